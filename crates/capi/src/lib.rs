//! # auvdive-capi
//!
//! A C ABI over the controllers of `auvdive-core`, for vehicle software written in C or C++
//! (autopilots, MOOS-IvP and ROS 2 nodes, firmware). The header `include/auvdive.h` is
//! generated from this crate by cbindgen (a test fails when it is stale; regenerate with
//! `AUVDIVE_BLESS=1 cargo test -p auvdive-capi --test header`). See `docs/c-abi.md`.
//!
//! - Create a controller from a `#[repr(C)]` gains struct (`auvdive_nn_backstepping_create`,
//!   `auvdive_nn_backstepping_robust_create`, `auvdive_sliding_mode_create`,
//!   `auvdive_backstepping_create`, `auvdive_depth_pid_create`, `auvdive_pvs_autopilot_create`,
//!   `auvdive_lqr_create`; each struct but the LQR schedule has its `*_default`, the schedule is
//!   designed on a host by `auvdive_lqr_gains_from_toml`) or, with the `std` feature (default), from TOML text in the scenario files' `[controller]` schema
//!   (`auvdive_create_from_toml`). Every value is validated; a failure returns an
//!   `AUVDIVE_ERR_*` code and fills an optional [`AuvdiveError`]. Create allocates the
//!   controller once.
//! - `auvdive_step` never allocates and returns the step's health (0 ok, 1 held bad input,
//!   2 held bad dt, 3 held bad output, 4 held stale input) or a negative status for a null or misaligned pointer.
//! - `auvdive_reset`, `auvdive_destroy`, `auvdive_version`, `auvdive_abi_version`,
//!   `auvdive_kind`, `auvdive_diagnostic_count`, `auvdive_diagnostic_name`.
//!
//! No panic is reachable from the ABI by design: every pointer is checked for null and
//! alignment, there is no unwrap, and indexing goes through `get` (clippy's
//! `indexing_slicing`, `unwrap_used`, `expect_used` and `panic` are denied in this crate). Should
//! a panic happen anyway (a bug in the core), it cannot unwind into C: an `extern "C"` function
//! aborts the process on a panic.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::undocumented_unsafe_blocks
)]
// The field docs are C-facing: cbindgen copies them into include/auvdive.h, where a unit in
// brackets (`[rad]`) reads as it should, and an escaped `\[rad\]` would not.
#![allow(rustdoc::broken_intra_doc_links)]

extern crate alloc;

mod create;
mod gains;
mod gains_baselines;
mod gains_lqr;
mod gains_robust;
mod mirror;
mod types;

#[cfg(feature = "std")]
mod from_toml;

pub use create::*;
#[cfg(feature = "std")]
pub use from_toml::{auvdive_create_from_toml, auvdive_lqr_gains_from_toml};
pub use gains::*;
pub use gains_baselines::*;
pub use gains_lqr::*;
pub use gains_robust::*;
pub use types::*;

use auvdive_core::controllers::{AnyController, ControllerKind, Health};
use auvdive_core::vehicles::ParamError;
use core::ffi::c_char;

/// Version of the layout of the structs and the meaning of the codes in this header; the
/// library's `auvdive_abi_version()` must return the same number.
pub const AUVDIVE_ABI_VERSION: u32 = 1;

