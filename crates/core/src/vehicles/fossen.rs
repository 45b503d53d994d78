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

use super::{ParamError, RigidBodyModel};
use crate::actuators::{ActuatorParams, ActuatorSet};
use crate::math::{EulerTrig, coriolis_force, deg2rad, eta_dot_with, sign, skew, symmetric_part};
use crate::state::Actuators;
use nalgebra::{Matrix6, Vector3, Vector6};

/// Most strips of the cross-flow integral a vehicle file may ask for.
pub const MAX_CROSSFLOW_STRIPS: u32 = 1000;

/// Everything the peer's `remus100` is. Field names are the TOML keys of
/// `vehicles/remus100-fossen.toml`; the defaults ([`FossenParams::remus100`]) are the peer's
/// literals. Body axes x forward, y starboard, z down; origin CO = centre of buoyancy.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct FossenParams {
    /// Hull length L \[m\]; the spheroid's major semi-axis is a = L/2. PVS `self.L = 1.6`.
    pub length: f64,
    /// Hull diameter D \[m\]; the minor semi-axis is b = D/2. PVS `self.diam = 0.19`.
    pub diameter: f64,
    /// Water density ρ [kg/m³]. PVS `self.rho = 1026` (the same literal is hard-coded inside
    /// `gnc.forceLiftDrag` and `gnc.crossFlowDrag`; here one value serves all three).
    pub rho: f64,
    /// Acceleration of gravity g [m/s²]; W = m·g. PVS `g = 9.81`.
    pub gravity: f64,
    /// Centre of gravity w.r.t. the CO, r_bg \[m\]. PVS `self.r_bg = [0, 0, 0.02]`.
    pub r_bg: [f64; 3],
    /// Centre of buoyancy w.r.t. the CO, r_bb \[m\]. PVS `self.r_bb = [0, 0, 0]`.
    pub r_bb: [f64; 3],
    /// Hull drag coefficient C_d on the frontal area π·b² [-]; the lift/drag model's parasitic
    /// drag is CD_0 = C_d·π·b²/S. PVS `Cd = 0.42`, from B. Allen, W. S. Vorus, T. Prestero,
    /// "Propulsion system performance enhancements on REMUS AUVs", OCEANS 2000.
    pub cd_hull: f64,
    /// Lift/drag reference area as a fraction of the rectangle L·D: S = k·L·D [-].
    /// PVS `self.S = 0.7 * self.L * self.diam` ("70% of rectangle L * diam").
    pub lift_area_factor: f64,
    /// Oswald efficiency e of the hull "wing" in CD = CD_0 + CL²/(π·e·AR) [-].
    /// PVS `gnc.forceLiftDrag` → `coeffLiftDrag`: `e = 0.7`.
    pub oswald_efficiency: f64,
    /// Stall blending σ ∈ [0, 1] of `coeffLiftDrag`: CL = (1−σ)·CL_α·α + σ·2·sign(α)·sin²α·cosα
    /// [-]. PVS `forceLiftDrag` passes `sigma = 0` (linear lift).
    pub lift_stall_blend: f64,
    /// Added roll inertia as a fraction of I_x: A_44 = r44·I_x [-]. PVS `r44 = 0.3`.
    pub r44: f64,
    /// Number of strips n of the cross-flow integral; the peer evaluates n + 1 points from
    /// x = −L/2 to +L/2, each with weight dx = L/n. PVS `gnc.crossFlowDrag`: `n = 20`.
    pub crossflow_strips: u32,
    /// Rudder area A_r \[m²\]. PVS `self.A_r = 2 * S_fin` with `S_fin = 0.00665`.
    pub rudder_area: f64,
    /// Stern-plane area A_s \[m²\]. PVS `self.A_s = 2 * S_fin` with `S_fin = 0.00665`.
    pub stern_plane_area: f64,
    /// Rudder lift coefficient C_L,δr [1/rad]. PVS `self.CL_delta_r = 0.5`.
    pub cl_rudder: f64,
    /// Stern-plane lift coefficient C_L,δs [1/rad]. PVS `self.CL_delta_s = 0.7`.
    pub cl_stern_plane: f64,
    /// Rudder x-position x_r \[m\]. PVS `self.x_r = -a` = −L/2.
    pub x_rudder: f64,
    /// Stern-plane x-position x_s \[m\]. PVS `self.x_s = -a` = −L/2.
    pub x_stern_plane: f64,
    /// Propeller diameter D_prop \[m\]. PVS `D_prop = 0.14` ("5.5 inches").
    pub propeller_diameter: f64,
    /// Thrust deduction number t: the hull feels (1 − t)·X_prop [-]. PVS `t_prop = 0.1`.
    pub thrust_deduction: f64,
    /// Advance-speed factor (1 − w) with wake fraction w: V_a = (1 − w)·U [-].
    /// PVS `Va = 0.944 * U` (Allen et al. 2000).
    pub advance_speed_factor: f64,
    /// Largest advance number of the linear K_T, K_Q fit, J_a,max [-].
    /// PVS `Ja_max = 0.6632` (= 0.944·2.5/(0.14·1525/60)).
    pub ja_max: f64,
    /// Thrust coefficient at J_a = 0, K_T(0) [-]. PVS `KT_0 = 0.4566` (MSS
    /// `wageningen(0,1,0.718,3)`: 3 blades, blade-area ratio 0.718, P/D = 1).
    pub kt_0: f64,
    /// Torque coefficient at J_a = 0, K_Q(0) [-]. PVS `KQ_0 = 0.0700`.
    pub kq_0: f64,
    /// Thrust coefficient at J_a,max [-]. PVS `KT_max = 0.1798` (MSS `wageningen(0.6632,1,0.718,3)`).
    pub kt_max: f64,
    /// Torque coefficient at J_a,max [-]. PVS `KQ_max = 0.0312`.
    pub kq_max: f64,
    /// Divisor of the propeller roll torque: K = K_prop / this [-]. PVS `K_prop / 10`
    /// ("scaled down by a factor of 10 to match exp. results").
    pub roll_torque_divisor: f64,
    /// Linear damping time constant in surge T_surge \[s\]: D11 = M11/T_surge. PVS `T_surge = 20`.
    pub t_surge: f64,
    /// Linear damping time constant in sway T_sway \[s\]: D22 = M22/T_sway. PVS `T_sway = 20`.
    pub t_sway: f64,
    /// Linear damping time constant in heave T_heave \[s\]: D33 = M33/T_heave.
    /// PVS `T_heave = T_sway` ("equal for a cylinder-shaped AUV").
    pub t_heave: f64,
    /// Linear damping time constant in yaw T_yaw \[s\]: D66 = M66/T_yaw. PVS `T_yaw = 1`.
    pub t_yaw: f64,
    /// Relative damping ratio in roll ζ_p: D44 = M44·2·ζ_p·ω_roll [-]. PVS `zeta_roll = 0.3`.
    pub zeta_roll: f64,
    /// Relative damping ratio in pitch ζ_q: D55 = M55·2·ζ_q·ω_pitch [-]. PVS `zeta_pitch = 0.8`.
    pub zeta_pitch: f64,
    /// Fade rate k of the surge and sway linear damping: D11, D22 × exp(−k·U_r) [s/m].
    /// PVS `math.exp(-3*U_r)` ("vanish at high speed where quadratic drag and lift dominate").
    pub damping_fade_rate: f64,
    /// Rudder amplitude limit on the *actual* rudder angle \[deg\]. PVS `deltaMax_r = 15 * D2R`.
    pub rudder_limit_deg: f64,
    /// Stern-plane amplitude limit on the actual angle \[deg\]. PVS `deltaMax_s = 15 * D2R`.
    pub stern_plane_limit_deg: f64,
    /// Propeller speed limit on the actual speed \[rpm\]. PVS `nMax = 1525`.
    pub n_max: f64,
    /// Rudder and stern-plane first-order lag time constant \[s\]. PVS `T_delta = 0.1`.
    pub fin_time_constant: f64,
    /// Propeller first-order lag time constant \[s\]. PVS `T_n = 1.0`.
    pub propeller_time_constant: f64,
}

