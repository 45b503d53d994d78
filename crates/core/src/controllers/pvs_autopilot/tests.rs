use super::*;
use nalgebra::Vector6;

fn reference() -> Reference {
    Reference {
        z_d: [30.0, 0.0, 0.0, 0.0],
        psi_d: 0.5,
        r_d: [0.0; 2],
        n_d: 1525.0,
    }
}

#[test]
fn first_step_matches_the_peer_by_hand() {
    let mut ap = PvsAutopilot::new(PvsAutopilotGains::default()).unwrap();
    let out = ap.step(&Measurement::default(), &reference(), 0.02);
    let z_d = (1.0 - libm::exp(-0.02 * 0.02)) * 30.0;
    assert_eq!(out.diagnostics.z_d, z_d);
    // θ_d = 0.1·(0 − z_d) < 0; δs = −5·ssa(0 − θ_d) < 0; command −δs > 0.
    assert!((out.diagnostics.theta_d + 0.1 * z_d).abs() < 1e-18);
    assert!((out.command.delta_s - 5.0 * 0.1 * z_d).abs() < 1e-15);
    assert_eq!(out.command.n, 1525.0);
    assert_eq!(out.health, Health::Ok);
}

#[test]
fn too_deep_commands_nose_up_and_heading_error_commands_rudder() {
    let mut ap = PvsAutopilot::new(PvsAutopilotGains::default()).unwrap();
    let mut m = Measurement::default();
    // 3 m below the filtered reference z_d (which starts at 0, not at z_ref). θ_d =
    // 0.1·(z − z_d) is not limited: beyond π/0.1 = 31 m of error ssa would wrap it, as in
    // the peer.
    m.eta[2] = 3.0;
    m.eta[5] = -0.5;
    let out = ap.step(&m, &reference(), 0.02);
    assert!(out.diagnostics.theta_d > 0.0);
    // The vehicle gets −δs < 0: stern plane up, nose up on REMUS.
    assert!(out.command.delta_s < 0.0);
    // ψ < ψ_d needs r > 0, which on the PVS REMUS is δr > 0.
    assert!(out.command.delta_r > 0.0);
}

#[test]
fn bad_input_holds_and_recovers() {
    let mut ap = PvsAutopilot::new(PvsAutopilotGains::default()).unwrap();
    let good = ap.step(&Measurement::default(), &reference(), 0.02);
    let nan = Measurement {
        eta: Vector6::repeat(f64::NAN),
        ..Measurement::default()
    };
    let held = ap.step(&nan, &reference(), 0.02);
    assert_eq!(held.command, good.command);
    assert_eq!(held.health, Health::HeldBadInput);
    let held = ap.step(&Measurement::default(), &reference(), 0.0);
    assert_eq!(held.health, Health::HeldBadDt);
    assert_eq!(held.command, good.command);
    let next = ap.step(&Measurement::default(), &reference(), 0.02);
    assert_eq!(next.health, Health::Ok);
    assert!(next.command.is_finite());
    // The bad frames did not advance the state: the second good step equals a fresh
    // autopilot's second step.
    let mut fresh = PvsAutopilot::new(PvsAutopilotGains::default()).unwrap();
    fresh.step(&Measurement::default(), &reference(), 0.02);
    let second = fresh.step(&Measurement::default(), &reference(), 0.02);
    assert_eq!(second.command, next.command);
}

#[test]
fn gains_are_validated() {
    let g = PvsAutopilotGains {
        phi_b: 0.0,
        ..PvsAutopilotGains::default()
    };
    assert_eq!(PvsAutopilot::new(g).unwrap_err().name, "phi_b");
    let g = PvsAutopilotGains {
        kp_z: f64::NAN,
        ..PvsAutopilotGains::default()
    };
    assert_eq!(PvsAutopilot::new(g).unwrap_err().name, "kp_z");
}
