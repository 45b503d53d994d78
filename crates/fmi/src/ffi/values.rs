//! Reading and setting variables: Float64 (and the Int32 health); the other FMI types have
//! no variables here.
use super::*;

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
