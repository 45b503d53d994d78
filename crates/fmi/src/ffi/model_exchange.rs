//! Model exchange: the continuous states, their derivatives, events (none).
use super::*;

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
