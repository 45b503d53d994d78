//! The `#[repr(C)]` gains and options of `nn-backstepping-robust`, mirrored field by field from
//! the core's (see `mirror`).

use crate::mirror::{CField, mirror};
use crate::types::{AUVDIVE_MAX_BASIS_BLOCKS, basis_from_codes, codes_of, option_error};
use auvdive_core::controllers::nn_backstepping_robust::PitchLimitSchedule;
use auvdive_core::controllers::{
    NnBacksteppingRobustGains, NnBacksteppingRobustOptions, RobustAdaptationGains,
    RobustCommandFilterGains, RobustDesignGains, RobustHeaveGains, RobustLimitGains,
    RobustPrefilterGains,
};
use auvdive_core::vehicles::ParamError;

/// Pitch-limit schedule `fin-authority`: from the fin's authority ∝ u_r² (the default).
pub const AUVDIVE_PITCH_LIMIT_FIN_AUTHORITY: u32 = 0;
/// Pitch-limit schedule `speed-band`: the smoothstep between two speeds, tuned at 1.5 m/s.
pub const AUVDIVE_PITCH_LIMIT_SPEED_BAND: u32 = 1;

impl CField<PitchLimitSchedule> for u32 {
    fn from_core(core: &PitchLimitSchedule) -> Self {
        match core {
            PitchLimitSchedule::FinAuthority => AUVDIVE_PITCH_LIMIT_FIN_AUTHORITY,
            PitchLimitSchedule::SpeedBand => AUVDIVE_PITCH_LIMIT_SPEED_BAND,
        }
    }

    fn to_core(&self, name: &'static str) -> Result<PitchLimitSchedule, ParamError> {
        match *self {
            AUVDIVE_PITCH_LIMIT_FIN_AUTHORITY => Ok(PitchLimitSchedule::FinAuthority),
            AUVDIVE_PITCH_LIMIT_SPEED_BAND => Ok(PitchLimitSchedule::SpeedBand),
            v => Err(option_error(name, v, "0 (fin-authority) or 1 (speed-band)")),
        }
    }
}