impl FossenParams {
    /// The peer's REMUS 100, literal for literal.
    pub fn remus100() -> Self {
        Self {
            length: 1.6,
            diameter: 0.19,
            rho: 1026.0,
            gravity: 9.81,
            r_bg: [0.0, 0.0, 0.02],
            r_bb: [0.0, 0.0, 0.0],
            cd_hull: 0.42,
            lift_area_factor: 0.7,
            oswald_efficiency: 0.7,
            lift_stall_blend: 0.0,
            r44: 0.3,
            crossflow_strips: 20,
            rudder_area: 2.0 * 0.00665,
            stern_plane_area: 2.0 * 0.00665,
            cl_rudder: 0.5,
            cl_stern_plane: 0.7,
            x_rudder: -0.8,
            x_stern_plane: -0.8,
            propeller_diameter: 0.14,
            thrust_deduction: 0.1,
            advance_speed_factor: 0.944,
            ja_max: 0.6632,
            kt_0: 0.4566,
            kq_0: 0.0700,
            kt_max: 0.1798,
            kq_max: 0.0312,
            roll_torque_divisor: 10.0,
            t_surge: 20.0,
            t_sway: 20.0,
            t_heave: 20.0,
            t_yaw: 1.0,
            zeta_roll: 0.3,
            zeta_pitch: 0.8,
            damping_fade_rate: 3.0,
            rudder_limit_deg: 15.0,
            stern_plane_limit_deg: 15.0,
            n_max: 1525.0,
            fin_time_constant: 0.1,
            propeller_time_constant: 1.0,
        }
    }
}

