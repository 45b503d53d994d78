//! REMUS 100 in the form of T. Prestero, "Verification of a six-degree of freedom simulation
//! model for the REMUS autonomous underwater vehicle", MIT/WHOI MS thesis, 2001, ch. 3.
//!
//! Prestero tabulates *combined* coefficients such as M_uw = M_uwa + M_uwb + M_uwf (added-mass
//! Munk moment + body lift + fin lift) and, separately, the added-mass cross terms X_wq, …,
//! N_pq. Every one of the added-mass parts follows from the added-mass matrix M_A, so here
//! they come from one source: C_A(ν_r)ν_r computed from M_A (Fossen 2021, eq. 3.46), and the
//! tabulated combined lift coefficients are reduced by their added-mass part at construction.
//! This keeps the model energy-consistent (the added-mass forces do no work) and the vehicle
//! file identical to Prestero's table. The derived cross terms equal Prestero's to his printed
//! precision except M_rp = −N_pq: K_ṗ − N_ṙ = 4.81 where he prints 4.86 (a rounding of his).
#![allow(non_snake_case)]

use super::mass_matrix::{Hints, Inverse, validated_inverse};
use super::{ParamError, RigidBodyModel};
use crate::actuators::ActuatorSet;
use crate::math::{EulerTrig, coriolis_force, skew, symmetric_part};
use crate::scalar::Scalar;
use crate::state::Actuators;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

mod params;
pub use params::{PresteroParams, Propulsion};

/// The non-added-mass (lift) parts of the combined coefficients, derived at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lift {
    y_uv: f64,
    y_ur: f64,
    z_uw: f64,
    z_uq: f64,
    m_uw: f64,
    m_uq: f64,
    n_uv: f64,
    n_ur: f64,
}

/// A validated Prestero-form vehicle with its inertia matrix inverted once.
#[derive(Debug, Clone, PartialEq)]
pub struct Prestero {
    params: PresteroParams,
    actuators: ActuatorSet,
    mass: f64,
    m_rb: Matrix6<f64>,
    m_a: Matrix6<f64>,
    m: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    /// ½(M + Mᵀ): C_RB(ν)ν + C_A(ν)ν is one Coriolis term of it (linear in M).
    m_coriolis: Matrix6<f64>,
    lift: Lift,
}

impl Prestero {
    /// Validate `params` and build the model. Fails on a non-finite coefficient, W, B or an
    /// inertia ≤ 0, or an inertia matrix that is not symmetric positive definite.
    pub fn new(params: PresteroParams, actuators: ActuatorSet) -> Result<Self, ParamError> {
        let p = params;
        p.validate()?;
        let mass = p.weight / p.gravity;
        let m_rb = rigid_body_mass(&p, mass);
        let m_a = added_mass(&p);
        let m = m_rb + m_a;
        let m_inv = validated_inverse(
            &m,
            Inverse::Cholesky,
            Hints {
                symmetric: "symmetric (check Y_rdot = N_vdot and Z_qdot = M_wdot)",
                definite: "positive definite (check masses, inertias and added mass)",
            },
        )?;
        let lift = Lift::of(&p);
        Ok(Self {
            params,
            actuators,
            mass,
            m_rb,
            m_a,
            m,
            m_inv,
            m_coriolis: symmetric_part(&m),
            lift,
        })
    }

