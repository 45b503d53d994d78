//! The `#[repr(C)]` types of the ABI and their conversions to and from the core's types.
//!
//! Enumerations that C passes in (derivative mode, bounding, basis) are `u32` codes checked at
//! create time, never Rust enums: a C caller can put any integer in a field, and an out-of-range
//! Rust enum would be undefined behaviour.

use auvdive_core::controllers::NnBacksteppingOptions;
use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisBlock, BasisPreset, Bounding, DerivativeMode, MAX_BLOCKS,
};
use auvdive_core::controllers::{
    DepthPidGains, Measurement, NnBacksteppingGains, PvsAutopilotGains, Reference,
};
use auvdive_core::nalgebra::Vector6;
use auvdive_core::state::Actuators;
use auvdive_core::vehicles::ParamError;
use core::ffi::c_char;

/// Most diagnostic values any controller reports per step (the length of
/// [`AuvdiveDiagnostics::values`]).
pub const AUVDIVE_MAX_DIAGNOSTICS: usize = 32;
/// Most blocks a custom basis may list (the length of [`AuvdiveNnBacksteppingOptions::blocks`]).
pub const AUVDIVE_MAX_BASIS_BLOCKS: usize = 12;
/// Length of [`AuvdiveError::field`], including the terminating NUL.
pub const AUVDIVE_ERROR_FIELD_LEN: usize = 64;
/// Length of [`AuvdiveError::message`], including the terminating NUL.
pub const AUVDIVE_ERROR_MESSAGE_LEN: usize = 256;

const _: () = assert!(AUVDIVE_MAX_BASIS_BLOCKS == MAX_BLOCKS);

/// Derivative mode `paper`: exactly the printed terms of eqs. (5) and (20).
pub const AUVDIVE_MODE_PAPER: u32 = 0;
/// Derivative mode `complete`: every known term the paper drops.
pub const AUVDIVE_MODE_COMPLETE: u32 = 1;
/// Bounding functions as printed (signed).
pub const AUVDIVE_BOUNDING_PAPER: u32 = 0;
/// Bounding functions with absolute values (Assumption 2).
pub const AUVDIVE_BOUNDING_ABS: u32 = 1;
/// Basis `paper-69`: eq. (41) literally, 69 entries.
pub const AUVDIVE_BASIS_PAPER_69: u32 = 0;
/// Basis `unique-34`: [v, v̇, unique vᵢvⱼ, b₃], 34 entries.
pub const AUVDIVE_BASIS_UNIQUE_34: u32 = 1;
/// Basis `diving`: the 28 entries of `paper-69` not identically zero in pure diving.
pub const AUVDIVE_BASIS_DIVING: u32 = 2;
/// A custom basis: the first `n_blocks` entries of `blocks` (codes `AUVDIVE_BLOCK_*`).
pub const AUVDIVE_BASIS_CUSTOM: u32 = 3;

/// Block v = [u, v, w, p, q, r] (6).
pub const AUVDIVE_BLOCK_V: u32 = 0;
/// Block v̇, one step old (6).
pub const AUVDIVE_BLOCK_V_DOT: u32 = 1;
/// Block v ⊗ v (36).
pub const AUVDIVE_BLOCK_V_KRON_V: u32 = 2;
/// Block of the unique products vᵢvⱼ, i ≤ j (21).
pub const AUVDIVE_BLOCK_V_UNIQUE: u32 = 3;
/// Block G = [sinφ, sinθ, cosφ, cosθ] (4).
pub const AUVDIVE_BLOCK_G: u32 = 4;
/// Block G ⊗ G (16).
pub const AUVDIVE_BLOCK_G_KRON_G: u32 = 5;
/// Block b₃ (1).
pub const AUVDIVE_BLOCK_B3: u32 = 6;
/// Block constant 1 (1).
pub const AUVDIVE_BLOCK_BIAS: u32 = 7;
/// Block w|w| (1).
pub const AUVDIVE_BLOCK_W_ABS_W: u32 = 8;
/// Block q|q| (1).
pub const AUVDIVE_BLOCK_Q_ABS_Q: u32 = 9;
/// Block (u, w, q) (3).
pub const AUVDIVE_BLOCK_V_LON: u32 = 10;
/// Block (u̇, ẇ, q̇), one step old (3).
pub const AUVDIVE_BLOCK_V_DOT_LON: u32 = 11;
/// Block (u, w, q) ⊗ (u, w, q) (9).
pub const AUVDIVE_BLOCK_V_LON_KRON_V_LON: u32 = 12;
/// Block (sinθ, cosφ, cosθ) (3).
pub const AUVDIVE_BLOCK_G_LON: u32 = 13;
/// Block (sinθ, cosφ, cosθ) ⊗ (sinθ, cosφ, cosθ) (9).
pub const AUVDIVE_BLOCK_G_LON_KRON_G_LON: u32 = 14;

