//! `auvdive trim` and `auvdive linearize` end to end: exit codes, printed values, files.

use std::path::PathBuf;
use std::process::Output;

mod common;
use common::auvdive;

fn scenario(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/robust")
        .join(name)
        .display()
        .to_string()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn trim_prints_the_trim_or_says_there_is_none() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario("remus-paper-20deg.toml");
    let o = auvdive(
        &["trim", &s, "--speed", "1.2", "--dive-rate", "0.2"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    for word in ["theta", "delta_s", "deg", "thrust", "residual"] {
        assert!(out.contains(word), "{word}: {out}");
    }
    let o = auvdive(&["trim", &s, "--buoyancy-error", "150"], dir.path());
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(
        text(&o).contains("no trim within the fin limit"),
        "{}",
        text(&o)
    );
    // Bad input: exit 2, named.
    let o = auvdive(&["trim", &s, "--speed", "-1"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--speed"));
    let o = auvdive(&["trim", "no-such-scenario.toml"], dir.path());
    assert_ne!(o.status.code(), Some(0));
}

#[test]
fn linearize_writes_json_and_csv_atomically_and_keeps_results_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario("remus-paper-20deg.toml");
    let o = auvdive(
        &["linearize", &s, "--speed", "1.544", "--out", "lin"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let lin = dir.path().join("lin");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(lin.join("linearization.json")).unwrap())
            .unwrap();
    let lon = &json["longitudinal"];
    assert_eq!(lon["states"], serde_json::json!(["w", "q", "z", "theta"]));
    assert_eq!(lon["inputs"], serde_json::json!(["delta_s"]));
    let eig = lon["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 4);
    assert!(
        eig.iter()
            .any(|e| (e["re"].as_f64().unwrap() + 2.19).abs() < 0.01),
        "{eig:?}"
    );
    assert_eq!(json["full"]["a"].as_array().unwrap().len(), 12);
    assert!(json["trim"]["residual"].as_f64().unwrap() <= 1e-9);
    let a = std::fs::read_to_string(lin.join("A.csv")).unwrap();
    assert!(
        a.starts_with("row,x,y,z,phi,theta,psi,u,v,w,p,q,r\nx,"),
        "{a}"
    );
    assert_eq!(a.lines().count(), 13);
    let b = std::fs::read_to_string(lin.join("B_longitudinal.csv")).unwrap();
    assert!(b.starts_with("row,delta_s\nw,"), "{b}");
    // No temporary files left (the output lock stays by design); an existing result is
    // kept without --force.
    assert!(std::fs::read_dir(&lin).unwrap().all(|e| {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        !name.starts_with('.') || name == auvdive_sim::output::LOCK_FILE
    }));
    std::fs::write(lin.join("A.csv"), "mine").unwrap();
    let o = auvdive(&["linearize", &s, "--out", "lin"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(lin.join("A.csv")).unwrap(), "mine");
    let o = auvdive(&["linearize", &s, "--out", "lin", "--force"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // No trim: exit 3 and nothing written.
    let o = auvdive(
        &["linearize", &s, "--buoyancy-error", "-150", "--out", "none"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(!dir.path().join("none").exists());
}

#[test]
fn compare_runs_lqr_beside_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    let body = std::fs::read_to_string(scenario("remus-step-20m.toml"))
        .unwrap()
        .replace("t_final = 200.0", "t_final = 20.0")
        .replace("transient = 60.0", "transient = 10.0");
    std::fs::write(&path, body).unwrap();
    let o = auvdive(
        &[
            "compare",
            "s.toml",
            "--controllers",
            "lqr,sliding-mode",
            "--out",
            "cmp",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let csv = std::fs::read_to_string(dir.path().join("cmp/compare.csv")).unwrap();
    assert!(csv.lines().any(|l| l.starts_with("lqr,")), "{csv}");
    let o = auvdive(&["list"], dir.path());
    assert!(text(&o).contains("lqr"));
}