/// Gains of the saturation-aware form of the paper's controller (`nn-backstepping-robust`, the one
/// to fly). Fill with `auvdive_nn_backstepping_robust_gains_default` (REMUS 100 at 1.5 m/s, 20°
/// stern plane), then change fields. Every field is validated at create.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveNnBacksteppingRobustGains {
    /// k₁ > 0, depth error feedback [1/s]. Default 0.4 (eq. 43: 0.3; 0.6 until the realistic Monte
    /// Carlo's development seed showed a heavier tail).
    pub k1: f64,
    /// k₂ > 0, pitch error feedback [1/s]. Default 2 (eq. 43: 0.5).
    pub k2: f64,
    /// k₃ > 0, pitch-rate error feedback [N·m·s/rad]. Default 40 (eq. 43: 0.5, which gives b·k₃ =
    /// 0.06 s⁻¹ on REMUS; 40 gives 4.8 s⁻¹; 20 until the realistic Monte Carlo's development seed
    /// showed a pitch limit cycle on slow dives, see `heave_filter_tc`).
    pub k3: f64,
    /// u₀ > 0, design forward speed [m/s]. Default 1.5.
    pub u0: f64,
    /// Use the measured surge speed max(u, u_floor) as u₀ each step (gain scheduling), so the
    /// kinematic residual u₀θ − u sinθ stays O(θ³). Default true. C: 0 (false) or 1 (true).
    pub schedule_speed: u32,
    /// Floor on u_r in δs = τ_q/(M_uuδs·u_r²) [m/s]. Default 0.5.
    pub u_floor: f64,
    /// Schedule the pitch limit, the dive rate and the fin inversion on the ground surge ν[0]
    /// instead of the speed through water u_r (the ablation that shows why u_r is meant: in a
    /// current the ground surge swings with the heading and the pitch limit collapses). Default
    /// false. C: 0 (false) or 1 (true).
    pub schedule_on_ground_speed: u32,
    /// M_uuδs ≠ 0, stern-plane moment coefficient [kg/rad]. Default −6.15 (REMUS 100).
    pub m_uu_delta_s: f64,
    /// Nominal pitch inertia 1/b̂ = I_yy − M_q̇ > 0 [kg·m²]. Used by the fin-saturation compensator
    /// ξ₃ and as the prior W₀ of the b₃ weight (−1/b̂). Default 8.33 (REMUS 100).
    pub inertia_nominal: f64,
    /// Stern-plane limit the design knows [rad]; the command never exceeds it. Default 20°.
    pub fin_limit: f64,
    /// Optional stern-plane rate limit [rad/s] the design knows. Default `None`. C: 0 = none.
    pub fin_rate_limit: f64,
    /// Pitch-command limit θ_max > 0 on α₁ (smooth saturation) at full speed [rad]. Default 0.6
    /// (34.4°).
    pub theta_max: f64,
    /// Pitch-command limit at rest, 0 < θ_min < θ_max [rad]. Default 0.05.
    pub theta_min: f64,
    /// How the pitch limit θ_lim follows the speed through water: `fin-authority` (default, from
    /// the vehicle: `fin_per_sin_pitch`, `pitch_limit_fin_fraction`) or `speed-band` (the former
    /// smoothstep between `pitch_limit_u_low` and `pitch_limit_u_high`, tuned at 1.5 m/s). C:
    /// `AUVDIVE_PITCH_LIMIT_FIN_AUTHORITY` (0) or `AUVDIVE_PITCH_LIMIT_SPEED_BAND` (1).
    pub pitch_limit_schedule: u32,
    /// k_θ > 0 [rad·m²/s²]: the stern plane times u² that holds a steady pitch θ of a neutral
    /// vehicle, per unit sinθ: (z_gW − z_bB)/|M_uuδs − M_uw·Z_uuδs/Z_uw|. Default 0.411 (REMUS 100,
    /// Prestero: 5.86/|−6.15 − 24·(−9.64)/(−28.6)|).
    pub fin_per_sin_pitch: f64,
    /// ρ ∈ (0, 1]: the fraction of the fin's authority the pitch limit may spend on holding the
    /// pitch (the rest is for the loop and the trim). Default 0.7.
    pub pitch_limit_fin_fraction: f64,
    /// With `speed-band`: speed u_lo ≥ 0 below which the pitch limit is θ_min [m/s]. Default 0.9.
    pub pitch_limit_u_low: f64,
    /// With `speed-band`: speed u_hi > u_lo from which the pitch limit is θ_max [m/s]; between, a
    /// smoothstep. Default 1.3.
    pub pitch_limit_u_high: f64,
    /// Look-ahead T_p ≥ 0 [s]: the pitch limit is scheduled on u + T_p·min(u̇, 0), u̇ the
    /// low-passed measured surge acceleration. Default 3.
    pub pitch_limit_lookahead: f64,
    /// Time constant of the low-pass on the measured surge acceleration [s]. Default 1.
    pub speed_filter_tc: f64,
    /// G ≥ 0: a drop of u_r below the cruise speed ū counts G-fold in the pitch limit's speed, u_s
    /// = u_r + T_p·min(u̇, 0) − G·max(ū − u_r, 0) (0 = off). Default 0.5.
    pub speed_keeping_gain: f64,
    /// Time constant with which ū follows a rising u_r [s]. Default 5.
    pub cruise_speed_tc_up: f64,
    /// Time constant with which ū follows a falling u_r [s] (a new, slower cruise speed is accepted
    /// after about this long). Default 60.
    pub cruise_speed_tc_down: f64,
    /// Pitch-rate command limit q_max > 0 on α₂ (smooth saturation) [rad/s], at full fin authority.
    /// Default 0.5.
    pub q_max: f64,
    /// With `fin-authority`: the pitch-rate limit at rest, 0 < q_min < q_max [rad/s]; above it
    /// q_lim = q_min + S(κ_q·|M_uuδs|·u_r²·δ_max/(J·k₂); q_max − q_min). Default 0.05.
    pub q_min: f64,
    /// κ_q > 0: the share of the fin's pitch acceleration the pitch-rate limit is sized for.
    /// Default 0.7, the share ρ the pitch limit spends (`pitch_limit_fin_fraction`). History:
    /// 1 left a saturated pitch limit cycle at 1 m/s before the heave filter of
    /// `heave_filter_tc`; 0.3, then 0.5, from the realistic Monte Carlo's development seed; 0.5
    /// held the pitch rate below what the paper trajectory needs at 1 m/s (about 7°/s), which
    /// the speed-held Monte Carlo's development seed showed as the robust form's only tail.
    pub q_limit_fin_fraction: f64,
    /// Exponent p (even, ≥ 2) of the smooth saturation x/(1 + (x/L)^p)^{1/p}. Default 6.
    pub sat_order: u32,
    /// Natural frequency of the θ command filter [rad/s]. Default 10.
    pub filter_omega_theta: f64,
    /// Natural frequency of the q command filter [rad/s]. Default 20.
    pub filter_omega_q: f64,
    /// Damping ratio of both command filters. Default 1.
    pub filter_zeta: f64,
    /// Compensated tracking errors (command-filter/saturation compensation ξ). Default true; false
    /// is the ablation that shows windup (ξ ≡ 0, adaptation driven by raw errors). C: 0 (false) or
    /// 1 (true).
    pub saturation_compensation: u32,
    /// Smooth start: prefilter the reference from the measured initial depth. Default true. C: 0
    /// (false) or 1 (true).
    pub reference_prefilter: u32,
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
    /// reaches at κ_v of its pitch limit (the rest is margin for the loop and for the angle of
    /// attack of the fin's lift, which slows the dive: 14 % at 1 m/s). Default 0.85.
    pub prefilter_pitch_fraction: f64,
    /// Limit on the prefiltered acceleration |z̈_r| [m/s²]; must exceed |z̈_d| for tracking (0.11
    /// on the paper trajectory). Default 0.2.
    pub prefilter_max_accel: f64,
    /// Limit on the prefilter's velocity correction a_r·(v* − ż_r) [m/s²]: how hard the reference
    /// may accelerate to match a start whose depth rate differs from ż_d. Default 0.1.
    pub prefilter_max_correction: f64,
    /// Weight λ_h ∈ [0, 1] of the measured heave term w_z = (v sinφ + w cosφ)cosθ fed forward in
    /// α₁. Default 1.
    pub heave_feedforward: f64,
    /// Time constant of the low-pass on the measured heave term [s] (0 = none). Default 3 (1 until
    /// the realistic Monte Carlo's development seed: on a slow dive the angle of attack that every
    /// pitch change makes went through a 1 s filter into α₁ fast enough to close a loop with the
    /// pitch-rate limit, a 5 s limit cycle with the fin between its limits; 3 s leaves the heave to
    /// the slow depth loop).
    pub heave_filter_tc: f64,
    /// Constant part φ_z0 ≥ 0 of the depth bounding function φ_Δz [m/s]. Default 0.01.
    pub phi_z0: f64,
    /// Adaptive trim moment b̂_τ (constant pitch-moment errors: buoyancy, CG). Default true; false
    /// is the ablation (the weights' σ-leak then leaves a steady error). C: 0 (false) or 1 (true).
    pub trim_bias: u32,
    /// γ_τ > 0 [N·m·s/rad per s]: b̂̇_τ = γ_τ·v̄₃, projected onto |b̂_τ| ≤ |M_uuδs|·u_r²·δ_max.
    /// Default 10 (with k₃ = 40 an integral time of 4 s on the pitch-rate error).
    pub gamma_trim: f64,
    /// γ_z > 0 (eq. 17). Default 1.
    pub gamma_z: f64,
    /// a_z ≥ 0, σ-modification of ĉ_z. Default 0.3.
    pub a_z: f64,
    /// σ_z > 0 in tanh(v̄₁φ_Δz/σ_z) [m²/s]. Default 0.01 (eq. 43: 5, which makes the term inert at
    /// centimetre errors).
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
    /// Constant part φ_q0 > 0 of φ_q = φ_q0 + |q| (Assumption 3's bounding function). Default 1.
    pub phi_q0: f64,
    /// c_q0 ≥ 0. Default 0.
    pub c_q0: f64,
    /// Upper bound of ĉ_q. Default 10.
    pub c_q_max: f64,
    /// Γ = γ_W·I > 0. Default 20 (eq. 43).
    pub gamma_w: f64,
    /// a_W ≥ 0, σ-modification of Ŵ. Default 0.005 (eq. 43).
    pub a_w: f64,
    /// Radius W_max > 0 of the projection ball ‖Ŵ‖ ≤ W_max. Must exceed the prior's norm. Default
    /// 40.
    pub w_max: f64,
}

