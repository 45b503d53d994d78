use super::*;
use nalgebra::Vector6;

/// Prestero's REMUS at 1.5 m/s: I_z − N_ṙ, N_ur, N_uuδr, 20°.
fn remus() -> YawModel {
    YawModel {
        inertia: 3.45 + 4.88,
        n_ur: -2.0,
        n_uu_delta_r: -6.15,
        rudder_limit: crate::math::deg2rad(20.0),
    }
}

fn laws() -> [HeadingLaw; 3] {
    [
        HeadingLaw::Pid(HeadingPidGains::default()),
        HeadingLaw::Backstepping(HeadingBacksteppingGains::default()),
        HeadingLaw::Ismc(HeadingIsmcGains::default()),
    ]
}

/// Closed loop on the nominal yaw model (explicit Euler at 10 ms) from ψ = ψ0.
fn simulate(law: HeadingLaw, model: YawModel, psi0: f64, psi_d: f64, t: f64) -> (f64, f64) {
    let mut c = HeadingController::new(law, remus(), HeadingSettings::default()).unwrap();
    let (mut psi, mut r) = (psi0, 0.0);
    let dt = 0.01;
    let mut max_rudder: f64 = 0.0;
    for k in 0..(t / dt) as usize {
        let mut eta = Vector6::zeros();
        eta[5] = psi;
        let mut nu = Vector6::zeros();
        nu[0] = 1.5;
        nu[5] = r;
        let m = Measurement::still_water(k as f64 * dt, eta, nu);
        let reference = Reference {
            psi_d,
            ..Reference::default()
        };
        let out = c.step(&m, &reference, dt);
        assert_eq!(out.health, Health::Ok);
        max_rudder = max_rudder.max(out.delta_r.abs());
        let r_dot =
            (model.n_ur * 1.5 * r + model.n_uu_delta_r * 2.25 * out.delta_r) / model.inertia;
        r += dt * r_dot;
        psi = ssa(psi + dt * r);
    }
    (ssa(psi - psi_d), max_rudder)
}

#[test]
fn every_law_turns_the_right_way_on_both_rudder_signs() {
    for law in laws() {
        for sign in [1.0, -1.0] {
            let model = YawModel {
                n_uu_delta_r: sign * 6.15,
                ..remus()
            };
            let mut c = HeadingController::new(law, model, HeadingSettings::default()).unwrap();
            let mut nu = Vector6::zeros();
            nu[0] = 1.5;
            let m = Measurement::still_water(0.0, Vector6::zeros(), nu);
            let reference = Reference {
                psi_d: 0.5,
                ..Reference::default()
            };
            // The ismc reference model starts at ψ: step it until it has moved.
            let mut out = c.step(&m, &reference, 0.1);
            for _ in 0..20 {
                out = c.step(&m, &reference, 0.1);
            }
            // A positive yaw moment N_uuδr·δr > 0 is wanted.
            assert!(
                sign * out.delta_r > 0.0,
                "{} sign {sign}: δr = {}",
                law.kind(),
                out.delta_r
            );
        }
    }
}

#[test]
fn every_law_settles_a_heading_step_across_180_degrees() {
    // From 170° to −170°: the short way is +20°, through ±180°.
    for law in laws() {
        let (e, max_rudder) = simulate(
            law,
            remus(),
            crate::math::deg2rad(170.0),
            crate::math::deg2rad(-170.0),
            200.0,
        );
        assert!(e.abs() < 1e-3, "{}: error {e} rad", law.kind());
        assert!(max_rudder <= crate::math::deg2rad(20.0) + 1e-15);
    }
}

#[test]
fn bad_input_holds_and_bad_gains_are_named() {
    let mut c = HeadingController::new(laws()[0], remus(), HeadingSettings::default()).unwrap();
    let m = Measurement::still_water(0.0, Vector6::repeat(f64::NAN), Vector6::zeros());
    let out = c.step(&m, &Reference::default(), 0.01);
    assert_eq!(out.health, Health::HeldBadInput);
    assert_eq!(out.delta_r, 0.0);
    let bad = HeadingLaw::Pid(HeadingPidGains {
        kp: -1.0,
        ..Default::default()
    });
    let e = HeadingController::new(bad, remus(), HeadingSettings::default()).unwrap_err();
    assert_eq!(e.name, "kp");
    let no_rudder = YawModel {
        n_uu_delta_r: 0.0,
        ..remus()
    };
    let e = HeadingController::new(laws()[1], no_rudder, HeadingSettings::default()).unwrap_err();
    assert_eq!(e.name, "n_uu_delta_r");
}

#[test]
fn integral_frozen_while_saturated() {
    let mut c = HeadingController::new(laws()[0], remus(), HeadingSettings::default()).unwrap();
    let mut nu = Vector6::zeros();
    nu[0] = 1.5;
    let m = Measurement::still_water(0.0, Vector6::zeros(), nu);
    let reference = Reference {
        psi_d: 3.0,
        ..Reference::default()
    };
    for _ in 0..1000 {
        let out = c.step(&m, &reference, 0.01);
        assert!(out.delta_r.abs() <= remus().rudder_limit);
    }
    assert_eq!(c.state.e_int, 0.0, "wound up while saturated");
}
