//! Test support shared by the CLI's integration tests.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run the `auvdive` binary with `args` in `cwd`.
pub fn auvdive(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run auvdive")
}

/// Its standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Its standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A 2 s depth-PID scenario holding 10 m: the base of the single-run tests (shared with the
/// scenario's unit tests in `crates/sim`; its first line is blank, so line numbers in the
/// messages count from 2).
pub const BASE: &str = include_str!("../../../sim/tests/data/short-depth-pid.toml");

/// A 2 s depth-PID scenario on a sine reference: the base of the small sweeps the tests run.
pub const SHORT_BASE: &str = r#"
name = "short"
[vehicle]
builtin = "remus100"
[initial]
z = 10.0
u = 1.5
[controller]
kind = "depth-pid"
[reference]
depth = { kind = "sines", offset = 10.0, terms = [{ amplitude = 1.0, omega = 0.3 }] }
[timing]
t_final = 2.0
h = 0.01
"#;

/// A 2 × 2 grid over [`SHORT_BASE`] (the depth-error limit × the sine's amplitude) in which
/// the 1 cm limit makes the runs with amplitude 2 diverge: failed cells for the maps.
pub const FAILING_GRID_AXES: &str = r#"
[[grid]]
key = "envelope.max_depth_error"
values = [0.01, 50.0]
[[grid]]
key = "reference.depth.terms.0.amplitude"
values = [0.0, 2.0]
"#;
