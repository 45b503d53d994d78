//! The `#[repr(C)]` gains of the `lqr` baseline: a schedule designed off line from a vehicle
//! model (on a host: `auvdive_lqr_gains_from_toml`), flown from plain structs.

use crate::mirror::{CField, mirror};
use crate::types::option_error;
use auvdive_core::controllers::{AntiWindup, LQR_MAX_SPEEDS, LqrGains, LqrPoint};
use auvdive_core::vehicles::ParamError;

/// The most design speeds an `AuvdiveLqrGains` schedule holds.
pub const AUVDIVE_LQR_MAX_SPEEDS: usize = 16;
/// Anti-windup `conditional`: integrate only inside the depth-error clamp and not while the fin
/// is saturated in the direction the integral pushes it.
pub const AUVDIVE_ANTI_WINDUP_CONDITIONAL: u32 = 0;
/// Anti-windup `back-calculation`: the saturation excess bleeds the integral with time constant
/// `tracking_time`.
pub const AUVDIVE_ANTI_WINDUP_BACK_CALCULATION: u32 = 1;

const _: () = assert!(AUVDIVE_LQR_MAX_SPEEDS == LQR_MAX_SPEEDS);

/// One design speed of an `lqr` schedule (as `auvdive_lqr_gains_from_toml` designs it).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvdiveLqrPoint {
    /// Speed through water U [m/s].
    pub speed: f64,
    /// State feedback K on [w − w_ff, q, e_z, θ − θ_ff, ξ] [rad·s/m, rad·s/rad, rad/m, rad/rad,
    /// rad/(m·s)].
    pub k: [f64; 5],
    /// Level-flight trim θ₀ [rad].
    pub theta_trim: f64,
    /// Level-flight trim w₀ [m/s].
    pub w_trim: f64,
    /// Level-flight trim δs₀ [rad].
    pub delta_s_trim: f64,
    /// ∂θ/∂W of the trim family [rad·s/m].
    pub theta_per_dive_rate: f64,
    /// ∂w/∂W of the trim family [1].
    pub w_per_dive_rate: f64,
    /// ∂δs/∂W of the trim family [rad·s/m].
    pub delta_s_per_dive_rate: f64,
    /// Clamp e_max on the depth error fed back [m].
    pub depth_error_max: f64,
}

mirror!(AuvdiveLqrPoint => LqrPoint {
    speed, k, theta_trim, w_trim, delta_s_trim, theta_per_dive_rate, w_per_dive_rate, delta_s_per_dive_rate, depth_error_max
});

/// Gains of the `lqr` baseline: the design points (sorted by strictly increasing speed; the
/// first `len` are used) and the limits. Fill with `auvdive_lqr_gains_from_toml` on a host, or
/// from numbers it printed. Every field is validated at create.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveLqrGains {
    /// The design points.
    pub schedule: [AuvdiveLqrPoint; AUVDIVE_LQR_MAX_SPEEDS],
    /// Number of design points (1 to 16).
    pub len: u32,
    /// Stern-plane limit [rad].
    pub fin_limit: f64,
    /// |ξ| limit [m·s].
    pub integral_limit: f64,
    /// `AUVDIVE_ANTI_WINDUP_CONDITIONAL` or `AUVDIVE_ANTI_WINDUP_BACK_CALCULATION`.
    pub anti_windup: u32,
    /// With back-calculation: the tracking time constant T_t > 0 [s]; else ignored.
    pub tracking_time: f64,
}

impl From<&LqrGains> for AuvdiveLqrGains {
    fn from(g: &LqrGains) -> Self {
        let (anti_windup, tracking_time) = match g.anti_windup {
            AntiWindup::Conditional => (AUVDIVE_ANTI_WINDUP_CONDITIONAL, 0.0),
            AntiWindup::BackCalculation { tracking_time } => {
                (AUVDIVE_ANTI_WINDUP_BACK_CALCULATION, tracking_time)
            }
        };
        Self {
            schedule: g.schedule.map(|p| AuvdiveLqrPoint::from(&p)),
            len: g.len as u32,
            fin_limit: g.fin_limit,
            integral_limit: g.integral_limit,
            anti_windup,
            tracking_time,
        }
    }
}

impl AuvdiveLqrGains {
    /// The core's gains, the anti-windup code checked; the values are checked by the core's
    /// validation at create.
    pub fn to_core(&self) -> Result<LqrGains, ParamError> {
        let anti_windup = match self.anti_windup {
            AUVDIVE_ANTI_WINDUP_CONDITIONAL => AntiWindup::Conditional,
            AUVDIVE_ANTI_WINDUP_BACK_CALCULATION => AntiWindup::BackCalculation {
                tracking_time: self.tracking_time,
            },
            v => {
                return Err(option_error(
                    "anti_windup",
                    v,
                    "0 (conditional) or 1 (back-calculation)",
                ));
            }
        };
        let mut schedule = [LqrPoint::default(); LQR_MAX_SPEEDS];
        for (dst, src) in schedule.iter_mut().zip(&self.schedule) {
            *dst = CField::to_core(src, "schedule")?;
        }
        Ok(LqrGains {
            schedule,
            len: self.len as usize,
            fin_limit: self.fin_limit,
            integral_limit: self.integral_limit,
            anti_windup,
        })
    }
}
