//! Helpers shared by the integration tests: where cargo put this build's artifacts, and a
//! recorded run of the paper scenario.
#![allow(dead_code)]

use auvdive_core::controllers::Reference;
use auvdive_sim::executor;
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use std::path::PathBuf;

use auvdive_capi::{
    AUVDIVE_OK, AuvdiveCommand, AuvdiveController, AuvdiveDiagnostics, AuvdiveError,
    AuvdiveMeasurement, AuvdiveReference, auvdive_create_from_toml, auvdive_destroy, auvdive_step,
};
use std::ffi::CString;
use std::ptr::null_mut;

/// `target/<profile>/`: the test executable lives in `target/<profile>/deps/`, whatever the
/// target directory is (`CARGO_TARGET_DIR`, `--target-dir` or the workspace's `target/`).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    assert_eq!(
        deps.file_name().unwrap(),
        "deps",
        "unexpected test location {exe:?}"
    );
    deps.parent().unwrap().to_path_buf()
}

/// The static library built from this crate for this test run.
pub fn staticlib() -> PathBuf {
    // `cargo build` puts it in target/<profile>/; `cargo test` leaves the one it builds with
    // the rlib in deps/ (cargo uplifts artifacts only for `build`).
    let mut p = profile_dir().join("libauvdive_capi.a");
    if !p.is_file() {
        p = profile_dir().join("deps").join("libauvdive_capi.a");
    }
    if !p.is_file() {
        // Neither (a test binary run on its own): build the staticlib in a target directory
        // of its own (the test's own is locked by the running cargo); this rebuilds every
        // dependency, which is why the two places above are looked at first.
        let target = profile_dir().parent().unwrap().join("capi-staticlib");
        let release = profile_dir().file_name().is_some_and(|n| n == "release");
        let mut cmd = std::process::Command::new(std::env::var("CARGO").unwrap_or("cargo".into()));
        cmd.args(["build", "-p", "auvdive-capi", "--lib", "--target-dir"])
            .arg(&target);
        if release {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("run cargo to build the staticlib");
        assert!(status.success(), "building the staticlib failed");
        p = target
            .join(if release { "release" } else { "debug" })
            .join("libauvdive_capi.a");
    }
    assert!(
        p.is_file(),
        "{} is missing (cargo builds it with the lib)",
        p.display()
    );
    p
}

/// An example binary of this crate (cargo test builds the examples).
pub fn example(name: &str) -> PathBuf {
    let p = profile_dir().join("examples").join(name);
    assert!(
        p.is_file(),
        "{} is missing: run the whole crate's tests (`cargo test -p auvdive-capi`), which build the examples",
        p.display()
    );
    p
}

/// One control step of a recorded Rust run.
#[derive(Debug, Clone)]
pub struct RecordedStep {
    pub t: f64,
    pub eta: [f64; 6],
    pub nu: [f64; 6],
    pub reference: Reference,
    pub dt: f64,
    pub command: [f64; 3],
    pub health: i32,
    pub diagnostics: Vec<f64>,
}

/// The paper scenario (`auvdive run paper`) run by the simulator library with every plant step
/// recorded, as the controller's inputs and outputs.
pub fn record_paper() -> (Scenario, Vec<RecordedStep>) {
    let scenario = Scenario::builtin("paper").unwrap().unwrap();
    assert_eq!(
        scenario.settings.control_every, 1,
        "the replay needs Ts = h"
    );
    let names = scenario.diagnostic_names(&scenario.controller);
    let mut ts = TimeSeries::new(1, &names);
    let report = executor::run(&scenario, &mut ts, &mut |_| {});
    ts.finish();
    assert_eq!(report.outcome, executor::Outcome::Completed);
    let col = |n: &str| ts.column_index(n).unwrap();
    let eta: Vec<usize> = ["x", "y", "z", "phi", "theta", "psi"].map(col).to_vec();
    let nu: Vec<usize> = ["u", "v", "w", "p", "q", "r"].map(col).to_vec();
    let cmd = ["delta_s_cmd", "delta_r_cmd", "n_cmd"].map(col);
    let (t_col, health_col) = (col("t"), col("health"));
    let diag: Vec<usize> = names.iter().map(|n| col(n)).collect();
    let steps = (0..ts.rows())
        .map(|i| {
            let row = ts.row(i);
            let t = row[t_col];
            RecordedStep {
                t,
                eta: std::array::from_fn(|j| row[eta[j]]),
                nu: std::array::from_fn(|j| row[nu[j]]),
                reference: scenario.reference.sample(t),
                dt: scenario.settings.ts,
                command: cmd.map(|j| row[j]),
                health: row[health_col] as i32,
                diagnostics: diag.iter().map(|&j| row[j]).collect(),
            }
        })
        .collect();
    (scenario, steps)
}

/// A handle made from TOML text by `auvdive_create_from_toml`, or its error.
// The error is the C struct the ABI fills.
#[allow(clippy::result_large_err)]
pub fn from_toml(text: &str) -> Result<*mut AuvdiveController, AuvdiveError> {
    let text = CString::new(text).unwrap();
    let mut out = null_mut();
    let mut err = AuvdiveError::default();
    // SAFETY: a NUL-terminated string and valid pointers.
    let rc = unsafe { auvdive_create_from_toml(text.as_ptr(), &mut out, &mut err) };
    if rc == AUVDIVE_OK {
        Ok(out)
    } else {
        assert!(out.is_null());
        assert_eq!(err.code, rc);
        Err(err)
    }
}

pub fn destroy(c: *mut AuvdiveController) {
    // SAFETY: a live handle, destroyed once.
    unsafe { auvdive_destroy(c) }
}

pub fn sample(t: f64) -> (AuvdiveMeasurement, AuvdiveReference) {
    (
        AuvdiveMeasurement {
            t,
            eta: [0.0, 0.0, 7.0 + 0.2 * t.sin(), 0.0, 0.03, 0.0],
            nu: [1.5, 0.0, 0.0, 0.0, 0.01 * t.cos(), 0.0],
        },
        AuvdiveReference {
            z_d: [7.0, 0.0, 0.0, 0.0],
            psi_d: 0.0,
            n_d: 1500.0,
        },
    )
}

pub fn step(
    c: *mut AuvdiveController,
    t: f64,
    dt: f64,
) -> (i32, AuvdiveCommand, AuvdiveDiagnostics) {
    let (m, r) = sample(t);
    let mut cmd = AuvdiveCommand::default();
    let mut d = AuvdiveDiagnostics::default();
    // SAFETY: valid pointers and a live handle.
    let h = unsafe { auvdive_step(c, &m, &r, dt, &mut cmd, &mut d) };
    (h, cmd, d)
}
