//! The six tables of [`super::NnBacksteppingRobustGains`], each with its defaults (REMUS 100,
//! Prestero, at 1.5 m/s with a 20° stern plane) and its own checks.

use super::PitchLimitSchedule;
use crate::vehicles::ParamError;

/// Feedback gains, the design model and the fin the design knows (`[controller.gains.design]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustDesignGains {
    /// k₁ > 0, depth error feedback [1/s]. Default 0.4 (eq. 43: 0.3; 0.6 until the realistic
    /// Monte Carlo's development seed showed a heavier tail).
    pub k1: f64,
    /// k₂ > 0, pitch error feedback [1/s]. Default 2 (eq. 43: 0.5).
    pub k2: f64,
    /// k₃ > 0, pitch-rate error feedback [N·m·s/rad]. Default 40 (eq. 43: 0.5, which gives
    /// b·k₃ = 0.06 s⁻¹ on REMUS; 40 gives 4.8 s⁻¹; 20 until the realistic Monte Carlo's
    /// development seed showed a pitch limit cycle on slow dives, see `heave_filter_tc`).
    pub k3: f64,
    /// u₀ > 0, design forward speed [m/s]. Default 1.5.
    pub u0: f64,
    /// Use the measured surge speed max(u, u_floor) as u₀ each step (gain scheduling), so the
    /// kinematic residual u₀θ − u sinθ stays O(θ³). Default true.
    pub schedule_speed: bool,
    /// Floor on u_r in δs = τ_q/(M_uuδs·u_r²) [m/s]. Default 0.5.
    pub u_floor: f64,
    /// Schedule the pitch limit, the dive rate and the fin inversion on the ground surge ν\[0\]
    /// instead of the speed through water u_r (the ablation that shows why u_r is meant: in a
    /// current the ground surge swings with the heading and the pitch limit collapses).
    /// Default false.
    pub schedule_on_ground_speed: bool,
    /// M_uuδs ≠ 0, stern-plane moment coefficient [kg/rad]. Default −6.15 (REMUS 100).
    pub m_uu_delta_s: f64,
    /// Nominal pitch inertia 1/b̂ = I_yy − M_q̇ > 0 [kg·m²]. Used by the fin-saturation
    /// compensator ξ₃ and as the prior W₀ of the b₃ weight (−1/b̂). Default 8.33 (REMUS 100).
    pub inertia_nominal: f64,
    /// Stern-plane limit the design knows \[rad\]; the command never exceeds it. Default 20°.
    pub fin_limit: f64,
    /// Optional stern-plane rate limit [rad/s] the design knows. Default `None`.
    pub fin_rate_limit: Option<f64>,
    /// Exponent p (even, ≥ 2) of the smooth saturation x/(1 + (x/L)^p)^{1/p}. Default 6.
    pub sat_order: u32,
}

impl Default for RobustDesignGains {
    fn default() -> Self {
        Self {
            k1: 0.4,
            k2: 2.0,
            k3: 40.0,
            u0: 1.5,
            schedule_speed: true,
            u_floor: 0.5,
            schedule_on_ground_speed: false,
            m_uu_delta_s: -6.15,
            inertia_nominal: 8.33,
            fin_limit: crate::math::deg2rad(20.0),
            fin_rate_limit: None,
            sat_order: 6,
        }
    }
}

impl RobustDesignGains {
    /// Check every value finite and in range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("u0", self.u0),
            ("u_floor", self.u_floor),
            ("inertia_nominal", self.inertia_nominal),
            ("fin_limit", self.fin_limit),
        ] {
            ParamError::positive(name, v)?;
        }
        ParamError::finite("m_uu_delta_s", self.m_uu_delta_s)?;
        ParamError::require(
            self.m_uu_delta_s != 0.0,
            "m_uu_delta_s",
            self.m_uu_delta_s,
            "finite and != 0",
        )?;
        if let Some(rate) = self.fin_rate_limit {
            ParamError::positive("fin_rate_limit", rate)?;
        }
        ParamError::require(
            (2..=16).contains(&self.sat_order) && self.sat_order.is_multiple_of(2),
            "sat_order",
            f64::from(self.sat_order),
            "even, in 2..=16",
        )
    }
}

