//! `nn-backstepping-robust` on the speed through water, at other cruise speeds and with a
//! buoyancy error (issue #13 items 3, 4 and 6), on the committed `scenarios/robust/` files
//! with gains or the environment changed in the text.

use auvdive_core::controllers::{Diagnostics, NnBacksteppingRobustDiagnostics};
use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robust")
}

/// The scenario `name` with `gains` (TOML inline-table body) given to the robust controller and
/// each `(from, to)` replaced in its text.
fn scenario(name: &str, gains: &str, edits: &[(&str, &str)]) -> Scenario {
    let mut text = std::fs::read_to_string(dir().join(format!("{name}.toml"))).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name}: no {from:?}");
        text = text.replace(from, to);
    }
    let kind = "kind = \"nn-backstepping-robust\"";
    assert!(text.contains(kind), "{name}");
    let text = text.replace(kind, &format!("{kind}\ngains = {{ {gains} }}"));
    Scenario::from_source(&TomlSource::new(name, text), &dir()).unwrap()
}

/// What a run did after `t_from`: depth errors, the smallest pitch limit, the last trim
/// fraction.
#[derive(Default)]
struct After {
    t_from: f64,
    sum_e2: f64,
    n: u64,
    max_e: f64,
    min_theta_lim: f64,
    trim_fraction: f64,
}

fn column(name: &str) -> usize {
    NnBacksteppingRobustDiagnostics::NAMES
        .iter()
        .position(|n| *n == name)
        .unwrap()
}

impl Observer for After {
    fn observe(&mut self, row: &Row<'_>) {
        if row.t < self.t_from {
            return;
        }
        let e = row.state.eta[2] - row.reference.z_d[0];
        self.sum_e2 += e * e;
        self.n += 1;
        self.max_e = self.max_e.max(e.abs());
        self.min_theta_lim = self.min_theta_lim.min(row.diagnostics[column("theta_lim")]);
        self.trim_fraction = row.diagnostics[column("trim_fraction")];
    }
}

impl After {
    fn rms(&self) -> f64 {
        (self.sum_e2 / self.n as f64).sqrt()
    }
}

fn run(s: &Scenario, t_from: f64) -> After {
    let mut a = After {
        t_from,
        min_theta_lim: f64::INFINITY,
        ..Default::default()
    };
    let report = executor::run(s, &mut a, &mut |_| {});
    assert!(
        matches!(report.outcome, executor::Outcome::Completed),
        "{}: {:?}",
        s.file.name,
        report.outcome
    );
    a
}

/// Paper trajectory in a 0.8 m/s head current, heading held: the ground surge is about 0.7 m/s
/// while u_r stays near 1.5. Scheduled on the ground surge the pitch limit collapses (measured
/// 14.8°, RMS 1.18 m); on u_r it stays at θ_max (34.4°, RMS 9.5 cm — the paper trajectory's
/// 0.5 m/s dive rate over 0.7 m/s of ground speed is near what any pitch can give; 3.4 cm with
/// the 1 s heave filter the defaults had before the realistic Monte Carlo's tail). (Before
/// the heading channel the vehicle spiralled, and 0.5 m/s of current already showed it: 11.5°
/// and 0.34 m against 34.4° and 1.1 cm.)
#[test]
fn speed_through_water_keeps_the_pitch_limit_in_a_current() {
    let current = [(
        "current_ned = [-0.3, 0.0, 0.0]",
        "current_ned = [-0.8, 0.0, 0.0]",
    )];
    let water = run(
        &scenario(
            "remus-paper-current",
            "schedule_on_ground_speed = false",
            &current,
        ),
        60.0,
    );
    let ground = run(
        &scenario(
            "remus-paper-current",
            "schedule_on_ground_speed = true",
            &current,
        ),
        60.0,
    );
    eprintln!(
        "u_r: RMS {:.4} m, min theta_lim {:.1} deg; ground: RMS {:.4} m, min theta_lim {:.1} deg",
        water.rms(),
        water.min_theta_lim.to_degrees(),
        ground.rms(),
        ground.min_theta_lim.to_degrees()
    );
    assert!(water.min_theta_lim > 30f64.to_radians() && water.rms() < 0.15);
    assert!(ground.min_theta_lim < 20f64.to_radians() && ground.rms() > 0.5);
}

/// Issue #13's target: 1.0 m/s cruise (thrust from rpm), a 10 → 30 m step at t = 20 s, within
/// 0.1 m of z_d from 60 s after the step on (measured 0.028 m). The former speed band, tuned
/// at 1.5 m/s, stalls the dive there (measured: 15.2 m off after 80 s).
#[test]
fn one_metre_per_second_step_settles_within_a_minute() {
    let s = run(&scenario("remus-step-1ms", "", &[]), 80.0);
    eprintln!("fin-authority: max |e| after 80 s {:.4} m", s.max_e);
    assert!(s.max_e <= 0.1, "{}", s.max_e);
    let band = run(
        &scenario(
            "remus-step-1ms",
            "pitch_limit_schedule = \"speed-band\"",
            &[],
        ),
        80.0,
    );
    eprintln!("speed-band: max |e| after 80 s {:.4} m", band.max_e);
    assert!(band.max_e > 0.5, "{}", band.max_e);
}

/// A 10 N positively buoyant vehicle holding 7 m at 1.5 m/s (a trim exists: about 15° of fin).
/// The measured heave fed forward and the adaptive trim moment take the error out (measured
/// 0.21 mm after 150 s; without the trim moment the weights' σ-leak leaves 0.85 mm); with both
/// off the heave the buoyancy causes stays in the depth loop (7.1 cm).
#[test]
fn buoyancy_error_is_rejected_where_a_trim_exists() {
    let hold = [(
        "depth = { kind = \"paper\" }",
        "depth = { kind = \"constant\", z = 7.0 }",
    )];
    let on = run(&scenario("remus-paper-buoyancy-plus10", "", &hold), 150.0);
    let no_trim = run(
        &scenario("remus-paper-buoyancy-plus10", "trim_bias = false", &hold),
        150.0,
    );
    let off = run(
        &scenario(
            "remus-paper-buoyancy-plus10",
            "trim_bias = false, heave_feedforward = 0.0",
            &hold,
        ),
        150.0,
    );
    eprintln!(
        "max |e| after 150 s: on {:.5} m (trim fraction {:.3}), trim off {:.5} m, both off {:.5} m",
        on.max_e, on.trim_fraction, no_trim.max_e, off.max_e
    );
    assert!(on.max_e <= 0.01 && on.max_e < no_trim.max_e, "{}", on.max_e);
    assert!(on.trim_fraction < -0.3 && on.trim_fraction > -1.0);
    assert!(off.max_e > 0.03, "{}", off.max_e);
}
