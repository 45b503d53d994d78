//! The small dynamic elements of the robust law: the smooth saturation, the second-order
//! command filter and the reference prefilter. All discretized so that they are stable for
//! any dt > 0.

/// Smooth, odd, monotone saturation S(x) = x/(1 + (x/L)^p)^{1/p}, p even: |S| < L, S′(0) = 1,
/// S(x) − x = O(x^{p+1}) (so the limit does not distort small commands the way L·tanh(x/L)
/// does: at x = L/2, p = 6 loses 0.26 %, tanh 7.6 %). Non-finite x gives 0.
pub fn smooth_sat(x: f64, limit: f64, p: u32) -> f64 {
    if !x.is_finite() {
        return if x.is_nan() { 0.0 } else { limit * x.signum() };
    }
    let r = x / limit;
    // Beyond |r| = 1e6 the result is ±L to round-off; avoid overflowing r^p.
    if r.abs() > 1e6 {
        return limit * r.signum();
    }
    let rp = libm::pow(r.abs(), f64::from(p));
    x / libm::pow(1.0 + rp, 1.0 / f64::from(p))
}

/// dS/dx = (1 + (x/L)^p)^{−(p+1)/p} ∈ (0, 1].
pub fn smooth_sat_slope(x: f64, limit: f64, p: u32) -> f64 {
    let r = (x / limit).abs();
    if !r.is_finite() || r > 1e6 {
        return 0.0;
    }
    let rp = libm::pow(r, f64::from(p));
    libm::pow(1.0 + rp, -(f64::from(p) + 1.0) / f64::from(p))
}

/// (S(x), S′(x)) = ([`smooth_sat`], [`smooth_sat_slope`]) bit for bit, sharing (x/L)^p when
/// both need it: `libm::pow` is most of a step's instructions, and the limited α₁⁰ and α₂⁰ take
/// both at the same x.
pub fn smooth_sat_with_slope(x: f64, limit: f64, p: u32) -> (f64, f64) {
    let a = (x / limit).abs();
    // Both reach the power exactly when x is finite and |x/L| ≤ 1e6 (which excludes NaN).
    if !(x.is_finite() && a <= 1e6) {
        return (smooth_sat(x, limit, p), smooth_sat_slope(x, limit, p));
    }
    let one_rp = 1.0 + libm::pow(a, f64::from(p));
    (
        x / libm::pow(one_rp, 1.0 / f64::from(p)),
        libm::pow(one_rp, -(f64::from(p) + 1.0) / f64::from(p)),
    )
}

/// Speed-aware pitch limit θ_lim(u) = θ_min + (θ_max − θ_min)·s(r), r = (u − u_lo)/(u_hi − u_lo)
/// clamped to [0, 1], s(r) = r²(3 − 2r) (C¹, so θ_c stays smooth while u changes). Below u_lo
/// the fin has little authority (moment ∝ u²) and a pitched vehicle that is not neutrally
/// buoyant loses speed to the buoyancy's axial component, (B − W)·sinθ: limiting the pitch as
/// the speed falls is what keeps the speed (and so the fin) from collapsing.
pub fn pitch_limit(u: f64, theta_min: f64, theta_max: f64, u_lo: f64, u_hi: f64) -> f64 {
    let r = (u - u_lo) / (u_hi - u_lo);
    let r = if r.is_nan() { 0.0 } else { r.clamp(0.0, 1.0) };
    theta_min + (theta_max - theta_min) * r * r * (3.0 - 2.0 * r)
}

