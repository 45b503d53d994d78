//! The `#[repr(C)]` gains and options of the paper's controller and of the `depth-pid` and
//! `pvs-autopilot` baselines, mirrored field by field from the core's (see `mirror`).

use crate::mirror::mirror;
use crate::types::{
    AUVDIVE_BASIS_CUSTOM, AUVDIVE_BASIS_DIVING, AUVDIVE_BASIS_PAPER_69, AUVDIVE_BASIS_UNIQUE_34,
    AUVDIVE_BOUNDING_ABS, AUVDIVE_BOUNDING_PAPER, AUVDIVE_MAX_BASIS_BLOCKS, AUVDIVE_MODE_COMPLETE,
    AUVDIVE_MODE_PAPER, basis_from_codes, option_error,
};
use auvdive_core::controllers::nn_backstepping::{Basis, BasisPreset, Bounding, DerivativeMode};
use auvdive_core::controllers::{
    DepthPidGains, NnBacksteppingGains, NnBacksteppingOptions, PvsAutopilotGains,
};
use auvdive_core::vehicles::ParamError;

/// Gains of the paper's NN adaptive backstepping controller (Li, Lee & Jun 2004). Fill with
/// `auvdive_nn_backstepping_gains_default` (eq. 43, REMUS 100 M_uuδs, u₀ = 1.5 m/s), then change
/// fields. Every field is validated at create.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveNnBacksteppingGains {
    /// k₁ > 0, eq. (11) [1/s]. Eq. (43): 0.3.
    pub k1: f64,
    /// k₂ > 0, eq. (20) [1/s]. Eq. (43): 0.5.
    pub k2: f64,
    /// k₃ > 0, eq. (28) [N·m·s/rad]. Eq. (43): 0.5.
    pub k3: f64,
    /// γ_z > 0, eq. (17) [-]. Eq. (43): 1.
    pub gamma_z: f64,
    /// γ_z2 > 0, eq. (25) [-]. Eq. (43): 1.
    pub gamma_z2: f64,
    /// γ_b > 0, eq. (30) [-]. Eq. (43): 1.
    pub gamma_b: f64,
    /// γ_q > 0, eq. (30) [-]. Eq. (43): 1.
    pub gamma_q: f64,
    /// Γ = γ_W·I > 0, eq. (30) [-]. Eq. (43): 20.
    pub gamma_w: f64,
    /// a_z ≥ 0 (σ-modification), eq. (17) [-]. Eq. (43): 0.3.
    pub a_z: f64,
    /// a_z2 ≥ 0, eq. (25) [-]. Eq. (43): 0.3.
    pub a_z2: f64,
    /// a_b ≥ 0, eq. (30) [-]. Eq. (43): 0.3.
    pub a_b: f64,
    /// a_q ≥ 0, eq. (30) [-]. Eq. (43): 0.3.
    pub a_q: f64,
    /// a_W ≥ 0, eq. (30) [-]. Eq. (43): 0.005.
    pub a_w: f64,
    /// σ_z > 0, eq. (11) [m²/s]. Eq. (43): 5.
    pub sigma_z: f64,
    /// σ_z2 > 0, eq. (20) [-]. Eq. (43): 5.
    pub sigma_z2: f64,
    /// σ_b > 0, eq. (28) [-]. Eq. (43): 5.
    pub sigma_b: f64,
    /// σ_q > 0, eq. (28) [-]. Eq. (43): 5.
    pub sigma_q: f64,
    /// c_z0 ≥ 0, prior and initial value of ĉ_z and ĉ_z2 [-]. Default 0.
    pub c_z0: f64,
    /// c_b0 ≥ 0, prior and initial value of ĉ_b [-]. Default 0.
    pub c_b0: f64,
    /// c_q0 ≥ 0, prior and initial value of ĉ_q [-]. Default 0.
    pub c_q0: f64,
    /// φ_b > 0, the constant bounding function of d(b⁻¹)/dt [-]. Default 1.
    pub phi_b: f64,
    /// u₀ > 0, the design model's constant forward speed [m/s]. Default 1.5.
    pub u0: f64,
    /// Floor on the measured u in δs = τ_q/(M_uuδs·u²), > 0 [m/s]. Default 0.5.
    pub u_floor: f64,
    /// M_uuδs ≠ 0, the stern-plane moment coefficient [kg/rad]. REMUS 100 (Prestero): −6.15.
    pub m_uu_delta_s: f64,
    /// Stern-plane limit that saturates δs [rad]; 0 = none (the paper's). Must be ≥ 0.
    pub fin_limit: f64,
    /// Time constant of the low-pass on the v̇ estimate [s]; 0 = the raw difference quotient.
    pub nu_dot_filter_tc: f64,
}

