//! End-to-end regression tests of issue 14 (hardening, round 2) through the binary.

mod common;
use common::{BASE, auvdive, stderr, stdout};

/// Write `text` as `s.toml` in a fresh directory.
fn scenario_dir(text: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    dir
}

/// Item 1: the issue's reproducer (ω = 1e308) exits 2 naming the key, writes nothing.
#[test]
fn item1_overflowing_reference_exits_2_and_writes_nothing() {
    let dir = scenario_dir(&BASE.replace(
        r#"depth = { kind = "constant", z = 10.0 }"#,
        r#"depth = { kind = "sines", offset = 20.0, terms = [{ amplitude = 2.0, omega = 1e308 }] }"#,
    ));
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("reference.depth.terms.0.omega"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("out").exists());
}

/// Item 1: a controller held on every update (depth sensor off throughout) ends "held", exit 3;
/// no NaN is printed as a metric.
#[test]
fn item1_controller_held_throughout_exits_3() {
    let text =
        format!("{BASE}\n[[faults]]\nkind = \"sensor-off\"\nsensor = \"depth\"\nt_start = 0.0\n");
    let dir = scenario_dir(&text);
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("held"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("NaN"), "{}", stdout(&o));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(summary.contains("\"kind\": \"held\""), "{summary}");
}

/// Item 10: `run --force` without `--html` removes the previous run's report.html (it would
/// describe the old results); with `--html` it is written anew.
#[test]
fn item10_run_force_drops_the_previous_report() {
    let dir = scenario_dir(BASE);
    let o = auvdive(&["run", "s.toml", "--out", "out", "--html"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = dir.path().join("out/report.html");
    assert!(report.exists());
    let o = auvdive(&["run", "s.toml", "--out", "out", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !report.exists(),
        "a stale report.html was left beside the new results"
    );
    assert!(dir.path().join("out/summary.json").exists());
}

/// Item 18: `bench --repeat 0` is refused (it printed a median of no runs).
#[test]
fn item18_bench_needs_at_least_one_repetition() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(&["bench", "--repeat", "0"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--repeat"), "{}", stderr(&o));
}
