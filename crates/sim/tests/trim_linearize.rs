//! Trim and linearisation of the 6-DOF vehicles (docs/trim-linearize.md).

use auvdive_core::nalgebra::{DMatrix, Matrix6};
use auvdive_core::vehicles::RigidBodyModel;
use auvdive_sim::analysis::linearize::{self, LinearModel};
use auvdive_sim::analysis::trim::{self, NoTrim, TRIM_TOLERANCE, TrimSpec};
use auvdive_sim::vehicle::{Vehicle, VehicleFile, VehicleModel};

fn vehicle(name: &str) -> Vehicle {
    Vehicle::builtin(name).unwrap().unwrap()
}

fn spec(speed: f64, dive_rate: f64, buoyancy_delta: f64) -> TrimSpec {
    TrimSpec {
        speed,
        dive_rate,
        buoyancy_delta,
    }
}

/// Prestero's REMUS at its natural speed √(X_prop/−X_u|u|) = 1.544 m/s: the pitch/heave
/// eigenvalues of the design notes (−2.19 and 0.436 ± 0.164i; open-loop unstable in pitch).
#[test]
fn remus_pitch_heave_eigenvalues_at_1544() {
    let v = vehicle("remus100").model;
    let t = trim::solve(&v, &spec(1.544, 0.0, 0.0)).unwrap();
    let lon = linearize::full(&v, &t).longitudinal();
    // [w, q, θ]: the depth z is a pure integrator (its eigenvalue 0) and does not feed back.
    let e = lon.sub(&[0, 1, 3], &[0]).eigenvalues();
    println!("pitch/heave eigenvalues at 1.544 m/s: {e:?}");
    assert_eq!(e.len(), 3);
    assert!((e[0].re + 2.19).abs() < 0.005 && e[0].im == 0.0, "{e:?}");
    for (x, sign) in [(e[1], -1.0), (e[2], 1.0)] {
        assert!((x.re - 0.436).abs() < 0.001, "{e:?}");
        assert!((x.im - sign * 0.164).abs() < 0.001, "{e:?}");
    }
    // With z: the same three and one zero.
    let e4 = lon.eigenvalues();
    assert_eq!(e4.len(), 4);
    assert!(
        e4.iter().any(|x| x.re.abs() < 1e-9 && x.im == 0.0),
        "{e4:?}"
    );
}

/// The longitudinal A, B from Prestero's tabulated combined coefficients written out by hand
/// (an implementation independent of the model code): at u = U, w = q = θ = 0, W = B,
/// f_w = [0, 0, Z_uw·U, 0, M_uw·U, 0], f_q = [0, 0, (Z_uq + m)·U, 0, M_uq·U, 0],
/// f_θ = [0, 0, 0, 0, −z_g·W, 0], f_δs = U²·[0, 0, Z_uuδs, 0, M_uuδs, 0]; ν̇ = M⁻¹f;
/// ż = −u·sinθ + w·cosθ, θ̇ = q.
#[test]
fn remus_longitudinal_model_matches_the_hand_derivation() {
    let veh = vehicle("remus100");
    let VehicleFile::Prestero {
        hydrodynamics: p, ..
    } = &veh.file
    else {
        panic!("remus100 is a Prestero vehicle")
    };
    let u = 1.3;
    let t = trim::solve(&veh.model, &spec(u, 0.0, 0.0)).unwrap();
    assert!(t.theta.abs() < 1e-12 && t.w.abs() < 1e-12 && t.delta_s.abs() < 1e-12);
    let m = p.weight / p.gravity;
    let mut f = Matrix6::<f64>::zeros(); // columns: w, q, θ, δs (first four)
    f[(2, 0)] = p.z_uw * u;
    f[(4, 0)] = p.m_uw * u;
    f[(2, 1)] = (p.z_uq + m) * u;
    f[(4, 1)] = p.m_uq * u;
    f[(4, 2)] = -p.r_g[2] * p.weight;
    f[(2, 3)] = p.z_uu_ds * u * u;
    f[(4, 3)] = p.m_uu_ds * u * u;
    let nu_dot = veh.model.mass_matrix_inv() * f;
    // States [w, q, z, θ].
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            nu_dot[(2, 0)],
            nu_dot[(2, 1)],
            0.0,
            nu_dot[(2, 2)],
            nu_dot[(4, 0)],
            nu_dot[(4, 1)],
            0.0,
            nu_dot[(4, 2)],
            1.0,
            0.0,
            0.0,
            -u,
            0.0,
            1.0,
            0.0,
            0.0,
        ],
    );
    let b = DMatrix::from_column_slice(4, 1, &[nu_dot[(2, 3)], nu_dot[(4, 3)], 0.0, 0.0]);
    let lon = linearize::full(&veh.model, &t).longitudinal();
    let err_a = (&lon.a - &a).amax();
    let err_b = (&lon.b - &b).amax();
    println!("hand-derived vs central differences: |dA| {err_a:.2e}, |dB| {err_b:.2e}");
    assert!(err_a < 1e-8 * a.amax(), "A\n{}\nvs\n{}", lon.a, a);
    assert!(err_b < 1e-8 * b.amax(), "B\n{}\nvs\n{}", lon.b, b);
}