/// The block codes in the order of [`BasisBlock::ALL`] (checked by a test).
const BLOCKS: [BasisBlock; 15] = BasisBlock::ALL;

/// What the controller is told each control period.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvdiveMeasurement {
    /// Time of the measurement [s].
    pub t: f64,
    /// η = [x, y, z, φ, θ, ψ]: NED position [m] (z positive down, depth) and ZYX Euler angles
    /// [rad] (θ positive nose up).
    pub eta: [f64; 6],
    /// ν = [u, v, w, p, q, r]: body-frame linear [m/s] and angular [rad/s] velocity.
    pub nu: [f64; 6],
}

/// The desired trajectory at one instant.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvdiveReference {
    /// [z_d, ż_d, z̈_d, z⃛_d]: desired depth [m] and its derivatives [m/s, m/s², m/s³].
    pub z_d: [f64; 4],
    /// Desired heading ψ_d [rad].
    pub psi_d: f64,
    /// Desired propeller speed [rpm].
    pub n_d: f64,
}

/// One control period's actuator command.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvdiveCommand {
    /// Stern-plane angle δs [rad]; δs > 0 pitches REMUS nose down.
    pub delta_s: f64,
    /// Rudder angle δr [rad].
    pub delta_r: f64,
    /// Propeller speed n [rpm].
    pub n: f64,
}

/// One step's telemetry: `count` values whose names `auvdive_diagnostic_name` gives (SI units,
/// rad; the same columns as `timeseries.csv` after `health`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveDiagnostics {
    /// Number of valid entries in `values`.
    pub count: u32,
    /// The controller kind (`AUVDIVE_KIND_*`) that wrote them.
    pub kind: u32,
    /// The values; entries from `count` on are 0.
    pub values: [f64; AUVDIVE_MAX_DIAGNOSTICS],
}

impl Default for AuvdiveDiagnostics {
    fn default() -> Self {
        Self {
            count: 0,
            kind: 0,
            values: [0.0; AUVDIVE_MAX_DIAGNOSTICS],
        }
    }
}

/// Why a create call failed.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveError {
    /// The status code also returned (`AUVDIVE_ERR_*`).
    pub code: i32,
    /// The offending value (NaN when there is none).
    pub value: f64,
    /// The offending parameter (`k1`, `options.basis`, `controller.gains` …), NUL-terminated.
    pub field: [c_char; AUVDIVE_ERROR_FIELD_LEN],
    /// A sentence for a log, NUL-terminated (truncated to fit).
    pub message: [c_char; AUVDIVE_ERROR_MESSAGE_LEN],
}

impl Default for AuvdiveError {
    fn default() -> Self {
        Self {
            code: 0,
            value: f64::NAN,
            field: [0; AUVDIVE_ERROR_FIELD_LEN],
            message: [0; AUVDIVE_ERROR_MESSAGE_LEN],
        }
    }
}

impl AuvdiveError {
    /// An error with the given code, field, value and message (each string truncated to fit,
    /// always NUL-terminated).
    pub fn new(code: i32, field: &str, value: f64, message: &str) -> Self {
        let mut e = Self {
            code,
            value,
            ..Self::default()
        };
        copy_c_str(&mut e.field, field);
        copy_c_str(&mut e.message, message);
        e
    }

    /// The field as a Rust string (up to the first NUL).
    pub fn field_str(&self) -> &str {
        c_chars_str(&self.field)
    }

    /// The message as a Rust string (up to the first NUL).
    pub fn message_str(&self) -> &str {
        c_chars_str(&self.message)
    }
}

