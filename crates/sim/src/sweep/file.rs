//! The sweep file schema (TOML). Every table denies unknown keys; ranges are checked in
//! [`super::plan`], where errors can name the file, line, key and value.

use serde::Deserialize;

/// A whole sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Sweep name; the default output directory is `out/sweep-<name>/`.
    pub name: String,
    /// One paragraph on what the sweep shows.
    #[serde(default)]
    pub description: String,
    /// The base scenario: a path relative to the sweep file, or a built-in scenario name.
    pub base: String,
    /// Master seed of the dispersions. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// Runs per grid point (the N of a Monte Carlo sweep). Default 1 with a grid; required
    /// without one.
    pub runs: Option<u64>,
    /// Points of the coarse time grid of the depth-error envelope (t = 0 … t_final).
    /// Default 201.
    #[serde(default = "default_envelope_points")]
    pub envelope_points: u64,
    /// Grid axes; the runs cover their Cartesian product, the last axis fastest.
    #[serde(default)]
    pub grid: Vec<GridAxis>,
    /// Random dispersions, drawn per run in the order written.
    #[serde(default)]
    pub dispersion: Vec<Dispersion>,
    /// `true`: run r of every grid point draws the same dispersions (a paired comparison, e.g.
    /// of controllers on the same cases). Default false: each run has its own draws.
    #[serde(default)]
    pub paired: bool,
    /// How the dispersions spread over the runs of a grid point: `random` (default), `lhs`
    /// (a Latin hypercube) or `sobol` (an Owen-scrambled Sobol sequence).
    #[serde(default)]
    pub sampling: super::plan::Sampling,
}

fn default_envelope_points() -> u64 {
    201
}

/// One grid axis: a key path and its values (exactly one of `values` or `linspace`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxis {
    /// Dotted key path into the scenario (`controller.gains.kp_z`) or, with the prefix
    /// `vehicle_file.`, into its vehicle file.
    pub key: String,
    /// The values, as TOML scalars (floats, integers, strings or booleans).
    pub values: Option<Vec<toml::Value>>,
    /// `n` evenly spaced floats from `start` to `stop` (inclusive).
    pub linspace: Option<Linspace>,
}

/// Evenly spaced values.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Linspace {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (≥ 1; 1 gives `start`).
    pub n: u64,
}

/// One random dispersion: key path(s) and exactly one distribution.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dispersion {
    /// A dotted key path (see [`GridAxis::key`]), or …
    pub key: Option<String>,
    /// … several, each drawn independently from the same distribution.
    pub keys: Option<Vec<String>>,
    /// Uniform in `[lo, hi]`.
    #[serde(default, deserialize_with = "crate::exact::option_array")]
    pub uniform: Option<[f64; 2]>,
    /// Normal with `mean` (default: the base scenario's value) and standard deviation `std`.
    pub normal: Option<Normal>,
    /// Uniform within ± this many percent of the base scenario's value (0 < x < 100).
    pub relative: Option<f64>,
    /// For a 3-vector key (`environment.current_ned`): a horizontal vector with speed
    /// uniform in `[lo, hi]` [m/s] and direction uniform in [0, 360) deg; the third entry is 0.
    #[serde(default, deserialize_with = "crate::exact::option_array")]
    pub horizontal_speed: Option<[f64; 2]>,
    /// One of these TOML values, each equally likely (scalars or tables such as whole
    /// reference trajectories). Inside a table, a number written `{ uniform = [lo, hi] }` is
    /// drawn uniformly when that option is chosen.
    pub choice: Option<Vec<toml::Value>>,
    /// With a single `key`: share the previous dispersion's draw (the same option of a
    /// `choice`, the same quantile of a `uniform`).
    /// With `keys`: one draw shared by all of them (for `relative`, the same factor), e.g. for
    /// coefficients that must stay equal (Y_rdot = N_vdot). Default false: independent draws.
    #[serde(default)]
    pub linked: bool,
}

/// A normal distribution.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Normal {
    /// Mean; default: the base scenario's value.
    pub mean: Option<f64>,
    /// Standard deviation (> 0).
    pub std: f64,
}
