//! LQR depth control with integral action, gain-scheduled on the speed through water u_r: the
//! linear baseline a control engineer tries first (docs/trim-linearize.md).
//!
//! At each design speed U_i (a row of [`LqrGains::schedule`], designed off line by the
//! simulator from the vehicle's linearised pitch/heave/depth model at trim) the law is
//! δs = δs_ff − K·[w − w_ff, q − q_ff, sat(z − z_d, e_max), θ − θ_ff, ξ], ξ̇ = z − z_d,
//! with the feed-forward of the reference's dive rate ż_d through the trim family:
//! (θ_ff, w_ff, δs_ff) = (θ₀, w₀, δs₀) + (∂θ/∂W, ∂w/∂W, ∂δs/∂W)·ż_d and q_ff = ∂θ/∂W·z̈_d.
//! Every entry is interpolated linearly in u_r (held at the ends of the table). The depth error
//! is clamped at e_max (chosen at design so the steady dive it commands keeps |θ − θ₀| within
//! the design's pitch bound), δs is limited to ±`fin_limit`, and the integrator is protected
//! against windup by conditional integration or back-calculation ([`AntiWindup`]).

use super::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::math::sat;
use crate::vehicles::ParamError;

/// The most design speeds a schedule holds.
pub const LQR_MAX_SPEEDS: usize = 16;

/// The design at one speed through water.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LqrPoint {
    /// Speed through water U [m/s].
    pub speed: f64,
    /// State feedback K on [w − w_ff, q, e_z, θ − θ_ff, ξ] [rad·s/m, rad·s/rad, rad/m, rad/rad,
    /// rad/(m·s)].
    pub k: [f64; 5],
    /// Level-flight trim θ₀ \[rad\].
    pub theta_trim: f64,
    /// Level-flight trim w₀ [m/s].
    pub w_trim: f64,
    /// Level-flight trim δs₀ \[rad\].
    pub delta_s_trim: f64,
    /// ∂θ/∂W of the trim family [rad·s/m].
    pub theta_per_dive_rate: f64,
    /// ∂w/∂W of the trim family \[1\].
    pub w_per_dive_rate: f64,
    /// ∂δs/∂W of the trim family [rad·s/m].
    pub delta_s_per_dive_rate: f64,
    /// Clamp e_max on the depth error fed back \[m\].
    pub depth_error_max: f64,
}

impl LqrPoint {
    fn lerp(&self, o: &Self, t: f64) -> Self {
        let l = |a: f64, b: f64| a + (b - a) * t;
        let mut k = [0.0; 5];
        for (i, v) in k.iter_mut().enumerate() {
            *v = l(self.k[i], o.k[i]);
        }
        Self {
            speed: l(self.speed, o.speed),
            k,
            theta_trim: l(self.theta_trim, o.theta_trim),
            w_trim: l(self.w_trim, o.w_trim),
            delta_s_trim: l(self.delta_s_trim, o.delta_s_trim),
            theta_per_dive_rate: l(self.theta_per_dive_rate, o.theta_per_dive_rate),
            w_per_dive_rate: l(self.w_per_dive_rate, o.w_per_dive_rate),
            delta_s_per_dive_rate: l(self.delta_s_per_dive_rate, o.delta_s_per_dive_rate),
            depth_error_max: l(self.depth_error_max, o.depth_error_max),
        }
    }
}

/// How the integrator is kept from winding up while the stern plane is at its limit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum AntiWindup {
    /// Integrate only while the fin is not saturated in the direction the integral pushes it,
    /// and while the depth error is inside its clamp.
    #[default]
    Conditional,
    /// ξ̇ = e_z − (δs − δs_unsat)/(k_ξ·T_t): the saturation excess bleeds the integral.
    BackCalculation {
        /// Tracking time constant T_t \[s\].
        tracking_time: f64,
    },
}

