use super::*;

#[test]
fn default_is_valid_and_each_bad_field_is_named() {
    NnBacksteppingRobustGains::default().validate().unwrap();
    assert_eq!(NnBacksteppingRobustOptions::default().basis.size(), 18);
    type Case = (&'static str, fn(&mut NnBacksteppingRobustGains));
    let cases: [Case; 16] = [
        ("k1", |g| g.design.k1 = 0.0),
        ("fin_limit", |g| g.design.fin_limit = -0.1),
        ("theta_max", |g| g.limits.theta_max = f64::NAN),
        ("a_w", |g| g.adaptation.a_w = -1e-3),
        ("w_max", |g| g.adaptation.w_max = 1.0),
        ("m_uu_delta_s", |g| g.design.m_uu_delta_s = 0.0),
        ("fin_rate_limit", |g| g.design.fin_rate_limit = Some(0.0)),
        ("sat_order", |g| g.design.sat_order = 3),
        ("heave_feedforward", |g| g.heave.heave_feedforward = 1.5),
        ("c_q0", |g| g.adaptation.c_q0 = 11.0),
        ("theta_min", |g| g.limits.theta_min = 0.7),
        ("pitch_limit_u_low", |g| g.limits.pitch_limit_u_low = 2.0),
        ("prefilter_pitch_fraction", |g| {
            g.prefilter.prefilter_pitch_fraction = 1.5
        }),
        ("pitch_limit_fin_fraction", |g| {
            g.limits.pitch_limit_fin_fraction = 1.5
        }),
        ("fin_per_sin_pitch", |g| g.limits.fin_per_sin_pitch = 0.0),
        ("gamma_trim", |g| g.adaptation.gamma_trim = -1.0),
    ];
    for (name, set) in cases {
        let mut g = NnBacksteppingRobustGains::default();
        set(&mut g);
        assert_eq!(g.validate().unwrap_err().name, name);
    }
}
