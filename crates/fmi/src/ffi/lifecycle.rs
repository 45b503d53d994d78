//! Version, logging, instantiation and the modes every FMU passes through.
use super::*;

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
