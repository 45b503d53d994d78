//! The target: on the full 6-DOF REMUS 100 (Prestero, 20° stern plane, ideal actuator), the
//! paper trajectory started level at z(0) = z_d(0) = 7 m, u = 1.5, 200 s, h = Ts = 0.01 s RK4,
//! `nn-backstepping-robust` completes with RMS depth error after 60 s ≤ 2 cm and never
//! commands beyond the fin limit.
mod common;
mod robust;

use auvdive_core::controllers::{
    NnBacksteppingRobust, NnBacksteppingRobustGains, NnBacksteppingRobustOptions,
};
use robust::Scenario;

#[test]
fn robust_tracks_the_paper_trajectory_on_six_dof_remus() {
    let s = Scenario::PAPER;
    let gains = {
        let mut g = NnBacksteppingRobustGains::default();
        g.design.m_uu_delta_s = robust::vehicle(&s).params().m_uu_ds;
        g.design.fin_limit = s.fin_limit_deg.to_radians();
        g
    };
    let mut c = NnBacksteppingRobust::new(gains, NnBacksteppingRobustOptions::default()).unwrap();
    let mut max_w: f64 = 0.0;
    let o = robust::run_with(&s, &mut c, |_, c, _| max_w = max_w.max(c.w_hat_norm()));
    println!(
        "robust, {}: {} RMS(z - z_d, t >= 60 s) = {:.4} m, max {:.4} m, max |δs| cmd {:.2}° \
         (first 1 s {:.2}°), max |θ| {:.1}°, max ‖Ŵ‖ {:.2}",
        s.name,
        o.describe(),
        o.rms_after_60,
        o.max_after_60,
        o.max_cmd_delta_s.to_degrees(),
        o.max_cmd_delta_s_first_s.to_degrees(),
        o.max_theta.to_degrees(),
        max_w,
    );
    assert!(o.diverged_at.is_none() && o.unhealthy_steps == 0 && !o.non_finite_command);
    assert!(o.rms_after_60 <= 0.02, "RMS {} m", o.rms_after_60);
    assert!(o.max_cmd_delta_s <= gains.design.fin_limit);
}
