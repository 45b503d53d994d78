//! Physics of the Prestero REMUS 100: inertia matrix, energy, trim and fin sign.
mod common;

use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::math::deg2rad;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{Plant, Prestero, RigidBodyModel, SixDof};
use nalgebra::Vector6;

fn run(plant: &impl Plant, x0: PlantState, h: f64, t_end: f64, integ: Integrator) -> PlantState {
    let env = Environment::default();
    let n = (t_end / h).round() as usize;
    let mut x = x0;
    for k in 0..n {
        x = integ.step(|t, s| plant.derivative(t, s, &env), k as f64 * h, &x, h);
    }
    x
}

/// M = M_RB + M_A is symmetric positive definite and its stored inverse is the inverse.
#[test]
fn mass_matrix_is_spd_and_inverted() {
    let v = common::remus100();
    let m = v.mass_matrix();
    assert!((m - m.transpose()).abs().max() < 1e-12);
    let eig = m.symmetric_eigen().eigenvalues;
    assert!(eig.min() > 0.0, "eigenvalues {eig}");
    let err = (m * v.mass_matrix_inv() - nalgebra::Matrix6::identity())
        .abs()
        .max();
    assert!(err < 1e-12, "M·M⁻¹ − I = {err}");
}

/// The added-mass cross terms derived from M_A equal Prestero's table (M_rp, N_pq: ±0.06,
/// his rounding, see the module doc of `prestero`).
#[test]
fn derived_cross_terms_match_prestero_table() {
    let v = common::remus100();
    let table = [
        -35.5, -1.93, 35.5, -1.93, 35.5, 1.93, -35.5, 1.93, -1.93, 4.86, -1.93, -4.86,
    ];
    let derived = v.added_mass_cross_terms();
    for (i, (d, t)) in derived.iter().zip(table).enumerate() {
        let tol = if i == 9 || i == 11 { 0.06 } else { 1e-12 };
        assert!((d - t).abs() <= tol, "term {i}: derived {d}, table {t}");
    }
}

/// A non-positive-definite inertia matrix is refused at construction.
#[test]
fn non_physical_added_mass_is_refused() {
    let mut p = common::remus100_params();
    p.z_wdot = 100.0; // negative effective heave mass
    let err = Prestero::new(p, common::actuators(20.0)).unwrap_err();
    assert!(err.requirement.contains("positive definite"), "{err}");
    let mut p = common::remus100_params();
    p.m_uw = f64::NAN;
    let err = Prestero::new(p, common::actuators(20.0)).unwrap_err();
    assert_eq!(err.name, "m_uw");
}

/// Unforced and undamped, the vehicle conserves kinetic + potential energy: with drag, lift,
/// fins and propeller removed only the inertia, Coriolis and restoring terms remain, and C(ν)
/// does no work. RK4 at 0.005 s over 100 s (at 0.01 s the roll mode, ≈ 5 rad/s with
/// I_xx = 0.177 kg·m², leaves 6e-6 of integration error).
#[test]
fn unforced_undamped_energy_is_conserved() {
    let mut p = common::remus100_params();
    for c in [
        &mut p.x_uu,
        &mut p.y_vv,
        &mut p.y_rr,
        &mut p.z_ww,
        &mut p.z_qq,
        &mut p.k_pp,
        &mut p.m_ww,
        &mut p.m_qq,
        &mut p.n_vv,
        &mut p.n_rr,
        &mut p.z_uu_ds,
        &mut p.m_uu_ds,
        &mut p.y_uu_dr,
        &mut p.n_uu_dr,
    ] {
        *c = 0.0;
    }
    // Lift parts zero: combined = added-mass part only.
    p.y_uv = 0.0;
    p.z_uw = 0.0;
    p.y_ur = p.x_udot;
    p.z_uq = -p.x_udot;
    p.m_uw = p.x_udot - p.z_wdot;
    p.m_uq = -p.z_qdot;
    p.n_uv = p.y_vdot - p.x_udot;
    p.n_ur = p.y_rdot;
    p.propulsion = auvdive_core::vehicles::Propulsion::Constant {
        x_prop: 0.0,
        k_prop: 0.0,
    };
    let v = Prestero::new(p, common::actuators(20.0)).unwrap();
    let energy = |x: &PlantState| v.kinetic_energy(&x.nu) + v.potential_energy(&x.eta);
    let plant = SixDof::new(v.clone());
    let x0 = PlantState {
        eta: Vector6::new(0.0, 0.0, 10.0, 0.2, -0.3, 0.5),
        nu: Vector6::new(1.5, 0.1, -0.1, 0.3, 0.2, -0.2),
        ..PlantState::default()
    };
    let e0 = energy(&x0);
    let coarse = run(&plant, x0, 0.01, 100.0, Integrator::Rk4);
    let fine = run(&plant, x0, 0.005, 100.0, Integrator::Rk4);
    let drift_coarse = ((energy(&coarse) - e0) / e0).abs();
    let drift = ((energy(&fine) - e0) / e0).abs();
    println!("relative energy drift: h = 0.01 s {drift_coarse:e}, h = 0.005 s {drift:e}");
    assert!(drift < 1e-6, "relative energy drift {drift:e}");
    // The drift is integration error (it falls at least 10x per halving), not the model's.
    assert!(
        drift_coarse / drift > 10.0,
        "drift does not converge: {drift_coarse:e} -> {drift:e}"
    );
    assert!(fine.nu.norm() > 0.1, "the vehicle must still be moving");
}

