//! The speed schedule of the saturation-aware controller: from the speed through water, the
//! pitch limit θ_lim, the prefilter's dive-rate and acceleration limits and the pitch-rate
//! limit q_lim, each derived from the fin's authority (∝ u_r²) or a speed band.

use super::filters::{fin_sin_pitch, pitch_limit, pitch_limit_of_fin_sin, smooth_sat};
use super::gains::{NnBacksteppingRobustGains, PitchLimitSchedule};

/// The limits of one control update, and the filtered speeds that carry over to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SpeedSchedule {
    /// Filtered du_r/dt \[m/s²\].
    pub u_dot: f64,
    /// Cruise speed ū \[m/s\]: follows u_r up quickly and down slowly.
    pub u_cruise: f64,
    /// Pitch limit \[rad\].
    pub theta_lim: f64,
    /// Largest dive rate of the reference prefilter \[m/s\].
    pub max_rate: f64,
    /// Pitch-rate limit \[rad/s\].
    pub q_lim: f64,
    /// Largest acceleration of the reference prefilter \[m/s²\].
    pub max_accel: f64,
}

/// The fin-authority pitch limit where the fin could hold any pitch (sin θ_fin ≥ 1, so
/// θ_fin = π/2), θ_min + S(π/2; θ_max − θ_min), and sin(κ_v·θ_lim) there: constants of the
/// gains, formed once instead of with two `pow` calls and a `sin` every update at speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PitchLimitTop {
    theta_lim: f64,
    sin_dive: f64,
}

impl PitchLimitTop {
    pub fn new(g: &NnBacksteppingRobustGains) -> Self {
        let l = &g.limits;
        let theta_lim = pitch_limit_of_fin_sin(1.0, l.theta_min, l.theta_max, g.design.sat_order);
        Self {
            theta_lim,
            sin_dive: dive_sine(g, theta_lim),
        }
    }
}

/// sin(κ_v·θ_lim): the prefilter dives no faster than u·sin(κ_v·θ_lim).
fn dive_sine(g: &NnBacksteppingRobustGains, theta_lim: f64) -> f64 {
    libm::sin(g.prefilter.prefilter_pitch_fraction * theta_lim)
}

impl SpeedSchedule {
    /// The schedule at speed through water `u_r` \[m/s\] after a step of `dt` \[s\];
    /// `prev` = (u_r, u̇_r, ū) of the previous update (`None` on the first).
    pub fn new(
        g: &NnBacksteppingRobustGains,
        top: &PitchLimitTop,
        prev: Option<(f64, f64, f64)>,
        u_r: f64,
        dt: f64,
    ) -> Self {
        // Pitch limit on the measured speed (fin moment ∝ u², and (B − W)·sinθ eats the
        // thrust of a pitched vehicle that is not neutral); the prefilter dives no faster than
        // the vehicle can at κ_v of that limit.
        // Scheduled on the speed expected `pitch_limit_lookahead` ahead when it is falling: a
        // buoyancy-stalled vehicle loses speed seconds after it pitched, and once u is low the
        // fin can no longer bring the pitch back, so the limit has to act while u still falls.
        let (u_dot, u_cruise) = speed_filters(g, prev, u_r, dt);
        // Speed keeping: the cruise speed ū follows u_r up quickly and down slowly, and a
        // drop below it (a pitched vehicle that is not neutral losing thrust to (B − W)·sinθ)
        // counts G-fold in the schedule, so the limit closes before the speed is gone.
        let speed_loss = if u_cruise > u_r { u_cruise - u_r } else { 0.0 };
        let u_sched = u_r + g.limits.pitch_limit_lookahead * if u_dot < 0.0 { u_dot } else { 0.0 }
            - g.limits.speed_keeping_gain * speed_loss;
        let l = &g.limits;
        let (theta_lim, sin_dive) = match l.pitch_limit_schedule {
            PitchLimitSchedule::FinAuthority => {
                let s_fin = fin_sin_pitch(
                    u_sched,
                    g.design.fin_limit,
                    l.fin_per_sin_pitch,
                    l.pitch_limit_fin_fraction,
                );
                if s_fin >= 1.0 && s_fin.is_finite() {
                    (top.theta_lim, top.sin_dive)
                } else {
                    let theta_lim =
                        pitch_limit_of_fin_sin(s_fin, l.theta_min, l.theta_max, g.design.sat_order);
                    (theta_lim, dive_sine(g, theta_lim))
                }
            }
            PitchLimitSchedule::SpeedBand => {
                let theta_lim = pitch_limit(
                    u_sched,
                    l.theta_min,
                    l.theta_max,
                    l.pitch_limit_u_low,
                    l.pitch_limit_u_high,
                );
                (theta_lim, dive_sine(g, theta_lim))
            }
        };
        let u_pos = if u_r > 0.0 { u_r } else { 0.0 };
        let dive_rate = u_pos * sin_dive;
        let max_rate = if dive_rate < g.prefilter.prefilter_max_rate {
            dive_rate
        } else {
            g.prefilter.prefilter_max_rate
        };
        let (q_lim, max_accel) = pitch_rate_limit(g, u_pos);
        Self {
            u_dot,
            u_cruise,
            theta_lim,
            max_rate,
            q_lim,
            max_accel,
        }
    }
}

