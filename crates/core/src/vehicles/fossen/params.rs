//! The peer's REMUS 100 parameters (`FossenParams`, the TOML keys of a `model = "fossen"`
//! vehicle file) and its constant current.

use super::*;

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
    /// Every number finite and in range; the error names the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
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
        p.validate_shape()
    }

    /// The values checked against fixed bounds of their own, and the stability condition.
    fn validate_shape(&self) -> Result<(), ParamError> {
        let p = self;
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
        ParamError::non_negative("r_bg[2] - r_bb[2]", p.r_bg[2] - p.r_bb[2])?;
        Ok(())
    }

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