/// Gains of [`Lqr`]: the schedule and its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrGains {
    /// Design points sorted by strictly increasing speed; the first `len` are used.
    pub schedule: [LqrPoint; LQR_MAX_SPEEDS],
    /// Number of design points (1 to [`LQR_MAX_SPEEDS`]).
    pub len: usize,
    /// Stern-plane limit \[rad\].
    pub fin_limit: f64,
    /// |ξ| limit [m·s].
    pub integral_limit: f64,
    /// Anti-windup.
    pub anti_windup: AntiWindup,
}

impl LqrGains {
    /// Gains from a slice of design points.
    pub fn from_points(
        points: &[LqrPoint],
        fin_limit: f64,
        integral_limit: f64,
        anti_windup: AntiWindup,
    ) -> Result<Self, ParamError> {
        if points.is_empty() || points.len() > LQR_MAX_SPEEDS {
            return Err(ParamError {
                name: "schedule",
                value: points.len() as f64,
                requirement: "1 to 16 design speeds",
            });
        }
        let mut schedule = [LqrPoint::default(); LQR_MAX_SPEEDS];
        schedule[..points.len()].copy_from_slice(points);
        let g = Self {
            schedule,
            len: points.len(),
            fin_limit,
            integral_limit,
            anti_windup,
        };
        g.validate()?;
        Ok(g)
    }

    /// The design points in use.
    pub fn points(&self) -> &[LqrPoint] {
        &self.schedule[..self.len.min(LQR_MAX_SPEEDS)]
    }

    /// Check every value finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.len == 0 || self.len > LQR_MAX_SPEEDS {
            return Err(ParamError {
                name: "schedule",
                value: self.len as f64,
                requirement: "1 to 16 design speeds",
            });
        }
        ParamError::positive("fin_limit", self.fin_limit)?;
        ParamError::positive("integral_limit", self.integral_limit)?;
        if let AntiWindup::BackCalculation { tracking_time } = self.anti_windup {
            ParamError::positive("anti_windup.tracking_time", tracking_time)?;
        }
        let mut last = 0.0;
        for p in self.points() {
            ParamError::positive("schedule.speed", p.speed)?;
            if p.speed <= last {
                return Err(ParamError {
                    name: "schedule.speed",
                    value: p.speed,
                    requirement: "strictly increasing",
                });
            }
            last = p.speed;
            for v in p.k {
                ParamError::finite("schedule.k", v)?;
            }
            for (name, v) in [
                ("schedule.theta_trim", p.theta_trim),
                ("schedule.w_trim", p.w_trim),
                ("schedule.delta_s_trim", p.delta_s_trim),
                ("schedule.theta_per_dive_rate", p.theta_per_dive_rate),
                ("schedule.w_per_dive_rate", p.w_per_dive_rate),
                ("schedule.delta_s_per_dive_rate", p.delta_s_per_dive_rate),
            ] {
                ParamError::finite(name, v)?;
            }
            ParamError::positive("schedule.depth_error_max", p.depth_error_max)?;
        }
        Ok(())
    }

    /// The design interpolated at speed through water `u_r` [m/s] (held at the table's ends).
    pub fn at(&self, u_r: f64) -> LqrPoint {
        let pts = self.points();
        let first = pts[0];
        let last = pts[pts.len() - 1];
        // NaN reads the first row (the input guard holds such a step before it gets here).
        if u_r.is_nan() || u_r <= first.speed {
            return first;
        }
        if u_r >= last.speed {
            return last;
        }
        let mut i = 0;
        while i + 2 < pts.len() && u_r >= pts[i + 1].speed {
            i += 1;
        }
        let (a, b) = (pts[i], pts[i + 1]);
        a.lerp(&b, (u_r - a.speed) / (b.speed - a.speed))
    }
}

/// Telemetry of [`Lqr`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LqrDiagnostics {
    /// z − z_d \[m\].
    pub x1: f64,
    /// θ_ff: the pitch the feed-forward expects \[rad\].
    pub theta_ff: f64,
    /// The integral ξ of the depth error [m·s].
    pub xi: f64,
    /// δs before the limit \[rad\].
    pub delta_s_unsat: f64,
    /// The speed the schedule was read at (u_r held to the table) [m/s].
    pub u_sched: f64,
    /// 1 when the integrator ran this step, 0 when anti-windup held it.
    pub integrating: f64,
}