mirror!(AuvdiveNnBacksteppingGains => NnBacksteppingGains {
    k1, k2, k3, gamma_z, gamma_z2, gamma_b, gamma_q, gamma_w, a_z, a_z2, a_b, a_q, a_w, sigma_z, sigma_z2, sigma_b, sigma_q, c_z0, c_b0, c_q0, phi_b, u0, u_floor, m_uu_delta_s, fin_limit, nu_dot_filter_tc
});

/// Structural choices of the NN backstepping law.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AuvdiveNnBacksteppingOptions {
    /// `AUVDIVE_MODE_PAPER` (default) or `AUVDIVE_MODE_COMPLETE`.
    pub mode: u32,
    /// `AUVDIVE_BOUNDING_PAPER` (default) or `AUVDIVE_BOUNDING_ABS`.
    pub bounding: u32,
    /// `AUVDIVE_BASIS_PAPER_69` (default), `_UNIQUE_34`, `_DIVING` or `_CUSTOM`.
    pub basis: u32,
    /// With `AUVDIVE_BASIS_CUSTOM`: how many entries of `blocks` are used (1 to 12); else 0.
    pub n_blocks: u32,
    /// With `AUVDIVE_BASIS_CUSTOM`: block codes `AUVDIVE_BLOCK_*`; else ignored.
    pub blocks: [u32; AUVDIVE_MAX_BASIS_BLOCKS],
}

impl AuvdiveNnBacksteppingOptions {
    /// The core's options, with every code checked.
    pub fn to_core(&self) -> Result<NnBacksteppingOptions, ParamError> {
        let mode = match self.mode {
            AUVDIVE_MODE_PAPER => DerivativeMode::Paper,
            AUVDIVE_MODE_COMPLETE => DerivativeMode::Complete,
            m => return Err(option_error("options.mode", m, "0 (paper) or 1 (complete)")),
        };
        let bounding = match self.bounding {
            AUVDIVE_BOUNDING_PAPER => Bounding::Paper,
            AUVDIVE_BOUNDING_ABS => Bounding::Abs,
            b => return Err(option_error("options.bounding", b, "0 (paper) or 1 (abs)")),
        };
        let preset = |p| {
            if self.n_blocks == 0 {
                Ok(Basis::preset(p))
            } else {
                Err(option_error(
                    "options.n_blocks",
                    self.n_blocks,
                    "0 unless basis = AUVDIVE_BASIS_CUSTOM",
                ))
            }
        };
        let basis = match self.basis {
            AUVDIVE_BASIS_PAPER_69 => preset(BasisPreset::Paper69)?,
            AUVDIVE_BASIS_UNIQUE_34 => preset(BasisPreset::Unique34)?,
            AUVDIVE_BASIS_DIVING => preset(BasisPreset::Diving)?,
            AUVDIVE_BASIS_CUSTOM => basis_from_codes(self.n_blocks, &self.blocks)?,
            b => return Err(option_error("options.basis", b, "a basis code 0 to 3")),
        };
        Ok(NnBacksteppingOptions {
            mode,
            bounding,
            basis,
        })
    }
}