/// The same estimate at a step 4× and 1/4× the default agrees with the default, for all 12
/// states and 3 inputs of both vehicles, away from the origin (a dive, a buoyancy error):
/// the truncation error is O(h²), so a wrong derivative or a kink left uncancelled shows.
#[test]
fn full_model_is_independent_of_the_step() {
    for (name, s) in [
        ("remus100", spec(1.544, 0.0, 0.0)),
        ("remus100", spec(1.2, 0.2, 3.0)),
        ("remus100-fossen", spec(1.5, -0.1, 0.0)),
    ] {
        let v = vehicle(name).model;
        let t = trim::solve(&v, &s).unwrap();
        let d = linearize::full(&v, &t);
        let rel = |x: &DMatrix<f64>, y: &DMatrix<f64>| {
            x.zip_map(y, |p, q| (p - q).abs() / (1.0 + q.abs())).max()
        };
        for step in [
            4.0 * linearize::DEFAULT_STEP,
            0.25 * linearize::DEFAULT_STEP,
        ] {
            let o = linearize::full_at(&v, &t, step);
            let (ea, eb) = (rel(&d.a, &o.a), rel(&d.b, &o.b));
            println!("{name} {s:?} step {step:e}: |dA| {ea:.2e}, |dB| {eb:.2e}");
            assert!(ea < 1e-6 && eb < 1e-6, "{name}: {ea} {eb}");
        }
        assert!(d.a.iter().chain(d.b.iter()).all(|x| x.is_finite()));
    }
}

#[test]
fn trims_meet_the_tolerance_and_the_dive_rate() {
    for (name, s) in [
        ("remus100", spec(1.544, 0.0, 0.0)),
        ("remus100", spec(0.8, 0.0, 0.0)),
        ("remus100", spec(2.2, 0.3, 0.0)),
        ("remus100", spec(1.5, 0.0, 5.0)),
        ("remus100", spec(1.5, -0.2, -5.0)),
        ("remus100-fossen", spec(1.0, 0.0, 0.0)),
        ("remus100-fossen", spec(1.8, 0.2, 2.0)),
    ] {
        let v = vehicle(name).model;
        let t = trim::solve(&v, &s).unwrap_or_else(|e| panic!("{name} {s:?}: {e:?}"));
        println!("{name} {s:?}: {t:?}");
        assert!(t.residual <= TRIM_TOLERANCE, "{t:?}");
        // Check the residual independently: the plant derivative at the trim.
        let x_dot = linearize::drift(&v, &t);
        for (i, want) in [(6, 0.0), (8, 0.0), (10, 0.0), (2, s.dive_rate)] {
            assert!(
                (x_dot[i] - want).abs() <= TRIM_TOLERANCE,
                "{name} row {i}: {x_dot}"
            );
        }
        assert!(t.delta_s.abs() <= RigidBodyModel::actuators(&v).stern_plane.limit);
    }
    // The constant-thrust REMUS needs no extra thrust at its natural speed, more above it.
    let v = vehicle("remus100").model;
    let natural = trim::solve(&v, &spec((3.86f64 / 1.62).sqrt(), 0.0, 0.0)).unwrap();
    assert!(natural.constant_thrust && natural.thrust_deficit.abs() < 1e-9);
    let fast = trim::solve(&v, &spec(2.0, 0.0, 0.0)).unwrap();
    assert!((fast.thrust - 1.62 * 4.0).abs() < 1e-6, "{fast:?}");
    // An rpm propeller: more speed, more rpm.
    let f = vehicle("remus100-fossen").model;
    let slow = trim::solve(&f, &spec(1.0, 0.0, 0.0)).unwrap();
    let quick = trim::solve(&f, &spec(1.8, 0.0, 0.0)).unwrap();
    assert!(
        !slow.constant_thrust && 0.0 < slow.n && slow.n < quick.n,
        "{slow:?} {quick:?}"
    );
}