/// The speed schedule of the pitch and pitch-rate limits (`[controller.gains.limits]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustLimitGains {
    /// Pitch-command limit θ_max > 0 on α₁ (smooth saturation) at full speed \[rad\].
    /// Default 0.6 (34.4°).
    pub theta_max: f64,
    /// Pitch-command limit at rest, 0 < θ_min < θ_max \[rad\]. Default 0.05.
    pub theta_min: f64,
    /// How the pitch limit θ_lim follows the speed through water: `fin-authority` (default,
    /// from the vehicle: `fin_per_sin_pitch`, `pitch_limit_fin_fraction`) or `speed-band` (the
    /// former smoothstep between `pitch_limit_u_low` and `pitch_limit_u_high`, tuned at
    /// 1.5 m/s).
    pub pitch_limit_schedule: PitchLimitSchedule,
    /// k_θ > 0 [rad·m²/s²]: the stern plane times u² that holds a steady pitch θ of a neutral
    /// vehicle, per unit sinθ: (z_gW − z_bB)/|M_uuδs − M_uw·Z_uuδs/Z_uw|. Default 0.411
    /// (REMUS 100, Prestero: 5.86/|−6.15 − 24·(−9.64)/(−28.6)|).
    pub fin_per_sin_pitch: f64,
    /// ρ ∈ (0, 1]: the fraction of the fin's authority the pitch limit may spend on holding
    /// the pitch (the rest is for the loop and the trim). Default 0.7.
    pub pitch_limit_fin_fraction: f64,
    /// With `speed-band`: speed u_lo ≥ 0 below which the pitch limit is θ_min [m/s].
    /// Default 0.9.
    pub pitch_limit_u_low: f64,
    /// With `speed-band`: speed u_hi > u_lo from which the pitch limit is θ_max [m/s];
    /// between, a smoothstep. Default 1.3.
    pub pitch_limit_u_high: f64,
    /// Look-ahead T_p ≥ 0 \[s\]: the pitch limit is scheduled on u + T_p·min(u̇, 0), u̇ the
    /// low-passed measured surge acceleration. Default 3.
    pub pitch_limit_lookahead: f64,
    /// Time constant of the low-pass on the measured surge acceleration \[s\]. Default 1.
    pub speed_filter_tc: f64,
    /// G ≥ 0: a drop of u_r below the cruise speed ū counts G-fold in the pitch limit's speed,
    /// u_s = u_r + T_p·min(u̇, 0) − G·max(ū − u_r, 0) (0 = off). Default 0.5.
    pub speed_keeping_gain: f64,
    /// Time constant with which ū follows a rising u_r \[s\]. Default 5.
    pub cruise_speed_tc_up: f64,
    /// Time constant with which ū follows a falling u_r \[s\] (a new, slower cruise speed is
    /// accepted after about this long). Default 60.
    pub cruise_speed_tc_down: f64,
    /// Pitch-rate command limit q_max > 0 on α₂ (smooth saturation) [rad/s], at full fin
    /// authority. Default 0.5.
    pub q_max: f64,
    /// With `fin-authority`: the pitch-rate limit at rest, 0 < q_min < q_max [rad/s]; above
    /// it q_lim = q_min + S(κ_q·|M_uuδs|·u_r²·δ_max/(J·k₂); q_max − q_min). Default 0.05.
    pub q_min: f64,
    /// κ_q > 0: the share of the fin's pitch acceleration the pitch-rate limit is sized for.
    /// Default 0.7, the share ρ the pitch limit spends (`pitch_limit_fin_fraction`). History:
    /// 1 left a saturated pitch limit cycle at 1 m/s before the heave filter of
    /// `heave_filter_tc`; 0.3, then 0.5, from the realistic Monte Carlo's development seed; 0.5
    /// held the pitch rate below what the paper trajectory needs at 1 m/s (about 7°/s), which
    /// the speed-held Monte Carlo's development seed showed as the robust form's only tail.
    pub q_limit_fin_fraction: f64,
}

impl Default for RobustLimitGains {
    fn default() -> Self {
        Self {
            theta_max: 0.6,
            theta_min: 0.05,
            pitch_limit_schedule: PitchLimitSchedule::FinAuthority,
            fin_per_sin_pitch: 0.411,
            pitch_limit_fin_fraction: 0.7,
            pitch_limit_u_low: 0.9,
            pitch_limit_u_high: 1.3,
            pitch_limit_lookahead: 3.0,
            speed_filter_tc: 1.0,
            speed_keeping_gain: 0.5,
            cruise_speed_tc_up: 5.0,
            cruise_speed_tc_down: 60.0,
            q_max: 0.5,
            q_min: 0.05,
            q_limit_fin_fraction: 0.7,
        }
    }
}

