//! The heading channel end to end: the rudder's sign comes from the vehicle, a 6-DOF run holds
//! its initial heading, heading references wrap across ±180°, a waypoint path is flown by
//! line-of-sight guidance, bad heading input is refused, and a 20-run version of the realistic Monte Carlo stays bounded.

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

/// Closest approach to each waypoint and the last cross-track error of a waypoint run.
struct TrackLog {
    points: Vec<[f64; 2]>,
    closest: Vec<f64>,
    last: [f64; 3],
    psi_d_changed: bool,
    first_psi_d: Option<f64>,
}

impl TrackLog {
    fn new(points: Vec<[f64; 2]>) -> Self {
        Self {
            closest: vec![f64::INFINITY; points.len()],
            points,
            last: [0.0; 3],
            psi_d_changed: false,
            first_psi_d: None,
        }
    }
}

impl Observer for TrackLog {
    fn observe(&mut self, row: &Row<'_>) {
        let (x, y) = (row.state.eta[0], row.state.eta[1]);
        for (p, c) in self.points.iter().zip(self.closest.iter_mut()) {
            *c = c.min((x - p[0]).hypot(y - p[1]));
        }
        self.last = [x, y, row.state.eta[5]];
        let first = *self.first_psi_d.get_or_insert(row.reference.psi_d);
        self.psi_d_changed |= (row.reference.psi_d - first).abs() > 0.1;
    }
}

#[test]
fn a_waypoint_path_is_flown_leg_by_leg_and_its_last_line_is_kept() {
    // A box from (0, 0): 150 m north, 150 m east, then back west along y = 0 northwards of it.
    let points = vec![[150.0, 0.0], [150.0, 150.0], [0.0, 150.0]];
    let text = six_dof(
        "remus100",
        "kind = \"nn-backstepping-robust\"",
        "heading = { kind = \"waypoints\", points = [[150.0, 0.0], [150.0, 150.0], [0.0, 150.0]] }",
    )
    .replace("t_final = 120.0", "t_final = 420.0");
    let s = scenario(&text).unwrap();
    let mut log = TrackLog::new(points);
    let report = executor::run(&s, &mut log, &mut |_| {});
    assert_eq!(report.outcome, Outcome::Completed);
    // Each waypoint reached within twice the default acceptance radius (5 m) ...
    for (i, c) in log.closest.iter().enumerate() {
        assert!(*c < 10.0, "waypoint {i}: closest approach {c:.1} m");
    }
    // ... and past the last one the vehicle keeps to the last leg's line, heading south.
    let [x, y, psi] = log.last;
    assert!(
        x < -50.0,
        "x = {x:.1} m: still flying south past the last waypoint"
    );
    assert!((y - 150.0).abs() < 1.0, "cross-track {:.2} m", y - 150.0);
    assert!(ssa(psi - std::f64::consts::PI).abs().to_degrees() < 3.0);
    assert!(
        log.psi_d_changed,
        "ψ_d comes from the guidance, not a constant"
    );
}

#[test]
fn integral_los_takes_up_the_cross_track_offset_of_a_cross_current() {
    // The committed survey in a 0.2 m/s current from the east: the last leg runs along
    // y = 80 m. Plain LOS (κ = 0) holds e = −Δ·tan β there (β ≈ 7.5°: about 1.3 m).
    let path = scenarios().join("remus-survey-waypoints.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let offset = |text: &str| {
        let s = scenario(text).unwrap();
        let mut log = TrackLog::new(vec![]);
        assert_eq!(
            executor::run(&s, &mut log, &mut |_| {}).outcome,
            Outcome::Completed
        );
        (log.last[1] - 80.0).abs()
    };
    let integral = offset(&text);
    let plain = offset(&text.replace(
        "acceptance_radius = 5.0",
        "acceptance_radius = 5.0, integral_gain = 0.0",
    ));
    assert!(integral < 0.1, "integral LOS: {integral:.3} m off the line");
    assert!(plain > 1.0, "plain LOS: {plain:.3} m off the line");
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
    let names = named.diagnostic_names(&named.controller);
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
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "heading = { kind = \"waypoints\", points = [[100.0, 0.0], [102.0, 0.0]] }",
            ),
            "reference.heading.points.1",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "heading = { kind = \"waypoints\", points = [] }",
            ),
            "reference.heading.points",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "heading = { kind = \"waypoints\", points = [[100.0, 0.0]], lookahead = -1.0 }",
            ),
            "reference.heading.lookahead",
        ),
        (
            six_dof(
                "remus100",
                "kind = \"sliding-mode\"",
                "heading = { kind = \"waypoints\", points = [[100.0, 1e300]] }",
            ),
            "reference.heading.points.0.1",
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
        assert_eq!(s.controller.name(), "nn-backstepping-robust");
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
