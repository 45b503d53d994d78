//! What changes each step: the plant state (η, ν and the actuator positions) and the actuator
//! command a controller sends.

use core::ops::{Add, Mul};
use nalgebra::Vector6;

/// Actuator positions or commands: stern plane, rudder and propeller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuators {
    /// Stern-plane (elevator) angle δs \[rad\]; δs > 0 pitches REMUS nose down.
    pub delta_s: f64,
    /// Rudder angle δr \[rad\].
    pub delta_r: f64,
    /// Propeller speed n \[rpm\] (ignored by a constant-thrust propulsion model).
    pub n: f64,
}

impl Actuators {
    /// All entries finite.
    pub fn is_finite(&self) -> bool {
        self.delta_s.is_finite() && self.delta_r.is_finite() && self.n.is_finite()
    }
}

/// The full plant state. Every plant (6-DOF or reduced) uses this one type, so recorders,
/// controllers and integrators never depend on which model runs; a reduced plant keeps the
/// states it does not model at zero derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantState {
    /// η = [x, y, z, φ, θ, ψ] in NED [m, m, m, rad, rad, rad]; z positive down.
    pub eta: Vector6<f64>,
    /// ν = [u, v, w, p, q, r] in body axes [m/s, m/s, m/s, rad/s, rad/s, rad/s].
    pub nu: Vector6<f64>,
    /// Actual actuator positions (the plant's, after limits, rate and lag).
    pub actuators: Actuators,
}

impl PlantState {
    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        let a = &self.actuators;
        crate::math::all_finite_values(
            self.eta
                .iter()
                .chain(self.nu.iter())
                .chain([a.delta_s, a.delta_r, a.n].iter()),
        )
    }
}

/// The time derivative of the continuous part of [`PlantState`] (η̇, ν̇). Actuators are
/// discrete-time states updated between plant steps (see [`crate::actuators`]), so their
/// derivative is not part of the ODE.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StateDerivative {
    /// η̇ = J(η)ν.
    pub eta_dot: Vector6<f64>,
    /// ν̇ [m/s², rad/s²].
    pub nu_dot: Vector6<f64>,
}

impl Add for StateDerivative {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            eta_dot: self.eta_dot + o.eta_dot,
            nu_dot: self.nu_dot + o.nu_dot,
        }
    }
}

impl Mul<f64> for StateDerivative {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self {
            eta_dot: self.eta_dot * k,
            nu_dot: self.nu_dot * k,
        }
    }
}

/// A state an integrator advances: its derivative, and x + h·ẋ. The integrators run every
/// implementor through the same arithmetic, component by component, so a plant that moves only
/// some of [`PlantState`]'s entries may integrate those alone and get the same bits for them.
pub trait OdeState: Copy {
    /// ẋ: zero by default, and added and scaled as the integrators combine their stages.
    type Derivative: Copy
        + Default
        + Add<Output = Self::Derivative>
        + Mul<f64, Output = Self::Derivative>;
    /// x + h·ẋ for the continuous states.
    fn advanced(&self, d: &Self::Derivative, h: f64) -> Self;
}

impl OdeState for PlantState {
    type Derivative = StateDerivative;
    /// Actuators are held: unchanged.
    fn advanced(&self, d: &StateDerivative, h: f64) -> Self {
        Self {
            eta: self.eta + d.eta_dot * h,
            nu: self.nu + d.nu_dot * h,
            actuators: self.actuators,
        }
    }
}
