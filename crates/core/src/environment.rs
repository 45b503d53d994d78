//! The vehicle's surroundings: ocean current and additive disturbances.

use nalgebra::{Vector3, Vector6};

/// The additive pitch-acceleration disturbance Δq of the reduced diving model (eq. 2/40).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum PitchDisturbance {
    /// No Δq (a scenario file says so by leaving the table out).
    #[default]
    #[cfg_attr(feature = "serde", serde(skip))]
    None,
    /// Δq = gain·q·cos(ω·t) [rad/s²]; the paper's simulation (sec. 4.2) uses gain = 1, ω = 10.
    QCos {
        /// Gain on q [1/s].
        gain: f64,
        /// Angular frequency ω [rad/s].
        omega: f64,
    },
}

impl PitchDisturbance {
    /// Δq [rad/s²] at time `t` \[s\] and pitch rate `q` [rad/s].
    pub fn delta_q(&self, t: f64, q: f64) -> f64 {
        self.delta_q_with(self.time_factor(t), q)
    }

    /// The factor of Δq that depends on time only: cos(ω·t) (0 without Δq).
    pub fn time_factor(&self, t: f64) -> f64 {
        match *self {
            Self::None => 0.0,
            Self::QCos { omega, .. } => libm::cos(omega * t),
        }
    }

    /// Δq [rad/s²] at pitch rate `q` [rad/s] with the [`Self::time_factor`] of its time.
    pub fn delta_q_with(&self, time_factor: f64, q: f64) -> f64 {
        match *self {
            Self::None => 0.0,
            Self::QCos { gain, .. } => gain * q * time_factor,
        }
    }
}

/// The part of an [`Environment`] that varies with time, at one time: what a plant's
/// derivative needs besides the state. Computed once per distinct stage time of an
/// integrator step (RK4's two mid-stages share theirs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvironmentAt {
    /// The time \[s\].
    pub t: f64,
    /// Δq's [`PitchDisturbance::time_factor`] at `t`.
    pub pitch_factor: f64,
}

/// Everything outside the vehicle that acts on it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Constant ocean current in NED [m/s] (north, east, down). Irrotational, so the equations
    /// of motion hold in the relative velocity ν_r = ν − ν_c (Fossen 2021, Property 8.1).
    pub current_ned: Vector3<f64>,
    /// Additive generalized force in body axes [N, N, N, N·m, N·m, N·m].
    pub tau_disturbance: Vector6<f64>,
    /// Additive pitch-acceleration disturbance Δq.
    pub pitch_disturbance: PitchDisturbance,
    /// Extra buoyancy \[N\] beyond the vehicle's B (positive = more buoyant), acting at the
    /// body origin (the centre of buoyancy of the built-in vehicles), e.g. a ballast change.
    pub buoyancy_delta: f64,
}

impl Environment {
    /// The time-varying part of the environment at `t` \[s\].
    pub fn at(&self, t: f64) -> EnvironmentAt {
        EnvironmentAt {
            t,
            pitch_factor: self.pitch_disturbance.time_factor(t),
        }
    }

    /// The body-axis force of [`Self::buoyancy_delta`] at an attitude: Rᵀ(Θ)·[0, 0, −ΔB].
    pub fn buoyancy_force(&self, attitude: &crate::math::EulerTrig) -> Vector3<f64> {
        if self.buoyancy_delta == 0.0 {
            return Vector3::zeros();
        }
        attitude.rzyx().transpose() * Vector3::new(0.0, 0.0, -self.buoyancy_delta)
    }
}
