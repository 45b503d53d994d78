//! The heading channel: a rudder loop that runs beside any depth controller on the 6-DOF
//! plant, so a vehicle holds or turns to a heading instead of spiralling under the propeller's
//! roll torque.
//!
//! Every law here asks for a yaw acceleration a_cmd and inverts the same nominal yaw model
//! (sway coupling left to feedback):
//!
//! I_z·ṙ = N_ur·u_r·r + N_uuδr·u_r²·δr  ⇒  δr = (I_z·a_cmd − N_ur·u_r·r)/(N_uuδr·u_r²),
//!
//! with the speed through water u_r (fin lift goes with it) and the vehicle's own N_uuδr, so the
//! rudder's sign and authority come from the vehicle, never from a constant. With the heading
//! error e = ssa(ψ − ψ_d) (wrapped to [−π, π)) and ė = r − r_d:
//!
//! - **pid**: a_cmd = ṙ_d − k_p·e − k_d·ė − k_i·∫e;
//! - **backstepping** (built like the depth law): x₁ = e, virtual yaw rate
//!   α₁ = r_d − k₁·x₁ − k_i·∫x₁ (limited to r_d ± r_max), x₂ = r − α₁,
//!   a_cmd = α̇₁ − x₁ − k₂·x₂, so V = ½x₁² + ½x₂² has V̇ = −k₁x₁² − k₂x₂² on the nominal model
//!   (without the integral and the rate limit);
//! - **ismc**: Fossen's integral sliding mode (PythonVehicleSimulator `integralSMC`) written for
//!   the yaw acceleration: σ = ė + 2λ·e + λ²·∫e, a_cmd = v̇_r − k_σ·σ − η·sat(σ/φ_b) with
//!   v̇_r = a_d − 2λ·ė − λ²·e, behind the peer's third-order reference model (ω, ζ, r_max) that
//!   turns a heading set-point into ψ_d, r_d, a_d. The reference model starts at the measured
//!   heading (the peer's starts at 0 rad).
//!
//! The integrals are conditional (they stop while the rudder is saturated) and bounded, so a
//! turn that saturates the rudder does not wind them up.

use super::{Health, Measurement, Reference, check_inputs};
use crate::math::{sat, ssa};
use crate::vehicles::ParamError;

/// The nominal yaw model the laws invert, taken from the vehicle by the simulator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawModel {
    /// I_z − N_ṙ: yaw inertia with added mass [kg·m²] (M\[5\]\[5\] of the vehicle).
    pub inertia: f64,
    /// Linear yaw damping per unit speed N_ur [kg·m/rad] (N = N_ur·u·r; negative when damped).
    pub n_ur: f64,
    /// Rudder yaw-moment coefficient N_uuδr [kg/rad]; its sign is the rudder's sign.
    pub n_uu_delta_r: f64,
    /// Rudder limit \[rad\].
    pub rudder_limit: f64,
}

impl YawModel {
    /// Check the model finite, the inertia and rudder limit positive and the rudder effective.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("inertia", self.inertia)?;
        ParamError::finite("n_ur", self.n_ur)?;
        ParamError::finite("n_uu_delta_r", self.n_uu_delta_r)?;
        if self.n_uu_delta_r == 0.0 {
            return Err(ParamError {
                name: "n_uu_delta_r",
                value: 0.0,
                requirement: "non-zero (a rudder without yaw moment cannot steer)",
            });
        }
        ParamError::positive("rudder_limit", self.rudder_limit)?;
        Ok(())
    }

    /// δr before the limit for the yaw acceleration `a_cmd` at speed through water `u` (already
    /// floored) and yaw rate `r` (eq. of the module doc).
    fn rudder(&self, a_cmd: f64, u: f64, r: f64) -> f64 {
        (self.inertia * a_cmd - self.n_ur * u * r) / (self.n_uu_delta_r * u * u)
    }
}

