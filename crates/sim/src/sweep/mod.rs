//! Monte Carlo runs and parameter sweeps over a base scenario.
//!
//! A sweep file ([`file::SweepFile`]) names a base scenario and varies scalar keys of it (or,
//! with the `vehicle_file.` prefix, of its vehicle file) over grid axes and random
//! dispersions. [`plan::Plan`] validates it and expands run `i` into its values and its
//! [`crate::scenario::Scenario`], a pure function of (sweep, seed, i);
//! [`runner::run_sweep`] runs a shard in parallel into a directory ([`store`]) with
//! `runs.csv` streamed in run-index order; [`aggregate::aggregate`] summarises a directory
//! from disk; [`sensitivity::sensitivity`] ranks which varied value drives which metric (and,
//! for a Saltelli design, [`sobol_indices`] estimates the variance each one explains);
//! [`merge::merge`] joins shards. See `docs/sweeps.md`.

pub mod aggregate;
pub mod distribution;
pub mod file;
pub mod label;
pub mod merge;
pub mod plan;
mod quantiles;
pub mod row;
pub mod runner;
pub mod sensitivity;
pub mod sobol_indices;
pub mod store;
pub mod summary;

pub use plan::Plan;
pub use runner::{Keep, RunConfig, RunStats};
pub use store::Shard;
