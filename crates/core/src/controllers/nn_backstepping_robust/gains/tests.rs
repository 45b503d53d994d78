use super::*;

#[test]
fn default_is_valid_and_each_bad_field_is_named() {
    NnBacksteppingRobustGains::default().validate().unwrap();
    assert_eq!(NnBacksteppingRobustOptions::default().basis.size(), 18);
    type Case = (&'static str, fn(&mut NnBacksteppingRobustGains));
    let cases: [Case; 16] = [
        ("k1", |g| g.k1 = 0.0),
        ("fin_limit", |g| g.fin_limit = -0.1),
        ("theta_max", |g| g.theta_max = f64::NAN),
        ("a_w", |g| g.a_w = -1e-3),
        ("w_max", |g| g.w_max = 1.0),
        ("m_uu_delta_s", |g| g.m_uu_delta_s = 0.0),
        ("fin_rate_limit", |g| g.fin_rate_limit = Some(0.0)),
        ("sat_order", |g| g.sat_order = 3),
        ("heave_feedforward", |g| g.heave_feedforward = 1.5),
        ("c_q0", |g| g.c_q0 = 11.0),
        ("theta_min", |g| g.theta_min = 0.7),
        ("pitch_limit_u_low", |g| g.pitch_limit_u_low = 2.0),
        ("prefilter_pitch_fraction", |g| {
            g.prefilter_pitch_fraction = 1.5
        }),
        ("pitch_limit_fin_fraction", |g| {
            g.pitch_limit_fin_fraction = 1.5
        }),
        ("fin_per_sin_pitch", |g| g.fin_per_sin_pitch = 0.0),
        ("gamma_trim", |g| g.gamma_trim = -1.0),
    ];
    for (name, set) in cases {
        let mut g = NnBacksteppingRobustGains::default();
        set(&mut g);
        assert_eq!(g.validate().unwrap_err().name, name);
    }
}
