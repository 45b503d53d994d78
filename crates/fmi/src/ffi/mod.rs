//! The FMI 3.0 C functions. Each checks its pointers, calls the safe `Instance` inside
//! `catch_unwind` (a panic becomes `fmi3Fatal`, never an unwind into the importing tool) and
//! reports every refusal through the importer's logger, naming the function and the value.
//!
//! # Safety
//! Every function is `unsafe`: its contract is the FMI 3.0 standard's. An instance pointer is
//! one an fmi3Instantiate function returned and fmi3FreeInstance has not freed; arrays have the
//! lengths passed beside them; strings are NUL-terminated; calls on one instance are not
//! concurrent. NULL pointers are checked and refused.
// The names are the standard's; the safety contract is the module's (above), not per function.
#![allow(non_snake_case, clippy::missing_safety_doc)]

mod lifecycle;
mod model_exchange;
mod step;
mod unsupported;
mod values;

pub use lifecycle::*;
pub use model_exchange::*;
pub use step::*;
pub use unsupported::*;
pub use values::*;

use crate::instance::{Instance, Saved};
use crate::variables::Type;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

type Status = c_int;
const OK: Status = 0;
const WARNING: Status = 1;
const ERROR: Status = 3;
const FATAL: Status = 4;

type LogMessage = Option<
    unsafe extern "C" fn(
        env: *mut c_void,
        status: Status,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// What `fmi3Instance` points to.
struct Handle {
    instance: Instance,
    env: *mut c_void,
    log: LogMessage,
}

impl Handle {
    fn log(&self, status: Status, category: &CStr, message: &str) {
        log_to(self.log, self.env, status, category, message);
    }
}

fn log_to(log: LogMessage, env: *mut c_void, status: Status, category: &CStr, message: &str) {
    let Some(f) = log else { return };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the importer gave this callback for this environment; both strings live
    // across the call.
    unsafe { f(env, status, category.as_ptr(), text.as_ptr()) };
}

/// The handle behind `instance`, or None for a null pointer.
///
/// # Safety
/// `instance` is null or a pointer returned by an fmi3Instantiate function and not freed.
unsafe fn handle<'a>(instance: *mut c_void) -> Option<&'a mut Handle> {
    // SAFETY: per the contract above, a non-null `instance` is a live, exclusive Box<Handle>
    // (FMI calls on one instance are not concurrent).
    unsafe { instance.cast::<Handle>().as_mut() }
}

/// Run `f` on the instance; a refusal is logged as an error, a panic as fatal.
fn with(
    instance: *mut c_void,
    function: &str,
    f: impl FnOnce(&mut Instance) -> Result<Status, String>,
) -> Status {
    // SAFETY: the importer passes what its fmi3Instantiate call returned.
    let Some(h) = (unsafe { handle(instance) }) else {
        return ERROR;
    };
    match catch_unwind(AssertUnwindSafe(|| f(&mut h.instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            h.log(ERROR, c"logStatusError", &format!("{function}: {message}"));
            ERROR
        }
        Err(_) => {
            h.log(
                FATAL,
                c"logStatusError",
                &format!("{function}: internal error (panic)"),
            );
            FATAL
        }
    }
}

/// A slice from a C array (empty for n = 0, whatever the pointer).
///
/// # Safety
/// When n > 0, `p` points to n readable values.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err("a NULL array".into());
    }
    // SAFETY: per the contract above.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array.
///
/// # Safety
/// When n > 0, `p` points to n writable values.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err("a NULL array".into());
    }
    // SAFETY: per the contract above.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A string argument.
///
/// # Safety
/// `p` is null or a NUL-terminated string.
unsafe fn string<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: per the contract above.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// Write through an out-pointer when it is not null.
///
/// # Safety
/// `p` is null or writable.
unsafe fn put<T>(p: *mut T, v: T) {
    // SAFETY: per the contract above.
    if let Some(p) = unsafe { p.as_mut() } {
        *p = v;
    }
}

fn instantiate(
    name: *const c_char,
    token: *const c_char,
    resources: *const c_char,
    env: *mut c_void,
    log: LogMessage,
    model_exchange: bool,
) -> *mut c_void {
    let made = catch_unwind(|| {
        // SAFETY: FMI passes NUL-terminated strings (or NULL, refused).
        let (token, resources) = unsafe {
            let _ = string(name, "instanceName")?;
            (
                string(token, "instantiationToken")?,
                string(resources, "resourcePath")?,
            )
        };
        Instance::new(Path::new(resources), token, model_exchange)
    });
    match made {
        Ok(Ok(instance)) => Box::into_raw(Box::new(Handle { instance, env, log })).cast(),
        Ok(Err(message)) => {
            log_to(
                log,
                env,
                ERROR,
                c"logStatusError",
                &format!("fmi3Instantiate: {message}"),
            );
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// OK for an empty request, else the refusal for a type or kind these FMUs have none of.
fn empty(n: usize, type_name: &str) -> Result<Status, String> {
    if n == 0 {
        Ok(OK)
    } else {
        Err(format!("these FMUs have no {type_name} variables"))
    }
}
