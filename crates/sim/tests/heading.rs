//! The heading channel end to end: the rudder's sign comes from the vehicle, a 6-DOF run holds
//! its initial heading, heading references wrap across ±180°, bad heading input is refused,
//! and a 20-run version of the realistic Monte Carlo stays bounded.

use auvdive_core::math::ssa;
use auvdive_sim::executor::{self, Observer, Outcome, Row};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::sweep::plan::Plan;
use auvdive_sim::toml_input::TomlSource;
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// ψ − ψ_d and ψ − ψ(0) extremes of a run after `after` [s].
#[derive(Default)]
struct HeadingLog {
    after: f64,
    psi0: Option<f64>,
    max_drift: f64,
    max_error: f64,
    last_psi: f64,
}

impl Observer for HeadingLog {
    fn observe(&mut self, row: &Row<'_>) {
        let psi = row.state.eta[5];
        let psi0 = *self.psi0.get_or_insert(psi);
        self.max_drift = self.max_drift.max(ssa(psi - psi0).abs());
        if row.t >= self.after {
            let e = ssa(psi - row.reference.psi_d).abs();
            self.max_error = self.max_error.max(e);
        }
        self.last_psi = psi;
    }
}

fn scenario(text: &str) -> Result<Scenario, auvdive_sim::Error> {
    Scenario::from_source(&TomlSource::new("<test>", text), Path::new("."))
}

fn run(s: &Scenario, after: f64) -> (Outcome, HeadingLog) {
    let mut log = HeadingLog {
        after,
        ..HeadingLog::default()
    };
    let report = executor::run(s, &mut log, &mut |_| {});
    (report.outcome, log)
}

/// A 6-DOF scenario of `vehicle` under sliding-mode depth control with `reference` lines.
fn six_dof(vehicle: &str, controller: &str, reference: &str) -> String {
    format!(
        "name = \"t\"\n[vehicle]\nbuiltin = \"{vehicle}\"\n[initial]\nz = 10.0\nu = 1.5\n\
         [controller]\n{controller}\n[reference]\ndepth = {{ kind = \"constant\", z = 10.0 }}\n\
         rpm = 1525.0\n{reference}\n[timing]\nt_final = 120.0\nh = 0.01\n"
    )
}

#[test]
fn a_positive_heading_step_turns_both_vehicles_to_starboard() {
    // Prestero's REMUS has N_uudr < 0, Fossen's > 0: the same law must turn both the right way.
    for vehicle in ["remus100", "remus100-fossen"] {
        for law in ["pid", "backstepping", "ismc"] {
            let text = six_dof(
                vehicle,
                &format!("kind = \"sliding-mode\"\nheading = {{ kind = \"{law}\" }}"),
                "heading = { kind = \"step\", psi0_deg = 0.0, psi1_deg = 30.0, t_step = 10.0 }",
            );
            let s = scenario(&text).unwrap();
            let (outcome, log) = run(&s, 110.0);
            assert_eq!(outcome, Outcome::Completed, "{vehicle} {law}");
            let psi = log.last_psi.to_degrees();
            assert!(
                (psi - 30.0).abs() < 2.0,
                "{vehicle} {law}: ψ(120 s) = {psi:.2}° (wanted 30°)"
            );
        }
    }
}

#[test]
fn a_six_dof_run_without_heading_reference_holds_its_initial_heading() {
    let s = Scenario::load(&scenarios().join("robust/remus-paper-20deg.toml")).unwrap();
    let (outcome, log) = run(&s, 0.0);
    assert_eq!(outcome, Outcome::Completed);
    // Issue 13's target: |ψ − ψ(0)| ≤ 2° throughout (it drifted by ~1,260° without the channel).
    assert!(
        log.max_drift.to_degrees() <= 2.0,
        "max |ψ − ψ(0)| = {:.2}°",
        log.max_drift.to_degrees()
    );
    // With the channel switched off the vehicle spirals: the test can fail.
    let text = std::fs::read_to_string(scenarios().join("robust/remus-paper-20deg.toml"))
        .unwrap()
        .replace(
            "kind = \"nn-backstepping-robust\"",
            "kind = \"nn-backstepping-robust\"\nheading = { kind = \"none\" }",
        );
    let (_, log) = run(&scenario(&text).unwrap(), 0.0);
    assert!(
        log.max_drift.to_degrees() > 90.0,
        "no spiral without a heading law"
    );
}