/// A constant horizontal current as the peer specifies it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FossenCurrent {
    /// Current speed V_c [m/s].
    pub speed: f64,
    /// Direction β_c \[rad\] the current flows *towards*, clockwise from north (PVS `beta_c`,
    /// given in degrees to its constructor and stored in radians).
    pub direction: f64,
}

impl FossenCurrent {
    /// The same current as an NED vector [V_c·cos β_c, V_c·sin β_c, 0] [m/s], for
    /// [`crate::environment::Environment::current_ned`].
    pub fn ned(&self) -> Vector3<f64> {
        Vector3::new(
            self.speed * libm::cos(self.direction),
            self.speed * libm::sin(self.direction),
            0.0,
        )
    }
}

/// The digitized Hoerner curve of the 2-D cross-flow drag coefficient C_D versus B/(2T), as
/// tabulated in PVS `gnc.Hoerner` (S. F. Hoerner, *Fluid-Dynamic Drag*, 1965).
const HOERNER_B_2T: [f64; 20] = [
    0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336, 0.9880, 1.3081,
    1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
];
/// C_D values of [`HOERNER_B_2T`] (PVS `gnc.Hoerner`, `DATA2`).
const HOERNER_CD: [f64; 20] = [
    1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796, 0.8284, 0.7599,
    0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
];

/// 2-D cross-flow drag coefficient of a section of beam `b` and draft `t` from the Hoerner
/// curve, by linear interpolation with constant extrapolation (numpy `interp`, as PVS).
pub fn hoerner(b: f64, t: f64) -> f64 {
    let x = b / (2.0 * t);
    let (xp, fp) = (&HOERNER_B_2T, &HOERNER_CD);
    if !x.is_finite() {
        return f64::NAN;
    }
    if x <= xp[0] {
        return fp[0];
    }
    if x >= xp[xp.len() - 1] {
        return fp[fp.len() - 1];
    }
    let mut j = 0;
    while xp[j + 1] <= x {
        j += 1;
    }
    if xp[j] == x {
        return fp[j];
    }
    // numpy: slope·(x − x_j) + y_j with slope = (y_{j+1} − y_j)/(x_{j+1} − x_j).
    let slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    slope * (x - xp[j]) + fp[j]
}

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
    /// ρ·D_prop⁴ and ρ·D_prop⁵ of the propeller law [kg/m, kg] (the peer's `rho * D_prop**4`
    /// evaluated once: a `pow` per step was a fifth of the step's cost).
    rho_d4: f64,
    rho_d5: f64,
    /// Linear damping D before the exp(−k·U_r) fade of D11 and D22.
    d_lin: [f64; 6],
    /// Lift/drag reference area S = k·L·D [m²].
    s_lift: f64,
    /// Parasitic drag CD_0 = C_d·π·b²/S [-].
    cd_0: f64,
    /// 2-D cross-flow drag coefficient C_D = Hoerner(D, D) [-].
    cd_2d: f64,
    /// Rudder and stern-plane limits [rad].
    delta_r_max: f64,
    delta_s_max: f64,
}