/// Pitch limit from the fin's authority: θ_lim(u) = θ_min + S(θ_fin(u); θ_max − θ_min), with
/// sin θ_fin = ρ·δ_max·u²/k_θ (1 when larger). A neutral vehicle pitched at θ in steady flight
/// needs the stern plane δs·u² = −k_θ·sinθ (the restoring moment (z_gW − z_bB)·sinθ, less the
/// Munk moment of the angle of attack the fin's own lift gives:
/// k_θ = (z_gW − z_bB)/|M_uuδs − M_uw·Z_uuδs/Z_uw|), so the pitch the vehicle can hold with a
/// fraction ρ of its fin grows with u² and nothing in it is tuned to one cruise speed; the
/// dive rate then follows as u·sin θ_lim. Monotone in |u|, θ_min ≤ θ_lim < θ_max, θ_min at rest;
/// a non-finite u gives θ_min.
pub fn pitch_limit_fin(
    u: f64,
    fin_limit: f64,
    fin_per_sin_pitch: f64,
    fraction: f64,
    theta_min: f64,
    theta_max: f64,
    p: u32,
) -> f64 {
    let s = fin_sin_pitch(u, fin_limit, fin_per_sin_pitch, fraction);
    pitch_limit_of_fin_sin(s, theta_min, theta_max, p)
}

/// sin θ_fin = ρ·δ_max·u²/k_θ of [`pitch_limit_fin`], before it is capped at 1.
pub fn fin_sin_pitch(u: f64, fin_limit: f64, fin_per_sin_pitch: f64, fraction: f64) -> f64 {
    fraction * fin_limit * u * u / fin_per_sin_pitch
}

/// [`pitch_limit_fin`] from its sin θ_fin = `s` ([`fin_sin_pitch`]): θ_fin = π/2 from s = 1
/// up, θ_min for a non-finite `s`.
pub fn pitch_limit_of_fin_sin(s: f64, theta_min: f64, theta_max: f64, p: u32) -> f64 {
    if !s.is_finite() {
        return theta_min;
    }
    let theta_fin = if s >= 1.0 {
        core::f64::consts::FRAC_PI_2
    } else {
        libm::asin(s)
    };
    theta_min + smooth_sat(theta_fin, theta_max - theta_min, p)
}

/// Second-order command filter (Farrell et al. 2009) with input-derivative feedforward:
/// ẍ_c = ω²(x⁰ − x_c) + 2ζω(ẋ⁰ − ẋ_c), output (x_c, ẋ_c), an amplitude clamp on x_c and an
/// optional rate clamp on ẋ_c. With the known ẋ⁰ fed forward the filter follows a ramp
/// without lag (x_c − x⁰ obeys the homogeneous filter equation), so unsaturated it is nearly
/// transparent and ξ only sees the limits; ẋ⁰ = 0 gives Farrell's filter. Discretization:
/// backward Euler of the linear part (A-stable: stable for any ωdt), then the clamps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CommandFilter {
    /// x_c.
    pub x: f64,
    /// ẋ_c.
    pub v: f64,
}

impl CommandFilter {
    /// Start at `x0` moving at `v0`.
    pub fn at(x0: f64, v0: f64) -> Self {
        Self { x: x0, v: v0 }
    }

    /// Advance by `dt` with input `input` (already inside ±`limit`) and its rate `input_dot`.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        input: f64,
        input_dot: f64,
        dt: f64,
        omega: f64,
        zeta: f64,
        limit: f64,
        rate: Option<f64>,
    ) -> Self {
        let w2dt = omega * omega * dt;
        let tzw = 2.0 * zeta * omega;
        let mut v = (self.v + w2dt * (input - self.x) + tzw * dt * input_dot)
            / (1.0 + tzw * dt + w2dt * dt);
        if let Some(r) = rate {
            v = crate::math::sat(v, r);
        }
        let x = crate::math::sat(self.x + dt * v, limit);
        Self { x, v }
    }
}