/// A buoyancy error far beyond what the stern plane can hold: the typed answer, no panic.
#[test]
fn huge_buoyancy_error_has_no_trim_within_the_fin_limit() {
    let v = vehicle("remus100").model;
    for b in [150.0, -150.0] {
        let e = trim::solve(&v, &spec(1.5, 0.0, b)).unwrap_err();
        println!("B = {b} N: {}", e.describe());
        assert!(
            matches!(e, NoTrim::FinLimit { .. } | NoTrim::NotConverged { .. }),
            "{e:?}"
        );
        assert!(e.describe().contains("no trim within the fin limit"));
    }
    // A modest error trims; a large one (still solvable) needs more fin than 20°.
    assert!(trim::solve(&v, &spec(1.5, 0.0, 10.0)).is_ok());
    let e = trim::solve(&v, &spec(1.5, 0.0, 40.0)).unwrap_err();
    assert!(
        matches!(e, NoTrim::FinLimit { delta_s, limit, .. } if delta_s.abs() > limit),
        "{e:?}"
    );
    assert!(matches!(
        trim::solve(&v, &spec(0.0, 0.0, 0.0)),
        Err(NoTrim::BadSpec { .. })
    ));
}

#[test]
fn matrix_csv_has_named_rows_and_columns() {
    let m = LinearModel {
        states: vec!["w", "q"],
        inputs: vec!["delta_s"],
        a: DMatrix::from_row_slice(2, 2, &[1.0, -0.5, 0.0, 2.0]),
        b: DMatrix::from_row_slice(2, 1, &[3.0, 4.0]),
    };
    let text = String::from_utf8(linearize::matrix_csv(&m.a, &m.states, &m.states)).unwrap();
    assert_eq!(text, "row,w,q\nw,1.0,-0.5\nq,0,2.0\n");
    let _: VehicleModel = vehicle("remus100").model;
}

fn committed(name: &str, set: &[&str]) -> auvdive_sim::scenario::Scenario {
    use auvdive_sim::scenario::{Override, Scenario};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/robust")
        .join(name);
    let set: Vec<Override> = set.iter().map(|s| Override::parse(s).unwrap()).collect();
    Scenario::from_arg(path.to_str().unwrap(), &set).unwrap()
}

/// The no-trim event of a constant-thrust vehicle asks whether it can sustain the reference's
/// fastest dive at any speed it may slow to, not only at its initial speed. On the paper
/// trajectory (0.475 m/s) at 1.5 m/s the REMUS with +3 N is short of thrust but balances
/// slower (at 1.1 m/s it has thrust to spare): no event. With +5 N it is short at every speed
/// down to the fin limit (the dive against the buoyancy costs more as it slows): the event,
/// which the former test (thrust short by half at the initial speed) missed.
#[test]
fn no_trim_event_asks_for_steady_flight_at_any_speed_the_vehicle_slows_to() {
    use auvdive_sim::analysis::trim::TrimRequest;
    let dive = |s: &auvdive_sim::scenario::Scenario, speed: f64| {
        s.trim(&TrimRequest {
            speed: Some(speed),
            dive_rate: Some(0.475),
            ..TrimRequest::default()
        })
    };
    let settles = committed(
        "remus-paper-buoyancy-plus5.toml",
        &["vehicle.buoyancy_error_n=3.0"],
    );
    let at_start = dive(&settles, 1.5).unwrap();
    assert!(
        at_start.constant_thrust && at_start.thrust_deficit > 0.0,
        "{at_start:?}"
    );
    assert!(dive(&settles, 1.1).unwrap().thrust_deficit < 0.0);
    assert_eq!(settles.no_trim_note(), None);

    let short = committed("remus-paper-buoyancy-plus5.toml", &[]);
    let at_start = dive(&short, 1.5).unwrap();
    let own = at_start.thrust - at_start.thrust_deficit;
    assert!(
        at_start.thrust_deficit > 0.0 && at_start.thrust_deficit < 0.5 * own,
        "{at_start:?}"
    );
    for u in [1.3, 1.1, 0.95] {
        assert!(dive(&short, u).unwrap().thrust_deficit > 0.0, "u = {u}");
    }
    assert!(matches!(dive(&short, 0.8), Err(NoTrim::FinLimit { .. })));
    let note = short
        .no_trim_note()
        .expect("no steady flight on the fast legs");
    assert!(
        note.contains("u = 0.522 to 1.500 m/s") && note.contains("dive rate 0.475"),
        "{note}"
    );
}
