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

/// FMI 3.0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Logging is always on: only refusals and the end of a run are logged.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    _logging_on: bool,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    with(instance, "fmi3SetDebugLogging", |_| Ok(OK))
}

/// Instantiate a vehicle FMU for model exchange.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    name: *const c_char,
    token: *const c_char,
    resources: *const c_char,
    _visible: bool,
    _logging_on: bool,
    env: *mut c_void,
    log: LogMessage,
) -> *mut c_void {
    instantiate(name, token, resources, env, log, true)
}

/// Instantiate for co-simulation.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    name: *const c_char,
    token: *const c_char,
    resources: *const c_char,
    _visible: bool,
    _logging_on: bool,
    _event_mode_used: bool,
    _early_return_allowed: bool,
    _required: *const u32,
    _n_required: usize,
    env: *mut c_void,
    log: LogMessage,
    _intermediate_update: *mut c_void,
) -> *mut c_void {
    instantiate(name, token, resources, env, log, false)
}

/// Scheduled execution is not offered.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _name: *const c_char,
    _token: *const c_char,
    _resources: *const c_char,
    _visible: bool,
    _logging_on: bool,
    env: *mut c_void,
    log: LogMessage,
    _clock_update: *mut c_void,
    _lock: *mut c_void,
    _unlock: *mut c_void,
) -> *mut c_void {
    let message = "fmi3InstantiateScheduledExecution: these FMUs offer co-simulation \
                   (and model exchange for the vehicle) only";
    log_to(log, env, ERROR, c"logStatusError", message);
    std::ptr::null_mut()
}

/// Free an instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        // SAFETY: a pointer from an fmi3Instantiate function, freed once (FMI's contract).
        drop(unsafe { Box::from_raw(instance.cast::<Handle>()) });
    }
}

/// Enter initialisation (startTime must be 0: scenarios start there).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start: f64,
    _stop_defined: bool,
    _stop: f64,
) -> Status {
    with(instance, "fmi3EnterInitializationMode", |i| {
        i.enter_initialization(start).map(|_| OK)
    })
}

/// Leave initialisation: the engine is built from the parameters set.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Status {
    with(instance, "fmi3ExitInitializationMode", |i| {
        i.exit_initialization().map(|_| OK)
    })
}

/// Event mode (model exchange): nothing happens at events.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: *mut c_void) -> Status {
    with(instance, "fmi3EnterEventMode", |_| Ok(OK))
}

/// Terminate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Status {
    with(instance, "fmi3Terminate", |i| {
        i.terminate();
        Ok(OK)
    })
}

/// Reset to the exported parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Status {
    with(instance, "fmi3Reset", |i| i.reset().map(|_| OK))
}

fn check_counts(n_vr: usize, n_values: usize) -> Result<(), String> {
    if n_vr != n_values {
        return Err(format!(
            "{n_vr} value references but {n_values} values (every variable is a scalar)"
        ));
    }
    Ok(())
}

/// Read Float64 variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vr: usize,
    values: *mut f64,
    n_values: usize,
) -> Status {
    with(instance, "fmi3GetFloat64", |i| {
        check_counts(n_vr, n_values)?;
        // SAFETY: FMI passes arrays of the given lengths.
        let (vrs, values) = unsafe { (slice(vrs, n_vr)?, slice_mut(values, n_values)?) };
        for (vr, out) in vrs.iter().zip(values) {
            *out = i.get(*vr)?;
        }
        Ok(OK)
    })
}

/// Set Float64 inputs and parameters.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vr: usize,
    values: *const f64,
    n_values: usize,
) -> Status {
    with(instance, "fmi3SetFloat64", |i| {
        check_counts(n_vr, n_values)?;
        // SAFETY: FMI passes arrays of the given lengths.
        let (vrs, values) = unsafe { (slice(vrs, n_vr)?, slice(values, n_values)?) };
        for (vr, v) in vrs.iter().zip(values) {
            i.check_type(*vr, Type::Float64)?;
            i.set(*vr, *v)?;
        }
        Ok(OK)
    })
}

