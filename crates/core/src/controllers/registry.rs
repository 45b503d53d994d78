//! The controller registry: every controller kind is declared once, in the `controllers!`
//! table of `controllers/mod.rs` (beside its `mod` line). The table generates
//! [`ControllerKind`](super::ControllerKind) (the C ABI's `AUVDIVE_KIND_*` codes, the names of
//! scenario files, one-line summaries) and [`AnyController`](super::AnyController), the
//! unboxed, allocation-free dispatch that the simulator, the C ABI and Python all step. A new
//! controller is its own module, one line in that table and its scenario section (auvdive-sim
//! `scenario::controllers`); whatever dispatches on kinds follows from this table or fails to
//! build.

use super::{Controller, Diagnostics, Health, Measurement, Reference};
use crate::state::Actuators;

/// One step of a typed controller into a diagnostics slice (what every `AnyController` arm
/// does); [`Controller::step_checked`] when `checked`.
pub(crate) fn step_typed<C: Controller>(
    c: &mut C,
    m: &Measurement,
    r: &Reference,
    dt: f64,
    checked: bool,
    diagnostics: &mut [f64],
) -> (Actuators, Health) {
    let out = if checked {
        c.step_checked(m, r, dt)
    } else {
        c.step(m, r, dt)
    };
    out.diagnostics.write_values(diagnostics);
    (out.command, out.health)
}

/// Generates `ControllerKind` and `AnyController` from the table of kinds.
macro_rules! controllers {
    ($(
        $(#[$doc:meta])*
        $variant:ident($ty:ty, $diag:ty) = $code:literal, $name:literal, $summary:literal,
        steers = $steers:literal;
    )*) => {
        /// A controller kind. The discriminant is the C ABI's `AUVDIVE_KIND_*` code (stable).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u32)]
        pub enum ControllerKind {
            $($(#[$doc])* $variant = $code,)*
        }

        impl ControllerKind {
            /// Every kind, in the order `auvdive list` shows them.
            pub const ALL: &'static [ControllerKind] = &[$(Self::$variant,)*];

            /// The name scenario files use (`kind = "..."`).
            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name,)*
                }
            }

            /// One line on what the controller is.
            pub fn summary(self) -> &'static str {
                match self {
                    $(Self::$variant => $summary,)*
                }
            }

            /// True when the controller commands the rudder itself (a heading loop of its own
            /// or a schedule); the others leave δr = 0 to a heading channel beside them.
            pub fn steers(self) -> bool {
                match self {
                    $(Self::$variant => $steers,)*
                }
            }

            /// Names of the controller's diagnostic values, in order.
            pub fn diagnostic_names(self) -> &'static [&'static str] {
                match self {
                    $(Self::$variant => <$diag as $crate::controllers::Diagnostics>::NAMES,)*
                }
            }

            /// The kind called `name`.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|k| k.name() == name)
            }

            /// The kind with C ABI code `code`.
            pub fn from_code(code: u32) -> Option<Self> {
                Self::ALL.iter().copied().find(|k| *k as u32 == code)
            }
        }

        impl core::fmt::Display for ControllerKind {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }

        // Every controller's diagnostics fit the fixed buffers sized by MAX_DIAGNOSTICS.
        const _: () = {
            $(assert!(<$diag as $crate::controllers::Diagnostics>::NAMES.len() <= $crate::controllers::MAX_DIAGNOSTICS);)*
        };

        /// Any controller, unboxed: the one dispatch over kinds.
        #[derive(Debug, Clone)]
        #[allow(clippy::large_enum_variant)]
        pub enum AnyController {
            $($(#[$doc])* $variant($ty),)*
        }

        impl AnyController {
            /// Which controller this is.
            pub fn kind(&self) -> ControllerKind {
                match self {
                    $(Self::$variant(_) => ControllerKind::$variant,)*
                }
            }

            /// The name scenario files use.
            pub fn name(&self) -> &'static str {
                self.kind().name()
            }

            /// Names of the diagnostic values, in order.
            pub fn diagnostic_names(&self) -> &'static [&'static str] {
                self.kind().diagnostic_names()
            }

            /// True when the controller commands the rudder itself.
            pub fn steers(&self) -> bool {
                self.kind().steers()
            }

            /// One control period; the diagnostics go to `diagnostics` (its length is
            /// `kind().diagnostic_names().len()`).
            pub fn step(
                &mut self,
                m: &$crate::controllers::Measurement,
                r: &$crate::controllers::Reference,
                dt: f64,
                diagnostics: &mut [f64],
            ) -> ($crate::state::Actuators, $crate::controllers::Health) {
                self.step_any(m, r, dt, false, diagnostics)
            }

            /// [`Self::step`] on inputs already checked
            /// ([`Controller::step_checked`](crate::controllers::Controller::step_checked)).
            pub fn step_checked(
                &mut self,
                m: &$crate::controllers::Measurement,
                r: &$crate::controllers::Reference,
                dt: f64,
                diagnostics: &mut [f64],
            ) -> ($crate::state::Actuators, $crate::controllers::Health) {
                self.step_any(m, r, dt, true, diagnostics)
            }

            #[inline(always)]
            fn step_any(
                &mut self,
                m: &$crate::controllers::Measurement,
                r: &$crate::controllers::Reference,
                dt: f64,
                checked: bool,
                diagnostics: &mut [f64],
            ) -> ($crate::state::Actuators, $crate::controllers::Health) {
                match self {
                    $(Self::$variant(c) => $crate::controllers::registry::step_typed(
                        c, m, r, dt, checked, diagnostics,
                    ),)*
                }
            }

            /// Back to the state right after construction.
            pub fn reset(&mut self) {
                match self {
                    $(Self::$variant(c) => $crate::controllers::Controller::reset(c),)*
                }
            }
        }

        $(
            impl From<$ty> for AnyController {
                fn from(c: $ty) -> Self {
                    Self::$variant(c)
                }
            }
        )*
    };
}

#[cfg(test)]
mod tests {
    use crate::controllers::ControllerKind;

    #[test]
    fn names_and_codes_are_unique_and_round_trip() {
        for (i, a) in ControllerKind::ALL.iter().enumerate() {
            assert_eq!(ControllerKind::from_name(a.name()), Some(*a));
            assert_eq!(ControllerKind::from_code(*a as u32), Some(*a));
            assert!(!a.summary().is_empty());
            for b in &ControllerKind::ALL[i + 1..] {
                assert!(a.name() != b.name() && *a as u32 != *b as u32);
            }
        }
        assert_eq!(ControllerKind::from_name("no-such"), None);
        assert_eq!(ControllerKind::from_code(0), None);
    }
}
