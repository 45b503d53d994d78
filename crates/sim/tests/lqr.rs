//! The `lqr` baseline: its design (Riccati solution, stable discrete loop at every speed) and
//! its flight on the 6-DOF REMUS 100 (docs/trim-linearize.md).

use auvdive_core::vehicles::Plant;
use auvdive_sim::analysis::lqr::{self, LqrDesign};
use auvdive_sim::executor::{self, Outcome};
use auvdive_sim::metrics::MetricsAccumulator;
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use auvdive_sim::vehicle::Vehicle;
use std::path::PathBuf;

fn robust(name: &str, kind: &str) -> Scenario {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robust");
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    let text = text.replace(
        "kind = \"nn-backstepping-robust\"",
        &format!("kind = \"{kind}\""),
    );
    Scenario::from_source(&TomlSource::new(name, text), &dir).unwrap()
}

#[test]
fn design_is_stable_at_every_speed_and_solves_the_riccati_equation() {
    let v = Vehicle::builtin("remus100").unwrap().unwrap().model;
    let d = LqrDesign::default();
    for &u in &d.speeds {
        let s = lqr::design_at(&v, 0.0, 0.01, &d, u).unwrap();
        let q = auvdive_core::nalgebra::DMatrix::from_diagonal(
            &auvdive_core::nalgebra::DVector::from_vec(vec![
                d.q_w, d.q_q, d.q_z, d.q_theta, d.q_xi,
            ]),
        );
        let r = auvdive_core::nalgebra::DMatrix::from_element(1, 1, d.r_delta_s);
        let res = lqr::dare_residual(&s.phi, &s.gamma, &q, &r, &s.p);
        let rho = s.closed_loop.iter().copied().fold(0.0, f64::max);
        println!(
            "U = {u:.1}: K = {:?}, e_max = {:.2} m, residual {res:.1e}, spectral radius {rho:.6}",
            s.point.k, s.point.depth_error_max
        );
        assert!(res <= 1e-8 * s.p.amax(), "{res}");
        assert!(rho < 1.0);
        // Depth too deep (z − z_d > 0) must pitch the nose up: δs < 0 (δs > 0 is nose down).
        assert!(s.point.k[2] > 0.0, "{:?}", s.point.k);
    }
    let g = lqr::design(&v, 0.0, 0.01, &d).unwrap();
    assert_eq!(g.len, d.speeds.len());
    // A bad weight names itself.
    let bad = LqrDesign {
        r_delta_s: 0.0,
        ..LqrDesign::default()
    };
    assert_eq!(
        lqr::design(&v, 0.0, 0.01, &bad).unwrap_err().key,
        "r_delta_s"
    );
}

/// A 20 m step from rest at the surface on the 6-DOF REMUS, 20° fins: lqr reaches the depth,
/// holds it, and never commands beyond the fin limit.
#[test]
fn lqr_holds_a_depth_step_on_the_6dof_remus_within_the_fin_limit() {
    let s = robust("remus-step-20m.toml", "lqr");
    let limit = s.plant.actuators().stern_plane.limit;
    let mut m = MetricsAccumulator::new(120.0, s.plant.actuators().stern_plane);
    let report = executor::run(&s, &mut m, &mut |_| {});
    let m = m.metrics();
    println!("{:?}\n{m:?}", report.outcome);
    assert_eq!(report.outcome, Outcome::Completed);
    assert!(m.max_abs_delta_s_cmd <= limit * (1.0 + 1e-12), "{m:?}");
    assert!(m.max_abs_delta_s <= limit * (1.0 + 1e-12), "{m:?}");
    // From t = 120 s on (the dive takes about a minute): within 5 cm of 20 m.
    assert!(m.max_depth_error.unwrap() < 0.05, "{m:?}");
}
