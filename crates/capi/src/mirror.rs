//! How a `#[repr(C)]` gains struct stands for the core's: one field list per struct, in the
//! [`mirror!`] call beside it, from which both conversions follow. The C struct itself is written
//! out (cbindgen reads it, with its field docs, into the header); a field missing from the list,
//! or listed but absent on either side, fails the build.
//!
//! Field types C can set safely stand for the core's richer ones: `u32` 0/1 for `bool`, `f64`
//! with 0 for "none" for `Option<f64>`, `u32` codes for enums. Each is checked at create, since
//! a C caller can put any bits in a field.

use crate::types::option_error;
use auvdive_core::vehicles::ParamError;

/// A C field type and the core field type it stands for.
pub trait CField<Core>: Sized {
    /// The C value of a core value.
    fn from_core(core: &Core) -> Self;
    /// The core value, checked; `name` is the field's name for the error.
    fn to_core(&self, name: &'static str) -> Result<Core, ParamError>;
}

impl<T: Copy> CField<T> for T {
    fn from_core(core: &T) -> Self {
        *core
    }

    fn to_core(&self, _name: &'static str) -> Result<T, ParamError> {
        Ok(*self)
    }
}

/// A flag: 0 or 1, anything else is an error (not "true").
impl CField<bool> for u32 {
    fn from_core(core: &bool) -> Self {
        u32::from(*core)
    }

    fn to_core(&self, name: &'static str) -> Result<bool, ParamError> {
        match self {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(option_error(name, *v, "0 (false) or 1 (true)")),
        }
    }
}

/// An optional limit: 0 is none; negative or non-finite values are errors.
impl CField<Option<f64>> for f64 {
    fn from_core(core: &Option<f64>) -> Self {
        core.unwrap_or(0.0)
    }

    fn to_core(&self, name: &'static str) -> Result<Option<f64>, ParamError> {
        ParamError::non_negative(name, *self)?;
        Ok((*self > 0.0).then_some(*self))
    }
}

/// Generates, for a C struct and the core struct it mirrors field by field:
/// `impl CField<Core> for C` (so mirrors nest), `From<&Core> for C` and `C::to_core()`. With
/// `..DEFAULT` after the list, core fields the C struct does not have take DEFAULT's values.
///
/// A core struct made of tables (`design: RobustDesignGains { k1, .. }, limits: ..`) is
/// mirrored by one flat C struct whose fields are the tables' fields.
macro_rules! mirror {
    (@conversions $c:ident => $core:ident) => {
        impl From<&$core> for $c {
            fn from(core: &$core) -> Self {
                $crate::mirror::CField::from_core(core)
            }
        }

        impl $c {
            /// The core's struct, every C-only encoding (flags, codes, 0 for none) checked;
            /// the values themselves are checked by the core's validation at create.
            pub fn to_core(&self) -> Result<$core, auvdive_core::vehicles::ParamError> {
                $crate::mirror::CField::to_core(self, stringify!($c))
            }
        }
    };
    ($c:ident => $core:ident { $($t:ident: $tt:ident { $($f:ident),* $(,)? }),* $(,)? }) => {
        impl $crate::mirror::CField<$core> for $c {
            fn from_core(core: &$core) -> Self {
                Self { $($($f: $crate::mirror::CField::from_core(&core.$t.$f),)*)* }
            }

            fn to_core(
                &self,
                _name: &'static str,
            ) -> Result<$core, auvdive_core::vehicles::ParamError> {
                Ok($core {
                    $($t: $tt {
                        $($f: $crate::mirror::CField::to_core(&self.$f, stringify!($f))?,)*
                    },)*
                })
            }
        }

        $crate::mirror::mirror!(@conversions $c => $core);
    };
    ($c:ident => $core:ident { $($f:ident),* $(,)? } $(..$rest:expr)?) => {
        impl $crate::mirror::CField<$core> for $c {
            fn from_core(core: &$core) -> Self {
                Self { $($f: $crate::mirror::CField::from_core(&core.$f),)* }
            }

            fn to_core(
                &self,
                _name: &'static str,
            ) -> Result<$core, auvdive_core::vehicles::ParamError> {
                Ok($core {
                    $($f: $crate::mirror::CField::to_core(&self.$f, stringify!($f))?,)*
                    $(..$rest)?
                })
            }
        }

        $crate::mirror::mirror!(@conversions $c => $core);
    };
}

pub(crate) use mirror;