/// Reference prefilter: (z_r, ż_r, z̈_r) converges to (z_d, ż_d, z̈_d) from wherever it starts
/// (the measured depth, depth rate and zero acceleration), by the cascade
/// v* = sat(ż_d − ω·e, v_max), a* = sat(z̈_d + a·(v* − ż_r), a_max), z⃛_r = z⃛_d + j·(a* − z̈_r),
/// e = z_r − z_d. Unsaturated the error obeys e⃛ + j·ë + j·a·ė + j·a·ω·e = 0 (stable for
/// j, a, ω > 0 with j > ω, Routh). The limits are on the reference's own rate and acceleration
/// (not on its distance from z_d): |ż_r| ≤ v_max, |z̈_r| ≤ a_max whatever z_d does, so a start far
/// from z_d never asks for more than the vehicle can dive, and never overshoots away from z_d
/// (a limit on the deviation alone let z_r follow z̈_d while its rate error was still being
/// corrected, which took it 2 m above the surface from rest). Tracking needs |ż_d| < v_max and
/// |z̈_d| < a_max. z̈_d and z⃛_d are fed forward only while the rate (and acceleration) limit is
/// inactive, so a held limit is approached, not offset: |ż_r| → ≤ v_max and |z̈_r| ≤ a_max.
/// Acceleration by backward Euler, then velocity and position by the new values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Prefilter {
    /// z_r \[m\].
    pub z: f64,
    /// ż_r [m/s].
    pub z_dot: f64,
    /// z̈_r [m/s²].
    pub z_ddot: f64,
}

/// The prefilter's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrefilterGains {
    /// ω [1/s].
    pub omega: f64,
    /// a [1/s].
    pub accel: f64,
    /// j [1/s].
    pub jerk: f64,
    /// v_max [m/s].
    pub max_rate: f64,
    /// a_max [m/s²].
    pub max_accel: f64,
    /// Limit on the correction a·(v* − ż_r) [m/s²] (a gentle start when ż_r(0) ≠ ż_d(0)).
    pub max_correction: f64,
}