/// Gains of the heading PID (on the yaw acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HeadingPidGains {
    /// Proportional gain k_p [1/s²]. Default 2.0 (1.0 until the realistic Monte Carlo's
    /// development seed: with ±30 % on the sway–yaw coefficients, one heading hold in nine
    /// kept a limit cycle of up to ±9° at 1.7–2 m/s).
    pub kp: f64,
    /// Integral gain k_i [1/s³]. Default 0.1.
    pub ki: f64,
    /// Derivative (yaw-rate error) gain k_d [1/s]. Default 4.0 (the sway–yaw coupling the
    /// nominal model leaves out needs the damping).
    pub kd: f64,
}

impl Default for HeadingPidGains {
    fn default() -> Self {
        Self {
            kp: 2.0,
            ki: 0.1,
            kd: 4.0,
        }
    }
}

/// Gains of the backstepping yaw law.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HeadingBacksteppingGains {
    /// Heading-error gain k₁ [1/s]. Default 0.6.
    pub k1: f64,
    /// Yaw-rate-error gain k₂ [1/s]. Default 1.5.
    pub k2: f64,
    /// Integral gain k_i on the heading error in α₁ [1/s²]. Default 0.02.
    pub ki: f64,
    /// Limit of the virtual yaw rate about r_d, r_max [rad/s]. Default 10°/s.
    pub r_max: f64,
}

impl Default for HeadingBacksteppingGains {
    fn default() -> Self {
        Self {
            k1: 0.6,
            k2: 1.5,
            ki: 0.02,
            r_max: crate::math::deg2rad(10.0),
        }
    }
}

/// Gains of the integral sliding mode and its reference model (defaults: the peer's, with the
/// Nomoto form's T = 1 s folded into k_σ = (1 + K_d)/T).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HeadingIsmcGains {
    /// Sliding-surface parameter λ [1/s]. Default 0.1 (PVS `lam`).
    pub lambda: f64,
    /// Linear gain on σ, k_σ [1/s]. Default 1.5 (PVS (1 + K_d)/T_nomoto).
    pub k_sigma: f64,
    /// Switching gain η [rad/s²]. Default 0.05 (PVS `K_sigma`/T_nomoto).
    pub eta: f64,
    /// Boundary-layer thickness φ_b [rad/s]. Default 0.1 (PVS `phi_b`).
    pub phi_b: f64,
    /// Reference-model natural frequency ω [rad/s]. Default 0.1 (PVS `wn_d`).
    pub omega: f64,
    /// Reference-model relative damping ζ [-]. Default 1 (PVS `zeta_d`).
    pub zeta: f64,
    /// Reference-model yaw-rate limit r_max [rad/s]. Default 5°/s (PVS `r_max`).
    pub r_max: f64,
}

impl Default for HeadingIsmcGains {
    fn default() -> Self {
        Self {
            lambda: 0.1,
            k_sigma: 1.5,
            eta: 0.05,
            phi_b: 0.1,
            omega: 0.1,
            zeta: 1.0,
            r_max: crate::math::deg2rad(5.0),
        }
    }
}

/// Which law steers, with its gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadingLaw {
    /// PID on the heading error.
    Pid(HeadingPidGains),
    /// Backstepping yaw law.
    Backstepping(HeadingBacksteppingGains),
    /// Integral sliding mode behind a reference model.
    Ismc(HeadingIsmcGains),
}

impl HeadingLaw {
    /// Check every gain finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            Self::Pid(g) => {
                ParamError::positive("kp", g.kp)?;
                ParamError::non_negative("ki", g.ki)?;
                ParamError::non_negative("kd", g.kd)?;
            }
            Self::Backstepping(g) => {
                ParamError::positive("k1", g.k1)?;
                ParamError::positive("k2", g.k2)?;
                ParamError::non_negative("ki", g.ki)?;
                ParamError::positive("r_max", g.r_max)?;
            }
            Self::Ismc(g) => {
                ParamError::positive("lambda", g.lambda)?;
                ParamError::positive("k_sigma", g.k_sigma)?;
                ParamError::non_negative("eta", g.eta)?;
                ParamError::positive("phi_b", g.phi_b)?;
                ParamError::positive("omega", g.omega)?;
                ParamError::positive("zeta", g.zeta)?;
                ParamError::positive("r_max", g.r_max)?;
            }
        }
        Ok(())
    }

    /// The law's name as written in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Pid(_) => "pid",
            Self::Backstepping(_) => "backstepping",
            Self::Ismc(_) => "ismc",
        }
    }
}