impl Fossen {
    /// Validate `params` and build the model: M_RB = Hᵀ(r_bg)·diag(m, m, m, I_x, I_y, I_z)·H(r_bg),
    /// M_A from Lamb's k-factors, M = M_RB + M_A (checked symmetric positive definite) and M⁻¹.
    pub fn new(params: FossenParams) -> Result<Self, ParamError> {
        let p = params;
        ParamError::positive("length", p.length)?;
        ParamError::positive("diameter", p.diameter)?;
        if p.diameter >= p.length {
            return Err(ParamError {
                name: "diameter",
                value: p.diameter,
                requirement: "smaller than length (a prolate spheroid)",
            });
        }
        for (name, v) in [
            ("rho", p.rho),
            ("gravity", p.gravity),
            ("cd_hull", p.cd_hull),
            ("lift_area_factor", p.lift_area_factor),
            ("oswald_efficiency", p.oswald_efficiency),
            ("propeller_diameter", p.propeller_diameter),
            ("ja_max", p.ja_max),
            ("roll_torque_divisor", p.roll_torque_divisor),
            ("t_surge", p.t_surge),
            ("t_sway", p.t_sway),
            ("t_heave", p.t_heave),
            ("t_yaw", p.t_yaw),
            ("rudder_limit_deg", p.rudder_limit_deg),
            ("stern_plane_limit_deg", p.stern_plane_limit_deg),
            ("n_max", p.n_max),
            ("fin_time_constant", p.fin_time_constant),
            ("propeller_time_constant", p.propeller_time_constant),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("r44", p.r44),
            ("rudder_area", p.rudder_area),
            ("stern_plane_area", p.stern_plane_area),
            ("zeta_roll", p.zeta_roll),
            ("zeta_pitch", p.zeta_pitch),
            ("damping_fade_rate", p.damping_fade_rate),
            ("advance_speed_factor", p.advance_speed_factor),
        ] {
            ParamError::non_negative(name, v)?;
        }
        for (name, v) in [
            ("r_bg[0]", p.r_bg[0]),
            ("r_bg[1]", p.r_bg[1]),
            ("r_bg[2]", p.r_bg[2]),
            ("r_bb[0]", p.r_bb[0]),
            ("r_bb[1]", p.r_bb[1]),
            ("r_bb[2]", p.r_bb[2]),
            ("cl_rudder", p.cl_rudder),
            ("cl_stern_plane", p.cl_stern_plane),
            ("x_rudder", p.x_rudder),
            ("x_stern_plane", p.x_stern_plane),
            ("kt_0", p.kt_0),
            ("kq_0", p.kq_0),
            ("kt_max", p.kt_max),
            ("kq_max", p.kq_max),
        ] {
            ParamError::finite(name, v)?;
        }
        if !(p.lift_stall_blend.is_finite() && (0.0..=1.0).contains(&p.lift_stall_blend)) {
            return Err(ParamError {
                name: "lift_stall_blend",
                value: p.lift_stall_blend,
                requirement: "in [0, 1]",
            });
        }
        if !(p.thrust_deduction.is_finite() && (0.0..1.0).contains(&p.thrust_deduction)) {
            return Err(ParamError {
                name: "thrust_deduction",
                value: p.thrust_deduction,
                requirement: "in [0, 1)",
            });
        }
        // Bounded above too: the integral is evaluated four times per RK4 step, and 2³² strips
        // would never finish a step (issue 14 item 8).
        if !(1..=MAX_CROSSFLOW_STRIPS).contains(&p.crossflow_strips) {
            return Err(ParamError {
                name: "crossflow_strips",
                value: f64::from(p.crossflow_strips),
                requirement: "in [1, 1000]",
            });
        }
        // CG not above the CB, so the roll and pitch natural frequencies are real.
        let gm = ParamError::non_negative("r_bg[2] - r_bb[2]", p.r_bg[2] - p.r_bb[2])?;

        // Hull (PVS `__init__`, Fossen 2021 sec. 8.4.2), in the peer's order of operations.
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

        // Lamb's k-factors of a prolate spheroid (Fossen 2021, sec. 8.4.2; PVS `__init__`).
        let e = libm::sqrt(1.0 - sq(b / a));
        let log_e = libm::log((1.0 + e) / (1.0 - e));
        let alpha_0 = (2.0 * (1.0 - sq(e)) / libm::pow(e, 3.0)) * (0.5 * log_e - e);
        let beta_0 = 1.0 / sq(e) - (1.0 - sq(e)) / (2.0 * libm::pow(e, 3.0)) * log_e;
        let k1 = alpha_0 / (2.0 - alpha_0);
        let k2 = beta_0 / (2.0 - beta_0);
        let k_prime = libm::pow(e, 4.0) * (beta_0 - alpha_0)
            / ((2.0 - sq(e)) * (2.0 * sq(e) - (2.0 - sq(e)) * (beta_0 - alpha_0)));
        let m_a = Matrix6::from_diagonal(&Vector6::new(
            mass * k1,
            mass * k2,
            mass * k2,
            p.r44 * ix,
            k_prime * iy,
            k_prime * iy,
        ));
        let m = m_rb + m_a;
        let m_inv = validated_inverse(&m)?;

        // Natural frequencies and linear damping (PVS `__init__` and `dynamics`).
        let w_roll = libm::sqrt(weight * gm / m[(3, 3)]);
        let w_pitch = libm::sqrt(weight * gm / m[(4, 4)]);
        let d_lin = [
            m[(0, 0)] / p.t_surge,
            m[(1, 1)] / p.t_sway,
            m[(2, 2)] / p.t_heave,
            m[(3, 3)] * 2.0 * p.zeta_roll * w_roll,
            m[(4, 4)] * 2.0 * p.zeta_pitch * w_pitch,
            m[(5, 5)] / p.t_yaw,
        ];
        let cd_2d = hoerner(p.diameter, p.diameter);
        let delta_r_max = deg2rad(p.rudder_limit_deg);
        let delta_s_max = deg2rad(p.stern_plane_limit_deg);
        let fin = |limit| ActuatorParams {
            limit,
            rate_limit: None,
            time_constant: Some(p.fin_time_constant),
        };
        let actuators = ActuatorSet {
            stern_plane: fin(delta_s_max),
            rudder: fin(delta_r_max),
            propeller: ActuatorParams {
                limit: p.n_max,
                rate_limit: None,
                time_constant: Some(p.propeller_time_constant),
            },
        };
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
            rho_d4: p.rho * libm::pow(p.propeller_diameter, 4.0),
            rho_d5: p.rho * libm::pow(p.propeller_diameter, 5.0),
            d_lin,
            s_lift,
            cd_0,
            cd_2d,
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

    /// Propeller force X_prop \[N\] and torque K_prop [N·m] (before the thrust deduction and the
    /// torque divisor) at propeller speed `n` \[rpm\] and advance speed V_a [m/s] (PVS `dynamics`):
    /// for n > 0, X = ρD⁴(K_T0·|n|n + (K_Tmax − K_T0)/J_max·(V_a/D)·|n|) with n in rps, and K
    /// alike with ρD⁵ and K_Q; else (reverse, braking) X = ρD⁴K_T0·|n|n and K = ρD⁵K_Q0·|n|n.
    pub fn propeller(&self, n: f64, v_a: f64) -> (f64, f64) {
        let p = &self.params;
        let d = p.propeller_diameter;
        let n_rps = n / 60.0;
        let an = libm::fabs(n_rps);
        if n_rps > 0.0 {
            let x = self.rho_d4
                * (p.kt_0 * an * n_rps + (p.kt_max - p.kt_0) / p.ja_max * (v_a / d) * an);
            let k = self.rho_d5
                * (p.kq_0 * an * n_rps + (p.kq_max - p.kq_0) / p.ja_max * (v_a / d) * an);
            (x, k)
        } else {
            (
                self.rho_d4 * p.kt_0 * an * n_rps,
                self.rho_d5 * p.kq_0 * an * n_rps,
            )
        }
    }

    /// Hull lift and drag (PVS `gnc.forceLiftDrag(D, S, CD_0, α, U_r)`, after Beard & McLain
    /// 2012): AR = b²/S, CL_α = π·AR/(1 + √(1 + (AR/2)²)), CL = CL_α·α,
    /// CD = CD_0 + CL²/(π·e·AR), forces ½ρU_r²·S·(CD, CL) rotated from flow to body axes by α.
    pub fn lift_drag(&self, alpha: f64, u_r: f64) -> Vector6<f64> {
        let p = &self.params;
        let b = p.diameter;
        let s = self.s_lift;
        let ar = sq(b) / s;
        let cl_alpha = core::f64::consts::PI * ar / (1.0 + libm::sqrt(1.0 + sq(ar / 2.0)));
        let cl_lin = cl_alpha * alpha;
        let cd = self.cd_0 + sq(cl_lin) / (core::f64::consts::PI * p.oswald_efficiency * ar);
        let sigma = p.lift_stall_blend;
        let (sa, ca) = libm::sincos(alpha);
        let cl = (1.0 - sigma) * cl_lin + sigma * 2.0 * sign(alpha) * sq(sa) * ca;
        let f_drag = 1.0 / 2.0 * p.rho * sq(u_r) * s * cd;
        let f_lift = 1.0 / 2.0 * p.rho * sq(u_r) * s * cl;
        Vector6::new(
            ca * (-f_drag) - sa * (-f_lift),
            0.0,
            sa * (-f_drag) + ca * (-f_lift),
            0.0,
            0.0,
            0.0,
        )
    }

    /// Strip-theory cross-flow drag in sway and yaw (PVS `gnc.crossFlowDrag(L, D, D, ν_r)`):
    /// Y = −Σ ½ρ·T·C_D·|v_r + x·r|(v_r + x·r)·dx and N = −Σ ½ρ·T·C_D·x·|…|(…)·dx over the
    /// n + 1 points x = −L/2, −L/2 + dx, …, +L/2 with dx = L/n and T = D.
    pub fn cross_flow(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let p = &self.params;
        let t = p.diameter;
        let n = p.crossflow_strips;
        let dx = p.length / f64::from(n);
        let (v_r, r) = (nu_r[1], nu_r[5]);
        let mut yh = 0.0;
        let mut nh = 0.0;
        let mut x_l = -p.length / 2.0;
        for _ in 0..=n {
            let vx = v_r + x_l * r;
            let ucf = libm::fabs(vx) * vx;
            yh -= 0.5 * p.rho * t * self.cd_2d * ucf * dx;
            nh -= 0.5 * p.rho * t * self.cd_2d * x_l * ucf * dx;
            x_l += dx;
        }
        Vector6::new(0.0, yh, 0.0, 0.0, 0.0, nh)
    }

    /// Restoring forces g(η) about the CO (PVS `gnc.gvect(W, B, θ, φ, r_bg, r_bb)`, Fossen
    /// 2021 eq. 4.6); enters as −g(η).
    pub fn restoring(&self, attitude: &EulerTrig) -> Vector6<f64> {
        let p = &self.params;
        let (w, b) = (self.weight, self.weight);
        let (sth, cth) = (attitude.sth, attitude.cth);
        let (sphi, cphi) = (attitude.sphi, attitude.cphi);
        let (rg, rb) = (p.r_bg, p.r_bb);
        Vector6::new(
            (w - b) * sth,
            -(w - b) * cth * sphi,
            -(w - b) * cth * cphi,
            -(rg[1] * w - rb[1] * b) * cth * cphi + (rg[2] * w - rb[2] * b) * cth * sphi,
            (rg[2] * w - rb[2] * b) * sth + (rg[0] * w - rb[0] * b) * cth * cphi,
            -(rg[0] * w - rb[0] * b) * cth * sphi - (rg[1] * w - rb[1] * b) * sth,
        )
    }

    /// f = τ + τ_liftdrag + τ_crossflow − (C + D)·ν_r − g(η) for *already saturated* actuator
    /// positions `[δr, δs, n]`, with propeller advance speed V_a = (1 − w)·`speed` [m/s].
    /// Summation order as in PVS `dynamics`.
    fn force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        sat: [f64; 3],
        speed: f64,
    ) -> Vector6<f64> {
        let p = &self.params;
        let [delta_r, delta_s, n] = sat;
        let alpha = libm::atan2(nu_r[2], nu_r[0]);
        let u_r = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]) + sq(nu_r[2]));

        let (x_prop, k_prop) = self.propeller(n, p.advance_speed_factor * speed);

        let coriolis =
            coriolis_force(&self.m_rb_sym, nu_r) + self.added_mass_coriolis_without_munk(nu_r);

        // Linear damping; surge and sway fade out with exp(−k·U_r).
        let fade = libm::exp(-p.damping_fade_rate * u_r);
        let mut damping = Vector6::from_fn(|i, _| self.d_lin[i] * nu_r[i]);
        damping[0] *= fade;
        damping[1] *= fade;

        let tau_liftdrag = self.lift_drag(alpha, u_r);
        let tau_crossflow = self.cross_flow(nu_r);
        let g = self.restoring(attitude);

        // Fins: ½ρU²·A·C_L·δ at x = −L/2, with the horizontal (rudder) and vertical (stern
        // plane) relative speeds; drag −½ρU²·A·C_L·δ².
        let u_rh = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]));
        let u_rv = libm::sqrt(sq(nu_r[0]) + sq(nu_r[2]));
        let x_r = -0.5 * p.rho * sq(u_rh) * p.rudder_area * p.cl_rudder * sq(delta_r);
        let x_s = -0.5 * p.rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * sq(delta_s);
        let y_r = -0.5 * p.rho * sq(u_rh) * p.rudder_area * p.cl_rudder * delta_r;
        let z_s = -0.5 * p.rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * delta_s;

        let tau = Vector6::new(
            (1.0 - p.thrust_deduction) * x_prop + x_r + x_s,
            y_r,
            z_s,
            k_prop / p.roll_torque_divisor,
            -p.x_stern_plane * z_s,
            p.x_rudder * y_r,
        );
        tau + tau_liftdrag + tau_crossflow - (coriolis + damping) - g
    }

    /// C_A(ν_r)ν_r of the diagonal M_A with the Munk cross terms of C_A in (5,1), (1,5), (5,3),
    /// (3,5), (6,1), (1,6), (6,2), (2,6) (1-based) zeroed, as PVS does, written out: with
    /// a₁ = M_A,11·v₁ and a₂ = M_A,22·v₂ the remaining entries of
    /// C_A = [0, −S(a₁); −S(a₁), −S(a₂)] give
    /// [0, −a₁z·p, a₁y·p, a₁z·v − a₁y·w + a₂z·q − a₂y·r, −a₂z·p + a₂x·r, a₂y·p − a₂x·q].
    pub fn added_mass_coriolis_without_munk(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let a = self.m_a_diag.component_mul(nu_r);
        let (a1y, a1z) = (a[1], a[2]);
        let (a2x, a2y, a2z) = (a[3], a[4], a[5]);
        let (v, w, p, q, r) = (nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
        Vector6::new(
            0.0,
            -a1z * p,
            a1y * p,
            a1z * v - a1y * w + a2z * q - a2y * r,
            -a2z * p + a2x * r,
            a2y * p - a2x * q,
        )
    }

    /// The peer's current in body axes at heading ψ: ν_c = [V_c·cos(β_c − ψ), V_c·sin(β_c − ψ),
    /// 0, 0, 0, 0] and its rate Dν_c = [r·v_c, −r·u_c, 0, 0, 0, 0] (PVS `dynamics`).
    pub fn peer_current(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        current: &FossenCurrent,
    ) -> (Vector6<f64>, Vector6<f64>) {
        let u_c = current.speed * libm::cos(current.direction - eta[5]);
        let v_c = current.speed * libm::sin(current.direction - eta[5]);
        (
            Vector6::new(u_c, v_c, 0.0, 0.0, 0.0, 0.0),
            Vector6::new(nu[5] * v_c, -nu[5] * u_c, 0.0, 0.0, 0.0, 0.0),
        )
    }

    /// The peer's continuous ν̇ [m/s², rad/s²] at (η, ν) with actuator state `u_actual`
    /// `[δr, δs, n]` (saturated here first, as PVS does) in a current `current`:
    /// ν̇ = Dν_c + M⁻¹·f(η, ν − ν_c, δ_sat) with the propeller's advance speed from the speed
    /// over ground U = |ν[0..3]|.
    pub fn peer_nu_dot(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        u_actual: &[f64; 3],
        current: &FossenCurrent,
    ) -> Vector6<f64> {
        self.peer_nu_dot_at(&EulerTrig::of(eta), eta, nu, u_actual, current)
    }

    /// [`Self::peer_nu_dot`] with the attitude's trigonometry already computed.
    fn peer_nu_dot_at(
        &self,
        attitude: &EulerTrig,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        u_actual: &[f64; 3],
        current: &FossenCurrent,
    ) -> Vector6<f64> {
        let (nu_c, dnu_c) = self.peer_current(eta, nu, current);
        let nu_r = nu - nu_c;
        let speed = libm::sqrt(sq(nu[0]) + sq(nu[1]) + sq(nu[2]));
        let f = self.force(attitude, &nu_r, self.saturate(u_actual), speed);
        dnu_c + self.m_inv * f
    }

    /// One step of PVS `remus100.dynamics(eta, nu, u_actual, u_control, h)`:
    /// 1. the actual actuator state `[δr, δs, n]` is saturated at the limits;
    /// 2. ν̇ from the saturated state ([`Self::peer_nu_dot`]);
    /// 3. forward Euler: ν ← ν + h·ν̇; δ ← δ_sat + h·(δ_c − δ_sat)/T_δ; n ← n_sat + h·(n_c − n_sat)/T_n.
    ///
    /// 4. the peer's main loop then moves η with the updated ν ([`peer_attitude_euler`]).
    ///
    /// Returns (η_{k+1}, ν_{k+1}, u_actual_{k+1}); the returned actuator state is not
    /// re-saturated. `u_control` is `[δr_c, δs_c, n_c]` (rad, rad, rpm). Steps 2 and 4 share
    /// the trigonometry of η_k.
    pub fn peer_step(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        u_actual: &[f64; 3],
        u_control: &[f64; 3],
        current: &FossenCurrent,
        h: f64,
    ) -> (Vector6<f64>, Vector6<f64>, [f64; 3]) {
        let p = &self.params;
        let attitude = EulerTrig::of(eta);
        let sat = self.saturate(u_actual);
        let nu_dot = self.peer_nu_dot_at(&attitude, eta, nu, &sat, current);
        let nu_next = nu + nu_dot * h;
        let eta_next = peer_attitude_euler(&attitude, eta, &nu_next, h);
        let dr_dot = (u_control[0] - sat[0]) / p.fin_time_constant;
        let ds_dot = (u_control[1] - sat[1]) / p.fin_time_constant;
        let n_dot = (u_control[2] - sat[2]) / p.propeller_time_constant;
        (
            eta_next,
            nu_next,
            [sat[0] + h * dr_dot, sat[1] + h * ds_dot, sat[2] + h * n_dot],
        )
    }
}