/// Success.
pub const AUVDIVE_OK: i32 = 0;
/// Step health: inputs valid, the command is fresh.
pub const AUVDIVE_HEALTH_OK: i32 = 0;
/// Step health: a non-finite measurement or reference; the last safe command is held.
pub const AUVDIVE_HEALTH_HELD_BAD_INPUT: i32 = 1;
/// Step health: dt outside [1e-6, 10] s (or non-finite); the last safe command is held.
pub const AUVDIVE_HEALTH_HELD_BAD_DT: i32 = 2;
/// Step health: the law's own result was non-finite; the last safe command is held.
pub const AUVDIVE_HEALTH_HELD_BAD_OUTPUT: i32 = 3;
/// Step health: a measurement has not changed for an implausible time (a frozen sensor); the
/// last safe command is held. (Reported by the simulator's input guard, which this ABI does not
/// run; a controller stepped through the ABI does not return it today.)
pub const AUVDIVE_HEALTH_HELD_STALE_INPUT: i32 = 4;
/// A required pointer was NULL.
pub const AUVDIVE_ERR_NULL: i32 = -1;
/// A pointer was not aligned for its type.
pub const AUVDIVE_ERR_MISALIGNED: i32 = -2;
/// A gain or option is out of range (the error names it).
pub const AUVDIVE_ERR_INVALID_PARAMETER: i32 = -3;
/// TOML text that does not parse, is not UTF-8, or does not fit the schema.
pub const AUVDIVE_ERR_PARSE: i32 = -4;
/// A controller kind this ABI does not expose.
pub const AUVDIVE_ERR_UNSUPPORTED: i32 = -5;
/// An index out of range.
pub const AUVDIVE_ERR_INDEX: i32 = -6;
/// A caller buffer too small for the result.
pub const AUVDIVE_ERR_BUFFER_TOO_SMALL: i32 = -7;
/// Memory for the controller could not be allocated.
pub const AUVDIVE_ERR_OUT_OF_MEMORY: i32 = -8;

/// Controller kind: the paper's NN adaptive backstepping (`nn-backstepping`).
pub const AUVDIVE_KIND_NN_BACKSTEPPING: u32 = 1;
/// Controller kind: the cascaded depth PID (`depth-pid`).
pub const AUVDIVE_KIND_DEPTH_PID: u32 = 2;
/// Controller kind: the PythonVehicleSimulator autopilot (`pvs-autopilot`).
pub const AUVDIVE_KIND_PVS_AUTOPILOT: u32 = 3;
/// Controller kind: an open-loop schedule (`open-loop`; from TOML only).
pub const AUVDIVE_KIND_OPEN_LOOP: u32 = 4;
/// Controller kind: the saturation-aware form of the paper's controller
/// (`nn-backstepping-robust`).
pub const AUVDIVE_KIND_NN_BACKSTEPPING_ROBUST: u32 = 5;
/// Controller kind: the sliding-mode baseline (`sliding-mode`).
pub const AUVDIVE_KIND_SLIDING_MODE: u32 = 6;
/// Controller kind: the plain backstepping baseline (`backstepping`).
pub const AUVDIVE_KIND_BACKSTEPPING: u32 = 7;
/// Controller kind: the scheduled LQR baseline (`lqr`), its schedule designed from a vehicle
/// model (`auvdive_lqr_gains_from_toml`).
pub const AUVDIVE_KIND_LQR: u32 = 8;

// The codes above are the registry's (core `controllers::registry`), and the diagnostics
// buffer is core's size: a change there fails this build instead of the ABI.
const _: () = {
    assert!(AUVDIVE_KIND_NN_BACKSTEPPING == ControllerKind::NnBackstepping as u32);
    assert!(AUVDIVE_KIND_DEPTH_PID == ControllerKind::DepthPid as u32);
    assert!(AUVDIVE_KIND_PVS_AUTOPILOT == ControllerKind::PvsAutopilot as u32);
    assert!(AUVDIVE_KIND_OPEN_LOOP == ControllerKind::OpenLoop as u32);
    assert!(AUVDIVE_KIND_NN_BACKSTEPPING_ROBUST == ControllerKind::NnBacksteppingRobust as u32);
    assert!(AUVDIVE_KIND_SLIDING_MODE == ControllerKind::SlidingMode as u32);
    assert!(AUVDIVE_KIND_BACKSTEPPING == ControllerKind::Backstepping as u32);
    assert!(AUVDIVE_KIND_LQR == ControllerKind::Lqr as u32);
    assert!(AUVDIVE_MAX_DIAGNOSTICS == auvdive_core::controllers::MAX_DIAGNOSTICS);
};

/// An opaque controller handle: create it with an `auvdive_*_create` function, free it with
/// `auvdive_destroy`. It wraps core's registry dispatch directly.
#[derive(Debug, Clone)]
pub struct AuvdiveController {
    inner: AnyController,
}

