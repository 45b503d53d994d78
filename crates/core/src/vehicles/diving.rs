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
use crate::state::{Actuators, OdeState, PlantState, StateDerivative};
use core::ops::{Add, Mul};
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

    /// The inverse of M's free sub-block over (u, w, q), zero in the rows and columns of a
    /// held surge or heave: ν̇ of the free entries is this times the force.
    pub fn m_free_inv(&self) -> &Matrix3<f64> {
        &self.m_free_inv
    }
}

/// The entries of [`PlantState`] the reduced model moves: η's x, z, θ and ν's u, w, q. The same
/// type holds their derivative (`theta` then holds θ̇ = q). The others (y, φ, ψ, v, p, r) have
/// a derivative of exactly +0, so they need no integrating: see [`Self::into_state`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Longitudinal {
    /// North position x \[m\] (or its rate \[m/s\]).
    pub x: f64,
    /// Depth z \[m\], positive down (or ż \[m/s\]).
    pub z: f64,
    /// Pitch θ \[rad\] (or θ̇ \[rad/s\]).
    pub theta: f64,
    /// Surge u \[m/s\] (or u̇ \[m/s²\]).
    pub u: f64,
    /// Heave w \[m/s\] (or ẇ \[m/s²\]).
    pub w: f64,
    /// Pitch rate q \[rad/s\] (or q̇ \[rad/s²\]).
    pub q: f64,
}

impl Longitudinal {
    /// The longitudinal entries of `x`.
    pub fn of(x: &PlantState) -> Self {
        Self {
            x: x.eta[0],
            z: x.eta[2],
            theta: x.eta[4],
            u: x.nu[0],
            w: x.nu[2],
            q: x.nu[4],
        }
    }

    /// `x` advanced by an integrator step whose longitudinal result is `self`. Each other
    /// entry becomes x + 0: the value any [`crate::integrators::Integrator`] gives an entry
    /// whose every stage derivative is +0 (its weighted sum of stages is +0, times h > 0),
    /// which turns a −0 into +0 as the full-state step does.
    pub fn into_state(self, x: &PlantState) -> PlantState {
        let (e, n) = (&x.eta, &x.nu);
        PlantState {
            eta: Vector6::new(
                self.x,
                e[1] + 0.0,
                self.z,
                e[3] + 0.0,
                self.theta,
                e[5] + 0.0,
            ),
            nu: Vector6::new(self.u, n[1] + 0.0, self.w, n[3] + 0.0, self.q, n[5] + 0.0),
            actuators: x.actuators,
        }
    }

    /// The derivative of the whole [`PlantState`] whose longitudinal part is `self`.
    fn into_derivative(self) -> StateDerivative {
        StateDerivative {
            eta_dot: Vector6::new(self.x, 0.0, self.z, 0.0, self.theta, 0.0),
            nu_dot: Vector6::new(self.u, 0.0, self.w, 0.0, self.q, 0.0),
        }
    }
}

impl Add for Longitudinal {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            z: self.z + o.z,
            theta: self.theta + o.theta,
            u: self.u + o.u,
            w: self.w + o.w,
            q: self.q + o.q,
        }
    }
}

impl Mul<f64> for Longitudinal {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self {
            x: self.x * k,
            z: self.z * k,
            theta: self.theta * k,
            u: self.u * k,
            w: self.w * k,
            q: self.q * k,
        }
    }
}

impl OdeState for Longitudinal {
    type Derivative = Self;
    fn advanced(&self, d: &Self, h: f64) -> Self {
        *self + *d * h
    }
}

impl<V: RigidBodyModel> DivingModel<V> {
    /// The derivative of the longitudinal entries `s` with the actuators at `actuators`: the
    /// reduced model's equations. [`Plant::derivative_at`] is this, with zeros for the rest.
    pub fn longitudinal_derivative(
        &self,
        at: &EnvironmentAt,
        s: &Longitudinal,
        actuators: &Actuators,
        env: &Environment,
    ) -> Longitudinal {
        // The longitudinal plane: φ = ψ = 0 and v = p = r = 0 whatever the state holds.
        let nu = Vector6::new(s.u, 0.0, s.w, 0.0, s.q, 0.0);
        let current = Vector3::new(env.current_ned.x, 0.0, env.current_ned.z);
        let attitude = EulerTrig::pitch_only(s.theta);
        let nu_c = current_in_body(&attitude, &current);
        let nu_r = nu - nu_c;
        let [fx, fz, fm] = self
            .vehicle
            .longitudinal_force(&attitude, nu_r[0], nu_r[2], nu_r[4], actuators);
        let tau = &env.tau_disturbance;
        let fb = env.buoyancy_force(&attitude);
        let acc =
            self.m_free_inv * Vector3::new(fx + tau[0] + fb.x, fz + tau[2] + fb.z, fm + tau[4]);
        let dc = current_rate_in_body(&nu, &nu_c);
        let (u, w, q) = (s.u, s.w, s.q);
        let (sth, cth) = (attitude.sth, attitude.cth);
        let u_dot = if self.options.surge == SurgeMode::Dynamic {
            acc.x + dc[0]
        } else {
            0.0
        };
        let w_dot = if self.options.heave == HeaveMode::Dynamic {
            acc.y + dc[2]
        } else {
            0.0
        };
        let q_dot = acc.z + env.pitch_disturbance.delta_q_with(at.pitch_factor, q);
        let z_dot = match self.options.kinematics {
            Kinematics::Paper => -u * sth,
            Kinematics::Full => -u * sth + w * cth,
        };
        Longitudinal {
            x: u * cth + w * sth,
            z: z_dot,
            theta: q,
            u: u_dot,
            w: w_dot,
            q: q_dot,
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
        self.longitudinal_derivative(at, &Longitudinal::of(x), &x.actuators, env)
            .into_derivative()
    }

    fn actuators(&self) -> &ActuatorSet {
        self.vehicle.actuators()
    }

    fn thrust(&self, x: &PlantState) -> f64 {
        self.vehicle.thrust(x.nu[0], &x.actuators)
    }
}
