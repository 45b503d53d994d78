//! Plain (non-adaptive) backstepping depth control on a nominal model, a baseline for
//! `nn-backstepping-robust`. Design model (all nominal constants from the gains, none hidden):
//! ż = −u·sinθ + w_z (w_z = (v sinφ + w cosφ)cosθ measured, so ż is measured too),
//! θ̇ = q, J·q̇ = J·f̂_q(θ, u, w, q) + M_uuδs·u²·δs with
//! J·f̂_q = M_uw·uw + M_uq·uq + M_q|q|·q|q| + M_w|w|·w|w| − m z_g·wq − (z_g W − z_b B)·sinθ
//! (Prestero's pitch equation without the mass-matrix coupling to ẇ, u̇).
//!
//! Steps: x₁ = z − z_d, α₁ = S(α₁⁰), α₁⁰ = (k₁x₁ − ż_d + w_z)/u (S: the smooth pitch limit of
//! `nn_backstepping_robust`), x₂ = θ − α₁, α₂ = α̇₁ − k₂x₂ + u·x₁, x₃ = q − α₂,
//! τ = J[−f̂_q + α̇₂ − k₃x₃ − x₂], δs = sat(τ/(M_uuδs·u_r²)) (f̂_q and the fin on the speed through
//! water u_r, the depth kinematics on the ground surge). α̇₁ = S′(α₁⁰)(k₁(ż − ż_d) − z̈_d)/u and
//! α̇₂ ≈ −k₂(q − α̇₁) + u(ż − ż_d) use the measured ż; α̈₁, ẇ_z and u̇ are left out. No
//! anti-windup, no adaptation: that is the point of the baseline.

use super::nn_backstepping_robust::smooth_sat_with_slope;
use super::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::math::sat;
use crate::vehicles::ParamError;

/// The nominal pitch model shared by the baselines. Defaults: REMUS 100 (Prestero 2001).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct NominalPitchModel {
    /// J = I_yy − M_q̇ > 0 [kg·m²]. REMUS: 3.45 + 4.88 = 8.33.
    pub inertia: f64,
    /// M_uw (combined, with the Munk moment) \[kg\]. REMUS: 24.0.
    pub m_uw: f64,
    /// M_uq − m x_g [kg·m/rad]. REMUS: −2.0.
    pub m_uq: f64,
    /// M_q|q| [kg·m²/rad²]. REMUS: −188.
    pub m_qq: f64,
    /// M_w|w| \[kg\]. REMUS: 3.18.
    pub m_ww: f64,
    /// m·z_g [kg·m]. REMUS: 30.48 × 0.0196 = 0.597.
    pub m_zg: f64,
    /// z_g W − z_b B [N·m]. REMUS: 0.0196 × 299 = 5.86.
    pub bg_moment: f64,
    /// M_uuδs ≠ 0 [kg/rad]. REMUS: −6.15.
    pub m_uu_delta_s: f64,
}

impl Default for NominalPitchModel {
    fn default() -> Self {
        Self {
            inertia: 8.33,
            m_uw: 24.0,
            m_uq: -2.0,
            m_qq: -188.0,
            m_ww: 3.18,
            m_zg: 0.597,
            bg_moment: 5.86,
            m_uu_delta_s: -6.15,
        }
    }
}

impl NominalPitchModel {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("inertia", self.inertia)?;
        for (name, v) in [
            ("m_uw", self.m_uw),
            ("m_uq", self.m_uq),
            ("m_qq", self.m_qq),
            ("m_ww", self.m_ww),
            ("m_zg", self.m_zg),
            ("bg_moment", self.bg_moment),
            ("m_uu_delta_s", self.m_uu_delta_s),
        ] {
            ParamError::finite(name, v)?;
        }
        if self.m_uu_delta_s == 0.0 {
            return Err(ParamError {
                name: "m_uu_delta_s",
                value: 0.0,
                requirement: "finite and != 0",
            });
        }
        Ok(())
    }

    /// f̂_q [rad/s²] (without the fin).
    pub fn f_q(&self, theta: f64, u: f64, w: f64, q: f64) -> f64 {
        (self.m_uw * u * w
            + self.m_uq * u * q
            + self.m_qq * q * libm::fabs(q)
            + self.m_ww * w * libm::fabs(w)
            - self.m_zg * w * q
            - self.bg_moment * libm::sin(theta))
            / self.inertia
    }

    /// δs = τ/(M_uuδs·u²) with u floored.
    pub fn delta_s(&self, tau: f64, u: f64, u_floor: f64) -> f64 {
        let u = if u > u_floor { u } else { u_floor };
        tau / (self.m_uu_delta_s * u * u)
    }
}

/// The depth kinematics every baseline uses: (u floored, measured ż, w_z).
pub(crate) fn depth_kinematics(m: &Measurement, u_floor: f64) -> (f64, f64, f64) {
    let (roll, theta) = (m.eta[3], m.eta[4]);
    let (u, v, w) = (m.nu[0], m.nu[1], m.nu[2]);
    let w_z = (v * libm::sin(roll) + w * libm::cos(roll)) * libm::cos(theta);
    let z_dot = -u * libm::sin(theta) + w_z;
    (if u > u_floor { u } else { u_floor }, z_dot, w_z)
}

