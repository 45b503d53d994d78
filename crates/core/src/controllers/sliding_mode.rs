//! Sliding-mode depth control with a boundary layer, a baseline for `nn-backstepping-robust`.
//!
//! Outer law (depth → pitch, the same kinematic inversion as [`super::Backstepping`]):
//! θ_c = S((k_z·x₁ − ż_d + w_z)/u), x₁ = z − z_d, with the measured w_z and the smooth pitch
//! limit S; θ̇_c = S′·(k_z(ż − ż_d) − z̈_d)/u from the measured ż.
//! Sliding surface on pitch and pitch rate: s = (q − θ̇_c) + λ(θ − θ_c).
//! Reaching law ṡ = −k_s·s − η·sat(s/Φ) on the nominal model J·q̇ = J·f̂_q + M_uuδs u² δs:
//! τ = J[−f̂_q + θ̈_c − λ(q − θ̇_c) − k_s·s − η·sat(s/Φ)] with θ̈_c left out (treated as part of
//! the uncertainty η covers), δs = sat(τ/(M_uuδs u_r²)) with the speed through water u_r (fin
//! lift and the hull terms of f̂_q depend on it; the depth kinematics on the ground surge). Inside the boundary layer |s| < Φ the
//! switching term is linear (no chattering); outside it drives s to the layer for any model
//! error below J·η in pitch moment.

use super::backstepping::{NominalPitchModel, depth_kinematics};
use super::nn_backstepping_robust::smooth_sat_with_slope;
use super::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::math::sat;
use crate::vehicles::ParamError;

/// Gains of [`SlidingMode`]. Defaults hold REMUS 100 (Prestero) at 1.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SlidingModeGains {
    /// Depth error → pitch gain k_z > 0 [1/s]. Default 0.6.
    pub k_z: f64,
    /// Surface slope λ > 0 [1/s]. Default 2.
    pub lambda: f64,
    /// Linear reaching gain k_s ≥ 0 [1/s]. Default 1.
    pub k_s: f64,
    /// Switching gain η ≥ 0 [rad/s²]. Default 0.3.
    pub eta: f64,
    /// Boundary-layer width Φ > 0 [rad/s]. Default 0.1.
    pub boundary_layer: f64,
    /// Pitch-command limit \[rad\] (smooth). Default 0.5.
    pub theta_max: f64,
    /// Stern-plane limit \[rad\]. Default 20°.
    pub fin_limit: f64,
    /// Floor on u [m/s]. Default 0.5.
    pub u_floor: f64,
    /// The nominal model.
    pub model: NominalPitchModel,
}

impl Default for SlidingModeGains {
    fn default() -> Self {
        Self {
            k_z: 0.6,
            lambda: 2.0,
            k_s: 1.0,
            eta: 0.3,
            boundary_layer: 0.1,
            theta_max: 0.5,
            fin_limit: crate::math::deg2rad(20.0),
            u_floor: 0.5,
            model: NominalPitchModel::default(),
        }
    }
}

impl SlidingModeGains {
    /// Check every value finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("k_z", self.k_z),
            ("lambda", self.lambda),
            ("boundary_layer", self.boundary_layer),
            ("theta_max", self.theta_max),
            ("fin_limit", self.fin_limit),
            ("u_floor", self.u_floor),
        ] {
            ParamError::positive(name, v)?;
        }
        ParamError::non_negative("k_s", self.k_s)?;
        ParamError::non_negative("eta", self.eta)?;
        self.model.validate()
    }
}

/// Telemetry of [`SlidingMode`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlidingModeDiagnostics {
    /// z − z_d \[m\].
    pub x1: f64,
    /// θ_c \[rad\].
    pub theta_c: f64,
    /// s [rad/s].
    pub s: f64,
    /// τ_q [N·m].
    pub tau_q: f64,
    /// δs before the limit \[rad\].
    pub delta_s_unsat: f64,
}

impl Diagnostics for SlidingModeDiagnostics {
    const NAMES: &'static [&'static str] = &["x1", "theta_c", "s", "tau_q", "delta_s_unsat"];
    fn write_values(&self, out: &mut [f64]) {
        out[..5].copy_from_slice(&[
            self.x1,
            self.theta_c,
            self.s,
            self.tau_q,
            self.delta_s_unsat,
        ]);
    }
}

/// The sliding-mode depth controller (module doc). δs within ±`fin_limit`, δr = 0, n = n_d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingMode {
    gains: SlidingModeGains,
    last: ControlOutput<SlidingModeDiagnostics>,
}

impl SlidingMode {
    /// Build with validated gains.
    pub fn new(gains: SlidingModeGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            last: ControlOutput::default(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &SlidingModeGains {
        &self.gains
    }
}

impl Controller for SlidingMode {
    type Diagnostics = SlidingModeDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        _dt: f64,
    ) -> ControlOutput<SlidingModeDiagnostics> {
        let g = &self.gains;
        let (u, z_dot, w_z) = depth_kinematics(m, g.u_floor);
        let (theta, q) = (m.eta[4], m.nu[4]);
        let x1 = m.eta[2] - r.z_d[0];
        let a0 = (g.k_z * x1 - r.z_d[1] + w_z) / u;
        let (theta_c, slope) = smooth_sat_with_slope(a0, g.theta_max, 6);
        let theta_c_dot = slope * (g.k_z * (z_dot - r.z_d[1]) - r.z_d[2]) / u;
        let s = (q - theta_c_dot) + g.lambda * (theta - theta_c);
        let f_q = g.model.f_q(theta, m.u_r, m.nu[2], q);
        let tau = g.model.inertia
            * (-f_q
                - g.lambda * (q - theta_c_dot)
                - g.k_s * s
                - g.eta * sat(s / g.boundary_layer, 1.0));
        let delta_s_unsat = g.model.delta_s(tau, m.u_r, g.u_floor);
        let delta_s = sat(delta_s_unsat, g.fin_limit);
        let diagnostics = SlidingModeDiagnostics {
            x1,
            theta_c,
            s,
            tau_q: tau,
            delta_s_unsat,
        };
        if !diagnostics.all_finite() {
            return self.last.held(Health::HeldBadOutput);
        }
        self.last = ControlOutput::depth(delta_s, r.n_d, diagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<SlidingModeDiagnostics> {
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
        SlidingModeGains::default().validate().unwrap();
        let g = SlidingModeGains {
            boundary_layer: 0.0,
            ..Default::default()
        };
        assert_eq!(g.validate().unwrap_err().name, "boundary_layer");
        let g = SlidingModeGains {
            eta: -1.0,
            ..Default::default()
        };
        assert_eq!(g.validate().unwrap_err().name, "eta");
    }
}