#[test]
fn the_initial_heading_is_held_and_a_turn_wraps_across_180_degrees() {
    // From ψ(0) = 170° held for 20 s, then a ramp to −170° the short way (+20° through 180°).
    let text = six_dof(
        "remus100",
        "kind = \"sliding-mode\"",
        "heading = { kind = \"ramp\", psi0_deg = 170.0, psi_end_deg = -170.0, rate_deg_s = 2.0, t_start = 20.0 }",
    )
    .replace("u = 1.5\n", "u = 1.5\npsi_deg = 170.0\n");
    let s = scenario(&text).unwrap();
    let (outcome, log) = run(&s, 60.0);
    assert_eq!(outcome, Outcome::Completed);
    assert!(
        log.max_error.to_degrees() < 1.0,
        "{:.3}°",
        log.max_error.to_degrees()
    );
    assert!(
        (ssa(log.last_psi - (-170f64).to_radians()))
            .abs()
            .to_degrees()
            < 1.0
    );
}

#[test]
fn steering_controllers_keep_their_own_rudder_unless_a_law_is_named() {
    let own = scenario(&six_dof("remus100-fossen", "kind = \"pvs-autopilot\"", "")).unwrap();
    assert!(own.heading.for_controller(&own.controller).is_none());
    let named = scenario(&six_dof(
        "remus100-fossen",
        "kind = \"pvs-autopilot\"\nheading = { kind = \"pid\" }",
        "",
    ))
    .unwrap();
    assert!(named.heading.for_controller(&named.controller).is_some());
    let names = executor::diagnostic_names(&named, &named.controller);
    assert_eq!(
        &names[names.len() - 3..],
        ["psi_error", "r_ref", "delta_r_unsat"]
    );
}

#[test]
fn bad_heading_input_is_refused_with_the_key() {
    let cases = [
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "psi_deg = 10.0\nheading = { kind = \"constant\", psi_deg = 5.0 }",
            ),
            "reference.heading",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"\nheading = { kind = \"pid\", kp = -1.0 }",
                "",
            ),
            "kp",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"\nheading = { kind = \"pid\", kq = 1.0 }",
                "",
            ),
            "kq",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "heading = { kind = \"ramp\", psi0_deg = 0.0, psi_end_deg = 90.0, rate_deg_s = 0.0 }",
            ),
            "rate_deg_s",
        ),
        (
            six_dof("remus100", "kind = \"sliding-mode\"", "psi_deg = nan"),
            "psi_deg",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"\nheading = { kind = \"pid\" }",
                "",
            )
            .replace("[vehicle]\n", "[vehicle]\nplant = \"diving\"\n"),
            "controller.heading",
        ),
    ];
    for (text, key) in cases {
        let e = scenario(&text).expect_err(key).to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
}

#[test]
fn twenty_runs_of_the_realistic_monte_carlo_stay_bounded() {
    // The committed sweep with its first 20 cases (paired: the same for every controller);
    // every run of the robust controller must complete inside the envelope.
    let path = scenarios().join("sweeps/realistic-mc.toml");
    let plan = Plan::load(&path).unwrap();
    assert!(plan.runs_per_point >= 1000 && plan.paired);
    for i in 0..20 {
        let s = plan.scenario(i).unwrap();
        assert_eq!(s.controller.kind(), "nn-backstepping-robust");
        let (outcome, _) = run(&s, 60.0);
        assert_eq!(outcome, Outcome::Completed, "run {i}");
    }
    // Paired: run r of the second grid point draws the same case.
    let a = plan.scenario(3).unwrap();
    let b = plan.scenario(plan.runs_per_point + 3).unwrap();
    assert_eq!(a.initial, b.initial);
    assert_eq!(a.reference, b.reference);
    assert_ne!(a.controller.kind(), b.controller.kind());
}
