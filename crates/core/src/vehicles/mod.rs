//! Vehicle models. A vehicle's *hydrodynamics* (its mass matrix and the generalized forces on
//! it) is a [`RigidBodyModel`]; a *plant* ([`Plant`]) turns one into equations of motion, either
//! all six degrees of freedom ([`SixDof`]) or the reduced diving model of the paper
//! ([`DivingModel`]). Models never integrate themselves: the executor owns time.

mod diving;
mod error;
mod fossen;
mod mass_matrix;
mod prestero;
mod six_dof;

pub use diving::{DivingModel, DivingOptions, HeaveMode, Kinematics, Longitudinal, SurgeMode};
pub use error::ParamError;
pub use fossen::{Fossen, FossenCurrent, FossenParams, hoerner, peer_attitude_euler};
pub use prestero::{Prestero, PresteroParams, Propulsion};
pub use six_dof::SixDof;

use crate::actuators::ActuatorSet;
use crate::environment::{Environment, EnvironmentAt};
use crate::math::EulerTrig;
use crate::state::{Actuators, PlantState, StateDerivative};
use nalgebra::{Matrix6, Vector3, Vector6};

/// A vehicle's hydrodynamics in the form M·ν̇_r = f(η, ν_r, δ), with the constant inertia
/// matrix M (rigid body + added mass) and every other force on the right-hand side.
pub trait RigidBodyModel {
    /// M = M_RB + M_A [kg, kg·m, kg·m²], validated symmetric positive definite.
    fn mass_matrix(&self) -> &Matrix6<f64>;
    /// M⁻¹, computed once at construction.
    fn mass_matrix_inv(&self) -> &Matrix6<f64>;
    /// f(η, ν_r, δ) = τ(δ) − C(ν_r)ν_r − D(ν_r)ν_r − g(η) [N, N·m]: everything but M·ν̇_r.
    /// g(η) depends on the attitude only, given as its trigonometry (computed once by the
    /// plant and shared with the kinematics).
    fn generalized_force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        actuators: &Actuators,
    ) -> Vector6<f64>;
    /// Rows X, Z, M of [`Self::generalized_force`] in the longitudinal plane (φ = ψ = 0 in
    /// `attitude`, ν_r = (u, 0, w, 0, q, 0)): all the reduced diving model needs, four times per
    /// RK4 step. The default takes them from the full vector; a model may override it with the
    /// same equations written for the plane (tested against the default).
    fn longitudinal_force(
        &self,
        attitude: &EulerTrig,
        u: f64,
        w: f64,
        q: f64,
        actuators: &Actuators,
    ) -> [f64; 3] {
        let nu_r = Vector6::new(u, 0.0, w, 0.0, q, 0.0);
        let f = self.generalized_force(attitude, &nu_r, actuators);
        [f[0], f[2], f[4]]
    }
    /// The actuators of this vehicle.
    fn actuators(&self) -> &ActuatorSet;
    /// Propeller thrust \[N\] at surge speed `u` [m/s] for actuator positions `a` (for recording).
    fn thrust(&self, u: f64, a: &Actuators) -> f64;
    /// Stern-plane pitch-moment coefficient M_uuδs [kg/rad]: M = M_uuδs·u²·δs.
    fn m_uu_delta_s(&self) -> f64;
    /// Rudder yaw-moment coefficient N_uuδr [kg/rad]: N = N_uuδr·u²·δr. Its sign differs
    /// between vehicle conventions (negative for Prestero's REMUS, positive for Fossen's), so a
    /// heading law takes its rudder sign from here, never from a constant.
    fn n_uu_delta_r(&self) -> f64;
}

/// A plant: the equations of motion the executor integrates.
pub trait Plant {
    /// ẋ = f(t, x) under `env`; actuator positions in `x` are inputs.
    fn derivative(&self, t: f64, x: &PlantState, env: &Environment) -> StateDerivative {
        self.derivative_at(&env.at(t), x, env)
    }
    /// [`Self::derivative`] with the time-varying part of `env` evaluated already (`at`).
    fn derivative_at(
        &self,
        at: &EnvironmentAt,
        x: &PlantState,
        env: &Environment,
    ) -> StateDerivative;
    /// The actuators of the plant.
    fn actuators(&self) -> &ActuatorSet;
    /// Propeller thrust \[N\] in state `x` (for recording).
    fn thrust(&self, x: &PlantState) -> f64;
}

/// The body-frame current velocity ν_c = [Rᵀ(Θ)·V_c, 0] for a constant NED current V_c.
pub fn current_in_body(attitude: &EulerTrig, current_ned: &Vector3<f64>) -> Vector6<f64> {
    if *current_ned == Vector3::zeros() {
        // Still water, the common case: no rotation needed.
        return Vector6::zeros();
    }
    let vc = attitude.rzyx().transpose() * current_ned;
    Vector6::new(vc.x, vc.y, vc.z, 0.0, 0.0, 0.0)
}

/// ν̇_c = [−ω × v_c, 0]: how a constant NED current turns in body axes as the vehicle rotates.
pub fn current_rate_in_body(nu: &Vector6<f64>, nu_c: &Vector6<f64>) -> Vector6<f64> {
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let vc = Vector3::new(nu_c[0], nu_c[1], nu_c[2]);
    let d = -w.cross(&vc);
    Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0)
}