/// How a heading channel runs (settings, not gains).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSettings {
    /// Floor on the speed through water in the inversion [m/s] (δr ∝ 1/u_r²).
    pub u_floor: f64,
    /// Bound on the heading integral [rad·s].
    pub integral_limit: f64,
}

impl Default for HeadingSettings {
    fn default() -> Self {
        Self {
            u_floor: 0.5,
            integral_limit: 20.0,
        }
    }
}

impl HeadingSettings {
    /// Check both positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("u_floor", self.u_floor)?;
        ParamError::positive("integral_limit", self.integral_limit)?;
        Ok(())
    }
}

/// Telemetry of the heading channel (the same columns for every law).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingDiagnostics {
    /// Heading error ssa(ψ − ψ_d) \[rad\] (ψ_d of the reference model for `ismc`).
    pub psi_error: f64,
    /// The yaw rate the law asks for [rad/s]: r_d (pid), α₁ (backstepping), v_r (ismc).
    pub r_ref: f64,
    /// Rudder before the limit \[rad\].
    pub delta_r_unsat: f64,
}

impl HeadingDiagnostics {
    /// Column names.
    pub const NAMES: &'static [&'static str] = &["psi_error", "r_ref", "delta_r_unsat"];

    /// The values in the order of [`Self::NAMES`].
    pub fn values(&self) -> [f64; 3] {
        [self.psi_error, self.r_ref, self.delta_r_unsat]
    }
}

/// One step's rudder command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeadingOutput {
    /// Rudder command within the limit \[rad\].
    pub delta_r: f64,
    /// Telemetry.
    pub diagnostics: HeadingDiagnostics,
    /// Input health this step.
    pub health: Health,
}

/// What changes each step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct HeadingState {
    /// ∫e dt [rad·s].
    e_int: f64,
    /// The ismc reference model (ψ_d, r_d, a_d) once started.
    model: Option<[f64; 3]>,
}

/// What a law asks of the yaw loop: (heading error e \[rad\], the yaw rate it steers to
/// \[rad/s\], the yaw acceleration it commands \[rad/s²\]).
type YawDemand = (f64, f64, f64);

impl HeadingPidGains {
    /// ṙ = ṙ_d − k_p·e − k_d·ė − k_i·∫e, e = ssa(ψ − ψ_d).
    fn accel(&self, psi: f64, yaw_rate: f64, e_int: f64, r: &Reference) -> YawDemand {
        let e = ssa(psi - r.psi_d);
        let e_dot = yaw_rate - r.r_d[0];
        let a = r.r_d[1] - self.kp * e - self.kd * e_dot - self.ki * e_int;
        (e, r.r_d[0], a)
    }
}

impl HeadingBacksteppingGains {
    /// The yaw-rate command α₁ (limited to r_d ± r_max) and the second step's acceleration.
    fn accel(&self, psi: f64, yaw_rate: f64, e_int: f64, r: &Reference) -> YawDemand {
        let x1 = ssa(psi - r.psi_d);
        let alpha_free = r.r_d[0] - self.k1 * x1 - self.ki * e_int;
        let alpha1 = r.r_d[0] + sat(alpha_free - r.r_d[0], self.r_max);
        let alpha1_dot = if alpha1 == alpha_free {
            r.r_d[1] - self.k1 * (yaw_rate - r.r_d[0]) - self.ki * x1
        } else {
            r.r_d[1]
        };
        let x2 = yaw_rate - alpha1;
        (x1, alpha1, alpha1_dot - x1 - self.k2 * x2)
    }
}

