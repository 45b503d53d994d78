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
use crate::state::Actuators;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// How the propeller makes thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum Propulsion {
    /// Prestero's constant propeller force and torque, independent of the rpm command.
    Constant {
        /// X_prop \[N\].
        x_prop: f64,
        /// K_prop [N·m].
        k_prop: f64,
    },
    /// Thrust and torque quadratic in propeller speed: X = c_t·n|n|, K = c_q·n|n|.
    Rpm {
        /// Thrust coefficient c_t [N/rpm²].
        c_t: f64,
        /// Torque coefficient c_q [N·m/rpm²].
        c_q: f64,
    },
}

/// What a Prestero-form vehicle is. Names follow SNAME: `m_uw` is M_uw, `x_uu` is X_u|u|,
/// `z_uu_ds` is Z_uuδs. Body axes, origin at the centre of buoyancy.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct PresteroParams {
    /// Weight W \[N\].
    pub weight: f64,
    /// Buoyancy B \[N\].
    pub buoyancy: f64,
    /// Gravity g [m/s²]; mass m = W/g.
    pub gravity: f64,
    /// Centre of gravity r_g = [x_g, y_g, z_g] \[m\].
    pub r_g: [f64; 3],
    /// Centre of buoyancy r_b \[m\].
    pub r_b: [f64; 3],
    /// Moments of inertia about the origin [I_xx, I_yy, I_zz] [kg·m²].
    pub inertia: [f64; 3],
    /// X_u̇ \[kg\].
    pub x_udot: f64,
    /// Y_v̇ \[kg\].
    pub y_vdot: f64,
    /// Y_ṙ [kg·m/rad].
    pub y_rdot: f64,
    /// Z_ẇ \[kg\].
    pub z_wdot: f64,
    /// Z_q̇ [kg·m/rad].
    pub z_qdot: f64,
    /// K_ṗ [kg·m²/rad].
    pub k_pdot: f64,
    /// M_ẇ [kg·m].
    pub m_wdot: f64,
    /// M_q̇ [kg·m²/rad].
    pub m_qdot: f64,
    /// N_v̇ [kg·m].
    pub n_vdot: f64,
    /// N_ṙ [kg·m²/rad].
    pub n_rdot: f64,
    /// X_u|u| [kg/m].
    pub x_uu: f64,
    /// Y_v|v| [kg/m].
    pub y_vv: f64,
    /// Y_r|r| [kg·m/rad²].
    pub y_rr: f64,
    /// Z_w|w| [kg/m].
    pub z_ww: f64,
    /// Z_q|q| [kg·m/rad²].
    pub z_qq: f64,
    /// K_p|p| [kg·m²/rad²].
    pub k_pp: f64,
    /// M_w|w| \[kg\].
    pub m_ww: f64,
    /// M_q|q| [kg·m²/rad²].
    pub m_qq: f64,
    /// N_v|v| \[kg\].
    pub n_vv: f64,
    /// N_r|r| [kg·m²/rad²].
    pub n_rr: f64,
    /// Combined Y_uv (added mass + body lift + fin lift) [kg/m].
    pub y_uv: f64,
    /// Combined Y_ur [kg/rad].
    pub y_ur: f64,
    /// Combined Z_uw [kg/m].
    pub z_uw: f64,
    /// Combined Z_uq [kg/rad].
    pub z_uq: f64,
    /// Combined M_uw \[kg\].
    pub m_uw: f64,
    /// Combined M_uq [kg·m/rad].
    pub m_uq: f64,
    /// Combined N_uv \[kg\].
    pub n_uv: f64,
    /// Combined N_ur [kg·m/rad].
    pub n_ur: f64,
    /// Z_uuδs [kg/(m·rad)].
    pub z_uu_ds: f64,
    /// M_uuδs [kg/rad]; negative on REMUS (δs > 0 pitches nose down).
    pub m_uu_ds: f64,
    /// Y_uuδr [kg/(m·rad)].
    pub y_uu_dr: f64,
    /// N_uuδr [kg/rad].
    pub n_uu_dr: f64,
    /// Propulsion model.
    pub propulsion: Propulsion,
}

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
        let p = &self.params;
        let l = &self.lift;
        let mc = &self.m_coriolis;
        let a_x = mc[(0, 0)] * u + mc[(0, 2)] * w + mc[(0, 4)] * q;
        let a_z = mc[(2, 0)] * u + mc[(2, 2)] * w + mc[(2, 4)] * q;
        let (x_prop, _) = self.propeller(actuators.n);
        let ab = libm::fabs;
        let uu = u * u;
        let ds = actuators.delta_s;
        let (sth, cth) = (attitude.sth, attitude.cth);
        let (w_, b) = (p.weight, p.buoyancy);
        let (xg, zg) = (p.r_g[0], p.r_g[2]);
        let (xb, zb) = (p.r_b[0], p.r_b[2]);
        let x = p.x_uu * u * ab(u) + x_prop - a_z * q - (w_ - b) * sth;
        let z = p.z_ww * w * ab(w)
            + p.z_qq * q * ab(q)
            + l.z_uw * u * w
            + l.z_uq * u * q
            + p.z_uu_ds * uu * ds
            + a_x * q
            + (w_ - b) * cth;
        let m = p.m_ww * w * ab(w)
            + p.m_qq * q * ab(q)
            + l.m_uw * u * w
            + l.m_uq * u * q
            + p.m_uu_ds * uu * ds
            - (a_x * w - a_z * u)
            - ((zg * w_ - zb * b) * sth + (xg * w_ - xb * b) * cth);
        [x, z, m]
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