    /// Replace the actuators (they do not enter the inertia or the coefficients).
    pub fn set_actuators(&mut self, actuators: ActuatorSet) {
        self.actuators = actuators;
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &PresteroParams {
        &self.params
    }

    /// Mass m = W/g \[kg\].
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Rigid-body inertia matrix M_RB.
    pub fn m_rb(&self) -> &Matrix6<f64> {
        &self.m_rb
    }

    /// Added-mass matrix M_A.
    pub fn m_a(&self) -> &Matrix6<f64> {
        &self.m_a
    }

    /// Restoring forces g(η) (Fossen 2021, eq. 4.6) at an attitude; enters as −g(η).
    pub fn restoring(&self, attitude: &EulerTrig) -> Vector6<f64> {
        let p = &self.params;
        let (sphi, cphi) = (attitude.sphi, attitude.cphi);
        let (sth, cth) = (attitude.sth, attitude.cth);
        let (w, b) = (p.weight, p.buoyancy);
        let (xg, yg, zg) = (p.r_g[0], p.r_g[1], p.r_g[2]);
        let (xb, yb, zb) = (p.r_b[0], p.r_b[1], p.r_b[2]);
        Vector6::new(
            (w - b) * sth,
            -(w - b) * cth * sphi,
            -(w - b) * cth * cphi,
            -(yg * w - yb * b) * cth * cphi + (zg * w - zb * b) * cth * sphi,
            (zg * w - zb * b) * sth + (xg * w - xb * b) * cth * cphi,
            -(xg * w - xb * b) * cth * sphi - (yg * w - yb * b) * sth,
        )
    }

    /// Potential energy U(η) \[J\] whose gradient along the motion is g(η): the work of weight
    /// and buoyancy, zero at level trim.
    pub fn potential_energy(&self, eta: &Vector6<f64>) -> f64 {
        let p = &self.params;
        let r = crate::math::rzyx(eta[3], eta[4], eta[5]);
        let moment_arm = r * (Vector3::from(p.r_g) * p.weight - Vector3::from(p.r_b) * p.buoyancy);
        -(p.weight - p.buoyancy) * eta[2] - moment_arm.z
    }

    /// Propeller force and torque [N, N·m] at propeller speed `n` \[rpm\].
    pub fn propeller(&self, n: f64) -> (f64, f64) {
        match self.params.propulsion {
            Propulsion::Constant { x_prop, k_prop } => (x_prop, k_prop),
            Propulsion::Rpm { c_t, c_q } => (c_t * n * libm::fabs(n), c_q * n * libm::fabs(n)),
        }
    }

    /// The hydrodynamic, fin and propeller forces of Prestero's model that are not added mass
    /// (quadratic drag, body and fin lift, control surfaces, propeller) [N, N·m].
    pub fn hydrodynamic_force(&self, nu_r: &Vector6<f64>, a: &Actuators) -> Vector6<f64> {
        let p = &self.params;
        let l = &self.lift;
        let (u, v, w, pr, q, r) = (nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
        let uu = u * u;
        let (x_prop, k_prop) = self.propeller(a.n);
        let ab = libm::fabs;
        Vector6::new(
            p.x_uu * u * ab(u) + x_prop,
            p.y_vv * v * ab(v)
                + p.y_rr * r * ab(r)
                + l.y_uv * u * v
                + l.y_ur * u * r
                + p.y_uu_dr * uu * a.delta_r,
            p.z_ww * w * ab(w)
                + p.z_qq * q * ab(q)
                + l.z_uw * u * w
                + l.z_uq * u * q
                + p.z_uu_ds * uu * a.delta_s,
            p.k_pp * pr * ab(pr) + k_prop,
            p.m_ww * w * ab(w)
                + p.m_qq * q * ab(q)
                + l.m_uw * u * w
                + l.m_uq * u * q
                + p.m_uu_ds * uu * a.delta_s,
            p.n_vv * v * ab(v)
                + p.n_rr * r * ab(r)
                + l.n_uv * u * v
                + l.n_ur * u * r
                + p.n_uu_dr * uu * a.delta_r,
        )
    }

    /// Kinetic energy ½ν_rᵀMν_r \[J\].
    pub fn kinetic_energy(&self, nu_r: &Vector6<f64>) -> f64 {
        0.5 * nu_r.dot(&(self.m * nu_r))
    }

    /// The added-mass cross-term coefficients Prestero tabulates, derived from M_A, in his
    /// order: X_wq, X_qq, X_vr, X_rr, Y_wp, Y_pq, Z_vp, Z_rp, M_vp, M_rp, N_wp, N_pq.
    pub fn added_mass_cross_terms(&self) -> [f64; 12] {
        let p = &self.params;
        [
            p.z_wdot,
            p.z_qdot,
            -p.y_vdot,
            -p.y_rdot,
            -p.z_wdot,
            -p.z_qdot,
            p.y_vdot,
            p.y_rdot,
            -p.y_rdot,
            p.k_pdot - p.n_rdot,
            p.z_qdot,
            p.m_qdot - p.k_pdot,
        ]
    }
}

impl RigidBodyModel for Prestero {
    fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    fn mass_matrix_inv(&self) -> &Matrix6<f64> {
        &self.m_inv
    }

    fn generalized_force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        actuators: &Actuators,
    ) -> Vector6<f64> {
        let coriolis = coriolis_force(&self.m_coriolis, nu_r);
        self.hydrodynamic_force(nu_r, actuators) - coriolis - self.restoring(attitude)
    }

    /// The rows X, Z, M of f for ν_r = (u, 0, w, 0, q, 0) at φ = 0, written out: with
    /// a = ½(M + Mᵀ)ν_r, C(ν_r)ν_r = (a_z·q, ·, −a_x·q, ·, a_x·w − a_z·u, ·).
    fn longitudinal_force(
        &self,
        attitude: &EulerTrig,
        u: f64,
        w: f64,
        q: f64,
        actuators: &Actuators,
    ) -> [f64; 3] {
        let (x_prop, _) = self.propeller(actuators.n);
        let trig = (attitude.sth, attitude.cth);
        self.longitudinal_force_on(trig, (u, w, q), actuators.delta_s, x_prop)
    }

    fn actuators(&self) -> &ActuatorSet {
        &self.actuators
    }

    fn thrust(&self, _u: f64, a: &Actuators) -> f64 {
        self.propeller(a.n).0
    }

    fn m_uu_delta_s(&self) -> f64 {
        self.params.m_uu_ds
    }

    fn n_uu_delta_r(&self) -> f64 {
        self.params.n_uu_dr
    }
}

impl Prestero {
    /// [`RigidBodyModel::longitudinal_force`] on any [`Scalar`] (the `auvdive-lanes`
    /// prototype runs it on several runs at once), given (sinθ, cosθ), (u, w, q) [m/s, rad/s],
    /// δs \[rad\] and the propeller's thrust X_prop \[N\]: the same operations, in the same
    /// order, for each number.
    pub fn longitudinal_force_on<T: Scalar>(
        &self,
        (sth, cth): (T, T),
        (u, w, q): (T, T, T),
        delta_s: T,
        x_prop: T,
    ) -> [T; 3] {
        let c = T::cst;
        let p = &self.params;
        let l = &self.lift;
        let mc = &self.m_coriolis;
        let a_x = c(mc[(0, 0)]) * u + c(mc[(0, 2)]) * w + c(mc[(0, 4)]) * q;
        let a_z = c(mc[(2, 0)]) * u + c(mc[(2, 2)]) * w + c(mc[(2, 4)]) * q;
        let uu = u * u;
        let ds = delta_s;
        let (w_, b) = (p.weight, p.buoyancy);
        let (xg, zg) = (p.r_g[0], p.r_g[2]);
        let (xb, zb) = (p.r_b[0], p.r_b[2]);
        let x = c(p.x_uu) * u * u.fabs() + x_prop - a_z * q - c(w_ - b) * sth;
        let z = c(p.z_ww) * w * w.fabs()
            + c(p.z_qq) * q * q.fabs()
            + c(l.z_uw) * u * w
            + c(l.z_uq) * u * q
            + c(p.z_uu_ds) * uu * ds
            + a_x * q
            + c(w_ - b) * cth;
        let m = c(p.m_ww) * w * w.fabs()
            + c(p.m_qq) * q * q.fabs()
            + c(l.m_uw) * u * w
            + c(l.m_uq) * u * q
            + c(p.m_uu_ds) * uu * ds
            - (a_x * w - a_z * u)
            - (c(zg * w_ - zb * b) * sth + c(xg * w_ - xb * b) * cth);
        [x, z, m]
    }
}

/// M_RB: the rigid body's mass and inertia about the body origin, CG at r_g.
fn rigid_body_mass(p: &PresteroParams, mass: f64) -> Matrix6<f64> {
    let r_g = Vector3::from(p.r_g);
    let mut m_rb = Matrix6::zeros();
    m_rb.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass));
    m_rb.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-mass * skew(&r_g)));
    m_rb.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(mass * skew(&r_g)));
    m_rb.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_diagonal(&Vector3::from(p.inertia)));
    m_rb
}