impl HeadingIsmcGains {
    /// The sliding-mode acceleration on the reference model's (ψ_d, r_d, a_d), and the
    /// model's next state.
    fn accel(
        &self,
        psi: f64,
        yaw_rate: f64,
        state: &HeadingState,
        r: &Reference,
        dt: f64,
    ) -> (YawDemand, [f64; 3]) {
        let [psi_d, r_d, a_d] = state.model.unwrap_or([psi, 0.0, 0.0]);
        let e = ssa(psi - psi_d);
        let e_dot = yaw_rate - r_d;
        let lam = self.lambda;
        let sigma = e_dot + 2.0 * lam * e + lam * lam * state.e_int;
        let v_r = r_d - 2.0 * lam * e - lam * lam * state.e_int;
        let v_r_dot = a_d - 2.0 * lam * e_dot - lam * lam * e;
        let a = v_r_dot - self.k_sigma * sigma - self.eta * sat(sigma / self.phi_b, 1.0);
        // Third-order reference model (Fossen 2021, eq. 16.479), forward Euler.
        let wn = self.omega;
        let zeta2 = 2.0 * self.zeta + 1.0;
        let j_d = wn * wn * wn * ssa(r.psi_d - psi_d) - zeta2 * wn * wn * r_d - zeta2 * wn * a_d;
        let model = [
            ssa(psi_d + dt * r_d),
            sat(r_d + dt * a_d, self.r_max),
            a_d + dt * j_d,
        ];
        ((e, v_r, a), model)
    }
}

/// A heading channel: law, yaw model, settings and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingController {
    law: HeadingLaw,
    model: YawModel,
    settings: HeadingSettings,
    state: HeadingState,
    last: HeadingOutput,
}

impl HeadingController {
    /// Build with validated gains, model and settings.
    pub fn new(
        law: HeadingLaw,
        model: YawModel,
        settings: HeadingSettings,
    ) -> Result<Self, ParamError> {
        law.validate()?;
        model.validate()?;
        settings.validate()?;
        Ok(Self {
            law,
            model,
            settings,
            state: HeadingState::default(),
            last: HeadingOutput::default(),
        })
    }

    /// The law.
    pub fn law(&self) -> &HeadingLaw {
        &self.law
    }

    /// Back to the state right after construction.
    pub fn reset(&mut self) {
        self.state = HeadingState::default();
        self.last = HeadingOutput::default();
    }

    /// One control period of length `dt` \[s\]: total, like [`super::Controller::step`].
    pub fn step(&mut self, m: &Measurement, r: &Reference, dt: f64) -> HeadingOutput {
        if let Some(health) = check_inputs(m, r, dt) {
            return HeadingOutput {
                health,
                ..self.last
            };
        }
        let (psi, yaw_rate) = (m.eta[5], m.nu[5]);
        let u = if m.u_r > self.settings.u_floor {
            m.u_r
        } else {
            self.settings.u_floor
        };
        let mut next = self.state;
        let (e, r_ref, a_cmd) = match self.law {
            HeadingLaw::Pid(g) => g.accel(psi, yaw_rate, self.state.e_int, r),
            HeadingLaw::Backstepping(g) => g.accel(psi, yaw_rate, self.state.e_int, r),
            HeadingLaw::Ismc(g) => {
                let (out, model) = g.accel(psi, yaw_rate, &self.state, r, dt);
                next.model = Some(model);
                out
            }
        };
        let delta_r_unsat = self.model.rudder(a_cmd, u, yaw_rate);
        let limit = self.model.rudder_limit;
        let delta_r = sat(delta_r_unsat, limit);
        // Conditional integration: frozen while the rudder is saturated.
        if libm::fabs(delta_r_unsat) < limit {
            let bound = self.settings.integral_limit;
            next.e_int = sat(self.state.e_int + dt * e, bound);
        }
        let diagnostics = HeadingDiagnostics {
            psi_error: e,
            r_ref,
            delta_r_unsat,
        };
        let finite = diagnostics.values().iter().all(|v| v.is_finite())
            && next.e_int.is_finite()
            && next.model.is_none_or(|s| s.iter().all(|v| v.is_finite()));
        if !finite {
            return HeadingOutput {
                health: Health::HeldBadOutput,
                ..self.last
            };
        }
        self.state = next;
        self.last = HeadingOutput {
            delta_r,
            diagnostics,
            health: Health::Ok,
        };
        self.last
    }
}

#[cfg(test)]
mod tests;