/// PVS `gnc.attitudeEuler(eta, nu, h)`: η_{k+1} = η_k + h·J(η_k)·ν with J = blockdiag(R_zyx,
/// T_zyx). Called with the already-updated ν_{k+1}, this makes the peer's kinematics
/// semi-implicit (symplectic) Euler. `attitude` is the trigonometry of η_k.
pub fn peer_attitude_euler(
    attitude: &EulerTrig,
    eta: &Vector6<f64>,
    nu: &Vector6<f64>,
    h: f64,
) -> Vector6<f64> {
    let d = eta_dot_with(attitude, nu);
    let mut next = *eta;
    for i in 0..6 {
        next[i] = eta[i] + h * d[i];
    }
    next
}

/// M⁻¹ after checking M symmetric (to 1e-9 relative) and positive definite (Cholesky).
fn validated_inverse(m: &Matrix6<f64>) -> Result<Matrix6<f64>, ParamError> {
    let asym = (m - m.transpose()).abs().max();
    if asym.is_nan() || asym > 1e-9 * m.abs().max() {
        return Err(ParamError {
            name: "mass matrix (M_RB + M_A)",
            value: asym,
            requirement: "symmetric",
        });
    }
    if m.cholesky().is_none() {
        return Err(ParamError {
            name: "mass matrix (M_RB + M_A)",
            value: m.determinant(),
            requirement: "positive definite (check the hull dimensions and r44)",
        });
    }
    m.try_inverse().ok_or(ParamError {
        name: "mass matrix (M_RB + M_A)",
        value: m.determinant(),
        requirement: "invertible",
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn remus() -> Fossen {
        Fossen::new(FossenParams::remus100()).unwrap()
    }

    #[test]
    fn coriolis_without_munk_equals_the_peers_matrix_form() {
        // The peer builds C_RB and C_A as matrices (m2c), zeroes eight entries of C_A and
        // multiplies; the written-out form must agree to round-off.
        let v = remus();
        let nu = Vector6::new(1.4, 0.12, -0.09, 0.03, -0.05, 0.07);
        let mut c_a = crate::math::m2c(v.m_a(), &nu);
        for (i, j) in [
            (4, 0),
            (0, 4),
            (4, 2),
            (2, 4),
            (5, 0),
            (0, 5),
            (5, 1),
            (1, 5),
        ] {
            c_a[(i, j)] = 0.0;
        }
        let matrix = (crate::math::m2c(v.m_rb(), &nu) + c_a) * nu;
        let direct = coriolis_force(&v.m_rb_sym, &nu) + v.added_mass_coriolis_without_munk(&nu);
        assert!(
            (direct - matrix).abs().max() < 1e-13 * matrix.abs().max(),
            "{direct} vs {matrix}"
        );
    }

    #[test]
    fn mass_matrix_is_the_peers() {
        let v = remus();
        // m = 4/3·π·1026·0.8·0.095² = 31.0 kg (the peer's docstring says 31.9 kg: MSS's value).
        assert!((v.mass() - 31.0).abs() < 0.05, "m = {}", v.mass());
        let m = v.mass_matrix();
        assert!((m - m.transpose()).abs().max() == 0.0);
        assert!((m * v.mass_matrix_inv() - Matrix6::identity()).abs().max() < 1e-12);
        // CG 2 cm below the CO couples surge–pitch and sway–roll.
        assert!((m[(0, 4)] - 0.02 * v.mass()).abs() < 1e-12);
        assert!((m[(1, 3)] + 0.02 * v.mass()).abs() < 1e-12);
    }

    #[test]
    fn hoerner_interpolates_like_numpy() {
        // B/2T = 0.5 lies between 0.4933 (1.2108) and 0.5585 (1.0836).
        let cd = hoerner(0.19, 0.19);
        let expect = 1.2108 + (1.0836 - 1.2108) / (0.5585 - 0.4933) * (0.5 - 0.4933);
        assert!((cd - expect).abs() < 1e-15);
        assert_eq!(hoerner(0.1, 10.0), 1.9661);
        assert_eq!(hoerner(10.0, 1.0), 0.5593);
    }

    #[test]
    fn stern_plane_sign_is_nose_down() {
        let v = remus();
        let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
        let eta = Vector6::zeros();
        let f0 = v.generalized_force(&EulerTrig::of(&eta), &nu, &Actuators::default());
        let a = Actuators {
            delta_s: 0.1,
            ..Actuators::default()
        };
        let f1 = v.generalized_force(&EulerTrig::of(&eta), &nu, &a);
        assert!(f1[4] - f0[4] < 0.0, "δs > 0 must give a nose-down moment");
        assert!(v.m_uu_delta_s() < 0.0);
    }

    #[test]
    fn saturation_is_applied_before_forces() {
        let v = remus();
        let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
        let eta = Vector6::zeros();
        let lim = deg2rad(15.0);
        let at = |d| {
            v.generalized_force(
                &EulerTrig::of(&eta),
                &nu,
                &Actuators {
                    delta_s: d,
                    delta_r: d,
                    n: 3000.0,
                },
            )
        };
        assert_eq!(at(lim), at(0.5));
    }

    #[test]
    fn bad_params_are_refused() {
        let mut p = FossenParams::remus100();
        p.diameter = 2.0;
        assert_eq!(Fossen::new(p).unwrap_err().name, "diameter");
        let mut p = FossenParams::remus100();
        p.t_yaw = f64::NAN;
        assert_eq!(Fossen::new(p).unwrap_err().name, "t_yaw");
        let mut p = FossenParams::remus100();
        p.r_bg[2] = -0.1;
        assert_eq!(Fossen::new(p).unwrap_err().name, "r_bg[2] - r_bb[2]");
        // Issue 14 item 8: 2³² − 1 strips hung the run; the range is [1, 1000].
        for strips in [0, MAX_CROSSFLOW_STRIPS + 1, u32::MAX] {
            let mut p = FossenParams::remus100();
            p.crossflow_strips = strips;
            assert_eq!(Fossen::new(p).unwrap_err().name, "crossflow_strips");
        }
        let mut p = FossenParams::remus100();
        p.crossflow_strips = MAX_CROSSFLOW_STRIPS;
        assert!(Fossen::new(p).is_ok());
    }

    #[test]
    fn current_vector_agrees_with_peer_rotation_at_level_attitude() {
        let v = remus();
        let c = FossenCurrent {
            speed: 0.5,
            direction: deg2rad(170.0),
        };
        let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.7);
        let (nu_c, _) = v.peer_current(&eta, &Vector6::zeros(), &c);
        let ours = super::super::current_in_body(&EulerTrig::of(&eta), &c.ned());
        assert!((nu_c - ours).abs().max() < 1e-15);
    }
}