/// A neutrally buoyant vehicle at rest with no input stays put.
#[test]
fn neutral_vehicle_at_rest_stays_put() {
    let mut p = common::remus100_params();
    p.propulsion = auvdive_core::vehicles::Propulsion::Constant {
        x_prop: 0.0,
        k_prop: 0.0,
    };
    let plant = SixDof::new(Prestero::new(p, common::actuators(20.0)).unwrap());
    let mut x0 = PlantState::default();
    x0.eta[2] = 10.0;
    let x1 = run(&plant, x0, 0.01, 60.0, Integrator::Rk4);
    assert!((x1.eta - x0.eta).abs().max() < 1e-12, "{}", x1.eta);
    assert!(x1.nu.abs().max() < 1e-12);
}

/// Level flight with Prestero's constant thrust settles near √(3.86/1.62) = 1.544 m/s. The
/// open-loop vehicle is unstable in pitch (`remus100-prestero.md`), so a depth PID holds the
/// pitch while surge settles from 0.5 m/s.
#[test]
fn constant_thrust_settles_near_trim_speed() {
    use auvdive_core::controllers::{Controller, DepthPid, DepthPidGains, Measurement, Reference};
    let plant = SixDof::new(common::remus100());
    let env = Environment::default();
    let mut pid = DepthPid::new(DepthPidGains::default()).unwrap();
    let reference = Reference {
        z_d: [10.0, 0.0, 0.0, 0.0],
        ..Reference::default()
    };
    let mut x = PlantState::default();
    x.eta[2] = 10.0;
    x.nu[0] = 0.5;
    let h = 0.01;
    for k in 0..12_000 {
        let t = k as f64 * h;
        let m = Measurement::still_water(t, x.eta, x.nu);
        let out = pid.step(&m, &reference, h);
        x.actuators = plant.actuators().step(&x.actuators, &out.command, h);
        x = Integrator::Rk4.step(|t, s| plant.derivative(t, s, &env), t, &x, h);
    }
    let u_trim = (3.86f64 / 1.62).sqrt();
    assert!(
        (x.nu[0] - u_trim).abs() < 0.01,
        "u = {}, trim {u_trim}",
        x.nu[0]
    );
    assert!((x.eta[2] - 10.0).abs() < 0.05, "z = {}", x.eta[2]);
}

/// A +5° stern-plane step at 1.5 m/s pitches REMUS nose down (θ ≈ −0.057 rad after 1 s).
#[test]
fn positive_stern_plane_pitches_nose_down() {
    let plant = SixDof::new(common::remus100());
    let mut x0 = PlantState::default();
    x0.eta[2] = 10.0;
    x0.nu[0] = 1.5;
    x0.actuators.delta_s = deg2rad(5.0);
    let x1 = run(&plant, x0, 0.01, 1.0, Integrator::Rk4);
    assert!(
        x1.eta[4] < -0.03 && x1.eta[4] > -0.09,
        "theta = {}",
        x1.eta[4]
    );
}

/// RK4 error falls 16× per halving of h on a smooth unsaturated manoeuvre, Euler 2×.
#[test]
fn integrator_orders() {
    let plant = SixDof::new(common::remus100());
    let mut x0 = PlantState {
        nu: Vector6::new(1.5, 0.05, 0.05, 0.05, 0.02, 0.03),
        ..PlantState::default()
    };
    x0.eta[2] = 10.0;
    x0.actuators.delta_s = deg2rad(3.0);
    x0.actuators.delta_r = deg2rad(2.0);
    let t_end = 10.0;
    let reference = run(&plant, x0, 0.0025 / 8.0, t_end, Integrator::Rk4);
    let err = |integ, h| {
        let x = run(&plant, x0, h, t_end, integ);
        let d = x.nu - reference.nu;
        let e = x.eta - reference.eta;
        d.norm() + e.norm()
    };
    let r_rk4 = err(Integrator::Rk4, 0.1) / err(Integrator::Rk4, 0.05);
    let r_euler = err(Integrator::Euler, 0.005) / err(Integrator::Euler, 0.0025);
    println!("RK4 error ratio {r_rk4:.3}, Euler error ratio {r_euler:.3}");
    assert!((r_rk4 - 16.0).abs() <= 1.5, "RK4 ratio {r_rk4}");
    assert!((r_euler - 2.0).abs() <= 0.2, "Euler ratio {r_euler}");
}

/// The written-out longitudinal rows equal the full 6-DOF force in the plane, for a
/// buoyant or heavy vehicle at any pitch, speed and fin angle (the diving model relies on it).
#[test]
fn longitudinal_force_equals_the_full_force_in_the_plane() {
    use auvdive_core::math::EulerTrig;
    use auvdive_core::state::Actuators;
    let mut params = *common::remus100().params();
    params.buoyancy = params.weight + 3.0;
    let v = Prestero::new(params, *common::remus100().actuators()).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..200 {
        let s = k as f64;
        let (u, w, q) = (
            -0.5 + 0.02 * s,
            0.3 * (0.7 * s).sin(),
            0.2 * (1.3 * s).cos(),
        );
        let attitude = EulerTrig::new(0.0, 0.8 * (0.37 * s).sin(), 0.0);
        let a = Actuators {
            delta_s: 0.3 * (0.11 * s).sin(),
            delta_r: 0.0,
            n: 1000.0 + 5.0 * s,
        };
        let full = v.generalized_force(&attitude, &Vector6::new(u, 0.0, w, 0.0, q, 0.0), &a);
        let plane = v.longitudinal_force(&attitude, u, w, q, &a);
        for (i, row) in [0, 2, 4].into_iter().enumerate() {
            let scale = full[row].abs().max(1.0);
            worst = worst.max((plane[i] - full[row]).abs() / scale);
        }
    }
    assert!(worst < 1e-12, "worst relative difference {worst:e}");
}
