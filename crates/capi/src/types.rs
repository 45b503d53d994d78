//! The `#[repr(C)]` types of the ABI and their conversions to and from the core's types.
//!
//! Enumerations that C passes in (derivative mode, bounding, basis) are `u32` codes checked at
//! create time, never Rust enums: a C caller can put any integer in a field, and an out-of-range
//! Rust enum would be undefined behaviour.

use auvdive_core::controllers::nn_backstepping::{Basis, BasisBlock, MAX_BLOCKS};
use auvdive_core::controllers::{Measurement, Reference};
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

pub(crate) fn option_error(
    name: &'static str,
    value: u32,
    requirement: &'static str,
) -> ParamError {
    ParamError {
        name,
        value: f64::from(value),
        requirement,
    }
}

/// The basis of the first `n_blocks` codes `AUVDIVE_BLOCK_*` of `blocks` (errors name
/// `options.n_blocks` and `options.blocks`).
pub(crate) fn basis_from_codes(
    n_blocks: u32,
    blocks: &[u32; AUVDIVE_MAX_BASIS_BLOCKS],
) -> Result<Basis, ParamError> {
    let n = n_blocks as usize;
    let Some(codes) = blocks.get(..n).filter(|c| !c.is_empty()) else {
        return Err(option_error(
            "options.n_blocks",
            n_blocks,
            "1 to 12 with AUVDIVE_BASIS_CUSTOM",
        ));
    };
    let mut out = [BasisBlock::Bias; MAX_BLOCKS];
    for (dst, &code) in out.iter_mut().zip(codes) {
        *dst = *BLOCKS
            .get(code as usize)
            .ok_or_else(|| option_error("options.blocks", code, "a block code AUVDIVE_BLOCK_*"))?;
    }
    Basis::from_blocks(out.get(..n).unwrap_or(&[]))
}

/// The codes of a basis's blocks, as `basis_from_codes` reads them back.
pub(crate) fn codes_of(basis: &Basis) -> (u32, [u32; AUVDIVE_MAX_BASIS_BLOCKS]) {
    let mut codes = [0; AUVDIVE_MAX_BASIS_BLOCKS];
    for (dst, b) in codes.iter_mut().zip(basis.blocks()) {
        *dst = BLOCKS.iter().position(|x| x == b).unwrap_or(0) as u32;
    }
    (basis.blocks().len() as u32, codes)
}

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