/// Read Int32 variables (the health code).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: *mut c_void,
    vrs: *const u32,
    n_vr: usize,
    values: *mut i32,
    n_values: usize,
) -> Status {
    with(instance, "fmi3GetInt32", |i| {
        check_counts(n_vr, n_values)?;
        // SAFETY: FMI passes arrays of the given lengths.
        let (vrs, values) = unsafe { (slice(vrs, n_vr)?, slice_mut(values, n_values)?) };
        for (vr, out) in vrs.iter().zip(values) {
            i.check_type(*vr, Type::Int32)?;
            *out = i.get(*vr)? as i32;
        }
        Ok(OK)
    })
}

/// No Int32 variable can be set (health, the only one, is an output).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vr: usize,
    _values: *const i32,
    _n_values: usize,
) -> Status {
    with(instance, "fmi3SetInt32", |_| {
        if n_vr == 0 {
            Ok(OK)
        } else {
            Err("the only Int32 variable, health, is an output".into())
        }
    })
}

/// The types these FMUs have no variable of: any value reference is refused.
macro_rules! no_variables_of_type {
    ($get:ident, $set:ident, $t:ty, $name:literal) => {
        #[doc = concat!("No ", $name, " variables: refused unless empty.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            _vrs: *const u32,
            n_vr: usize,
            _values: *mut $t,
            _n_values: usize,
        ) -> Status {
            with(instance, stringify!($get), |_| empty(n_vr, $name))
        }

        #[doc = concat!("No ", $name, " variables: refused unless empty.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            _vrs: *const u32,
            n_vr: usize,
            _values: *const $t,
            _n_values: usize,
        ) -> Status {
            with(instance, stringify!($set), |_| empty(n_vr, $name))
        }
    };
}

fn empty(n: usize, type_name: &str) -> Result<Status, String> {
    if n == 0 {
        Ok(OK)
    } else {
        Err(format!("these FMUs have no {type_name} variables"))
    }
}

no_variables_of_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_variables_of_type!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_variables_of_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_variables_of_type!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_variables_of_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_variables_of_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_variables_of_type!(fmi3GetInt64, fmi3SetInt64, i64, "Int64");
no_variables_of_type!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
no_variables_of_type!(fmi3GetBoolean, fmi3SetBoolean, bool, "Boolean");
no_variables_of_type!(fmi3GetString, fmi3SetString, *const c_char, "String");

/// No Binary variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vr: usize,
    _sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> Status {
    with(instance, "fmi3GetBinary", |_| empty(n_vr, "Binary"))
}

/// No Binary variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vr: usize,
    _sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> Status {
    with(instance, "fmi3SetBinary", |_| empty(n_vr, "Binary"))
}

/// No clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vr: usize,
    _values: *mut bool,
) -> Status {
    with(instance, "fmi3GetClock", |_| empty(n_vr, "Clock"))
}

/// No clocks.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vr: usize,
    _values: *const bool,
) -> Status {
    with(instance, "fmi3SetClock", |_| empty(n_vr, "Clock"))
}

/// Refuse a function these FMUs do not offer (their modelDescription.xml says so).
fn not_offered(instance: *mut c_void, function: &str) -> Status {
    with(instance, function, |_| {
        Err("not offered by this FMU (see its modelDescription.xml)".into())
    })
}

/// The functions that only refuse, with their C signatures.
macro_rules! not_offered {
    ($($name:ident($($arg:ident: $t:ty),*);)*) => {$(
        #[doc = concat!("Not offered: `", stringify!($name), "` returns fmi3Error.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: *mut c_void, $($arg: $t),*) -> Status {
            $(let _ = $arg;)*
            not_offered(instance, stringify!($name))
        }
    )*};
}