/// (u̇_r, ū): the low-passed surge acceleration and the cruise speed after this update.
fn speed_filters(
    g: &NnBacksteppingRobustGains,
    prev: Option<(f64, f64, f64)>,
    u_r: f64,
    dt: f64,
) -> (f64, f64) {
    let l = &g.limits;
    match prev {
        None => (0.0, u_r),
        Some((u_prev, u_dot_prev, u_cruise_prev)) => {
            let u_dot =
                u_dot_prev + dt / (l.speed_filter_tc + dt) * ((u_r - u_prev) / dt - u_dot_prev);
            let tc = if u_r > u_cruise_prev {
                l.cruise_speed_tc_up
            } else {
                l.cruise_speed_tc_down
            };
            (
                u_dot,
                u_cruise_prev + dt / (tc + dt) * (u_r - u_cruise_prev),
            )
        }
    }
}

/// (q_lim, the prefilter's largest acceleration) at speed `u_pos` = max(u_r, 0).
///
/// From the fin's pitch acceleration |M_uuδs|·u_r²·δ_max/J: the pitch loop (bandwidth k₂) asks
/// q̇ ≈ k₂·q, so q_lim = κ_q·that/k₂ keeps it inside the fin; the reference then levels off no
/// harder than the vehicle can turn its flight path, u_r·q_lim.
fn pitch_rate_limit(g: &NnBacksteppingRobustGains, u_pos: f64) -> (f64, f64) {
    let (d, l, p) = (&g.design, &g.limits, &g.prefilter);
    match l.pitch_limit_schedule {
        PitchLimitSchedule::FinAuthority => {
            let q_fin =
                l.q_limit_fin_fraction * libm::fabs(d.m_uu_delta_s) * u_pos * u_pos * d.fin_limit
                    / (d.inertia_nominal * d.k2);
            let q_lim = l.q_min + smooth_sat(q_fin, l.q_max - l.q_min, d.sat_order);
            let turn = p.prefilter_pitch_fraction * u_pos * q_lim;
            (
                q_lim,
                if turn < p.prefilter_max_accel {
                    turn
                } else {
                    p.prefilter_max_accel
                },
            )
        }
        PitchLimitSchedule::SpeedBand => (l.q_max, p.prefilter_max_accel),
    }
}

#[cfg(test)]
mod tests {
    use super::super::filters::pitch_limit_fin;
    use super::*;

    /// With the precomputed top, θ_lim and sin(κ_v·θ_lim) are what `pitch_limit_fin` and
    /// `libm::sin` give, bit for bit, at speeds below, at and above the fin's full authority
    /// (and non-finite ones), for the default gains and a stiffer fin.
    #[test]
    fn the_pitch_limit_top_is_the_fin_authority_limit() {
        let default = NnBacksteppingRobustGains::default();
        let mut stiff = default;
        stiff.limits.fin_per_sin_pitch = 0.05;
        for g in [default, stiff] {
            let top = PitchLimitTop::new(&g);
            let l = &g.limits;
            let (mut at_top, mut below) = (0, 0);
            for i in -50i32..=400 {
                let u = match i.rem_euclid(13) {
                    0 => f64::NAN,
                    1 => f64::INFINITY,
                    2 => 1e200,
                    _ => i as f64 * 0.01,
                };
                let sched = SpeedSchedule::new(&g, &top, None, u, 0.01);
                let theta_lim = pitch_limit_fin(
                    u,
                    g.design.fin_limit,
                    l.fin_per_sin_pitch,
                    l.pitch_limit_fin_fraction,
                    l.theta_min,
                    l.theta_max,
                    g.design.sat_order,
                );
                assert_eq!(sched.theta_lim.to_bits(), theta_lim.to_bits(), "u = {u}");
                if theta_lim == top.theta_lim {
                    at_top += 1;
                } else {
                    below += 1;
                }
                let u_pos = if u > 0.0 { u } else { 0.0 };
                let dive = u_pos * libm::sin(g.prefilter.prefilter_pitch_fraction * theta_lim);
                let max_rate = if dive < g.prefilter.prefilter_max_rate {
                    dive
                } else {
                    g.prefilter.prefilter_max_rate
                };
                assert_eq!(sched.max_rate.to_bits(), max_rate.to_bits(), "u = {u}");
            }
            assert!(at_top > 10 && below > 10, "{at_top} {below}");
        }
    }
}