/// Gains of [`Backstepping`]. Defaults hold REMUS 100 (Prestero) at 1.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct BacksteppingGains {
    /// k₁ > 0 [1/s]. Default 0.6.
    pub k1: f64,
    /// k₂ > 0 [1/s]. Default 2.
    pub k2: f64,
    /// k₃ > 0 [1/s]. Default 3.
    pub k3: f64,
    /// Pitch-command limit \[rad\] (smooth). Default 0.5.
    pub theta_max: f64,
    /// Stern-plane limit \[rad\]. Default 20°.
    pub fin_limit: f64,
    /// Floor on u [m/s]. Default 0.5.
    pub u_floor: f64,
    /// The nominal model.
    pub model: NominalPitchModel,
}

impl Default for BacksteppingGains {
    fn default() -> Self {
        Self {
            k1: 0.6,
            k2: 2.0,
            k3: 3.0,
            theta_max: 0.5,
            fin_limit: crate::math::deg2rad(20.0),
            u_floor: 0.5,
            model: NominalPitchModel::default(),
        }
    }
}

impl BacksteppingGains {
    /// Check every value finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("theta_max", self.theta_max),
            ("fin_limit", self.fin_limit),
            ("u_floor", self.u_floor),
        ] {
            ParamError::positive(name, v)?;
        }
        self.model.validate()
    }
}

/// Telemetry of [`Backstepping`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BacksteppingDiagnostics {
    /// x₁ = z − z_d \[m\].
    pub x1: f64,
    /// x₂ = θ − α₁ \[rad\].
    pub x2: f64,
    /// x₃ = q − α₂ [rad/s].
    pub x3: f64,
    /// α₁ \[rad\].
    pub alpha1: f64,
    /// α₂ [rad/s].
    pub alpha2: f64,
    /// τ_q [N·m].
    pub tau_q: f64,
    /// δs before the limit \[rad\].
    pub delta_s_unsat: f64,
}

impl Diagnostics for BacksteppingDiagnostics {
    const NAMES: &'static [&'static str] = &[
        "x1",
        "x2",
        "x3",
        "alpha1",
        "alpha2",
        "tau_q",
        "delta_s_unsat",
    ];
    fn write_values(&self, out: &mut [f64]) {
        out[..7].copy_from_slice(&[
            self.x1,
            self.x2,
            self.x3,
            self.alpha1,
            self.alpha2,
            self.tau_q,
            self.delta_s_unsat,
        ]);
    }
}

/// Plain backstepping on the nominal model (module doc). δs within ±`fin_limit`, δr = 0,
/// n = n_d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Backstepping {
    gains: BacksteppingGains,
    last: ControlOutput<BacksteppingDiagnostics>,
}

impl Backstepping {
    /// Build with validated gains.
    pub fn new(gains: BacksteppingGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            last: ControlOutput::default(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &BacksteppingGains {
        &self.gains
    }
}

impl Controller for Backstepping {
    type Diagnostics = BacksteppingDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        _dt: f64,
    ) -> ControlOutput<BacksteppingDiagnostics> {
        let g = &self.gains;
        let (u, z_dot, w_z) = depth_kinematics(m, g.u_floor);
        let (theta, q) = (m.eta[4], m.nu[4]);
        let x1 = m.eta[2] - r.z_d[0];
        let e1_dot = z_dot - r.z_d[1];
        let a0 = (g.k1 * x1 - r.z_d[1] + w_z) / u;
        let (alpha1, slope) = smooth_sat_with_slope(a0, g.theta_max, 6);
        let alpha1_dot = slope * (g.k1 * e1_dot - r.z_d[2]) / u;
        let x2 = theta - alpha1;
        let alpha2 = alpha1_dot - g.k2 * x2 + u * x1;
        let alpha2_dot = -g.k2 * (q - alpha1_dot) + u * e1_dot;
        let x3 = q - alpha2;
        let f_q = g.model.f_q(theta, m.u_r, m.nu[2], q);
        let tau = g.model.inertia * (-f_q + alpha2_dot - g.k3 * x3 - x2);
        let delta_s_unsat = g.model.delta_s(tau, m.u_r, g.u_floor);
        let delta_s = sat(delta_s_unsat, g.fin_limit);
        let diagnostics = BacksteppingDiagnostics {
            x1,
            x2,
            x3,
            alpha1,
            alpha2,
            tau_q: tau,
            delta_s_unsat,
        };
        if !(delta_s_unsat.is_finite() && diagnostics.all_finite()) {
            return self.last.held(Health::HeldBadOutput);
        }
        self.last = ControlOutput::depth(delta_s, r.n_d, diagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<BacksteppingDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.last = ControlOutput::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_valid_and_bad_fields_named() {
        BacksteppingGains::default().validate().unwrap();
        let g = BacksteppingGains {
            k3: 0.0,
            ..Default::default()
        };
        assert_eq!(g.validate().unwrap_err().name, "k3");
        let mut g = BacksteppingGains::default();
        g.model.inertia = f64::NAN;
        assert_eq!(g.validate().unwrap_err().name, "inertia");
        let mut g = BacksteppingGains::default();
        g.model.m_uu_delta_s = 0.0;
        assert_eq!(g.validate().unwrap_err().name, "m_uu_delta_s");
    }
}
