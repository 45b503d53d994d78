//! The functions these FMUs do not offer: each returns fmi3Error and says so.
use super::*;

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