impl RobustLimitGains {
    /// Check every value finite and in range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("theta_max", self.theta_max),
            ("theta_min", self.theta_min),
            ("fin_per_sin_pitch", self.fin_per_sin_pitch),
            ("pitch_limit_fin_fraction", self.pitch_limit_fin_fraction),
            ("pitch_limit_u_high", self.pitch_limit_u_high),
            ("speed_filter_tc", self.speed_filter_tc),
            ("cruise_speed_tc_up", self.cruise_speed_tc_up),
            ("cruise_speed_tc_down", self.cruise_speed_tc_down),
            ("q_max", self.q_max),
            ("q_min", self.q_min),
            ("q_limit_fin_fraction", self.q_limit_fin_fraction),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("pitch_limit_u_low", self.pitch_limit_u_low),
            ("pitch_limit_lookahead", self.pitch_limit_lookahead),
            ("speed_keeping_gain", self.speed_keeping_gain),
        ] {
            ParamError::non_negative(name, v)?;
        }
        ParamError::require(
            self.theta_min < self.theta_max,
            "theta_min",
            self.theta_min,
            "< theta_max",
        )?;
        ParamError::require(self.q_min < self.q_max, "q_min", self.q_min, "< q_max")?;
        ParamError::require(
            self.pitch_limit_u_low < self.pitch_limit_u_high,
            "pitch_limit_u_low",
            self.pitch_limit_u_low,
            "< pitch_limit_u_high",
        )?;
        ParamError::require(
            self.pitch_limit_fin_fraction <= 1.0,
            "pitch_limit_fin_fraction",
            self.pitch_limit_fin_fraction,
            "in (0, 1]",
        )
    }
}

/// The second-order command filters of θ_c and q_c and their compensation
/// (`[controller.gains.command_filter]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustCommandFilterGains {
    /// Natural frequency of the θ command filter [rad/s]. Default 10.
    pub filter_omega_theta: f64,
    /// Natural frequency of the q command filter [rad/s]. Default 20.
    pub filter_omega_q: f64,
    /// Damping ratio of both command filters. Default 1.
    pub filter_zeta: f64,
    /// Compensated tracking errors (command-filter/saturation compensation ξ). Default true;
    /// false is the ablation that shows windup (ξ ≡ 0, adaptation driven by raw errors).
    pub saturation_compensation: bool,
}

impl Default for RobustCommandFilterGains {
    fn default() -> Self {
        Self {
            filter_omega_theta: 10.0,
            filter_omega_q: 20.0,
            filter_zeta: 1.0,
            saturation_compensation: true,
        }
    }
}

impl RobustCommandFilterGains {
    /// Check every value finite and positive; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("filter_omega_theta", self.filter_omega_theta),
            ("filter_omega_q", self.filter_omega_q),
            ("filter_zeta", self.filter_zeta),
        ] {
            ParamError::positive(name, v)?;
        }
        Ok(())
    }
}

/// The reference prefilter that starts the reference from the measured depth and keeps it
/// within what the vehicle can dive (`[controller.gains.prefilter]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustPrefilterGains {
    /// Smooth start: prefilter the reference from the measured initial depth. Default true.
    pub reference_prefilter: bool,
    /// Prefilter position gain ω_r > 0 [1/s]. Default 0.2.
    pub prefilter_omega: f64,
    /// Prefilter velocity gain a_r > 0 [1/s] (critically damped at 4ω_r). Default 0.8.
    pub prefilter_accel: f64,
    /// Prefilter acceleration-smoothing gain j > prefilter_omega [1/s]. Default 3.
    pub prefilter_jerk: f64,
    /// Cap on the prefiltered depth rate |ż_r| [m/s]; the rate used is the smaller of this and
    /// u·sin(κ_v·θ_lim(u)). Default 1.
    pub prefilter_max_rate: f64,
    /// κ_v ∈ (0, 1]: the prefilter dives at most at u·sin(κ_v·θ_lim(u)), the rate the vehicle
    /// reaches at κ_v of its pitch limit (the rest is margin for the loop and for
    /// the angle of attack of the fin's lift, which slows the dive: 14 % at 1 m/s). Default 0.85.
    pub prefilter_pitch_fraction: f64,
    /// Limit on the prefiltered acceleration |z̈_r| [m/s²]; must exceed |z̈_d| for tracking
    /// (0.11 on the paper trajectory). Default 0.2.
    pub prefilter_max_accel: f64,
    /// Limit on the prefilter's velocity correction a_r·(v* − ż_r) [m/s²]: how hard the
    /// reference may accelerate to match a start whose depth rate differs from ż_d. Default 0.1.
    pub prefilter_max_correction: f64,
}