impl AuvdiveController {
    pub(crate) fn new(inner: AnyController) -> Self {
        Self { inner }
    }

    /// The kind code `AUVDIVE_KIND_*`.
    pub fn kind(&self) -> u32 {
        self.inner.kind() as u32
    }

    /// Names of the diagnostic values, in order.
    pub fn diagnostic_names(&self) -> &'static [&'static str] {
        self.inner.diagnostic_names()
    }

    /// One control period (what `auvdive_step` calls after its pointer checks).
    pub fn step(
        &mut self,
        m: &AuvdiveMeasurement,
        r: &AuvdiveReference,
        dt: f64,
        command: &mut AuvdiveCommand,
        diagnostics: Option<&mut AuvdiveDiagnostics>,
    ) -> Health {
        let mut values = [0.0; AUVDIVE_MAX_DIAGNOSTICS];
        let count = self.diagnostic_names().len();
        // Every kind's count fits (asserted by the registry), so the slice always exists.
        let slot = values.get_mut(..count).unwrap_or_default();
        let (out, health) = self.inner.step(&m.into(), &r.into(), dt, slot);
        *command = out.into();
        if let Some(d) = diagnostics {
            d.kind = self.kind();
            d.count = count as u32;
            d.values = values;
        }
        health
    }

    /// Back to the state right after create.
    pub fn reset(&mut self) {
        self.inner.reset();
    }
}

fn health_code(h: Health) -> i32 {
    match h {
        Health::Ok => AUVDIVE_HEALTH_OK,
        Health::HeldBadInput => AUVDIVE_HEALTH_HELD_BAD_INPUT,
        Health::HeldBadDt => AUVDIVE_HEALTH_HELD_BAD_DT,
        Health::HeldBadOutput => AUVDIVE_HEALTH_HELD_BAD_OUTPUT,
        Health::HeldStaleInput => AUVDIVE_HEALTH_HELD_STALE_INPUT,
    }
}

/// A shared reference from a C pointer: `Err(code)` when it is null or misaligned.
///
/// # Safety
/// A non-null, aligned `p` must point to a valid `T` that nothing mutates for `'a`.
unsafe fn from_ptr<'a, T>(p: *const T) -> Result<&'a T, i32> {
    if p.is_null() {
        Err(AUVDIVE_ERR_NULL)
    } else if !p.is_aligned() {
        Err(AUVDIVE_ERR_MISALIGNED)
    } else {
        // SAFETY: non-null and aligned here; validity is the caller's contract.
        Ok(unsafe { &*p })
    }
}

/// An exclusive reference from a C pointer: `Err(code)` when it is null or misaligned.
///
/// # Safety
/// A non-null, aligned `p` must point to a valid `T` that nothing else accesses for `'a`.
unsafe fn from_mut_ptr<'a, T>(p: *mut T) -> Result<&'a mut T, i32> {
    if p.is_null() {
        Err(AUVDIVE_ERR_NULL)
    } else if !p.is_aligned() {
        Err(AUVDIVE_ERR_MISALIGNED)
    } else {
        // SAFETY: non-null and aligned here; validity and exclusivity are the caller's contract.
        Ok(unsafe { &mut *p })
    }
}

/// Write `e` to `error` if the caller gave one; returns `e.code`.
///
/// # Safety
/// `error` is null or points to writable memory for an `AuvdiveError`.
pub(crate) unsafe fn report(error: *mut AuvdiveError, e: AuvdiveError) -> i32 {
    // SAFETY: the caller's contract; null and misaligned pointers are skipped.
    if let Ok(slot) = unsafe { from_mut_ptr(error) } {
        *slot = e;
    }
    e.code
}

pub(crate) fn param_error(field_prefix: &str, e: &ParamError) -> AuvdiveError {
    let mut field = [0u8; AUVDIVE_ERROR_FIELD_LEN];
    let n = join(&mut field, &[field_prefix, e.name]);
    let field = core::str::from_utf8(field.get(..n).unwrap_or(&[])).unwrap_or(e.name);
    let mut msg = [0u8; AUVDIVE_ERROR_MESSAGE_LEN];
    let n = join(&mut msg, &[field, " must be ", e.requirement]);
    let msg = core::str::from_utf8(msg.get(..n).unwrap_or(&[])).unwrap_or(e.requirement);
    AuvdiveError::new(AUVDIVE_ERR_INVALID_PARAMETER, field, e.value, msg)
}

