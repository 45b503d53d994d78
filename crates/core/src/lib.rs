//! # auvdive-core
//!
//! The `no_std`, allocation-free heart of auvdive: the math of marine craft in Fossen/SNAME
//! notation, the vehicle models (6-DOF and the reduced diving model of Li, Lee & Jun 2004,
//! eq. 2/40), actuators, integrators and the controllers. Nothing here allocates, reads a file
//! or knows about time series; the `auvdive-sim` crate drives it.
//!
//! Dependency rule: `math`, `scalar` ← `state` ← `actuators`, `environment` ← `vehicles` ← `integrators`;
//! `controllers` depend on `math` and `state` only (a controller never sees the plant);
//! `guidance` (waypoints → desired heading) on `math` only.
//!
//! # A controller at a fixed rate
//!
//! The paper's controller with the gains of eq. (43), stepped once on a measurement: every
//! controller is stepped this way, and `step` never panics and never returns a non-finite
//! command (a bad input holds the last command and says so in `health`).
//!
//! ```
//! use auvdive_core::controllers::{
//!     Controller, Health, Measurement, NnBackstepping, NnBacksteppingGains,
//!     NnBacksteppingOptions, Reference,
//! };
//! use auvdive_core::nalgebra::Vector6;
//!
//! let mut c = NnBackstepping::new(NnBacksteppingGains::default(), NnBacksteppingOptions::default())
//!     .expect("the paper's gains are valid");
//! // 1 m above a constant 10 m reference, level, at 1.5 m/s.
//! let eta = Vector6::new(0.0, 0.0, 9.0, 0.0, 0.0, 0.0);
//! let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
//! let reference = Reference { z_d: [10.0, 0.0, 0.0, 0.0], ..Reference::default() };
//! let out = c.step(&Measurement::still_water(0.0, eta, nu), &reference, 0.01);
//! assert_eq!(out.health, Health::Ok);
//! assert!(out.command.delta_s.is_finite());
//!
//! // A NaN depth is refused: the last command is held and the health says why.
//! let bad = Vector6::new(0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0);
//! let held = c.step(&Measurement::still_water(0.01, bad, nu), &reference, 0.01);
//! assert_eq!(held.health, Health::HeldBadInput);
//! assert_eq!(held.command.delta_s, out.command.delta_s);
//! ```
#![no_std]
// Every public item says what it is, with its unit (clippy -D warnings makes this an error).
#![warn(missing_docs)]

pub mod actuators;
pub mod controllers;
pub mod environment;
pub mod guidance;
pub mod integrators;
pub mod math;
pub mod scalar;
pub mod state;
pub mod vehicles;

pub use nalgebra;
