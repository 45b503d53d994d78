use super::params::MAX_CROSSFLOW_STRIPS;
use super::*;

fn remus() -> Fossen {
    Fossen::new(FossenParams::remus100()).unwrap()
}

#[test]
fn coriolis_without_munk_equals_the_peers_matrix_form() {
    // The peer builds C_RB and C_A as matrices (m2c), zeroes eight entries of C_A and
    // multiplies; the written-out form must agree to round-off.
    let v = remus();
    let nu = Vector6::new(1.4, 0.12, -0.09, 0.03, -0.05, 0.07);
    let mut c_a = crate::math::m2c(v.m_a(), &nu);
    for (i, j) in [
        (4, 0),
        (0, 4),
        (4, 2),
        (2, 4),
        (5, 0),
        (0, 5),
        (5, 1),
        (1, 5),
    ] {
        c_a[(i, j)] = 0.0;
    }
    let matrix = (crate::math::m2c(v.m_rb(), &nu) + c_a) * nu;
    let direct = coriolis_force(&v.m_rb_sym, &nu) + v.added_mass_coriolis_without_munk(&nu);
    assert!(
        (direct - matrix).abs().max() < 1e-13 * matrix.abs().max(),
        "{direct} vs {matrix}"
    );
}

#[test]
fn mass_matrix_is_the_peers() {
    let v = remus();
    // m = 4/3·π·1026·0.8·0.095² = 31.0 kg (the peer's docstring says 31.9 kg: MSS's value).
    assert!((v.mass() - 31.0).abs() < 0.05, "m = {}", v.mass());
    let m = v.mass_matrix();
    assert!((m - m.transpose()).abs().max() == 0.0);
    assert!((m * v.mass_matrix_inv() - Matrix6::identity()).abs().max() < 1e-12);
    // CG 2 cm below the CO couples surge–pitch and sway–roll.
    assert!((m[(0, 4)] - 0.02 * v.mass()).abs() < 1e-12);
    assert!((m[(1, 3)] + 0.02 * v.mass()).abs() < 1e-12);
}

#[test]
fn hoerner_interpolates_like_numpy() {
    // B/2T = 0.5 lies between 0.4933 (1.2108) and 0.5585 (1.0836).
    let cd = hoerner(0.19, 0.19);
    let expect = 1.2108 + (1.0836 - 1.2108) / (0.5585 - 0.4933) * (0.5 - 0.4933);
    assert!((cd - expect).abs() < 1e-15);
    assert_eq!(hoerner(0.1, 10.0), 1.9661);
    assert_eq!(hoerner(10.0, 1.0), 0.5593);
}

#[test]
fn stern_plane_sign_is_nose_down() {
    let v = remus();
    let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
    let eta = Vector6::zeros();
    let f0 = v.generalized_force(&EulerTrig::of(&eta), &nu, &Actuators::default());
    let a = Actuators {
        delta_s: 0.1,
        ..Actuators::default()
    };
    let f1 = v.generalized_force(&EulerTrig::of(&eta), &nu, &a);
    assert!(f1[4] - f0[4] < 0.0, "δs > 0 must give a nose-down moment");
    assert!(v.m_uu_delta_s() < 0.0);
}

#[test]
fn saturation_is_applied_before_forces() {
    let v = remus();
    let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
    let eta = Vector6::zeros();
    let lim = deg2rad(15.0);
    let at = |d| {
        v.generalized_force(
            &EulerTrig::of(&eta),
            &nu,
            &Actuators {
                delta_s: d,
                delta_r: d,
                n: 3000.0,
            },
        )
    };
    assert_eq!(at(lim), at(0.5));
}

#[test]
fn bad_params_are_refused() {
    let mut p = FossenParams::remus100();
    p.diameter = 2.0;
    assert_eq!(Fossen::new(p).unwrap_err().name, "diameter");
    let mut p = FossenParams::remus100();
    p.t_yaw = f64::NAN;
    assert_eq!(Fossen::new(p).unwrap_err().name, "t_yaw");
    let mut p = FossenParams::remus100();
    p.r_bg[2] = -0.1;
    assert_eq!(Fossen::new(p).unwrap_err().name, "r_bg[2] - r_bb[2]");
    // Issue 14 item 8: 2³² − 1 strips hung the run; the range is [1, 1000].
    for strips in [0, MAX_CROSSFLOW_STRIPS + 1, u32::MAX] {
        let mut p = FossenParams::remus100();
        p.crossflow_strips = strips;
        assert_eq!(Fossen::new(p).unwrap_err().name, "crossflow_strips");
    }
    let mut p = FossenParams::remus100();
    p.crossflow_strips = MAX_CROSSFLOW_STRIPS;
    assert!(Fossen::new(p).is_ok());
}

#[test]
fn current_vector_agrees_with_peer_rotation_at_level_attitude() {
    let v = remus();
    let c = FossenCurrent {
        speed: 0.5,
        direction: deg2rad(170.0),
    };
    let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.7);
    let (nu_c, _) = v.peer_current(&eta, &Vector6::zeros(), &c);
    let ours = super::super::current_in_body(&EulerTrig::of(&eta), &c.ned());
    assert!((nu_c - ours).abs().max() < 1e-15);
}