not_offered! {
    fmi3GetNumberOfVariableDependencies(_vr: u32, _n: *mut usize);
    fmi3GetVariableDependencies(_d: u32, _e: *mut usize, _i: *mut u32, _ei: *mut usize,
        _k: *mut c_int, _n: usize);
    fmi3SerializedFMUStateSize(_s: *mut c_void, _size: *mut usize);
    fmi3SerializeFMUState(_s: *mut c_void, _bytes: *mut u8, _size: usize);
    fmi3DeserializeFMUState(_bytes: *const u8, _size: usize, _s: *mut *mut c_void);
    fmi3GetDirectionalDerivative(_u: *const u32, _nu: usize, _k: *const u32, _nk: usize,
        _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize);
    fmi3GetAdjointDerivative(_u: *const u32, _nu: usize, _k: *const u32, _nk: usize,
        _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize);
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3GetIntervalDecimal(_vrs: *const u32, _n: usize, _i: *mut f64, _q: *mut c_int);
    fmi3GetIntervalFraction(_vrs: *const u32, _n: usize, _c: *mut u64, _r: *mut u64,
        _q: *mut c_int);
    fmi3GetShiftDecimal(_vrs: *const u32, _n: usize, _s: *mut f64);
    fmi3GetShiftFraction(_vrs: *const u32, _n: usize, _c: *mut u64, _r: *mut u64);
    fmi3SetIntervalDecimal(_vrs: *const u32, _n: usize, _i: *const f64);
    fmi3SetIntervalFraction(_vrs: *const u32, _n: usize, _c: *const u64, _r: *const u64);
    fmi3SetShiftDecimal(_vrs: *const u32, _n: usize, _s: *const f64);
    fmi3SetShiftFraction(_vrs: *const u32, _n: usize, _c: *const u64, _r: *const u64);
    fmi3EvaluateDiscreteStates();
    fmi3GetOutputDerivatives(_vrs: *const u32, _n: usize, _o: *const i32, _v: *mut f64,
        _nv: usize);
    fmi3ActivateModelPartition(_clock: u32, _t: f64);
}

/// Save the state (controller and vehicle FMUs).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(instance: *mut c_void, state: *mut *mut c_void) -> Status {
    with(instance, "fmi3GetFMUState", |i| {
        if state.is_null() {
            return Err("FMUState is NULL".into());
        }
        let saved = Box::new(i.save()?);
        // SAFETY: `state` is a writable pointer (checked non-null); an earlier state it held
        // is replaced in place, as FMI allows.
        unsafe {
            let old = *state;
            if !old.is_null() {
                drop(Box::from_raw(old.cast::<Saved>()));
            }
            *state = Box::into_raw(saved).cast();
        }
        Ok(OK)
    })
}

/// Restore a saved state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(instance: *mut c_void, state: *mut c_void) -> Status {
    with(instance, "fmi3SetFMUState", |i| {
        // SAFETY: a pointer fmi3GetFMUState returned for this FMU, not yet freed.
        let Some(saved) = (unsafe { state.cast::<Saved>().as_ref() }) else {
            return Err("FMUState is NULL".into());
        };
        i.restore(saved).map(|_| OK)
    })
}

/// Free a saved state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    with(instance, "fmi3FreeFMUState", |_| {
        // SAFETY: `state` is null or points to a pointer from fmi3GetFMUState (or null).
        unsafe {
            if let Some(p) = state.as_mut()
                && !p.is_null()
            {
                drop(Box::from_raw(p.cast::<Saved>()));
                *p = std::ptr::null_mut();
            }
        }
        Ok(OK)
    })
}

/// Nothing is discrete: no update needed, no next event.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: *mut c_void,
    needs_update: *mut bool,
    terminate: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status {
    with(instance, "fmi3UpdateDiscreteStates", |_| {
        // SAFETY: FMI passes writable out-pointers (null ones are skipped).
        unsafe {
            put(needs_update, false);
            put(terminate, false);
            put(nominals_changed, false);
            put(values_changed, false);
            put(next_event_defined, false);
            put(next_event_time, 0.0);
        }
        Ok(OK)
    })
}

/// Continuous-time mode (model exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: *mut c_void) -> Status {
    with(instance, "fmi3EnterContinuousTimeMode", |_| Ok(OK))
}

