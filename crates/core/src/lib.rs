//! # auvdive-core
//!
//! The `no_std`, allocation-free heart of auvdive: the math of marine craft in Fossen/SNAME
//! notation, the vehicle models (6-DOF and the reduced diving model of Li, Lee & Jun 2004,
//! eq. 2/40), actuators, integrators and the controllers. Nothing here allocates, reads a file
//! or knows about time series; the `auvdive-sim` crate drives it.
//!
//! Dependency rule: `math` ← `state` ← `actuators`, `environment` ← `vehicles` ← `integrators`;
//! `controllers` depend on `math` and `state` only (a controller never sees the plant);
//! `guidance` (waypoints → desired heading) on `math` only.
#![no_std]
// Every public item says what it is, with its unit (clippy -D warnings makes this an error).
#![warn(missing_docs)]

pub mod actuators;
pub mod controllers;
pub mod environment;
pub mod guidance;
pub mod integrators;
pub mod math;
pub mod state;
pub mod vehicles;

pub use nalgebra;