/// Concatenate `parts` into `buf` (truncated); returns the length.
fn join(buf: &mut [u8], parts: &[&str]) -> usize {
    let mut n = 0;
    for b in parts.iter().flat_map(|p| p.bytes()) {
        let Some(slot) = buf.get_mut(n) else { break };
        *slot = b;
        n += 1;
    }
    n
}

/// Move `c` to the heap and hand it to `out`.
///
/// # Safety
/// `out` must be valid for writing a pointer (checked for null and alignment here).
pub(crate) unsafe fn install(
    c: AuvdiveController,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    let slot = match unsafe { from_mut_ptr(out) } {
        Ok(s) => s,
        Err(code) => {
            // SAFETY: the caller's contract on `error`.
            return unsafe { report(error, AuvdiveError::new(code, "out", f64::NAN, "no out")) };
        }
    };
    let layout = core::alloc::Layout::new::<AuvdiveController>();
    // SAFETY: the layout has non-zero size (the controller holds data).
    let p = unsafe { alloc::alloc::alloc(layout) }.cast::<AuvdiveController>();
    if p.is_null() {
        *slot = core::ptr::null_mut();
        // SAFETY: the caller's contract on `error`.
        return unsafe {
            report(
                error,
                AuvdiveError::new(AUVDIVE_ERR_OUT_OF_MEMORY, "", f64::NAN, "out of memory"),
            )
        };
    }
    // SAFETY: `p` is freshly allocated with the layout of `AuvdiveController` and non-null.
    unsafe { p.write(c) };
    *slot = p;
    AUVDIVE_OK
}

/// Null `*out` (when `out` is usable) and report `e`.
///
/// # Safety
/// `out` is null or valid for writing a pointer; `error` is null or valid for writing.
pub(crate) unsafe fn fail(
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
    e: AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    if let Ok(slot) = unsafe { from_mut_ptr(out) } {
        *slot = core::ptr::null_mut();
    }
    // SAFETY: the caller's contract.
    unsafe { report(error, e) }
}

fn null_arg(name: &str) -> AuvdiveError {
    AuvdiveError::new(
        AUVDIVE_ERR_NULL,
        name,
        f64::NAN,
        "a required pointer is NULL",
    )
}

fn pointer_error(code: i32, name: &str) -> AuvdiveError {
    if code == AUVDIVE_ERR_NULL {
        null_arg(name)
    } else {
        AuvdiveError::new(
            code,
            name,
            f64::NAN,
            "a pointer is not aligned for its type",
        )
    }
}

/// The library version (`CARGO_PKG_VERSION`), a static NUL-terminated string.
#[unsafe(no_mangle)]
pub extern "C" fn auvdive_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The ABI version the library was built with; compare with `AUVDIVE_ABI_VERSION`.
#[unsafe(no_mangle)]
pub extern "C" fn auvdive_abi_version() -> u32 {
    AUVDIVE_ABI_VERSION
}

