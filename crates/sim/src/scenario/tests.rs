//! The bad inputs a user can write in a scenario file, each refused by its section's check with
//! the file, the key and the value named. (The CLI's tests keep a few of them end to end: exit
//! code 2, the message's form, nothing written.)

use super::Scenario;
use crate::toml_input::TomlSource;
use std::path::Path;

/// A 2 s depth-PID run on a constant reference (also the CLI tests' base).
const BASE: &str = include_str!("../../tests/data/short-depth-pid.toml");

/// Each case: what it is, the text `from` in [`BASE`] and what replaces it, and the words the
/// message must hold (besides the file name).
type Case = (
    &'static str,
    &'static str,
    &'static str,
    &'static [&'static str],
);

fn refused(cases: &[Case]) {
    assert!(Scenario::from_source(&TomlSource::new("s.toml", BASE), Path::new(".")).is_ok());
    for (what, from, to, words) in cases {
        assert!(BASE.contains(from), "{what}: the base lacks {from:?}");
        let text = BASE.replace(from, to);
        let e = match Scenario::from_source(&TomlSource::new("s.toml", text), Path::new(".")) {
            Ok(_) => panic!("{what}: accepted"),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains("s.toml"),
            "{what}: the message does not name the file: {e}"
        );
        for w in *words {
            assert!(e.contains(w), "{what}: the message lacks {w:?}: {e}");
        }
    }
}

#[test]
fn the_file_must_fit_the_schema() {
    refused(&[
        (
            "unknown key",
            "h = 0.01",
            "h = 0.01\nstep = 3",
            &["step", "s.toml:15:"],
        ),
        (
            "misspelled key",
            "t_final = 2.0",
            "t_fianl = 2.0",
            &["t_fianl"],
        ),
        (
            "duplicate key",
            "h = 0.01",
            "h = 0.01\nh = 0.02",
            &["duplicate", "h"],
        ),
        (
            "missing table",
            "[timing]\nt_final = 2.0\nh = 0.01\n",
            "",
            &["timing"],
        ),
        ("wrong type", "h = 0.01", "h = \"fast\"", &["fast"]),
        ("empty", BASE, "", &["missing"]),
        (
            "bad name",
            "name = \"t\"",
            "name = \"../evil\"",
            &["name", "evil"],
        ),
    ]);
}

#[test]
fn timing_is_checked() {
    refused(&[
        ("h = 0", "h = 0.01", "h = 0.0", &["timing.h", "0"]),
        ("h < 0", "h = 0.01", "h = -0.01", &["timing.h", "-0.01"]),
        ("h = nan", "h = 0.01", "h = nan", &["timing.h", "NaN"]),
        ("h too coarse", "h = 0.01", "h = 0.5", &["timing.h", "0.5"]),
        (
            "t_final = inf",
            "t_final = 2.0",
            "t_final = inf",
            &["timing.t_final", "inf"],
        ),
        (
            "t_final < h",
            "t_final = 2.0",
            "t_final = 0.001",
            &["timing.t_final", "0.001"],
        ),
        (
            "ts not a multiple",
            "h = 0.01",
            "h = 0.01\nts = 0.015",
            &["timing.ts", "0.015"],
        ),
        (
            "every = 0",
            "[timing]",
            "[output]\nevery = 0\n[timing]",
            &["output.every", "0"],
        ),
    ]);
}

#[test]
fn the_vehicle_is_checked() {
    refused(&[
        (
            "unknown vehicle",
            "builtin = \"remus100\"",
            "builtin = \"remus9000\"",
            &["vehicle.builtin", "remus9000"],
        ),
        (
            "missing vehicle file",
            "builtin = \"remus100\"",
            "file = \"nope.toml\"",
            &["nope.toml"],
        ),
        (
            "fin limit 0",
            "[initial]",
            "stern_plane = { limit_deg = 0.0 }\n[initial]",
            &["vehicle.stern_plane.limit_deg", "0"],
        ),
        (
            "rate limit < 0",
            "[initial]",
            "stern_plane = { rate_limit_deg_s = -5.0 }\n[initial]",
            &["vehicle.stern_plane.rate_limit_deg_s", "-5"],
        ),
        (
            "buoyancy error too large",
            "builtin = \"remus100\"",
            "builtin = \"remus100\"\nbuoyancy_error_n = 1000.0",
            &["vehicle.buoyancy_error_n", "1000"],
        ),
    ]);
}

#[test]
fn controller_reference_and_initial_state_are_checked() {
    refused(&[
        (
            "negative gain",
            "kind = \"depth-pid\"",
            "kind = \"depth-pid\"\ngains = { kp_z = -1.0 }",
            &["controller.gains.kp_z", "-1"],
        ),
        (
            "reference above surface",
            "{ kind = \"constant\", z = 10.0 }",
            "{ kind = \"constant\", z = -3.0 }",
            &["reference.depth", "-3", "surface"],
        ),
        (
            "initial pitch outside envelope",
            "z = 10.0\nu = 1.5",
            "z = 10.0\nu = 1.5\ntheta_deg = 95.0",
            &["initial.theta_deg", "95"],
        ),
    ]);
}
