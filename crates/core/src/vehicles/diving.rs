//! The reduced diving model (paper eq. 2/40): the longitudinal plane of a 6-DOF vehicle with
//! sway, roll and yaw frozen, surge held at u₀ or free, heave frozen (the paper: "the heave
//! velocity during diving is small and negligible") or free, and either the paper's depth
//! kinematics ż = −u·sinθ or the true ż = −u·sinθ + w·cosθ.
//!
//! Frozen degrees of freedom are constraints: the free accelerations solve the sub-block
//! M_SS·ν̇_S = f_S of the same inertia matrix and forces the 6-DOF model uses, so the pitch
//! equation is exactly Prestero's (eq. 40's bracket) with the frozen terms at zero.

use super::{Plant, RigidBodyModel, current_in_body, current_rate_in_body};
use crate::actuators::ActuatorSet;
use crate::environment::{Environment, EnvironmentAt};
use crate::math::EulerTrig;
use crate::state::{PlantState, StateDerivative};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Surge in the reduced model (`held`, `dynamic` in a scenario file).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum SurgeMode {
    /// u is held at the initial value (the paper's constant forward speed u₀).
    Held,
    /// u follows the surge equation.
    Dynamic,
}

/// Heave in the reduced model (`held`, `dynamic`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum HeaveMode {
    /// w is held at its initial value (zero in the paper).
    Held,
    /// w follows the heave equation.
    Dynamic,
}

/// Depth kinematics of the reduced model (`paper`, `full`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Kinematics {
    /// ż = −u·sinθ (the paper's simulation: Δz = u₀θ − u·sinθ).
    Paper,
    /// ż = −u·sinθ + w·cosθ (the true longitudinal kinematics).
    Full,
}

/// How the reduced model is reduced. Default: the paper's (u and w held, ż = −u·sinθ).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct DivingOptions {
    /// Surge held or dynamic.
    pub surge: SurgeMode,
    /// Heave held or dynamic.
    pub heave: HeaveMode,
    /// Depth kinematics.
    pub kinematics: Kinematics,
}

impl Default for DivingOptions {
    fn default() -> Self {
        Self {
            surge: SurgeMode::Held,
            heave: HeaveMode::Held,
            kinematics: Kinematics::Paper,
        }
    }
}

/// The reduced diving plant around a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct DivingModel<V> {
    /// The vehicle's hydrodynamics.
    pub vehicle: V,
    /// The reduction.
    pub options: DivingOptions,
    /// Inverse of the free sub-block of M, padded with zero rows/columns for frozen DOFs
    /// (indices u, w, q).
    m_free_inv: Matrix3<f64>,
}

impl<V: RigidBodyModel> DivingModel<V> {
    /// Build the reduced plant; the sub-block of a positive definite M is positive definite,
    /// so its inverse exists.
    pub fn new(vehicle: V, options: DivingOptions) -> Self {
        let m = vehicle.mass_matrix();
        let idx = [0usize, 2, 4];
        let free = [
            options.surge == SurgeMode::Dynamic,
            options.heave == HeaveMode::Dynamic,
            true,
        ];
        let mut sub = Matrix3::identity();
        for i in 0..3 {
            for j in 0..3 {
                if free[i] && free[j] {
                    sub[(i, j)] = m[(idx[i], idx[j])];
                } else if i != j {
                    sub[(i, j)] = 0.0;
                }
            }
        }
        let mut m_free_inv = sub.try_inverse().unwrap_or_else(Matrix3::zeros);
        for i in 0..3 {
            if !free[i] {
                m_free_inv[(i, i)] = 0.0;
            }
        }
        Self {
            vehicle,
            options,
            m_free_inv,
        }
    }
}

impl<V: RigidBodyModel> Plant for DivingModel<V> {
    fn derivative_at(
        &self,
        at: &EnvironmentAt,
        x: &PlantState,
        env: &Environment,
    ) -> StateDerivative {
        // The longitudinal plane: φ = ψ = 0 and v = p = r = 0 whatever the state holds.
        let nu = Vector6::new(x.nu[0], 0.0, x.nu[2], 0.0, x.nu[4], 0.0);
        let current = Vector3::new(env.current_ned.x, 0.0, env.current_ned.z);
        let attitude = EulerTrig::pitch_only(x.eta[4]);
        let nu_c = current_in_body(&attitude, &current);
        let nu_r = nu - nu_c;
        let [fx, fz, fm] =
            self.vehicle
                .longitudinal_force(&attitude, nu_r[0], nu_r[2], nu_r[4], &x.actuators);
        let tau = &env.tau_disturbance;
        let fb = env.buoyancy_force(&attitude);
        let acc =
            self.m_free_inv * Vector3::new(fx + tau[0] + fb.x, fz + tau[2] + fb.z, fm + tau[4]);
        let dc = current_rate_in_body(&nu, &nu_c);
        let (u, w, q) = (x.nu[0], x.nu[2], x.nu[4]);
        let (sth, cth) = (attitude.sth, attitude.cth);
        let mut nu_dot = Vector6::zeros();
        nu_dot[0] = if self.options.surge == SurgeMode::Dynamic {
            acc.x + dc[0]
        } else {
            0.0
        };
        nu_dot[2] = if self.options.heave == HeaveMode::Dynamic {
            acc.y + dc[2]
        } else {
            0.0
        };
        nu_dot[4] = acc.z + env.pitch_disturbance.delta_q_with(at.pitch_factor, q);
        let z_dot = match self.options.kinematics {
            Kinematics::Paper => -u * sth,
            Kinematics::Full => -u * sth + w * cth,
        };
        let x_dot = u * cth + w * sth;
        StateDerivative {
            eta_dot: Vector6::new(x_dot, 0.0, z_dot, 0.0, q, 0.0),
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