mirror!(AuvdiveNnBacksteppingRobustGains => NnBacksteppingRobustGains {
    design: RobustDesignGains { k1, k2, k3, u0, schedule_speed, u_floor, schedule_on_ground_speed, m_uu_delta_s, inertia_nominal, fin_limit, fin_rate_limit, sat_order },
    limits: RobustLimitGains { theta_max, theta_min, pitch_limit_schedule, fin_per_sin_pitch, pitch_limit_fin_fraction, pitch_limit_u_low, pitch_limit_u_high, pitch_limit_lookahead, speed_filter_tc, speed_keeping_gain, cruise_speed_tc_up, cruise_speed_tc_down, q_max, q_min, q_limit_fin_fraction },
    command_filter: RobustCommandFilterGains { filter_omega_theta, filter_omega_q, filter_zeta, saturation_compensation },
    prefilter: RobustPrefilterGains { reference_prefilter, prefilter_omega, prefilter_accel, prefilter_jerk, prefilter_max_rate, prefilter_pitch_fraction, prefilter_max_accel, prefilter_max_correction },
    heave: RobustHeaveGains { heave_feedforward, heave_filter_tc },
    adaptation: RobustAdaptationGains { phi_z0, trim_bias, gamma_trim, gamma_z, a_z, sigma_z, c_z0, c_z_max, gamma_b, a_b, sigma_b, phi_b, c_b0, c_b_max, gamma_q, a_q, sigma_q, phi_q0, c_q0, c_q_max, gamma_w, a_w, w_max },
});

/// Structural choices of `nn-backstepping-robust`: its basis, as block codes. Fill with
/// `auvdive_nn_backstepping_robust_options_default` (the 18-entry longitudinal basis).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AuvdiveNnBacksteppingRobustOptions {
    /// How many entries of `blocks` are used (1 to 12).
    pub n_blocks: u32,
    /// Block codes `AUVDIVE_BLOCK_*`.
    pub blocks: [u32; AUVDIVE_MAX_BASIS_BLOCKS],
}

impl Default for AuvdiveNnBacksteppingRobustOptions {
    fn default() -> Self {
        let (n_blocks, blocks) = codes_of(&NnBacksteppingRobustOptions::default().basis);
        Self { n_blocks, blocks }
    }
}

impl AuvdiveNnBacksteppingRobustOptions {
    /// The core's options, with every code checked.
    pub fn to_core(&self) -> Result<NnBacksteppingRobustOptions, ParamError> {
        Ok(NnBacksteppingRobustOptions {
            basis: basis_from_codes(self.n_blocks, &self.blocks)?,
        })
    }
}
