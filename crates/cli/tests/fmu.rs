//! `auvdive fmu` at the command line: what it writes and what it refuses. (The FMUs
//! themselves are tested through FMPy: crates/fmi/tests/test_fmpy.py.)

use std::process::Command;

fn auvdive(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn fmu_writes_the_file_and_refuses_to_overwrite_it_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper.fmu");
    let out_s = out.to_str().unwrap();
    let first = auvdive(&["fmu", "paper", "--what", "controller", "--out", out_s]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let size = std::fs::metadata(&out).unwrap().len();
    assert!(
        size > 100_000,
        "an FMU of {size} bytes has no library in it"
    );
    let again = auvdive(&["fmu", "paper", "--what", "controller", "--out", out_s]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let forced = auvdive(&["fmu", "paper", "--out", out_s, "--force"]);
    assert!(forced.status.success());
}

#[test]
fn fmu_names_a_wrong_kind_and_a_missing_library() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.fmu");
    let out_s = out.to_str().unwrap();
    let r = auvdive(&["fmu", "paper", "--what", "controler", "--out", out_s]);
    assert_eq!(r.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(
        stderr.contains("\"controler\"") && stderr.contains("`controller`"),
        "{stderr}"
    );
    let missing = dir.path().join("no-such-lib.so");
    let missing_s = missing.to_str().unwrap();
    let r = auvdive(&["fmu", "paper", "--library", missing_s, "--out", out_s]);
    assert_eq!(r.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&r.stderr).contains("no-such-lib.so"));
    assert!(!out.exists(), "a failed export left {out_s}");
}
