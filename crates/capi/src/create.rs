//! Default gains and create functions: every controller kind but `open-loop` (a schedule, from
//! TOML) can be made from plain structs, without TOML, std or any allocation but the handle's.
//! `lqr` has no defaults: its schedule is designed from a vehicle model on a host
//! (`auvdive_lqr_gains_from_toml`).

use crate::{
    AUVDIVE_OK, AnyController, AuvdiveBacksteppingGains, AuvdiveController, AuvdiveDepthPidGains,
    AuvdiveError, AuvdiveLqrGains, AuvdiveNnBacksteppingGains, AuvdiveNnBacksteppingOptions,
    AuvdiveNnBacksteppingRobustGains, AuvdiveNnBacksteppingRobustOptions, AuvdivePvsAutopilotGains,
    AuvdiveSlidingModeGains, fail, from_mut_ptr, from_ptr, install, param_error, pointer_error,
};
use auvdive_core::controllers::{
    Backstepping, BacksteppingGains, DepthPid, DepthPidGains, Lqr, NnBackstepping,
    NnBacksteppingGains, NnBacksteppingRobust, NnBacksteppingRobustGains, PvsAutopilot,
    PvsAutopilotGains, SlidingMode, SlidingModeGains,
};
use auvdive_core::vehicles::ParamError;

/// Write `value` to `out`: `AUVDIVE_OK`, or the pointer error with nothing written.
///
/// # Safety
/// `out` is null or points to writable memory for a `T`.
unsafe fn write_default<T>(out: *mut T, value: T) -> i32 {
    // SAFETY: the caller's contract.
    match unsafe { from_mut_ptr(out) } {
        Ok(slot) => {
            *slot = value;
            AUVDIVE_OK
        }
        Err(code) => code,
    }
}

/// `*p`, or `T::default()` when `p` is null; a misaligned `p` is the error naming `name`.
///
/// # Safety
/// `p` is null or points to a readable `T`.
// The error is the C struct the caller receives; it is built once, at create.
#[allow(clippy::result_large_err)]
unsafe fn read_or_default<T: Copy + Default>(p: *const T, name: &str) -> Result<T, AuvdiveError> {
    if p.is_null() {
        return Ok(T::default());
    }
    // SAFETY: the caller's contract.
    unsafe { from_ptr(p) }
        .copied()
        .map_err(|code| pointer_error(code, name))
}

/// Read `gains` and `options` (NULL: the defaults), build the controller with `build` and hand
/// it to `out`: what every create function does. A bad `gains` pointer is reported before a bad
/// `options` pointer.
///
/// # Safety
/// `gains` and `options` are null or readable; `out` and `error` are null or writable.
unsafe fn create_with_options<G: Copy, O: Copy + Default>(
    gains: *const G,
    options: *const O,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
    build: impl FnOnce(G, O) -> Result<AnyController, ParamError>,
) -> i32 {
    // SAFETY: the caller's contract.
    let g = match unsafe { from_ptr(gains) } {
        Ok(g) => *g,
        // SAFETY: the caller's contract.
        Err(code) => return unsafe { fail(out, error, pointer_error(code, "gains")) },
    };
    // SAFETY: the caller's contract.
    let o = match unsafe { read_or_default(options, "options") } {
        Ok(o) => o,
        // SAFETY: the caller's contract.
        Err(e) => return unsafe { fail(out, error, e) },
    };
    match build(g, o) {
        // SAFETY: the caller's contract.
        Ok(c) => unsafe { install(AuvdiveController::new(c), out, error) },
        // SAFETY: the caller's contract.
        Err(e) => unsafe { fail(out, error, param_error("", &e)) },
    }
}

/// [`create_with_options`] for a controller without options.
///
/// # Safety
/// As [`create_with_options`].
unsafe fn create<G: Copy>(
    gains: *const G,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
    build: impl FnOnce(G) -> Result<AnyController, ParamError>,
) -> i32 {
    // SAFETY: the caller's contract; a NULL `options` is never read.
    unsafe { create_with_options(gains, core::ptr::null::<()>(), out, error, |g, ()| build(g)) }
}

/// Fill `out` with the default gains of the NN backstepping controller (eq. 43, REMUS 100).
/// Returns `AUVDIVE_OK` or `AUVDIVE_ERR_NULL`/`AUVDIVE_ERR_MISALIGNED`.
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_gains_default(
    out: *mut AuvdiveNnBacksteppingGains,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&NnBacksteppingGains::default()).into()) }
}

