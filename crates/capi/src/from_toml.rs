//! Create a controller from TOML text (hosts with std): the `[controller]` table of a scenario
//! file, parsed and validated by auvdive-sim exactly as `auvdive run` does.

// The error is the C struct the caller receives, built once per call.
#![allow(clippy::result_large_err)]

use crate::{
    AUVDIVE_ERR_INVALID_PARAMETER, AUVDIVE_ERR_PARSE, AUVDIVE_OK, AuvdiveController, AuvdiveError,
    AuvdiveLqrGains, fail, from_mut_ptr, install, pointer_error, report,
};
use auvdive_core::controllers::{AnyController, Lqr};
use auvdive_sim::scenario::file::ControllerSection;
use auvdive_sim::scenario::{Scenario, build_controller};
use auvdive_sim::toml_input::{TomlSource, parse_toml};
use core::ffi::{CStr, c_char};
use std::path::Path;

/// The document: a `[controller]` table; other top-level keys are ignored, so a whole
/// scenario file may be passed.
#[derive(Debug, serde::Deserialize)]
struct Document {
    controller: ControllerSection,
}

/// The controller a `[controller]` table describes, or the error to report.
fn controller_from_toml(text: &str) -> Result<AuvdiveController, AuvdiveError> {
    let src = TomlSource::new("<auvdive_create_from_toml>", text);
    let doc: Document = parse_toml(&src).map_err(|e| {
        AuvdiveError::new(AUVDIVE_ERR_PARSE, "controller", f64::NAN, &e.to_string())
    })?;
    if matches!(doc.controller, ControllerSection::Lqr { .. }) {
        return lqr_scenario(&src).map(|g| AuvdiveController::new(AnyController::Lqr(g)));
    }
    let built = build_controller(&src, &doc.controller).map_err(|e| sim_error(&e))?;
    Ok(AuvdiveController::new(built))
}

/// The C error of a simulator error: an invalid value names its key, anything else is a parse
/// error of `controller`.
fn sim_error(e: &auvdive_sim::Error) -> AuvdiveError {
    let (field, code) = match e {
        auvdive_sim::Error::Invalid { key, .. } => (key.as_str(), AUVDIVE_ERR_INVALID_PARAMETER),
        _ => ("controller", AUVDIVE_ERR_PARSE),
    };
    AuvdiveError::new(code, field, f64::NAN, &e.to_string())
}

/// An `lqr` controller is designed from a vehicle: the text is a whole scenario (its vehicle,
/// timing and `[controller]`), built as `auvdive run` builds it; relative vehicle files resolve
/// against the working directory.
fn lqr_scenario(src: &TomlSource) -> Result<Lqr, AuvdiveError> {
    let scenario = Scenario::from_source(src, Path::new(".")).map_err(|e| sim_error(&e))?;
    match scenario.controller {
        AnyController::Lqr(c) => Ok(c),
        _ => Err(AuvdiveError::new(
            AUVDIVE_ERR_PARSE,
            "controller.kind",
            f64::NAN,
            "the scenario's controller is not lqr",
        )),
    }
}

/// Create a controller from NUL-terminated UTF-8 TOML text holding a `[controller]` table in
/// the scenario files' schema (`kind = "nn-backstepping"`, `gains = {..}`, `mode`, `bounding`,
/// `basis`; `depth-pid`; `pvs-autopilot`; `nn-backstepping-robust`; `sliding-mode`;
/// `backstepping`; `open-loop` with `schedule`; `lqr`, which is designed from a vehicle, so for
/// it the text is a whole scenario file). Other top-level tables are ignored, so a whole
/// scenario file may be passed. Results as
/// `auvdive_nn_backstepping_create`; parse errors give `AUVDIVE_ERR_PARSE` with the line and
/// column in `error->message`. Allocates (host use; needs the `std` feature).
///
/// # Safety
/// `toml` is null or a NUL-terminated string; `out` and `error` are null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_create_from_toml(
    toml: *const c_char,
    out: *mut *mut AuvdiveController,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    let text = match unsafe { text_of(toml) } {
        Ok(t) => t,
        // SAFETY: the caller's contract.
        Err(e) => return unsafe { fail(out, error, e) },
    };
    match controller_from_toml(text) {
        // SAFETY: the caller's contract.
        Ok(c) => unsafe { install(c, out, error) },
        // SAFETY: the caller's contract.
        Err(e) => unsafe { fail(out, error, e) },
    }
}

/// Design the `lqr` schedule of a whole scenario (NUL-terminated UTF-8 TOML, `[controller]
/// kind = "lqr"`, its vehicle and timing) into `*out`, for `auvdive_lqr_create` on a target
/// without std: design on the host, ship the numbers. Returns `AUVDIVE_OK` or an
/// `AUVDIVE_ERR_*` code with `*error` (if not NULL) filled; `*out` is written only on success.
/// Allocates (host use; needs the `std` feature).
///
/// # Safety
/// `toml` is null or a NUL-terminated string; `out` and `error` are null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn auvdive_lqr_gains_from_toml(
    toml: *const c_char,
    out: *mut AuvdiveLqrGains,
    error: *mut AuvdiveError,
) -> i32 {
    // SAFETY: the caller's contract.
    let designed = unsafe { text_of(toml) }
        .and_then(|text| lqr_scenario(&TomlSource::new("<auvdive_lqr_gains_from_toml>", text)));
    match designed {
        // SAFETY: the caller's contract.
        Ok(c) => match unsafe { from_mut_ptr(out) } {
            Ok(slot) => {
                *slot = AuvdiveLqrGains::from(c.gains());
                AUVDIVE_OK
            }
            // SAFETY: the caller's contract.
            Err(code) => unsafe { report(error, pointer_error(code, "out")) },
        },
        // SAFETY: the caller's contract.
        Err(e) => unsafe { report(error, e) },
    }
}

/// The UTF-8 text of a C string.
///
/// # Safety
/// `toml` is null or a NUL-terminated string that outlives `'a`.
unsafe fn text_of<'a>(toml: *const c_char) -> Result<&'a str, AuvdiveError> {
    if toml.is_null() {
        return Err(pointer_error(crate::AUVDIVE_ERR_NULL, "toml"));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(toml) }
        .to_str()
        .map_err(|_| AuvdiveError::new(AUVDIVE_ERR_PARSE, "toml", f64::NAN, "not valid UTF-8"))
}
