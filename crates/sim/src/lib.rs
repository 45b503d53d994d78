//! # auvdive-sim
//!
//! Everything around the `no_std` core that needs std: scenario and vehicle files, reference
//! trajectories, the simulation executor (plant step h, controller period Ts, zero-order hold,
//! outcomes), recorders, metrics and result files.
//!
//! Dependency rule: this crate depends on `auvdive-core` only; plotting and the CLI depend on
//! it, never the reverse.
// Every public item says what it is, with its unit (clippy -D warnings makes this an error).
#![warn(missing_docs)]

pub mod error;
pub mod reference;
pub mod run;
pub mod toml_input;
pub mod vehicle;

pub use error::{Error, ErrorKind, Result};
pub mod analysis;
pub mod channel;
pub mod control_loop;
pub mod controller;
pub mod events;
pub mod exact;
pub mod executor;
pub mod faults;
pub mod finite;
pub mod heading;
pub mod key_path;
pub mod metrics;
pub mod observer;
pub mod outcome;
pub mod output;
pub mod paper;
pub mod plant;
pub mod recorder;
pub mod scenario;
pub mod sensors;
pub mod speed;
pub mod suggest;
pub mod supervisor;
pub mod sweep;