/// Fill `out` with the default options (paper mode, paper bounding, `paper-69` basis).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_options_default(
    out: *mut AuvdiveNnBacksteppingOptions,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, AuvdiveNnBacksteppingOptions::default()) }
}

/// Fill `out` with the default gains of `nn-backstepping-robust` (REMUS 100 at 1.5 m/s, 20°
/// stern plane).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_robust_gains_default(
    out: *mut AuvdiveNnBacksteppingRobustGains,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&NnBacksteppingRobustGains::default()).into()) }
}

/// Fill `out` with the default options of `nn-backstepping-robust` (its 18-entry basis).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_robust_options_default(
    out: *mut AuvdiveNnBacksteppingRobustOptions,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, AuvdiveNnBacksteppingRobustOptions::default()) }
}

/// Fill `out` with the default depth-PID gains.
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_depth_pid_gains_default(out: *mut AuvdiveDepthPidGains) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&DepthPidGains::default()).into()) }
}

/// Fill `out` with the default PVS autopilot gains (the peer's).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_pvs_autopilot_gains_default(
    out: *mut AuvdivePvsAutopilotGains,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&PvsAutopilotGains::default()).into()) }
}

/// Fill `out` with the default sliding-mode gains (REMUS 100 at 1.5 m/s).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_sliding_mode_gains_default(
    out: *mut AuvdiveSlidingModeGains,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&SlidingModeGains::default()).into()) }
}

/// Fill `out` with the default backstepping-baseline gains (REMUS 100 at 1.5 m/s).
///
/// # Safety
/// `out` is null or points to writable memory for the struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_backstepping_gains_default(
    out: *mut AuvdiveBacksteppingGains,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe { write_default(out, (&BacksteppingGains::default()).into()) }
}

/// Create the paper's NN adaptive backstepping controller. `options` may be NULL (the
/// defaults). On success `*out` is the handle and the result is `AUVDIVE_OK`; on failure `*out`
/// is NULL, the result is an `AUVDIVE_ERR_*` code and `*error` (if not NULL) names the field.
///
/// # Safety
/// Each pointer is null or valid for its type (`gains`, `options` readable; `out`, `error`
/// writable).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_create(
    gains: *const AuvdiveNnBacksteppingGains,
    options: *const AuvdiveNnBacksteppingOptions,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create_with_options(gains, options, out, error, |g, o| {
            NnBackstepping::new(g.to_core()?, o.to_core()?).map(AnyController::NnBackstepping)
        })
    }
}

/// Create `nn-backstepping-robust`, the saturation-aware form (the controller to fly).
/// `options` may be NULL (the defaults). Results as `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_nn_backstepping_robust_create(
    gains: *const AuvdiveNnBacksteppingRobustGains,
    options: *const AuvdiveNnBacksteppingRobustOptions,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create_with_options(gains, options, out, error, |g, o| {
            NnBacksteppingRobust::new(g.to_core()?, o.to_core()?)
                .map(AnyController::NnBacksteppingRobust)
        })
    }
}

/// Create the cascaded depth PID. Results as `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_depth_pid_create(
    gains: *const AuvdiveDepthPidGains,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create(gains, out, error, |g| {
            DepthPid::new(g.to_core()?).map(AnyController::DepthPid)
        })
    }
}

/// Create the PythonVehicleSimulator depth and heading autopilot. Results as
/// `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_pvs_autopilot_create(
    gains: *const AuvdivePvsAutopilotGains,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create(gains, out, error, |g| {
            PvsAutopilot::new(g.to_core()?).map(AnyController::PvsAutopilot)
        })
    }
}

/// Create the sliding-mode depth baseline. Results as `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_sliding_mode_create(
    gains: *const AuvdiveSlidingModeGains,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create(gains, out, error, |g| {
            SlidingMode::new(g.to_core()?).map(AnyController::SlidingMode)
        })
    }
}

/// Create the plain backstepping baseline. Results as `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_backstepping_create(
    gains: *const AuvdiveBacksteppingGains,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create(gains, out, error, |g| {
            Backstepping::new(g.to_core()?).map(AnyController::Backstepping)
        })
    }
}

/// Create the `lqr` baseline from a designed schedule. Results as
/// `auvdive_nn_backstepping_create`.
///
/// # Safety
/// Each pointer is null or valid for its type.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_lqr_create(
    gains: *const AuvdiveLqrGains,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    unsafe {
        create(gains, out, error, |g| {
            Lqr::new(g.to_core()?).map(AnyController::Lqr)
        })
    }
}