/// M_A: the added mass, −(the acceleration derivatives).
fn added_mass(p: &PresteroParams) -> Matrix6<f64> {
    let mut m_a = Matrix6::zeros();
    m_a[(0, 0)] = -p.x_udot;
    m_a[(1, 1)] = -p.y_vdot;
    m_a[(1, 5)] = -p.y_rdot;
    m_a[(2, 2)] = -p.z_wdot;
    m_a[(2, 4)] = -p.z_qdot;
    m_a[(3, 3)] = -p.k_pdot;
    m_a[(4, 2)] = -p.m_wdot;
    m_a[(4, 4)] = -p.m_qdot;
    m_a[(5, 1)] = -p.n_vdot;
    m_a[(5, 5)] = -p.n_rdot;
    m_a
}

impl Lift {
    /// The combined lift coefficients with their added-mass parts, read off C_A(ν)ν (see the
    /// module doc).
    fn of(p: &PresteroParams) -> Self {
        Lift {
            y_uv: p.y_uv,
            y_ur: p.y_ur - p.x_udot,
            z_uw: p.z_uw,
            z_uq: p.z_uq + p.x_udot,
            m_uw: p.m_uw - (p.x_udot - p.z_wdot),
            m_uq: p.m_uq + p.z_qdot,
            n_uv: p.n_uv - (p.y_vdot - p.x_udot),
            n_ur: p.n_ur - p.y_rdot,
        }
    }
}
