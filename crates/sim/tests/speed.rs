//! The speed channel end to end: with `[reference] speed_mps` the propeller holds the speed
//! through water, which lets a buoyant vehicle keep its depth where constant rpm loses it; a
//! speed change is flown without passing the propeller limit; bad speed input is refused with
//! its key; and a scenario without a speed demand has no speed columns.

use auvdive_sim::executor::{self, Observer, Outcome, Row};
use auvdive_sim::metrics::{Metrics, MetricsAccumulator};
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::PathBuf;

fn vehicles() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../vehicles")
}

fn scenario(text: &str) -> Result<Scenario, auvdive_sim::Error> {
    Scenario::from_source(&TomlSource::new("<test>", text), &vehicles())
}

/// The paper trajectory on the rpm REMUS 100 with `buoyancy` \[N\], starting at `u0` \[m/s\] and
/// the trim rpm of 1.5 m/s, under the robust controller; `reference` adds lines.
fn paper(buoyancy: f64, u0: f64, reference: &str) -> String {
    format!(
        "name = \"t\"\n[vehicle]\nfile = \"remus100-rpm.toml\"\nplant = \"six-dof\"\n\
         buoyancy_error_n = {buoyancy:?}\n[initial]\nz = 7.0\nu = {u0:?}\nn_rpm = 1458.0\n\
         [controller]\nkind = \"nn-backstepping-robust\"\n[reference]\n\
         depth = {{ kind = \"paper\" }}\n{reference}\n[timing]\nt_final = 200.0\nh = 0.01\n\
         [envelope]\nmin_z = -2.0\n[metrics]\ntransient = 60.0\n"
    )
}

/// The largest |n| commanded and the last surge speed u.
#[derive(Default)]
struct Propeller {
    max_n_cmd: f64,
    last_u: f64,
}

impl Observer for Propeller {
    fn observe(&mut self, row: &Row<'_>) {
        self.max_n_cmd = self.max_n_cmd.max(row.command.n.abs());
        self.last_u = row.state.nu[0];
    }
}

fn run(s: &Scenario) -> (Outcome, Metrics, Propeller) {
    let mut observers = (MetricsAccumulator::for_scenario(s), Propeller::default());
    let report = executor::run(s, &mut observers, &mut |_| {});
    (report.outcome, observers.0.metrics(), observers.1)
}

#[test]
fn a_buoyant_vehicle_keeps_its_depth_when_the_propeller_holds_its_speed() {
    // Ablation: the same +10 N vehicle at the same trim rpm, held constant, climbs its dives
    // too slowly and loses the trajectory; with the speed held it follows.
    let constant = scenario(&paper(10.0, 1.5, "rpm = 1458.0")).unwrap();
    let held = scenario(&paper(10.0, 1.5, "speed_mps = 1.5")).unwrap();
    let (o1, m1, _) = run(&constant);
    let (o2, m2, p2) = run(&held);
    assert_eq!((o1, o2), (Outcome::Completed, Outcome::Completed));
    let (rms1, rms2) = (m1.rms_depth_error.unwrap(), m2.rms_depth_error.unwrap());
    assert!(rms1 > 0.5, "constant rpm: RMS {rms1} m");
    assert!(rms2 < 0.03, "speed held: RMS {rms2} m");
    assert!(m1.rms_speed_error.is_none());
    let e_u = m2.rms_speed_error.unwrap();
    assert!(e_u < 0.15, "RMS speed error {e_u} m/s");
    assert!(p2.max_n_cmd <= 2400.0);
}

#[test]
fn a_speed_change_is_flown_within_the_propeller_limit() {
    // Start at 1.5 m/s and hold 1.0 m/s: the loop slows the vehicle and settles on the demand
    // while the vehicle dives 7 → 12 m.
    let text = paper(0.0, 1.5, "speed_mps = 1.0").replace(
        "{ kind = \"paper\" }",
        "{ kind = \"step\", z0 = 7.0, z1 = 12.0, t_step = 20.0 }",
    );
    let s = scenario(&text).unwrap();
    let (outcome, m, p) = run(&s);
    assert_eq!(outcome, Outcome::Completed);
    assert!(p.max_n_cmd <= 2400.0);
    assert!(m.max_speed_error.unwrap() < 0.2, "{:?}", m.max_speed_error);
    assert!(m.rms_depth_error.unwrap() < 0.05, "{:?}", m.rms_depth_error);
    assert!((p.last_u - 1.0).abs() < 0.15, "u(200) = {}", p.last_u);
}

#[test]
fn the_speed_error_is_measured_through_the_water_a_current_step_included() {
    // A 0.3 m/s head current from 60 s on: the law holds the speed through water, so the
    // ground speed drops by 0.3 m/s and the speed metrics, of the true u_r, stay small.
    let text = paper(0.0, 1.5, "speed_mps = 1.5").replace(
        "[timing]",
        "[[faults]]\nt_start = 60.0\nkind = \"current-step\"\ndelta_ned = [-0.3, 0.0, 0.0]\n[timing]",
    );
    let s = scenario(&text).unwrap();
    let (outcome, m, p) = run(&s);
    assert_eq!(outcome, Outcome::Completed);
    let e_u = m.rms_speed_error.unwrap();
    assert!(e_u < 0.05, "RMS speed error {e_u} m/s");
    assert!((p.last_u - 1.2).abs() < 0.1, "ground u(200) = {}", p.last_u);
}

