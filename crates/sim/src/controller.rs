//! The controllers a scenario can name: core's registry ([`ControllerKind`], [`AnyController`],
//! declared once in `auvdive_core::controllers::registry`), and what only the simulator asks
//! of them.

pub use auvdive_core::controllers::{AnyController, ControllerKind};

/// Which form of the controller `c` is, where a kind has several (`compare`'s `form` column);
/// empty for a kind with one form.
pub fn form(c: &AnyController) -> String {
    match c {
        AnyController::PvsAutopilot(c) => format!(
            "reference_filter = {}, rudder sign {:+} (vehicle)",
            c.options().reference_filter.name(),
            c.gains().rudder_sign
        ),
        _ => String::new(),
    }
}
