//! REMUS 100 as modelled by T. I. Fossen's PythonVehicleSimulator (PVS,
//! cybergalactic/PythonVehicleSimulator at commit c717e07, `vehicles/remus100.py` and
//! `lib/gnc.py`), after Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., Wiley 2021 (ch. 8.4).
//!
//! The hull is a prolate spheroid (semi-axes a = L/2, b = D/2) with W = B, the centre of gravity
//! r_bg below the body origin CO (which is the centre of buoyancy). The inertia is the spheroid's
//! moved from the CG to the CO with H(r_bg), plus Lamb's added mass. The forces are
//!
//! ```text
//! f(η, ν_r, δ) = τ(δ, n) + τ_liftdrag + τ_crossflow − (C_RB(ν_r) + C_A(ν_r) + D(ν_r))·ν_r − g(η)
//! ```
//!
//! with the Munk terms of C_A zeroed, linear damping from time constants (surge and sway faded
//! out by exp(−3·U_r)), hull lift and drag of a "wing" of span D and area 0.7·L·D, strip-theory
//! cross-flow drag in sway and yaw, fin forces ½ρU²·A·C_L·δ at x = −L/2 and a two-coefficient
//! Wageningen-B propeller. Everything is reproduced as the peer has it, including the parts
//! that look odd (see `docs/fossen-remus100.md`).
//!
//! Two ways to run it:
//! * **continuous**, as a [`RigidBodyModel`] inside our [`super::SixDof`] plant with any
//!   integrator. There the current is the plant's NED current (full rotation, ν̇_c = −ω × v_c)
//!   and the propeller's advance speed uses the speed through the water U_r. The peer rotates
//!   the current by ψ only, uses ν̇_c = [r·v_c, −r·u_c, 0, …] and the speed over ground U;
//!   without current all of these agree.
//! * **peer-compatible**, [`Fossen::peer_step`] + [`peer_attitude_euler`]: the peer's forward
//!   Euler step at the peer's order of operations, which reproduces its trajectories to
//!   round-off (see `crates/core/tests/pvs_reference.rs`).
#![allow(non_snake_case)]

use super::mass_matrix::{Hints, Inverse, validated_inverse};
use super::{ParamError, RigidBodyModel};
use crate::actuators::{ActuatorParams, ActuatorSet};
use crate::math::{EulerTrig, coriolis_force, deg2rad, eta_dot_with, sign, skew, symmetric_part};
use crate::state::Actuators;
use hydro::ForceFactors;
use nalgebra::{Matrix6, Vector3, Vector6};

mod hydro;
mod params;
mod peer;

/// The hull as a prolate spheroid (PVS `__init__`, Fossen 2021 sec. 8.4.2), in the peer's order
/// of operations.
#[derive(Debug, Clone, Copy)]
struct Hull {
    /// Lift reference area [m²].
    s_lift: f64,
    /// Zero-lift drag coefficient on `s_lift`.
    cd_0: f64,
    /// Mass of the displaced water \[kg\].
    mass: f64,
    /// Roll inertia [kg·m²].
    ix: f64,
    /// Pitch (and yaw) inertia [kg·m²].
    iy: f64,
    /// M_RB about the body origin, CG at r_bg.
    m_rb: Matrix6<f64>,
    /// Weight \[N\].
    weight: f64,
}

impl Hull {
    fn of(p: &FossenParams) -> Self {
        let a = p.length / 2.0;
        let b = p.diameter / 2.0;
        let s_lift = p.lift_area_factor * p.length * p.diameter;
        let cd_0 = p.cd_hull * core::f64::consts::PI * sq(b) / s_lift;
        let mass = 4.0 / 3.0 * core::f64::consts::PI * p.rho * a * sq(b);
        let ix = (2.0 / 5.0) * mass * sq(b);
        let iy = (1.0 / 5.0) * mass * (sq(a) + sq(b));
        let iz = iy;
        let m_cg = Matrix6::from_diagonal(&Vector6::new(mass, mass, mass, ix, iy, iz));
        let mut h = Matrix6::identity();
        h.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&skew(&Vector3::from(p.r_bg)).transpose());
        let m_rb = h.transpose() * m_cg * h;
        let weight = mass * p.gravity;
        Self {
            s_lift,
            cd_0,
            mass,
            ix,
            iy,
            m_rb,
            weight,
        }
    }
}

