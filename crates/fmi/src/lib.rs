//! # auvdive-fmi
//!
//! FMI 3.0 Functional Mock-up Units of auvdive scenarios (docs/fmi.md):
//!
//! - **controller** (co-simulation): the scenario's control loop — depth law, heading law,
//!   input guard — with the measured η, ν, u_r and the references as inputs, the fin and
//!   propeller commands, the health and the diagnostics as outputs, and the numeric keys of the
//!   `[controller]` table as parameters (validated like the file when set). Its state survives
//!   fmi3GetFMUState/fmi3SetFMUState.
//! - **vehicle** (model exchange, and co-simulation with the scenario's integrator): commands
//!   and current in, η, ν, fin positions and thrust out.
//! - **closed-loop** (co-simulation): the whole scenario, stepped by the same code as
//!   `auvdive run`.
//!
//! One shared library (this crate's cdylib) serves all three: the FMU's instantiation token
//! names the kind and the hash of the scenario in its `resources/`. `auvdive fmu` writes the
//! zip with [`package::write_fmu`]; the variable table of [`variables`] is the single source of
//! both `modelDescription.xml` and the library's value references.
#![warn(missing_docs)]

pub mod description;
pub mod ffi;
mod instance;
pub mod package;
pub mod variables;
