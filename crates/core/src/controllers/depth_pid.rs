//! A simple cascaded depth PID: an outer PI loop turns depth error into a pitch command, an
//! inner PD loop with pitch-rate damping turns pitch error into a stern-plane command. Both
//! integrators are clamped (anti-windup by conditional integration). Heading: a PD on ψ.

use super::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::math::{sat, ssa};
use crate::state::Actuators;
use crate::vehicles::ParamError;

/// Gains of [`DepthPid`]. Defaults hold REMUS 100 (Prestero) at 1.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct DepthPidGains {
    /// Depth → pitch proportional gain [rad/m].
    pub kp_z: f64,
    /// Depth → pitch integral gain [rad/(m·s)].
    pub ki_z: f64,
    /// Pitch-command limit \[rad\].
    pub theta_max: f64,
    /// Pitch → stern plane proportional gain [rad/rad].
    pub kp_theta: f64,
    /// Pitch rate → stern plane gain [rad/(rad/s)].
    pub kd_theta: f64,
    /// Heading → rudder proportional gain [rad/rad]; negative for a vehicle whose δr > 0
    /// turns to starboard.
    pub kp_psi: f64,
    /// Yaw rate → rudder gain [rad/(rad/s)].
    pub kd_psi: f64,
    /// Stern-plane and rudder command limit \[rad\].
    pub fin_limit: f64,
}

impl Default for DepthPidGains {
    fn default() -> Self {
        Self {
            kp_z: 0.15,
            ki_z: 0.005,
            theta_max: 0.5,
            kp_theta: 2.0,
            kd_theta: 1.5,
            kp_psi: 1.0,
            kd_psi: 1.0,
            fin_limit: crate::math::deg2rad(20.0),
        }
    }
}

impl DepthPidGains {
    /// Check every gain finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::non_negative("kp_z", self.kp_z)?;
        ParamError::non_negative("ki_z", self.ki_z)?;
        ParamError::positive("theta_max", self.theta_max)?;
        ParamError::non_negative("kp_theta", self.kp_theta)?;
        ParamError::non_negative("kd_theta", self.kd_theta)?;
        ParamError::non_negative("kp_psi", self.kp_psi)?;
        ParamError::non_negative("kd_psi", self.kd_psi)?;
        ParamError::positive("fin_limit", self.fin_limit)?;
        Ok(())
    }
}

/// Telemetry of [`DepthPid`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DepthPidDiagnostics {
    /// Pitch command θ_c \[rad\].
    pub theta_cmd: f64,
    /// Depth-error integral [m·s].
    pub z_int: f64,
}

impl Diagnostics for DepthPidDiagnostics {
    const NAMES: &'static [&'static str] = &["theta_cmd", "z_int"];
    fn write_values(&self, out: &mut [f64]) {
        out[0] = self.theta_cmd;
        out[1] = self.z_int;
    }
}

/// The cascaded depth PID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthPid {
    gains: DepthPidGains,
    z_int: f64,
    last: ControlOutput<DepthPidDiagnostics>,
}

impl DepthPid {
    /// Build with validated gains.
    pub fn new(gains: DepthPidGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            z_int: 0.0,
            last: ControlOutput::default(),
        })
    }
}

impl Controller for DepthPid {
    type Diagnostics = DepthPidDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
    ) -> ControlOutput<DepthPidDiagnostics> {
        let g = &self.gains;
        let e_z = m.eta[2] - r.z_d[0];
        // A positive depth error (too deep) needs nose up (θ > 0).
        let theta_unsat = g.kp_z * e_z + g.ki_z * self.z_int;
        let theta_cmd = sat(theta_unsat, g.theta_max);
        let z_int = if theta_cmd == theta_unsat {
            self.z_int + e_z * dt
        } else {
            self.z_int
        };
        // An overflowing increment (extreme but finite inputs) must not poison the state.
        if !(z_int.is_finite() && theta_cmd.is_finite()) {
            return self.last.held(Health::HeldBadOutput);
        }
        self.z_int = z_int;
        // δs > 0 pitches nose down, so a nose-low error (θ < θ_c) needs δs < 0.
        let delta_s = sat(
            g.kp_theta * (m.eta[4] - theta_cmd) + g.kd_theta * m.nu[4],
            g.fin_limit,
        );
        // On Prestero's REMUS δr > 0 turns to port (N_uuδr < 0), so ψ > ψ_d needs δr > 0.
        let delta_r = sat(
            g.kp_psi * ssa(m.eta[5] - r.psi_d) + g.kd_psi * m.nu[5],
            g.fin_limit,
        );
        self.last = ControlOutput {
            command: Actuators {
                delta_s,
                delta_r,
                n: r.n_d,
            },
            diagnostics: DepthPidDiagnostics {
                theta_cmd,
                z_int: self.z_int,
            },
            health: Health::Ok,
        };
        self.last
    }

    fn last_output(&self) -> &ControlOutput<DepthPidDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.z_int = 0.0;
        self.last = ControlOutput::default();
    }
}