/// M_A from Lamb's k-factors of a prolate spheroid (Fossen 2021, sec. 8.4.2; PVS `__init__`).
fn added_mass(p: &FossenParams, hull: &Hull) -> Matrix6<f64> {
    let (a, b) = (p.length / 2.0, p.diameter / 2.0);
    let (mass, ix, iy) = (hull.mass, hull.ix, hull.iy);
    let e = libm::sqrt(1.0 - sq(b / a));
    let log_e = libm::log((1.0 + e) / (1.0 - e));
    let alpha_0 = (2.0 * (1.0 - sq(e)) / libm::pow(e, 3.0)) * (0.5 * log_e - e);
    let beta_0 = 1.0 / sq(e) - (1.0 - sq(e)) / (2.0 * libm::pow(e, 3.0)) * log_e;
    let k1 = alpha_0 / (2.0 - alpha_0);
    let k2 = beta_0 / (2.0 - beta_0);
    let k_prime = libm::pow(e, 4.0) * (beta_0 - alpha_0)
        / ((2.0 - sq(e)) * (2.0 * sq(e) - (2.0 - sq(e)) * (beta_0 - alpha_0)));
    Matrix6::from_diagonal(&Vector6::new(
        mass * k1,
        mass * k2,
        mass * k2,
        p.r44 * ix,
        k_prime * iy,
        k_prime * iy,
    ))
}

/// The linear damping of each degree of freedom: time constants in surge, sway, heave and yaw,
/// damping ratios at the natural frequencies in roll and pitch (PVS `__init__` and `dynamics`).
fn linear_damping(p: &FossenParams, m: &Matrix6<f64>, weight: f64, gm: f64) -> [f64; 6] {
    let w_roll = libm::sqrt(weight * gm / m[(3, 3)]);
    let w_pitch = libm::sqrt(weight * gm / m[(4, 4)]);
    [
        m[(0, 0)] / p.t_surge,
        m[(1, 1)] / p.t_sway,
        m[(2, 2)] / p.t_heave,
        m[(3, 3)] * 2.0 * p.zeta_roll * w_roll,
        m[(4, 4)] * 2.0 * p.zeta_pitch * w_pitch,
        m[(5, 5)] / p.t_yaw,
    ]
}

/// The fins' and the propeller's limits and lags.
fn actuators(p: &FossenParams) -> ActuatorSet {
    let fin = |limit| ActuatorParams {
        limit,
        rate_limit: None,
        time_constant: Some(p.fin_time_constant),
    };
    ActuatorSet {
        stern_plane: fin(deg2rad(p.stern_plane_limit_deg)),
        rudder: fin(deg2rad(p.rudder_limit_deg)),
        propeller: ActuatorParams {
            limit: p.n_max,
            rate_limit: None,
            time_constant: Some(p.propeller_time_constant),
        },
    }
}

#[cfg(test)]
mod peer_reference;
#[cfg(test)]
mod tests;

pub use hydro::hoerner;
pub use params::{FossenCurrent, FossenParams};
pub use peer::peer_attitude_euler;

/// Python's `x**2` on a float (CPython calls C `pow(x, 2.0)`, which rounds like `x*x`).
#[inline]
fn sq(x: f64) -> f64 {
    x * x
}

/// The peer's amplitude saturation of an actual actuator state: if |x| ≥ limit then
/// x = sign(x)·limit (NaN passes through, as in the peer).
#[inline]
fn peer_saturate(x: f64, limit: f64) -> f64 {
    if libm::fabs(x) >= limit {
        sign(x) * limit
    } else {
        x
    }
}

/// A validated PVS REMUS 100 with its inertia matrix built and inverted once.
#[derive(Debug, Clone, PartialEq)]
pub struct Fossen {
    params: FossenParams,
    actuators: ActuatorSet,
    /// Spheroid mass m = 4/3·π·ρ·a·b² [kg].
    mass: f64,
    /// Weight W = m·g [N] (= buoyancy B).
    weight: f64,
    m_rb: Matrix6<f64>,
    m_a: Matrix6<f64>,
    m: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    /// ½(M_RB + M_RBᵀ) for C_RB(ν)ν.
    m_rb_sym: Matrix6<f64>,
    /// Diagonal of M_A (Lamb's added mass is diagonal) for C_A(ν)ν.
    m_a_diag: Vector6<f64>,
    /// Linear damping D before the exp(−k·U_r) fade of D11 and D22.
    d_lin: [f64; 6],
    /// Lift/drag reference area S = k·L·D [m²].
    s_lift: f64,
    /// Parasitic drag CD_0 = C_d·π·b²/S [-].
    cd_0: f64,
    /// The force laws' parameter-only factors.
    factors: ForceFactors,
    /// Rudder and stern-plane limits [rad].
    delta_r_max: f64,
    delta_s_max: f64,
}