/// No events follow an integrator step.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: *mut c_void,
    _no_set_state_prior: bool,
    enter_event_mode: *mut bool,
    terminate: *mut bool,
) -> Status {
    with(instance, "fmi3CompletedIntegratorStep", |_| {
        // SAFETY: FMI passes writable out-pointers (null ones are skipped).
        unsafe {
            put(enter_event_mode, false);
            put(terminate, false);
        }
        Ok(OK)
    })
}

/// Set the time (model exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: *mut c_void, time: f64) -> Status {
    with(instance, "fmi3SetTime", |i| i.set_time(time).map(|_| OK))
}

/// Set [η, ν] (model exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: *mut c_void,
    states: *const f64,
    n: usize,
) -> Status {
    with(instance, "fmi3SetContinuousStates", |i| {
        // SAFETY: FMI passes an array of length n.
        i.set_states(unsafe { slice(states, n)? }).map(|_| OK)
    })
}

/// [η̇, ν̇] (model exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: *mut c_void,
    derivatives: *mut f64,
    n: usize,
) -> Status {
    with(instance, "fmi3GetContinuousStateDerivatives", |i| {
        // SAFETY: FMI passes an array of length n.
        i.get_derivatives(unsafe { slice_mut(derivatives, n)? })
            .map(|_| OK)
    })
}

/// No event indicators.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: *mut c_void,
    _indicators: *mut f64,
    n: usize,
) -> Status {
    with(instance, "fmi3GetEventIndicators", |_| {
        empty(n, "event indicator")
    })
}

/// [η, ν] (model exchange).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: *mut c_void,
    states: *mut f64,
    n: usize,
) -> Status {
    with(instance, "fmi3GetContinuousStates", |i| {
        // SAFETY: FMI passes an array of length n.
        i.get_states(unsafe { slice_mut(states, n)? }).map(|_| OK)
    })
}

/// Nominal values: 1 for every state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: *mut c_void,
    nominals: *mut f64,
    n: usize,
) -> Status {
    with(instance, "fmi3GetNominalsOfContinuousStates", |_| {
        // SAFETY: FMI passes an array of length n.
        unsafe { slice_mut(nominals, n)? }.fill(1.0);
        Ok(OK)
    })
}

/// No event indicators.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: *mut c_void,
    n: *mut usize,
) -> Status {
    with(instance, "fmi3GetNumberOfEventIndicators", |_| {
        // SAFETY: FMI passes a writable pointer (null is skipped).
        unsafe { put(n, 0) };
        Ok(OK)
    })
}

/// 12 states in model exchange (η, ν), none otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: *mut c_void,
    n: *mut usize,
) -> Status {
    with(instance, "fmi3GetNumberOfContinuousStates", |i| {
        // SAFETY: FMI passes a writable pointer (null is skipped).
        unsafe { put(n, i.continuous_states()) };
        Ok(OK)
    })
}

/// Step mode needs no action (no event mode in co-simulation).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Status {
    with(instance, "fmi3EnterStepMode", |_| Ok(OK))
}

/// One communication step: whole controller periods (controller) or plant steps (vehicle,
/// closed loop). A run that ends (diverged, left its envelope, reached t_final) sets
/// `terminateSimulation` and says why through the logger.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    t: f64,
    step: f64,
    _no_set_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    // SAFETY: the importer passes what its fmi3Instantiate call returned.
    let (env, log) = match unsafe { handle(instance) } {
        Some(h) => (h.env, h.log),
        None => return ERROR,
    };
    let mut ended = None;
    let status = with(instance, "fmi3DoStep", |i| {
        let r = i.do_step(t, step)?;
        ended = r.terminate.then_some(r.message);
        // SAFETY: FMI passes writable out-pointers (null ones are skipped).
        unsafe {
            put(event_handling_needed, false);
            put(terminate, r.terminate);
            put(early_return, false);
            put(last_successful_time, t + step);
        }
        Ok(OK)
    });
    if let Some(Some(message)) = ended {
        log_to(log, env, WARNING, c"logEvents", &message);
    }
    status
}