impl PresteroParams {
    /// Every coefficient finite, and the masses and inertias positive; the error names the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        ParamError::positive("weight", p.weight)?;
        ParamError::positive("buoyancy", p.buoyancy)?;
        ParamError::positive("gravity", p.gravity)?;
        for (name, v) in [
            ("inertia[0]", p.inertia[0]),
            ("inertia[1]", p.inertia[1]),
            ("inertia[2]", p.inertia[2]),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("r_g[0]", p.r_g[0]),
            ("r_g[1]", p.r_g[1]),
            ("r_g[2]", p.r_g[2]),
            ("r_b[0]", p.r_b[0]),
            ("r_b[1]", p.r_b[1]),
            ("r_b[2]", p.r_b[2]),
            ("x_udot", p.x_udot),
            ("y_vdot", p.y_vdot),
            ("y_rdot", p.y_rdot),
            ("z_wdot", p.z_wdot),
            ("z_qdot", p.z_qdot),
            ("k_pdot", p.k_pdot),
            ("m_wdot", p.m_wdot),
            ("m_qdot", p.m_qdot),
            ("n_vdot", p.n_vdot),
            ("n_rdot", p.n_rdot),
            ("x_uu", p.x_uu),
            ("y_vv", p.y_vv),
            ("y_rr", p.y_rr),
            ("z_ww", p.z_ww),
            ("z_qq", p.z_qq),
            ("k_pp", p.k_pp),
            ("m_ww", p.m_ww),
            ("m_qq", p.m_qq),
            ("n_vv", p.n_vv),
            ("n_rr", p.n_rr),
            ("y_uv", p.y_uv),
            ("y_ur", p.y_ur),
            ("z_uw", p.z_uw),
            ("z_uq", p.z_uq),
            ("m_uw", p.m_uw),
            ("m_uq", p.m_uq),
            ("n_uv", p.n_uv),
            ("n_ur", p.n_ur),
            ("z_uu_ds", p.z_uu_ds),
            ("m_uu_ds", p.m_uu_ds),
            ("y_uu_dr", p.y_uu_dr),
            ("n_uu_dr", p.n_uu_dr),
        ] {
            ParamError::finite(name, v)?;
        }
        match p.propulsion {
            Propulsion::Constant { x_prop, k_prop } => {
                ParamError::finite("x_prop", x_prop)?;
                ParamError::finite("k_prop", k_prop)?;
            }
            Propulsion::Rpm { c_t, c_q } => {
                ParamError::finite("c_t", c_t)?;
                ParamError::finite("c_q", c_q)?;
            }
        }
        Ok(())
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