/// Copy `s` into `buf` as a NUL-terminated C string, truncated at a UTF-8 boundary so the
/// result stays valid UTF-8. Returns the number of bytes copied (without the NUL).
pub(crate) fn copy_c_str(buf: &mut [c_char], s: &str) -> usize {
    let Some(room) = buf.len().checked_sub(1) else {
        return 0;
    };
    let mut n = s.len().min(room);
    while !s.is_char_boundary(n) {
        n -= 1;
    }
    let mut written = 0;
    for (dst, &b) in buf.iter_mut().zip(s.as_bytes().iter().take(n)) {
        *dst = b as c_char;
        written += 1;
    }
    if let Some(nul) = buf.get_mut(written) {
        *nul = 0;
    }
    written
}

fn c_chars_str(buf: &[c_char]) -> &str {
    let len = buf.iter().position(|&c| c == 0).unwrap_or(buf.len());
    let bytes = buf.get(..len).unwrap_or(&[]);
    // SAFETY: c_char and u8 have the same size and alignment; `bytes` is a valid slice.
    let bytes: &[u8] = unsafe { core::slice::from_raw_parts(bytes.as_ptr().cast(), bytes.len()) };
    core::str::from_utf8(bytes).unwrap_or("")
}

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

impl From<&NnBacksteppingGains> for AuvdiveNnBacksteppingGains {
    fn from(g: &NnBacksteppingGains) -> Self {
        Self {
            k1: g.k1,
            k2: g.k2,
            k3: g.k3,
            gamma_z: g.gamma_z,
            gamma_z2: g.gamma_z2,
            gamma_b: g.gamma_b,
            gamma_q: g.gamma_q,
            gamma_w: g.gamma_w,
            a_z: g.a_z,
            a_z2: g.a_z2,
            a_b: g.a_b,
            a_q: g.a_q,
            a_w: g.a_w,
            sigma_z: g.sigma_z,
            sigma_z2: g.sigma_z2,
            sigma_b: g.sigma_b,
            sigma_q: g.sigma_q,
            c_z0: g.c_z0,
            c_b0: g.c_b0,
            c_q0: g.c_q0,
            phi_b: g.phi_b,
            u0: g.u0,
            u_floor: g.u_floor,
            m_uu_delta_s: g.m_uu_delta_s,
            fin_limit: g.fin_limit.unwrap_or(0.0),
            nu_dot_filter_tc: g.nu_dot_filter_tc,
        }
    }
}

impl AuvdiveNnBacksteppingGains {
    /// The core's gains; `fin_limit` must be finite and ≥ 0 (0 = none). The rest is checked
    /// by the core's own validation at construction.
    pub fn to_core(&self) -> Result<NnBacksteppingGains, ParamError> {
        ParamError::non_negative("fin_limit", self.fin_limit)?;
        Ok(NnBacksteppingGains {
            k1: self.k1,
            k2: self.k2,
            k3: self.k3,
            gamma_z: self.gamma_z,
            gamma_z2: self.gamma_z2,
            gamma_b: self.gamma_b,
            gamma_q: self.gamma_q,
            gamma_w: self.gamma_w,
            a_z: self.a_z,
            a_z2: self.a_z2,
            a_b: self.a_b,
            a_q: self.a_q,
            a_w: self.a_w,
            sigma_z: self.sigma_z,
            sigma_z2: self.sigma_z2,
            sigma_b: self.sigma_b,
            sigma_q: self.sigma_q,
            c_z0: self.c_z0,
            c_b0: self.c_b0,
            c_q0: self.c_q0,
            phi_b: self.phi_b,
            u0: self.u0,
            u_floor: self.u_floor,
            m_uu_delta_s: self.m_uu_delta_s,
            fin_limit: if self.fin_limit > 0.0 {
                Some(self.fin_limit)
            } else {
                None
            },
            nu_dot_filter_tc: self.nu_dot_filter_tc,
        })
    }
}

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

