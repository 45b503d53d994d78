//! Create a controller from TOML text (hosts with std): the `[controller]` table of a scenario
//! file, parsed and validated by auvdive-sim exactly as `auvdive run` does.

use crate::{
    AUVDIVE_ERR_INVALID_PARAMETER, AUVDIVE_ERR_PARSE, AUVDIVE_ERR_UNSUPPORTED, AuvdiveController,
    AuvdiveError, fail, install, pointer_error,
};
use auvdive_sim::scenario::build_controller;
use auvdive_sim::scenario::file::ControllerSection;
use auvdive_sim::toml_input::{TomlSource, parse_toml};
use core::ffi::{CStr, c_char};

/// The document: a `[controller]` table; other top-level keys are ignored, so a whole
/// scenario file may be passed.
#[derive(Debug, serde::Deserialize)]
struct Document {
    controller: ControllerSection,
}

/// The controller a `[controller]` table describes, or the error to report.
// The error is the C struct the caller receives; it is built once, at create.
#[allow(clippy::result_large_err)]
fn controller_from_toml(text: &str) -> Result<AuvdiveController, AuvdiveError> {
    let src = TomlSource::new("<auvdive_create_from_toml>", text);
    let doc: Document = parse_toml(&src).map_err(|e| {
        AuvdiveError::new(AUVDIVE_ERR_PARSE, "controller", f64::NAN, &e.to_string())
    })?;
    if matches!(doc.controller, ControllerSection::Lqr { .. }) {
        return Err(AuvdiveError::new(
            AUVDIVE_ERR_UNSUPPORTED,
            "controller.kind",
            f64::NAN,
            "kind \"lqr\" is designed from a vehicle model and is not exposed by the C ABI",
        ));
    }
    let built = build_controller(&src, &doc.controller).map_err(|e| {
        let (field, code) = match &e {
            auvdive_sim::Error::Invalid { key, .. } => {
                (key.as_str(), AUVDIVE_ERR_INVALID_PARAMETER)
            }
            _ => ("controller", AUVDIVE_ERR_PARSE),
        };
        AuvdiveError::new(code, field, f64::NAN, &e.to_string())
    })?;
    Ok(AuvdiveController::new(built))
}

/// Create a controller from NUL-terminated UTF-8 TOML text holding a `[controller]` table in
/// the scenario files' schema (`kind = "nn-backstepping"`, `gains = {..}`, `mode`, `bounding`,
/// `basis`; `depth-pid`; `pvs-autopilot`; `nn-backstepping-robust`; `sliding-mode`;
/// `backstepping`; `open-loop` with `schedule`). Other top-level tables
/// are ignored, so a whole scenario file may be passed. Results as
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
    if toml.is_null() {
        // SAFETY: the caller's contract.
        return unsafe { fail(out, error, pointer_error(crate::AUVDIVE_ERR_NULL, "toml")) };
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    let text = unsafe { CStr::from_ptr(toml) };
    let Ok(text) = text.to_str() else {
        let e = AuvdiveError::new(AUVDIVE_ERR_PARSE, "toml", f64::NAN, "not valid UTF-8");
        // SAFETY: the caller's contract.
        return unsafe { fail(out, error, e) };
    };
    match controller_from_toml(text) {
        // SAFETY: the caller's contract.
        Ok(c) => unsafe { install(c, out, error) },
        // SAFETY: the caller's contract.
        Err(e) => unsafe { fail(out, error, e) },
    }
}
