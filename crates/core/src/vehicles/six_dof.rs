//! The full 6-DOF plant: M·ν̇_r = f(η, ν_r, δ) + τ_dist, η̇ = J(η)ν.

use super::{Plant, RigidBodyModel, current_in_body, current_rate_in_body};
use crate::actuators::ActuatorSet;
use crate::environment::{Environment, EnvironmentAt};
use crate::math::{EulerTrig, eta_dot_with};
use crate::state::{PlantState, StateDerivative};

/// All six nonlinear equations of motion of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct SixDof<V> {
    /// The vehicle's hydrodynamics.
    pub vehicle: V,
}

impl<V: RigidBodyModel> SixDof<V> {
    /// Wrap a vehicle.
    pub fn new(vehicle: V) -> Self {
        Self { vehicle }
    }
}

impl<V: RigidBodyModel> Plant for SixDof<V> {
    fn derivative_at(
        &self,
        at: &EnvironmentAt,
        x: &PlantState,
        env: &Environment,
    ) -> StateDerivative {
        let attitude = EulerTrig::of(&x.eta);
        let nu_c = current_in_body(&attitude, &env.current_ned);
        let nu_r = x.nu - nu_c;
        let mut f = self
            .vehicle
            .generalized_force(&attitude, &nu_r, &x.actuators)
            + env.tau_disturbance;
        let fb = env.buoyancy_force(&attitude);
        f[0] += fb.x;
        f[1] += fb.y;
        f[2] += fb.z;
        let mut nu_dot = self.vehicle.mass_matrix_inv() * f + current_rate_in_body(&x.nu, &nu_c);
        nu_dot[4] += env.pitch_disturbance.delta_q_with(at.pitch_factor, x.nu[4]);
        StateDerivative {
            eta_dot: eta_dot_with(&attitude, &x.nu),
            nu_dot,
        }
    }

    fn actuators(&self) -> &ActuatorSet {
        self.vehicle.actuators()
    }

    fn thrust(&self, x: &PlantState) -> f64 {
        self.vehicle.thrust(x.nu[0], &x.actuators)
    }
}