impl Default for RobustPrefilterGains {
    fn default() -> Self {
        Self {
            reference_prefilter: true,
            prefilter_omega: 0.2,
            prefilter_accel: 0.8,
            prefilter_jerk: 3.0,
            prefilter_max_rate: 1.0,
            prefilter_pitch_fraction: 0.85,
            prefilter_max_accel: 0.2,
            prefilter_max_correction: 0.1,
        }
    }
}

impl RobustPrefilterGains {
    /// Check every value finite and in range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("prefilter_pitch_fraction", self.prefilter_pitch_fraction),
            ("prefilter_omega", self.prefilter_omega),
            ("prefilter_accel", self.prefilter_accel),
            ("prefilter_jerk", self.prefilter_jerk),
            ("prefilter_max_rate", self.prefilter_max_rate),
            ("prefilter_max_accel", self.prefilter_max_accel),
            ("prefilter_max_correction", self.prefilter_max_correction),
        ] {
            ParamError::positive(name, v)?;
        }
        ParamError::require(
            self.prefilter_pitch_fraction <= 1.0,
            "prefilter_pitch_fraction",
            self.prefilter_pitch_fraction,
            "in (0, 1]",
        )
    }
}

/// The measured heave fed forward into α₁ (`[controller.gains.heave]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustHeaveGains {
    /// Weight λ_h ∈ [0, 1] of the measured heave term w_z = (v sinφ + w cosφ)cosθ fed forward
    /// in α₁. Default 1.
    pub heave_feedforward: f64,
    /// Time constant of the low-pass on the measured heave term \[s\] (0 = none). Default 3
    /// (1 until the realistic Monte Carlo's development seed: on a slow dive the angle of
    /// attack that every pitch change makes went through a 1 s filter into α₁ fast enough to
    /// close a loop with the pitch-rate limit, a 5 s limit cycle with the fin between its
    /// limits; 3 s leaves the heave to the slow depth loop).
    pub heave_filter_tc: f64,
}

impl Default for RobustHeaveGains {
    fn default() -> Self {
        Self {
            heave_feedforward: 1.0,
            heave_filter_tc: 3.0,
        }
    }
}

impl RobustHeaveGains {
    /// Check every value finite and in range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::non_negative("heave_filter_tc", self.heave_filter_tc)?;
        ParamError::require(
            (0.0..=1.0).contains(&self.heave_feedforward),
            "heave_feedforward",
            self.heave_feedforward,
            "in [0, 1]",
        )
    }
}