impl Prefilter {
    /// Advance by `dt` toward the reference `z_d = [z_d, ż_d, z̈_d, z⃛_d]`.
    pub fn step(&self, z_d: &[f64; 4], dt: f64, g: &PrefilterGains) -> Self {
        let e = self.z - z_d[0];
        // The reference's own acceleration and jerk are fed forward only while its rate
        // (acceleration) is what the cascade follows: with v* held at v_max, z̈_d would otherwise
        // settle ż_r at z̈_d/a away from v* (upwards from rest, where v_max = 0).
        let v_free = z_d[1] - g.omega * e;
        let v_target = crate::math::sat(v_free, g.max_rate);
        let rate_free = v_free.abs() < g.max_rate;
        let ff_a = if rate_free { z_d[2] } else { 0.0 };
        let a_free = ff_a + crate::math::sat(g.accel * (v_target - self.z_dot), g.max_correction);
        let a_target = crate::math::sat(a_free, g.max_accel);
        let ff_j = if rate_free && a_free.abs() < g.max_accel {
            z_d[3]
        } else {
            0.0
        };
        let z_ddot = (self.z_ddot + dt * (ff_j + g.jerk * a_target)) / (1.0 + g.jerk * dt);
        let z_dot = self.z_dot + dt * z_ddot;
        Self {
            z: self.z + dt * z_dot,
            z_dot,
            z_ddot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_sat_is_bounded_monotone_and_nearly_identity_inside() {
        let l = 0.4;
        let mut prev = f64::NEG_INFINITY;
        for i in -2000..=2000 {
            let x = i as f64 * 0.005;
            let s = smooth_sat(x, l, 6);
            assert!(s.abs() < l + 1e-15 && s >= prev);
            prev = s;
            // slope matches a central difference
            let h = 1e-6;
            let fd = (smooth_sat(x + h, l, 6) - smooth_sat(x - h, l, 6)) / (2.0 * h);
            assert!((fd - smooth_sat_slope(x, l, 6)).abs() < 1e-6, "x = {x}");
        }
        assert!((smooth_sat(0.2, l, 6) - 0.2).abs() / 0.2 < 0.003);
        assert_eq!(smooth_sat(f64::NAN, l, 6), 0.0);
        assert_eq!(smooth_sat(f64::INFINITY, l, 6), l);
        assert_eq!(smooth_sat(-1e300, l, 6), -l);
    }

    /// The shared evaluation is the two functions bit for bit, at ±0, tiny, huge and
    /// non-finite x and limits, for several orders.
    #[test]
    fn smooth_sat_with_slope_is_smooth_sat_and_its_slope() {
        let mut state = 0x853c_49e6_748f_ea9bu64;
        let mut value = || {
            let u = crate::math::xorshift(&mut state);
            match state % 64 {
                0 => 0.0,
                1 => -0.0,
                2 => f64::NAN,
                3 => f64::INFINITY,
                4 => f64::NEG_INFINITY,
                5 => 1e300 * (u - 0.5),
                6 => 1e-300 * (u - 0.5),
                7 => 5e-324,
                8..=15 => (u - 0.5) * 1e-2,
                _ => (u - 0.5) * 4.0,
            }
        };
        for i in 0..20_000 {
            let (x, limit) = (value(), value());
            let p = [2, 4, 6, 8][i % 4];
            let (s, ds) = smooth_sat_with_slope(x, limit, p);
            assert_eq!(
                (s.to_bits(), ds.to_bits()),
                (
                    smooth_sat(x, limit, p).to_bits(),
                    smooth_sat_slope(x, limit, p).to_bits()
                ),
                "x = {x:e}, L = {limit:e}, p = {p}"
            );
        }
    }

    #[test]
    fn command_filter_converges_and_is_stable_for_huge_steps() {
        let mut f = CommandFilter::at(0.0, 0.0);
        for _ in 0..2000 {
            f = f.step(0.3, 0.0, 0.01, 10.0, 1.0, 1.0, None);
        }
        assert!((f.x - 0.3).abs() < 1e-9 && f.v.abs() < 1e-8);
        // A ramp with its rate fed forward is followed without lag.
        let mut r = CommandFilter::at(0.0, 0.1);
        for k in 1..=1000 {
            r = r.step(0.1 * k as f64 * 0.01, 0.1, 0.01, 10.0, 1.0, 10.0, None);
        }
        assert!((r.x - 1.0).abs() < 1e-9 && (r.v - 0.1).abs() < 1e-9);
        let mut g = CommandFilter::at(0.0, 0.0);
        for _ in 0..50 {
            g = g.step(0.3, 0.0, 10.0, 10.0, 1.0, 1.0, Some(0.5));
            assert!(g.x.abs() <= 1.0 && g.v.abs() <= 0.5);
        }
        assert!((g.x - 0.3).abs() < 1e-3);
    }

    #[test]
    fn pitch_limit_is_monotone_between_its_bounds() {
        let (lo, hi) = (0.05, 0.6);
        assert_eq!(pitch_limit(0.0, lo, hi, 0.8, 1.3), lo);
        assert_eq!(pitch_limit(0.8, lo, hi, 0.8, 1.3), lo);
        assert_eq!(pitch_limit(1.3, lo, hi, 0.8, 1.3), hi);
        assert_eq!(pitch_limit(5.0, lo, hi, 0.8, 1.3), hi);
        assert_eq!(pitch_limit(f64::NAN, lo, hi, 0.8, 1.3), lo);
        let mut prev = 0.0;
        for i in 0..=300 {
            let l = pitch_limit(i as f64 * 0.01, lo, hi, 0.8, 1.3);
            assert!(l >= prev && (lo..=hi).contains(&l));
            prev = l;
        }
        assert!((pitch_limit(1.05, lo, hi, 0.8, 1.3) - 0.5 * (lo + hi)).abs() < 1e-12);
    }

    #[test]
    fn fin_pitch_limit_grows_with_the_square_of_the_speed() {
        let (lo, hi, k, d) = (0.05, 0.6, 0.411, 0.349);
        assert_eq!(pitch_limit_fin(0.0, d, k, 0.5, lo, hi, 6), lo);
        assert_eq!(pitch_limit_fin(f64::NAN, d, k, 0.5, lo, hi, 6), lo);
        let mut prev = 0.0;
        for i in 0..=300 {
            let l = pitch_limit_fin(i as f64 * 0.01, d, k, 0.5, lo, hi, 6);
            assert!(l >= prev && l >= lo && l < hi, "{i} {l}");
            prev = l;
        }
        // Small angles: θ_fin ∝ u², so half the speed holds a quarter of the pitch.
        let small = |u: f64| pitch_limit_fin(u, d, k, 0.5, lo, hi, 6) - lo;
        assert!((small(0.2) / small(0.4) - 0.25).abs() < 0.01);
        // 1 m/s, half the fin: asin(0.5·0.349/0.411) = 0.4386 rad (25.1°), S(·; 0.6) = 0.4282.
        let l1 = pitch_limit_fin(1.0, d, k, 0.5, 0.0, hi, 6);
        assert!((l1 - 0.4282).abs() < 1e-3, "{l1}");
    }

    #[test]
    fn prefilter_started_far_below_only_moves_towards_the_reference() {
        // From rest at the surface toward the paper trajectory (z_d(0) = 7 m, z̈_d down to
        // −0.11 m/s², more than a_max): with a limit on the deviation from z_d instead of on
        // the reference itself, z_r followed z̈_d and rose to −2 m (the vehicle surfaced).
        let g = PrefilterGains {
            omega: 0.2,
            accel: 0.8,
            jerk: 3.0,
            max_rate: 0.3,
            max_accel: 0.05,
            max_correction: 1.0,
        };
        let zd = |t: f64| {
            let (s3, c3) = (0.3 * t).sin_cos();
            let (s1, c1) = (0.1 * t).sin_cos();
            [
                5.0 + s3 + 2.0 * c1,
                0.3 * c3 - 0.2 * s1,
                -0.09 * s3 - 0.02 * c1,
                -0.027 * c3 + 0.002 * s1,
            ]
        };
        let mut p = Prefilter::default();
        let mut min_z: f64 = 0.0;
        for k in 1..=3000 {
            p = p.step(&zd(k as f64 * 0.01), 0.01, &g);
            min_z = min_z.min(p.z);
            assert!(
                p.z_dot.abs() <= 0.31 && p.z_ddot.abs() <= 0.05 + 0.03 / 3.0,
                "{p:?}"
            );
        }
        assert!(min_z > -1e-6, "z_r rose to {min_z} m");
        // Within a metre of z_d after 30 s (it cannot track exactly: a_max < max |z̈_d|).
        assert!((p.z - zd(30.0)[0]).abs() < 1.0, "{p:?}");
    }

    #[test]
    fn prefilter_reaches_the_reference_with_a_limited_rate() {
        let g = PrefilterGains {
            omega: 0.2,
            accel: 0.8,
            jerk: 3.0,
            max_rate: 0.3,
            max_accel: 0.05,
            max_correction: 1.0,
        };
        let mut p = Prefilter::default();
        let zd = [50.0, 0.0, 0.0, 0.0];
        let (mut max_rate, mut max_acc): (f64, f64) = (0.0, 0.0);
        for _ in 0..100_000 {
            p = p.step(&zd, 0.01, &g);
            max_rate = max_rate.max(p.z_dot.abs());
            max_acc = max_acc.max(p.z_ddot.abs());
        }
        assert!((p.z - 50.0).abs() < 1e-6, "{p:?}");
        assert!(
            max_rate <= 0.3 + 1e-3 && max_acc <= 0.05 + 1e-9,
            "{max_rate} {max_acc}"
        );
        // Started off a sinusoid, it locks on to it (and its derivatives) when its limits exceed
        // the sinusoid's rate and acceleration (0.3 m/s, 0.09 m/s²).
        let g = PrefilterGains {
            max_accel: 0.2,
            max_rate: 1.0,
            ..g
        };
        let zs = |t: f64| {
            [
                (0.3 * t).sin(),
                0.3 * (0.3 * t).cos(),
                -0.09 * (0.3 * t).sin(),
                -0.027 * (0.3 * t).cos(),
            ]
        };
        let mut p = Prefilter {
            z: 2.0,
            z_dot: 0.0,
            z_ddot: 0.0,
        };
        for k in 1..=20_000 {
            p = p.step(&zs(k as f64 * 0.01), 0.01, &g);
        }
        let r = zs(200.0);
        // O(dt) discretization lag: about 4 mm at dt = 0.01 on this 0.3 rad/s sinusoid.
        assert!(
            (p.z - r[0]).abs() < 1e-2 && (p.z_dot - r[1]).abs() < 1e-2,
            "{p:?} {r:?}"
        );
    }
}
