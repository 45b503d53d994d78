//! Dispatch over the vehicles and plant models a scenario can name: one `match` here, so the
//! executor is monomorphic and every vehicle works with every plant form.

use crate::vehicle::VehicleModel;
use auvdive_core::actuators::ActuatorSet;
use auvdive_core::environment::Environment;
use auvdive_core::nalgebra::{Matrix6, Vector6};
use auvdive_core::state::{Actuators, PlantState, StateDerivative};
use auvdive_core::vehicles::{DivingModel, Plant, RigidBodyModel, SixDof};

impl RigidBodyModel for VehicleModel {
    fn mass_matrix(&self) -> &Matrix6<f64> {
        match self {
            Self::Prestero(v) => v.mass_matrix(),
        }
    }

    fn mass_matrix_inv(&self) -> &Matrix6<f64> {
        match self {
            Self::Prestero(v) => v.mass_matrix_inv(),
        }
    }

    fn generalized_force(
        &self,
        eta: &Vector6<f64>,
        nu_r: &Vector6<f64>,
        actuators: &Actuators,
    ) -> Vector6<f64> {
        match self {
            Self::Prestero(v) => v.generalized_force(eta, nu_r, actuators),
        }
    }

    fn actuators(&self) -> &ActuatorSet {
        match self {
            Self::Prestero(v) => RigidBodyModel::actuators(v),
        }
    }

    fn thrust(&self, u: f64, a: &Actuators) -> f64 {
        match self {
            Self::Prestero(v) => v.thrust(u, a),
        }
    }

    fn m_uu_delta_s(&self) -> f64 {
        match self {
            Self::Prestero(v) => v.m_uu_delta_s(),
        }
    }
}

impl VehicleModel {
    /// Replace the actuators (a scenario's overrides).
    pub fn set_actuators(&mut self, a: ActuatorSet) {
        match self {
            Self::Prestero(v) => v.set_actuators(a),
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

impl Plant for AnyPlant {
    fn derivative(&self, t: f64, x: &PlantState, env: &Environment) -> StateDerivative {
        match self {
            Self::SixDof(p) => p.derivative(t, x, env),
            Self::Diving(p) => p.derivative(t, x, env),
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