/// The adaptive laws: the bounds ĉ_z, ĉ_b, ĉ_q (eqs. 17, 29, 30), the network's weights Ŵ
/// (eq. 31) and the trim moment b̂_τ (`[controller.gains.adaptation]`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustAdaptationGains {
    /// Constant part φ_z0 ≥ 0 of the depth bounding function φ_Δz [m/s]. Default 0.01.
    pub phi_z0: f64,
    /// Adaptive trim moment b̂_τ (constant pitch-moment errors: buoyancy, CG). Default true;
    /// false is the ablation (the weights' σ-leak then leaves a steady error).
    pub trim_bias: bool,
    /// γ_τ > 0 [N·m·s/rad per s]: b̂̇_τ = γ_τ·v̄₃, projected onto |b̂_τ| ≤ |M_uuδs|·u_r²·δ_max.
    /// Default 10 (with k₃ = 40 an integral time of 4 s on the pitch-rate error).
    pub gamma_trim: f64,
    /// γ_z > 0 (eq. 17). Default 1.
    pub gamma_z: f64,
    /// a_z ≥ 0, σ-modification of ĉ_z. Default 0.3.
    pub a_z: f64,
    /// σ_z > 0 in tanh(v̄₁φ_Δz/σ_z) [m²/s]. Default 0.01 (eq. 43: 5, which makes the term
    /// inert at centimetre errors).
    pub sigma_z: f64,
    /// c_z0 ≥ 0, prior and initial ĉ_z. Default 0.
    pub c_z0: f64,
    /// Upper bound of ĉ_z (projection onto [0, c_z_max]). Default 5.
    pub c_z_max: f64,
    /// γ_b > 0. Default 1.
    pub gamma_b: f64,
    /// a_b ≥ 0. Default 0.3.
    pub a_b: f64,
    /// σ_b > 0. Default 5.
    pub sigma_b: f64,
    /// φ_b > 0 (constant bounding function of d(b⁻¹)/dt). Default 1.
    pub phi_b: f64,
    /// c_b0 ≥ 0. Default 0.
    pub c_b0: f64,
    /// Upper bound of ĉ_b. Default 5.
    pub c_b_max: f64,
    /// γ_q > 0. Default 1.
    pub gamma_q: f64,
    /// a_q ≥ 0. Default 0.3.
    pub a_q: f64,
    /// σ_q > 0. Default 0.05.
    pub sigma_q: f64,
    /// Constant part φ_q0 > 0 of φ_q = φ_q0 + |q| (Assumption 3's bounding function).
    /// Default 1.
    pub phi_q0: f64,
    /// c_q0 ≥ 0. Default 0.
    pub c_q0: f64,
    /// Upper bound of ĉ_q. Default 10.
    pub c_q_max: f64,
    /// Γ = γ_W·I > 0. Default 20 (eq. 43).
    pub gamma_w: f64,
    /// a_W ≥ 0, σ-modification of Ŵ. Default 0.005 (eq. 43).
    pub a_w: f64,
    /// Radius W_max > 0 of the projection ball ‖Ŵ‖ ≤ W_max. Must exceed the prior's norm
    /// (`inertia_nominal`). Default 40.
    pub w_max: f64,
}

impl Default for RobustAdaptationGains {
    fn default() -> Self {
        Self {
            phi_z0: 0.01,
            trim_bias: true,
            gamma_trim: 10.0,
            gamma_z: 1.0,
            a_z: 0.3,
            sigma_z: 0.01,
            c_z0: 0.0,
            c_z_max: 5.0,
            gamma_b: 1.0,
            a_b: 0.3,
            sigma_b: 5.0,
            phi_b: 1.0,
            c_b0: 0.0,
            c_b_max: 5.0,
            gamma_q: 1.0,
            a_q: 0.3,
            sigma_q: 0.05,
            phi_q0: 1.0,
            c_q0: 0.0,
            c_q_max: 10.0,
            gamma_w: 20.0,
            a_w: 0.005,
            w_max: 40.0,
        }
    }
}

impl RobustAdaptationGains {
    /// Check every value finite and in range; the error names the field. (W_max against the
    /// prior's norm needs the design's inertia: [`super::NnBacksteppingRobustGains::validate`].)
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("gamma_trim", self.gamma_trim),
            ("gamma_z", self.gamma_z),
            ("sigma_z", self.sigma_z),
            ("c_z_max", self.c_z_max),
            ("gamma_b", self.gamma_b),
            ("sigma_b", self.sigma_b),
            ("phi_b", self.phi_b),
            ("c_b_max", self.c_b_max),
            ("gamma_q", self.gamma_q),
            ("sigma_q", self.sigma_q),
            ("phi_q0", self.phi_q0),
            ("c_q_max", self.c_q_max),
            ("gamma_w", self.gamma_w),
            ("w_max", self.w_max),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("phi_z0", self.phi_z0),
            ("a_z", self.a_z),
            ("c_z0", self.c_z0),
            ("a_b", self.a_b),
            ("c_b0", self.c_b0),
            ("a_q", self.a_q),
            ("c_q0", self.c_q0),
            ("a_w", self.a_w),
        ] {
            ParamError::non_negative(name, v)?;
        }
        for (name, prior, max) in [
            ("c_z0", self.c_z0, self.c_z_max),
            ("c_b0", self.c_b0, self.c_b_max),
            ("c_q0", self.c_q0, self.c_q_max),
        ] {
            ParamError::require(prior <= max, name, prior, "<= its upper bound (c_*_max)")?;
        }
        Ok(())
    }
}