impl Diagnostics for LqrDiagnostics {
    const NAMES: &'static [&'static str] = &[
        "x1",
        "theta_ff",
        "xi",
        "delta_s_unsat",
        "u_sched",
        "integrating",
    ];
    fn write_values(&self, out: &mut [f64]) {
        out[..6].copy_from_slice(&[
            self.x1,
            self.theta_ff,
            self.xi,
            self.delta_s_unsat,
            self.u_sched,
            self.integrating,
        ]);
    }
}

/// The scheduled LQR depth controller (module doc). δs within ±`fin_limit`, δr = 0, n = n_d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqr {
    gains: LqrGains,
    xi: f64,
    last: ControlOutput<LqrDiagnostics>,
}

impl Lqr {
    /// Build with validated gains.
    pub fn new(gains: LqrGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            xi: 0.0,
            last: ControlOutput::default(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &LqrGains {
        &self.gains
    }
}

impl Controller for Lqr {
    type Diagnostics = LqrDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
    ) -> ControlOutput<LqrDiagnostics> {
        let g = &self.gains;
        let p = g.at(m.u_r);
        let u_sched = m
            .u_r
            .clamp(g.points()[0].speed, g.points()[g.len - 1].speed);
        // The feed-forward follows a dive rate the vehicle can fly at this speed.
        let dive_rate = sat(r.z_d[1], 0.9 * u_sched);
        let theta_ff = p.theta_trim + p.theta_per_dive_rate * dive_rate;
        let w_ff = p.w_trim + p.w_per_dive_rate * dive_rate;
        let delta_s_ff = p.delta_s_trim + p.delta_s_per_dive_rate * dive_rate;
        let x1 = m.eta[2] - r.z_d[0];
        let e_z = sat(x1, p.depth_error_max);
        // The pitch rate the reference's acceleration asks for: q_ff = θ̇_ff = ∂θ/∂W·z̈_d.
        let q_ff = if r.z_d[1].abs() < 0.9 * u_sched {
            p.theta_per_dive_rate * r.z_d[2]
        } else {
            0.0
        };
        let x = [
            m.nu[2] - w_ff,
            m.nu[4] - q_ff,
            e_z,
            m.eta[4] - theta_ff,
            self.xi,
        ];
        let mut feedback = 0.0;
        for (k, v) in p.k.iter().zip(x.iter()) {
            feedback += k * v;
        }
        let delta_s_unsat = delta_s_ff - feedback;
        let delta_s = sat(delta_s_unsat, g.fin_limit);
        // Integrate only inside the depth-error clamp (outside it the law is flying a dive).
        let inside = x1.abs() < p.depth_error_max;
        let k_xi = p.k[4];
        let (xi_dot, integrating) = match g.anti_windup {
            AntiWindup::Conditional => {
                // The integral's push on δs is −k_ξ·e_z: hold it when that deepens saturation.
                let excess = delta_s_unsat - delta_s;
                let deepens = excess * (-k_xi * x1) > 0.0;
                if inside && !deepens {
                    (x1, true)
                } else {
                    (0.0, false)
                }
            }
            AntiWindup::BackCalculation { tracking_time } => {
                let e = if inside { x1 } else { 0.0 };
                let bleed = if k_xi.abs() > 1e-12 {
                    (delta_s - delta_s_unsat) / (k_xi * tracking_time)
                } else {
                    0.0
                };
                (e - bleed, inside)
            }
        };
        let xi = sat(self.xi + xi_dot * dt, g.integral_limit);
        let diagnostics = LqrDiagnostics {
            x1,
            theta_ff,
            xi,
            delta_s_unsat,
            u_sched,
            integrating: if integrating { 1.0 } else { 0.0 },
        };
        if !diagnostics.all_finite() {
            return self.last.held(Health::HeldBadOutput);
        }
        self.xi = xi;
        self.last = ControlOutput::depth(delta_s, r.n_d, diagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<LqrDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.xi = 0.0;
        self.last = ControlOutput::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector6;

    fn point(speed: f64, k_z: f64) -> LqrPoint {
        LqrPoint {
            speed,
            k: [0.5, 1.0, k_z, 2.0, 0.01],
            depth_error_max: 2.0,
            ..Default::default()
        }
    }

    fn gains() -> LqrGains {
        LqrGains::from_points(
            &[point(1.0, -0.1), point(2.0, -0.3)],
            0.35,
            10.0,
            AntiWindup::Conditional,
        )
        .unwrap()
    }

    #[test]
    fn validate_names_the_field() {
        let mut g = gains();
        g.schedule[1].speed = 0.5;
        assert_eq!(g.validate().unwrap_err().name, "schedule.speed");
        let mut g = gains();
        g.schedule[0].depth_error_max = 0.0;
        assert_eq!(g.validate().unwrap_err().name, "schedule.depth_error_max");
        let mut g = gains();
        g.fin_limit = f64::NAN;
        assert_eq!(g.validate().unwrap_err().name, "fin_limit");
        let mut g = gains();
        g.anti_windup = AntiWindup::BackCalculation { tracking_time: 0.0 };
        assert_eq!(g.validate().unwrap_err().name, "anti_windup.tracking_time");
        assert!(LqrGains::from_points(&[], 0.3, 1.0, AntiWindup::Conditional).is_err());
    }

    #[test]
    fn schedule_interpolates_and_holds_at_the_ends() {
        let g = gains();
        assert_eq!(g.at(0.2).k[2], -0.1);
        assert_eq!(g.at(f64::NAN).k[2], -0.1);
        assert_eq!(g.at(3.0).k[2], -0.3);
        assert!((g.at(1.5).k[2] + 0.2).abs() < 1e-15);
    }

    #[test]
    fn fin_limit_holds_and_the_integral_does_not_wind_up() {
        let mut c = Lqr::new(gains()).unwrap();
        let mut m = Measurement::still_water(0.0, Vector6::zeros(), Vector6::zeros());
        m.u_r = 1.5;
        m.nu[0] = 1.5;
        // 1 m too shallow: inside the clamp; q large so the fin saturates.
        m.eta[2] = -1.0;
        m.nu[4] = 1.0;
        let r = Reference::default();
        for _ in 0..100 {
            let out = c.step(&m, &r, 0.1);
            assert!(out.command.delta_s.abs() <= 0.35);
            assert_eq!(out.health, Health::Ok);
        }
        // δs_unsat = −(1.0·1 + k_z·(−1) + k_ξ·ξ) < −0.35: saturated low; −k_ξ·e_z = +0.01 pushes
        // up (unwinds), so it integrates.
        assert!(c.xi < 0.0);
        // Now saturated the other way with the integral pushing deeper: held.
        m.nu[4] = -1.0;
        m.eta[2] = 1.0;
        let before = c.xi;
        let out = c.step(&m, &r, 0.1);
        assert_eq!(
            out.diagnostics.integrating, 1.0,
            "the push unwinds: integrate"
        );
        assert!(c.xi > before);
        m.eta[2] = -1.0;
        let out = c.step(&m, &r, 0.1);
        assert!(out.diagnostics.delta_s_unsat > 0.35);
        assert_eq!(out.diagnostics.integrating, 0.0, "deepening: held");
    }

    #[test]
    fn bad_input_holds() {
        let mut c = Lqr::new(gains()).unwrap();
        let m = Measurement::still_water(0.0, Vector6::zeros(), Vector6::zeros());
        let r = Reference::default();
        let ok = c.step(&m, &r, 0.01);
        let mut bad = m;
        bad.u_r = f64::NAN;
        let held = c.step(&bad, &r, 0.01);
        assert_eq!(held.health, Health::HeldBadInput);
        assert_eq!(held.command, ok.command);
        assert_eq!(c.step(&m, &r, -1.0).health, Health::HeldBadDt);
    }
}