impl Fossen {
    /// Validate `params` and build the model: M_RB = Hᵀ(r_bg)·diag(m, m, m, I_x, I_y, I_z)·H(r_bg),
    /// M_A from Lamb's k-factors, M = M_RB + M_A (checked symmetric positive definite) and M⁻¹.
    pub fn new(params: FossenParams) -> Result<Self, ParamError> {
        let p = params;
        p.validate()?;
        // CG not above the CB, so the roll and pitch natural frequencies are real (checked).
        let gm = p.r_bg[2] - p.r_bb[2];
        let hull = Hull::of(&p);
        let Hull {
            s_lift,
            cd_0,
            mass,
            m_rb,
            weight,
            ..
        } = hull;
        let m_a = added_mass(&p, &hull);
        let m = m_rb + m_a;
        let m_inv = validated_inverse(
            &m,
            Inverse::Lu,
            Hints {
                symmetric: "symmetric",
                definite: "positive definite (check the hull dimensions and r44)",
            },
        )?;

        let d_lin = linear_damping(&p, &m, weight, gm);
        let cd_2d = hoerner(p.diameter, p.diameter);
        let actuators = actuators(&p);
        let (delta_r_max, delta_s_max) = (actuators.rudder.limit, actuators.stern_plane.limit);
        Ok(Self {
            params,
            actuators,
            mass,
            weight,
            m_rb,
            m_a,
            m,
            m_inv,
            m_rb_sym: symmetric_part(&m_rb),
            m_a_diag: m_a.diagonal(),
            d_lin,
            s_lift,
            cd_0,
            factors: ForceFactors::of(&p, s_lift, weight, cd_2d),
            delta_r_max,
            delta_s_max,
        })
    }

    /// Replace the actuator set the plant steps (e.g. from a vehicle file's `[actuators]`
    /// table; by default it is built from the limits and time constants in [`FossenParams`]).
    /// The forces still saturate the actual positions at the peer's limits in [`FossenParams`].
    pub fn set_actuators(&mut self, actuators: ActuatorSet) {
        self.actuators = actuators;
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &FossenParams {
        &self.params
    }

    /// Mass m \[kg\] of the spheroid (30.48 kg for the peer's REMUS 100).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Weight W = buoyancy B \[N\].
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Rigid-body inertia matrix M_RB about the CO.
    pub fn m_rb(&self) -> &Matrix6<f64> {
        &self.m_rb
    }

    /// Added-mass matrix M_A (diagonal).
    pub fn m_a(&self) -> &Matrix6<f64> {
        &self.m_a
    }

    /// Parasitic drag coefficient CD_0 of the lift/drag model [-].
    pub fn cd_0(&self) -> f64 {
        self.cd_0
    }

    /// The peer's saturation of the actual actuator state `[δr, δs, n]` (rad, rad, rpm).
    pub fn saturate(&self, u_actual: &[f64; 3]) -> [f64; 3] {
        [
            peer_saturate(u_actual[0], self.delta_r_max),
            peer_saturate(u_actual[1], self.delta_s_max),
            peer_saturate(u_actual[2], self.params.n_max),
        ]
    }

    /// Every limit of [`Self::saturate`] is > 0, so saturating a saturated state keeps every
    /// bit (it is ±limit or inside the limits; NaN passes both). A fin limit that underflowed
    /// to 0 rad would turn −0 into +0.
    pub(super) fn saturation_is_idempotent(&self) -> bool {
        self.delta_r_max > 0.0 && self.delta_s_max > 0.0 && self.params.n_max > 0.0
    }
}

impl RigidBodyModel for Fossen {
    fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    fn mass_matrix_inv(&self) -> &Matrix6<f64> {
        &self.m_inv
    }

    /// The peer's forces with the actual positions saturated at the peer's limits; the
    /// propeller's advance speed is V_a = (1 − w)·U_r (speed through the water; the peer uses
    /// the speed over ground, the same without current).
    fn generalized_force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        actuators: &Actuators,
    ) -> Vector6<f64> {
        let sat = self.saturate(&[actuators.delta_r, actuators.delta_s, actuators.n]);
        let u_r = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]) + sq(nu_r[2]));
        self.force(attitude, nu_r, sat, u_r)
    }

    fn actuators(&self) -> &ActuatorSet {
        &self.actuators
    }

    /// Net propeller thrust (1 − t)·X_prop \[N\] at advance speed (1 − w)·|u|.
    fn thrust(&self, u: f64, a: &Actuators) -> f64 {
        let p = &self.params;
        let n = peer_saturate(a.n, p.n_max);
        let (x, _) = self.propeller(n, p.advance_speed_factor * libm::fabs(u));
        (1.0 - p.thrust_deduction) * x
    }

    /// M_uuδs = ½ρ·A_s·C_L,δs·x_s [kg/rad] (pitch moment −x_s·Z_s with U_rv ≈ u): −3.82 for
    /// the peer's REMUS 100, so δs > 0 pitches nose down.
    fn m_uu_delta_s(&self) -> f64 {
        let p = &self.params;
        0.5 * p.rho * p.stern_plane_area * p.cl_stern_plane * p.x_stern_plane
    }

    fn n_uu_delta_r(&self) -> f64 {
        // N = x_rudder·Y_r with Y_r = −½ρU²·A·C_L·δr (the force above).
        let p = &self.params;
        -0.5 * p.rho * p.rudder_area * p.cl_rudder * p.x_rudder
    }
}