fn option_error(name: &'static str, value: u32, requirement: &'static str) -> ParamError {
    ParamError {
        name,
        value: f64::from(value),
        requirement,
    }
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
            AUVDIVE_BASIS_CUSTOM => {
                let n = self.n_blocks as usize;
                let Some(codes) = self.blocks.get(..n).filter(|c| !c.is_empty()) else {
                    return Err(option_error(
                        "options.n_blocks",
                        self.n_blocks,
                        "1 to 12 with AUVDIVE_BASIS_CUSTOM",
                    ));
                };
                let mut blocks = [BasisBlock::Bias; MAX_BLOCKS];
                for (dst, &code) in blocks.iter_mut().zip(codes) {
                    *dst = *BLOCKS.get(code as usize).ok_or_else(|| {
                        option_error("options.blocks", code, "a block code AUVDIVE_BLOCK_*")
                    })?;
                }
                Basis::from_blocks(blocks.get(..n).unwrap_or(&[]))?
            }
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

impl From<&DepthPidGains> for AuvdiveDepthPidGains {
    fn from(g: &DepthPidGains) -> Self {
        Self {
            kp_z: g.kp_z,
            ki_z: g.ki_z,
            theta_max: g.theta_max,
            kp_theta: g.kp_theta,
            kd_theta: g.kd_theta,
            kp_psi: g.kp_psi,
            kd_psi: g.kd_psi,
            fin_limit: g.fin_limit,
        }
    }
}

impl From<&AuvdiveDepthPidGains> for DepthPidGains {
    fn from(g: &AuvdiveDepthPidGains) -> Self {
        Self {
            kp_z: g.kp_z,
            ki_z: g.ki_z,
            theta_max: g.theta_max,
            kp_theta: g.kp_theta,
            kd_theta: g.kd_theta,
            kp_psi: g.kp_psi,
            kd_psi: g.kd_psi,
            fin_limit: g.fin_limit,
        }
    }
}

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

impl From<&PvsAutopilotGains> for AuvdivePvsAutopilotGains {
    fn from(g: &PvsAutopilotGains) -> Self {
        Self {
            omega_z: g.omega_z,
            kp_z: g.kp_z,
            t_z: g.t_z,
            kp_theta: g.kp_theta,
            kd_theta: g.kd_theta,
            ki_theta: g.ki_theta,
            k_w: g.k_w,
            t_nomoto: g.t_nomoto,
            k_nomoto: g.k_nomoto,
            omega_psi: g.omega_psi,
            zeta_psi: g.zeta_psi,
            r_max: g.r_max,
            lambda: g.lambda,
            phi_b: g.phi_b,
            k_d: g.k_d,
            k_sigma: g.k_sigma,
        }
    }
}

impl From<&AuvdivePvsAutopilotGains> for PvsAutopilotGains {
    fn from(g: &AuvdivePvsAutopilotGains) -> Self {
        Self {
            omega_z: g.omega_z,
            kp_z: g.kp_z,
            t_z: g.t_z,
            kp_theta: g.kp_theta,
            kd_theta: g.kd_theta,
            ki_theta: g.ki_theta,
            k_w: g.k_w,
            t_nomoto: g.t_nomoto,
            k_nomoto: g.k_nomoto,
            omega_psi: g.omega_psi,
            zeta_psi: g.zeta_psi,
            r_max: g.r_max,
            lambda: g.lambda,
            phi_b: g.phi_b,
            k_d: g.k_d,
            k_sigma: g.k_sigma,
            // The C struct has no vehicle: the peer's signs (its REMUS 100).
            ..PvsAutopilotGains::default()
        }
    }
}

impl From<&AuvdiveMeasurement> for Measurement {
    fn from(m: &AuvdiveMeasurement) -> Self {
        // The C frame has no water-track channel yet: the speed through water is taken as
        // the surge over ground (exact in still water).
        Measurement::still_water(m.t, Vector6::from(m.eta), Vector6::from(m.nu))
    }
}

impl From<&AuvdiveReference> for Reference {
    fn from(r: &AuvdiveReference) -> Self {
        Self {
            z_d: r.z_d,
            psi_d: r.psi_d,
            r_d: [0.0; 2],
            n_d: r.n_d,
        }
    }
}

impl From<Actuators> for AuvdiveCommand {
    fn from(a: Actuators) -> Self {
        Self {
            delta_s: a.delta_s,
            delta_r: a.delta_r,
            n: a.n,
        }
    }
}

/// The basis block with code `code`, if any (for tests and tools).
pub fn block_from_code(code: u32) -> Option<BasisBlock> {
    BLOCKS.get(code as usize).copied()
}