#[test]
fn a_sweep_designs_the_speed_law_on_the_nominal_vehicle() {
    // A run whose drag a sweep perturbed by 30 % gets the gains of the vehicle as named: a
    // design knows the nominal model only.
    let sweeps = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let plan =
        auvdive_sim::sweep::plan::Plan::load(&sweeps.join("realistic-mc-speed.toml")).unwrap();
    let run0 = plan.scenario(0).unwrap();
    // The same scenario file, its vehicle read from the file as named.
    let nominal =
        Scenario::from_file(&TomlSource::new("<test>", ""), &sweeps, run0.file.clone()).unwrap();
    assert_ne!(
        run0.vehicle.model, nominal.vehicle.model,
        "the sweep perturbs the vehicle"
    );
    let gains = |s: &Scenario| s.speed.unwrap().gains();
    assert_eq!(gains(&run0), gains(&nominal));
}

#[test]
fn a_scenario_without_a_speed_demand_has_no_speed_columns() {
    let s = scenario(&paper(0.0, 1.5, "rpm = 1458.0")).unwrap();
    assert!(s.speed.is_none());
    assert!(!s.diagnostic_names(&s.controller).contains(&"u_d"));
    let s = scenario(&paper(0.0, 1.5, "speed_mps = 1.5")).unwrap();
    let names = s.diagnostic_names(&s.controller);
    assert_eq!(
        &names[names.len() - 3..],
        ["u_d", "speed_error", "n_integral"]
    );
}

#[test]
fn bad_speed_input_is_refused_with_the_key() {
    let held = |extra: &str| paper(0.0, 1.5, &format!("speed_mps = 1.5\n{extra}"));
    let cases = [
        (held("rpm = 1000.0"), "reference.rpm"),
        (paper(0.0, 1.5, "speed_mps = nan"), "reference.speed_mps"),
        (paper(0.0, 1.5, "speed_mps = 0.1"), "reference.speed_mps"),
        // 3 m/s needs about 2,900 rpm, beyond the propeller's 2,400.
        (paper(0.0, 1.5, "speed_mps = 3.0"), "reference.speed_mps"),
        (
            held("").replace("plant = \"six-dof\"", "plant = \"diving\""),
            "reference.speed_mps",
        ),
        (
            held("").replace("file = \"remus100-rpm.toml\"", "builtin = \"remus100\""),
            "reference.speed_mps",
        ),
        (
            paper(0.0, 1.5, "").replace(
                "kind = \"nn-backstepping-robust\"",
                "kind = \"nn-backstepping-robust\"\nspeed = { kind = \"pi\" }",
            ),
            "controller.speed",
        ),
        (
            held("").replace(
                "kind = \"nn-backstepping-robust\"",
                "kind = \"nn-backstepping-robust\"\nspeed = { kind = \"pi\", bandwidth = -1.0 }",
            ),
            "controller.speed.bandwidth",
        ),
        (
            held("").replace(
                "kind = \"nn-backstepping-robust\"",
                "kind = \"nn-backstepping-robust\"\nspeed = { kind = \"pi\", omega = 1.0 }",
            ),
            "omega",
        ),
        // ω·Ts = 0.3 · 1 s: too fast a loop for its control period.
        (
            held("").replace("h = 0.01\n", "h = 0.01\nts = 1.0\n"),
            "controller.speed.bandwidth",
        ),
    ];
    for (text, key) in cases {
        let e = scenario(&text).expect_err(key).to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
}

#[test]
fn twenty_runs_of_the_speed_held_monte_carlo_stay_bounded_and_draw_the_same_cases() {
    // The committed speed-held sweep's first 20 cases: every run of the robust controller
    // completes inside the envelope with the speed law on; the cases are those of
    // realistic-mc.toml but for the propeller.
    let sweeps = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let held =
        auvdive_sim::sweep::plan::Plan::load(&sweeps.join("realistic-mc-speed.toml")).unwrap();
    let constant = auvdive_sim::sweep::plan::Plan::load(&sweeps.join("realistic-mc.toml")).unwrap();
    assert!(held.runs_per_point >= 1000 && held.paired);
    for i in 0..20 {
        let s = held.scenario(i).unwrap();
        let c = constant.scenario(i).unwrap();
        assert_eq!(s.controller.name(), "nn-backstepping-robust");
        let u_d = s.file.reference.speed_mps.expect("a speed demand");
        assert!(s.speed.is_some() && (1.0..=2.0).contains(&u_d));
        assert_eq!(s.initial.nu[0], u_d, "u(0) drawn with the speed (linked)");
        assert_eq!(s.initial.nu[0], c.initial.nu[0], "case {i}");
        assert_eq!(s.reference.depth, c.reference.depth, "case {i}");
        assert_eq!(s.environment, c.environment, "case {i}");
        let (outcome, _, _) = run(&s);
        assert_eq!(outcome, Outcome::Completed, "run {i}");
    }
}