/// Gains of the cascaded depth PID (PI depth → pitch command, PD pitch → stern plane; PD
/// heading → rudder). Defaults (`auvdive_depth_pid_gains_default`) hold REMUS 100 at 1.5 m/s.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveDepthPidGains {
    /// Depth → pitch proportional gain ≥ 0 [rad/m].
    pub kp_z: f64,
    /// Depth → pitch integral gain ≥ 0 [rad/(m·s)].
    pub ki_z: f64,
    /// Pitch-command limit > 0 [rad].
    pub theta_max: f64,
    /// Pitch → stern plane proportional gain ≥ 0 [rad/rad].
    pub kp_theta: f64,
    /// Pitch rate → stern plane gain ≥ 0 [rad/(rad/s)].
    pub kd_theta: f64,
    /// Heading → rudder proportional gain ≥ 0 [rad/rad].
    pub kp_psi: f64,
    /// Yaw rate → rudder gain ≥ 0 [rad/(rad/s)].
    pub kd_psi: f64,
    /// Stern-plane and rudder command limit > 0 [rad].
    pub fin_limit: f64,
}

mirror!(AuvdiveDepthPidGains => DepthPidGains {
    kp_z, ki_z, theta_max, kp_theta, kd_theta, kp_psi, kd_psi, fin_limit
});

/// Gains of the PythonVehicleSimulator depth (successive loop closure) and heading (integral
/// sliding mode) autopilot (Fossen 2021). Defaults (`auvdive_pvs_autopilot_gains_default`) are
/// the peer's. The stern-plane command it outputs is the peer's −δs.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdivePvsAutopilotGains {
    /// Natural frequency of the depth low-pass reference ω_z ≥ 0 [rad/s]. Default 0.02.
    pub omega_z: f64,
    /// Outer-loop depth → pitch gain K_pz ≥ 0 [rad/m]. Default 0.1.
    pub kp_z: f64,
    /// Outer-loop integral time T_z > 0 [s]. Default 100.
    pub t_z: f64,
    /// Pitch proportional gain K_pθ ≥ 0 [rad/rad]. Default 5.
    pub kp_theta: f64,
    /// Pitch-rate gain K_dθ ≥ 0 [rad/(rad/s)]. Default 2.
    pub kd_theta: f64,
    /// Pitch integral gain K_iθ ≥ 0 [rad/(rad·s)]. Default 0.3.
    pub ki_theta: f64,
    /// Heave-velocity feedback gain K_w ≥ 0 [rad/(m/s)]. Default 5.
    pub k_w: f64,
    /// Nomoto time constant T ≥ 0 [s]. Default 1.
    pub t_nomoto: f64,
    /// Nomoto gain K > 0 [1/s]. Default 0.25.
    pub k_nomoto: f64,
    /// Natural frequency of the heading reference model ω_ψ ≥ 0 [rad/s]. Default 0.1.
    pub omega_psi: f64,
    /// Relative damping of the heading reference model ζ_ψ ≥ 0 [-]. Default 1.
    pub zeta_psi: f64,
    /// Yaw-rate limit of the reference model r_max > 0 [rad/s]. Default 5π/180.
    pub r_max: f64,
    /// Sliding-surface parameter λ ≥ 0 [1/s]. Default 0.1.
    pub lambda: f64,
    /// Boundary-layer thickness φ_b > 0 [rad/s]. Default 0.1.
    pub phi_b: f64,
    /// Linear gain on σ, K_d ≥ 0 [1/s]. Default 0.5.
    pub k_d: f64,
    /// Switching gain K_σ ≥ 0 [rad/s²]. Default 0.05.
    pub k_sigma: f64,
}

// The C struct has no vehicle: the peer's signs (its REMUS 100).
mirror!(AuvdivePvsAutopilotGains => PvsAutopilotGains {
    omega_z, kp_z, t_z, kp_theta, kd_theta, ki_theta, k_w, t_nomoto, k_nomoto, omega_psi, zeta_psi, r_max, lambda, phi_b, k_d, k_sigma
} ..PvsAutopilotGains::default());
