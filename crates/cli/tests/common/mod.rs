//! Test support shared by the CLI's integration tests.
#![allow(dead_code)]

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
