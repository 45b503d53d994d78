//! End-to-end tests of the `auvdive` binary: exit codes, result files, determinism and the
//! bad inputs a user can write (each must name the key and value and leave the
//! output directory untouched).

use std::path::PathBuf;
use std::process::{Command, Output};

mod common;
use common::{BASE, auvdive, stderr};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run `text` as a scenario into a fresh output directory.
fn run_text(text: &[u8]) -> (Output, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
    (o, dir)
}

#[test]
fn default_run_writes_results_and_completes() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(&["run", "--out", "res"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for f in ["timeseries.csv", "summary.json"] {
        assert!(dir.path().join("res").join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(dir.path().join("res/timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with(
            "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,delta_s_cmd,delta_s,delta_r_cmd,delta_r,"
        )
    );
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("res/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["outcome"]["kind"], "completed");
    assert!(summary["metrics"]["rms_depth_error"].as_f64().unwrap() < 0.5);
    assert_eq!(summary["scenario_hash"].as_str().unwrap().len(), 64);
}

#[test]
fn same_scenario_twice_gives_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for out in ["a", "b"] {
        let o = auvdive(&["run", "--out", out], dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let a = std::fs::read(dir.path().join("a/timeseries.csv")).unwrap();
    let b = std::fs::read(dir.path().join("b/timeseries.csv")).unwrap();
    assert!(a == b, "timeseries.csv differs between two identical runs");
}

#[test]
fn existing_results_are_kept_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(&["run", "--out", "res"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    let path = dir.path().join("res/timeseries.csv");
    std::fs::write(&path, "mine").unwrap();
    let o = auvdive(&["run", "--out", "res"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "mine");
    let o = auvdive(&["run", "--out", "res", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    assert_ne!(std::fs::read_to_string(&path).unwrap(), "mine");
}

#[test]
fn a_pitch_runaway_exits_3_with_data_and_no_nan() {
    let text = BASE
        .replace(
            "kind = \"depth-pid\"",
            "kind = \"open-loop\"\nschedule = [{ t = 0.0, delta_s_deg = 20.0 }]",
        )
        .replace("t_final = 2.0", "t_final = 60.0")
        .replace("z = 10.0\nu", "z = 100.0\nu")
        .replace(
            "{ kind = \"constant\", z = 10.0 }",
            "{ kind = \"constant\", z = 100.0 }",
        );
    let (o, dir) = run_text(text.as_bytes());
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("out/timeseries.csv")).unwrap();
    assert!(!csv.to_lowercase().contains("nan") && !csv.contains("inf"));
    assert!(csv.lines().count() > 10);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["outcome"]["kind"], "envelope-violated", "{summary}");
    assert_eq!(summary["outcome"]["what"]["kind"], "pitch-limit");
    assert!(summary["outcome"]["t"].as_f64().unwrap() > 0.0);
}

/// (what, scenario text, words the message must contain): one of each kind of failure end to
/// end (schema, range, a file that cannot be read). Every other bad input is a unit test beside
/// its section's check (`crates/sim/src/scenario/tests.rs`).
fn bad_cases() -> Vec<(&'static str, Vec<u8>, Vec<&'static str>)> {
    let r = |from: &str, to: &str| BASE.replace(from, to).into_bytes();
    vec![
        ("h = 0", r("h = 0.01", "h = 0.0"), vec!["timing.h", "0"]),
        (
            "unknown key",
            r("h = 0.01", "h = 0.01\nstep = 3"),
            vec!["step", "s.toml:15:"],
        ),
        ("empty file", Vec::new(), vec!["missing"]),
        ("not UTF-8", vec![0xff, 0xfe, 0x00, 0x41], vec!["UTF-8"]),
        (
            "missing vehicle file",
            r("builtin = \"remus100\"", "file = \"nope.toml\""),
            vec!["nope.toml"],
        ),
    ]
}

#[test]
fn bad_inputs_exit_2_name_key_and_value_and_write_nothing() {
    for (what, text, words) in bad_cases() {
        let (o, dir) = run_text(&text);
        let err = stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{what}: exit {:?}, stderr {err}",
            o.status.code()
        );
        assert!(
            err.contains("s.toml"),
            "{what}: message does not name the file: {err}"
        );
        for w in words {
            assert!(err.contains(w), "{what}: message lacks {w:?}: {err}");
        }
        assert!(
            !dir.path().join("out").exists(),
            "{what}: output directory was created"
        );
    }
}

#[test]
fn bad_vehicle_files_are_refused_with_file_and_key() {
    let base = std::fs::read_to_string(repo().join("vehicles/remus100.toml")).unwrap();
    let cases = [
        ("weight = 299.0 ", "weight = 0.0 ", "hydrodynamics.weight"),
        ("z_wdot = -35.5", "z_wdot = 100.0", "positive definite"),
        ("m_uw = 24.0", "m_uw = nan", "hydrodynamics.m_uw"),
        (
            "limit_deg = 20.0        # amplitude limit [deg] (MSS",
            "limit_deg = -1.0 # (MSS",
            "actuators.stern_plane.limit_deg",
        ),
    ];
    for (from, to, key) in cases {
        assert!(
            base.contains(from),
            "fixture text {from:?} not in vehicle file"
        );
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("v.toml"), base.replacen(from, to, 1)).unwrap();
        let s = BASE.replace("builtin = \"remus100\"", "file = \"v.toml\"");
        std::fs::write(dir.path().join("s.toml"), s).unwrap();
        let o = auvdive(&["run", "s.toml", "--out", "out"], dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains("v.toml") && err.contains(key), "{to}: {err}");
        assert!(!dir.path().join("out").exists());
    }
}

#[test]
fn huge_file_is_refused() {
    let mut text = BASE.as_bytes().to_vec();
    text.extend(std::iter::repeat_n(b'#', 5 * 1024 * 1024));
    let (o, dir) = run_text(&text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("limited"), "{}", stderr(&o));
    assert!(!dir.path().join("out").exists());
}

#[test]
fn check_accepts_every_example_scenario_and_each_runs() {
    let mut n = 0;
    for entry in std::fs::read_dir(repo().join("scenarios")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            n += 1;
            let o = auvdive(&["check", p.to_str().unwrap()], &repo());
            assert_eq!(o.status.code(), Some(0), "{}: {}", p.display(), stderr(&o));
            let out = tempfile::tempdir().unwrap();
            let o = auvdive(
                &[
                    "run",
                    p.to_str().unwrap(),
                    "--out",
                    out.path().to_str().unwrap(),
                    "--force",
                ],
                &repo(),
            );
            assert!(
                matches!(o.status.code(), Some(0) | Some(3)),
                "{}: {}",
                p.display(),
                stderr(&o)
            );
        }
    }
    assert!(n >= 2, "expected example scenarios, found {n}");
}

#[test]
fn list_names_vehicles_controllers_and_scenarios() {
    let o = auvdive(&["list"], &repo());
    let s = String::from_utf8_lossy(&o.stdout);
    for w in [
        "remus100",
        "depth-pid",
        "open-loop",
        "depth-pid-step",
        "[default]",
    ] {
        assert!(s.contains(w), "list lacks {w}: {s}");
    }
}

#[test]
fn compare_writes_a_row_per_controller() {
    let dir = tempfile::tempdir().unwrap();
    let text = BASE.replace("t_final = 2.0", "t_final = 5.0");
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let kinds = "depth-pid,nn-backstepping-robust,sliding-mode,backstepping,nn-backstepping";
    let o = auvdive(
        &["compare", "s.toml", "--controllers", kinds, "--out", "cmp"],
        dir.path(),
    );
    assert!(
        matches!(o.status.code(), Some(0) | Some(3)),
        "{}",
        stderr(&o)
    );
    let csv = std::fs::read_to_string(dir.path().join("cmp/compare.csv")).unwrap();
    let md = std::fs::read_to_string(dir.path().join("cmp/compare.md")).unwrap();
    assert_eq!(csv.lines().count(), 1 + kinds.split(',').count(), "{csv}");
    for k in kinds.split(',') {
        assert!(
            csv.lines().any(|l| l.starts_with(&format!("{k},"))),
            "no row for {k}: {csv}"
        );
        assert!(md.contains(&format!("| {k} |")), "no markdown row for {k}");
    }
    for f in ["depth_error.png", "pitch.svg", "fins.png"] {
        assert!(dir.path().join("cmp").join(f).exists(), "{f} missing");
    }
    let o = auvdive(
        &[
            "compare",
            "s.toml",
            "--controllers",
            "pid-9000",
            "--out",
            "cmp2",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pid-9000"), "{}", stderr(&o));
    assert!(!dir.path().join("cmp2").exists());
}

#[test]
fn compare_says_which_form_of_the_peer_autopilot_ran() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), BASE).unwrap();
    let o = auvdive(
        &[
            "compare",
            "s.toml",
            "--controllers",
            "pvs-autopilot,pvs-autopilot:none,depth-pid",
            "--out",
            "cmp",
        ],
        dir.path(),
    );
    assert!(
        matches!(o.status.code(), Some(0) | Some(3)),
        "{}",
        stderr(&o)
    );
    let csv = std::fs::read_to_string(dir.path().join("cmp/compare.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        // `feasible` (issue 14 item 19) is appended after `form`, the integral and step
        // metrics (issue 15 item 4) after it, the heading step's after those.
        header.contains(
            ",max_abs_delta_s_cmd,rms_heading_error,max_heading_error,form,feasible,iae_depth,"
        ) && header.ends_with(
            ",step_rise_time,step_settling_time,step_overshoot,heading_step_rise_time,\
             heading_step_settling_time,heading_step_overshoot"
        ),
        "{header}"
    );
    let row = |k: &str| {
        csv.lines()
            .find(|l| l.starts_with(&format!("{k},")))
            .unwrap_or_else(|| panic!("no row {k}: {csv}"))
            .to_owned()
    };
    // Prestero's REMUS: N_uudr < 0, so the peer's law runs with the rudder sign -1.
    let peer = row("pvs-autopilot");
    assert!(
        peer.contains(
            ",\"reference_filter = peer, rudder sign -1 (vehicle); default gains\",true,"
        ),
        "{peer}"
    );
    let none = row("pvs-autopilot:none");
    assert!(none.contains("reference_filter = none"), "{none}");
    assert!(
        row("depth-pid").contains(",\"scenario gains\",true,"),
        "{csv}"
    );
    let md = std::fs::read_to_string(dir.path().join("cmp/compare.md")).unwrap();
    assert!(md.contains("| controller | form | outcome |"), "{md}");
    let o = auvdive(
        &[
            "compare",
            "s.toml",
            "--controllers",
            "sliding-mode:none",
            "--out",
            "cmp2",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("sliding-mode:none"), "{}", stderr(&o));
    assert!(!dir.path().join("cmp2").exists());
}

/// Issue 15 item 6: `--set KEY=VALUE` changes one value of a scenario on `check`, `run` and
/// `compare`, validated like the file (a bad value names its key, exit 2), recorded in
/// summary.json's source; a mistyped built-in name gets a suggestion.
#[test]
fn set_changes_one_value_and_is_validated_like_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(
        &["check", "paper", "--set", "controller.gains.k1=-1"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("controller.gains.k1") && e.contains("> 0"),
        "{e}"
    );
    let o = auvdive(&["check", "paper", "--set", "k1"], dir.path());
    assert!(stderr(&o).contains("KEY=VALUE"), "{}", stderr(&o));
    let o = auvdive(
        &[
            "run",
            "depth-pid-step",
            "--set",
            "timing.t_final=5.0",
            "--set",
            "metrics.transient=1",
            "--set",
            "controller.gains.kp_z=0.2",
            "--out",
            "r",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.path().join("r/summary.json")).unwrap();
    assert!(
        summary.contains(
            "--set timing.t_final=5.0 --set metrics.transient=1 --set controller.gains.kp_z=0.2"
        ),
        "{summary}"
    );
    assert!(summary.contains("\"simulated_time_s\": 5.0"), "{summary}");
    let o = auvdive(
        &[
            "compare",
            "depth-pid-step",
            "--set",
            "timing.t_final=2.0",
            "--set",
            "metrics.transient=0.5",
            "--controllers",
            "depth-pid",
            "--out",
            "c",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvdive(&["run", "papr"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean the built-in scenario `paper`"),
        "{}",
        stderr(&o)
    );
    // The same for controller and vehicle names.
    let o = auvdive(
        &["compare", "paper", "--controllers", "nn-backsteping"],
        dir.path(),
    );
    assert!(
        stderr(&o).contains("did you mean `nn-backstepping`?"),
        "{}",
        stderr(&o)
    );
    let o = auvdive(
        &["check", "paper", "--set", "vehicle.builtin=remus10"],
        dir.path(),
    );
    assert!(
        stderr(&o).contains("did you mean `remus100`?"),
        "{}",
        stderr(&o)
    );
}

/// Issue 15 item 4: the run page's table gives every metric with its unit, in degrees where
/// the value is an angle, and to 4 significant digits (no 17-digit floats).
#[test]
fn the_run_page_table_has_units_and_four_digits() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(
        &["run", "depth-pid-step", "--out", "r", "--html"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.path().join("r/report.html")).unwrap();
    for label in [
        "RMS depth error [m]",
        "max |θ| [deg]",
        "stern plane at its limit [%]",
        "IAE depth [m·s]",
        "step: rise time, 10–90 % [s]",
    ] {
        assert!(
            html.contains(&format!("<td>{label}</td>")),
            "no row {label:?}"
        );
    }
    let table = &html[html.find("<table").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    let long = table
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .find(|w| {
            // Significant digits: those after the leading zeros (0.02505 has 4).
            let significant = w.trim_start_matches(['0', '.']);
            w.contains('.') && significant.chars().filter(char::is_ascii_digit).count() > 4
        });
    assert!(
        long.is_none(),
        "a number with more than 4 significant digits: {long:?}"
    );
}

/// Issue 15 target: the paper run's page (all its charts and the 3-D view, plotly.js inside)
/// stays at most 3 MB: the cartesian bundle of plotly.js and values drawn with 6 significant
/// digits (the time series keeps full precision).
#[test]
fn the_paper_run_page_is_at_most_3_mb() {
    let dir = tempfile::tempdir().unwrap();
    let o = auvdive(&["run", "paper", "--out", "r", "--html"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(dir.path().join("r/report.html")).unwrap();
    assert!(html.len() <= 3_000_000, "{} bytes", html.len());
    assert!(html.contains("<canvas id=\"trajectory-0\""));
    // Full precision stays in the CSV: its values have more digits than the page draws.
    let csv = std::fs::read_to_string(dir.path().join("r/timeseries.csv")).unwrap();
    let long = csv
        .split([',', '\n'])
        .filter(|c| c.trim_start_matches('-').replace('.', "").len() > 10)
        .count();
    assert!(long > 1000, "{long} long values in the CSV");
}

/// `bench` counts instructions per step with valgrind when there is one, and says why there
/// is no figure when there is not (here: a PATH without it).
#[test]
fn bench_says_why_it_has_no_instruction_count() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(["bench", "--repeat", "1"])
        .current_dir(dir.path())
        .env("PATH", dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("whole scenario")
            && out.contains("instructions per step: no figure (valgrind is not installed)"),
        "{out}"
    );
    // What the count runs under callgrind: the scenario once, printing the steps it made
    // (the paper's 200 s at h = 0.01 s).
    let once = auvdive(&["bench", "paper", "--count-one-run"], dir.path());
    assert!(once.status.success(), "{}", stderr(&once));
    assert_eq!(String::from_utf8_lossy(&once.stdout).trim(), "20000");
    let skipped = auvdive(&["bench", "--repeat", "1", "--no-instructions"], dir.path());
    assert!(skipped.status.success(), "{}", stderr(&skipped));
    assert!(!String::from_utf8_lossy(&skipped.stdout).contains("instructions"));
}
