//! Co-simulation stepping and the saved FMU states.
use super::*;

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
