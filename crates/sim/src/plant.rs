//! Dispatch over the vehicles and plant models a scenario can name: one `match` here, so the
//! executor is monomorphic and every vehicle works with every plant form.

use crate::vehicle::VehicleModel;
use auvdive_core::actuators::ActuatorSet;
use auvdive_core::environment::{Environment, EnvironmentAt};
use auvdive_core::integrators::Integrator;
use auvdive_core::math::EulerTrig;
use auvdive_core::nalgebra::{Matrix6, Vector6};
use auvdive_core::state::{Actuators, PlantState, StateDerivative};
use auvdive_core::vehicles::{
    DivingModel, FossenCurrent, Longitudinal, Plant, RigidBodyModel, SixDof,
};

impl RigidBodyModel for VehicleModel {
    fn mass_matrix(&self) -> &Matrix6<f64> {
        match self {
            Self::Prestero(v) => v.mass_matrix(),
            Self::Fossen(v) => v.mass_matrix(),
        }
    }

    fn mass_matrix_inv(&self) -> &Matrix6<f64> {
        match self {
            Self::Prestero(v) => v.mass_matrix_inv(),
            Self::Fossen(v) => v.mass_matrix_inv(),
        }
    }

    fn generalized_force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        actuators: &Actuators,
    ) -> Vector6<f64> {
        match self {
            Self::Prestero(v) => v.generalized_force(attitude, nu_r, actuators),
            Self::Fossen(v) => v.generalized_force(attitude, nu_r, actuators),
        }
    }

    fn longitudinal_force(
        &self,
        attitude: &EulerTrig,
        u: f64,
        w: f64,
        q: f64,
        actuators: &Actuators,
    ) -> [f64; 3] {
        match self {
            Self::Prestero(v) => v.longitudinal_force(attitude, u, w, q, actuators),
            Self::Fossen(v) => v.longitudinal_force(attitude, u, w, q, actuators),
        }
    }

    fn actuators(&self) -> &ActuatorSet {
        match self {
            Self::Prestero(v) => RigidBodyModel::actuators(v),
            Self::Fossen(v) => RigidBodyModel::actuators(v),
        }
    }

    fn thrust(&self, u: f64, a: &Actuators) -> f64 {
        match self {
            Self::Prestero(v) => v.thrust(u, a),
            Self::Fossen(v) => v.thrust(u, a),
        }
    }

    fn m_uu_delta_s(&self) -> f64 {
        match self {
            Self::Prestero(v) => v.m_uu_delta_s(),
            Self::Fossen(v) => v.m_uu_delta_s(),
        }
    }

    fn n_uu_delta_r(&self) -> f64 {
        match self {
            Self::Prestero(v) => v.n_uu_delta_r(),
            Self::Fossen(v) => v.n_uu_delta_r(),
        }
    }
}

impl VehicleModel {
    /// Replace the actuators (a scenario's overrides).
    pub fn set_actuators(&mut self, a: ActuatorSet) {
        match self {
            Self::Prestero(v) => v.set_actuators(a),
            Self::Fossen(v) => v.set_actuators(a),
        }
    }
}

/// The plant a scenario runs.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyPlant {
    /// All six equations of motion.
    SixDof(SixDof<VehicleModel>),
    /// The reduced diving model.
    Diving(DivingModel<VehicleModel>),
}

impl AnyPlant {
    /// The vehicle's hydrodynamics.
    pub fn vehicle(&self) -> &VehicleModel {
        match self {
            Self::SixDof(p) => &p.vehicle,
            Self::Diving(p) => &p.vehicle,
        }
    }
}

impl AnyPlant {
    /// One step h \[s\] of `integrator` from `(t, x)` under `env`, with its part that varies
    /// in time from `at`. The diving model's step integrates only the entries it moves
    /// ([`Longitudinal`]): the same arithmetic on them as on the whole state, so the same bits,
    /// on half the entries.
    pub fn integrate_at<G>(
        &self,
        integrator: Integrator,
        at: G,
        t: f64,
        x: &PlantState,
        env: &Environment,
        h: f64,
    ) -> PlantState
    where
        G: Fn(f64) -> EnvironmentAt,
    {
        match self {
            Self::SixDof(p) => integrator.step_at(at, |a, s| p.derivative_at(a, s, env), t, x, h),
            Self::Diving(p) => {
                let a = &x.actuators;
                let f =
                    |e: &EnvironmentAt, s: &Longitudinal| p.longitudinal_derivative(e, s, a, env);
                integrator
                    .step_at(at, f, t, &Longitudinal::of(x), h)
                    .into_state(x)
            }
        }
    }

    /// One step of Fossen's PythonVehicleSimulator in its own order of operations: ν and
    /// the actuator lags by forward Euler from the saturated actuator state, then η from the
    /// updated ν. `None` unless the plant is the six-dof `fossen` vehicle. The current is the
    /// horizontal part of `env.current_ned` (the peer has no vertical current).
    pub fn peer_step(
        &self,
        x: &PlantState,
        command: &Actuators,
        env: &Environment,
        h: f64,
    ) -> Option<PlantState> {
        let Self::SixDof(p) = self else { return None };
        let VehicleModel::Fossen(f) = &p.vehicle else {
            return None;
        };
        let current = if env.current_ned.x == 0.0 && env.current_ned.y == 0.0 {
            FossenCurrent::default()
        } else {
            FossenCurrent {
                speed: env.current_ned.x.hypot(env.current_ned.y),
                direction: env.current_ned.y.atan2(env.current_ned.x),
            }
        };
        let a = &x.actuators;
        let (eta, nu, act) = f.peer_step(
            &x.eta,
            &x.nu,
            &[a.delta_r, a.delta_s, a.n],
            &[command.delta_r, command.delta_s, command.n],
            &current,
            h,
        );
        Some(PlantState {
            eta,
            nu,
            actuators: Actuators {
                delta_r: act[0],
                delta_s: act[1],
                n: act[2],
            },
        })
    }
}

impl Plant for AnyPlant {
    fn derivative_at(
        &self,
        at: &EnvironmentAt,
        x: &PlantState,
        env: &Environment,
    ) -> StateDerivative {
        match self {
            Self::SixDof(p) => p.derivative_at(at, x, env),
            Self::Diving(p) => p.derivative_at(at, x, env),
        }
    }

    fn actuators(&self) -> &ActuatorSet {
        match self {
            Self::SixDof(p) => p.actuators(),
            Self::Diving(p) => p.actuators(),
        }
    }

    fn thrust(&self, x: &PlantState) -> f64 {
        match self {
            Self::SixDof(p) => p.thrust(x),
            Self::Diving(p) => p.thrust(x),
        }
    }
}