/// One control period of length `dt` [s]: reads `measurement` and `reference`, writes the
/// command to `command` and, if `diagnostics` is not NULL, the step's telemetry. Never
/// allocates. Returns the health (`AUVDIVE_HEALTH_*`, ≥ 0; on a held step `command` is the
/// last safe command) or, for a NULL or misaligned pointer, `AUVDIVE_ERR_NULL` or
/// `AUVDIVE_ERR_MISALIGNED` with nothing written and the controller untouched.
///
/// # Safety
/// `ctrl` is null or a live handle from a create function, used by one thread at a time;
/// the other pointers are null or valid for their types.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_step(
    ctrl: *mut AuvdiveController,
    measurement: *const AuvdiveMeasurement,
    reference: *const AuvdiveReference,
    dt: f64,
    command: *mut AuvdiveCommand,
    diagnostics: *mut AuvdiveDiagnostics,
) -> i32 {
    // SAFETY: the caller's contract on each pointer.
    let checked = unsafe {
        (
            from_mut_ptr(ctrl),
            from_ptr(measurement),
            from_ptr(reference),
            from_mut_ptr(command),
        )
    };
    let (c, m, r, cmd) = match checked {
        (Ok(c), Ok(m), Ok(r), Ok(cmd)) => (c, m, r, cmd),
        (Err(e), ..) | (_, Err(e), ..) | (_, _, Err(e), _) | (.., Err(e)) => return e,
    };
    let diag = if diagnostics.is_null() {
        None
    } else {
        // SAFETY: the caller's contract.
        match unsafe { from_mut_ptr(diagnostics) } {
            Ok(d) => Some(d),
            Err(e) => return e,
        }
    };
    health_code(c.step(m, r, dt, cmd, diag))
}

/// Reset the controller to its state right after create. Returns `AUVDIVE_OK` or a pointer
/// error.
///
/// # Safety
/// `ctrl` is null or a live handle, not used by another thread meanwhile.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_reset(ctrl: *mut AuvdiveController) -> i32 {
    // SAFETY: the caller's contract.
    match unsafe { from_mut_ptr(ctrl) } {
        Ok(c) => {
            c.reset();
            AUVDIVE_OK
        }
        Err(e) => e,
    }
}

/// Free a handle. NULL is a no-op. The handle must not be used afterwards.
///
/// # Safety
/// `ctrl` is null or a live handle from a create function, destroyed at most once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_destroy(ctrl: *mut AuvdiveController) {
    if !ctrl.is_null() && ctrl.is_aligned() {
        // SAFETY: the handle was allocated by `install` with the global allocator and the
        // layout of `AuvdiveController`, which is what `Box` uses; the caller gives it up.
        drop(unsafe { alloc::boxed::Box::from_raw(ctrl) });
    }
}

/// The controller's kind (`AUVDIVE_KIND_*`), or a negative pointer error.
///
/// # Safety
/// `ctrl` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_kind(ctrl: *const AuvdiveController) -> i32 {
    // SAFETY: the caller's contract.
    match unsafe { from_ptr(ctrl) } {
        Ok(c) => c.kind() as i32,
        Err(e) => e,
    }
}

/// How many diagnostic values the controller writes per step, or a negative pointer error.
///
/// # Safety
/// `ctrl` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_diagnostic_count(ctrl: *const AuvdiveController) -> i32 {
    // SAFETY: the caller's contract.
    match unsafe { from_ptr(ctrl) } {
        Ok(c) => c.diagnostic_names().len() as i32,
        Err(e) => e,
    }
}

/// Copy the name of diagnostic value `index` (ASCII, snake case, as in `timeseries.csv`) into
/// `buf` of `len` bytes, NUL-terminated. Returns the name's length, or `AUVDIVE_ERR_INDEX`,
/// `AUVDIVE_ERR_BUFFER_TOO_SMALL` (nothing written) or a pointer error.
///
/// # Safety
/// `ctrl` is null or a live handle; `buf` is null or writable for `len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_diagnostic_name(
    ctrl: *const AuvdiveController,
    index: u32,
    buf: *mut c_char,
    len: usize,
) -> i32 {
    // SAFETY: the caller's contract.
    let c = match unsafe { from_ptr(ctrl) } {
        Ok(c) => c,
        Err(e) => return e,
    };
    let Some(name) = c.diagnostic_names().get(index as usize) else {
        return AUVDIVE_ERR_INDEX;
    };
    if buf.is_null() {
        return AUVDIVE_ERR_NULL;
    }
    if len <= name.len() {
        return AUVDIVE_ERR_BUFFER_TOO_SMALL;
    }
    // SAFETY: `buf` is non-null and writable for `len` bytes by the caller's contract; c_char
    // has alignment 1.
    let out = unsafe { core::slice::from_raw_parts_mut(buf, len) };
    types::copy_c_str(out, name) as i32
}
