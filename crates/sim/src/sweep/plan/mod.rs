//! A validated sweep: the base scenario and vehicle as TOML values, the grid axes and the
//! dispersions, and the expansion of a run index into its values and its [`Scenario`].
//!
//! Run `i` is a pure function of (sweep, seed, i): grid point `i / runs_per_point` (the last
//! axis fastest) and, for the dispersions, a ChaCha8 stream keyed by the master seed with
//! stream number `i`, placed by the sweep's [`Sampling`] design (row `i % runs_per_point`).
//! Thread count, sharding and resumption cannot change it.

mod axis;
mod dispersion;
mod expand;
mod sampling;

use axis::axis;
pub use axis::{Axis, AxisValues, MAX_CHECKED_PER_AXIS};
pub use dispersion::Draw;
use dispersion::dispersion;
pub use expand::{cell, inner};
pub use sampling::{MAX_SOBOL_DIMENSIONS, MAX_SOBOL_RUNS, Sampling};

// The axis and dispersion modules take these imports through `use super::*`.
use super::distribution::{Distribution, MAX_CHOICES, check_templates, fill};
use super::file::{Dispersion, GridAxis, SweepFile};
use crate::error::{Error, Result};
use crate::key_path::{KeyPath, Target, get};
use crate::scenario::{BUILTIN_SCENARIOS, Scenario};
use crate::toml_input::{TomlSource, parse_toml};
use crate::vehicle::{BUILTIN_VEHICLES, VehicleFile};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

/// Most runs one sweep may hold.
pub const MAX_RUNS: u64 = 10_000_000;
/// Most points of the envelope's time grid.
pub const MAX_ENVELOPE_POINTS: u64 = 100_001;

/// A loaded, validated sweep.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Sweep name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The sweep file's text.
    pub sweep_src: TomlSource,
    /// The base scenario's text (its `source` name says where it came from).
    pub base_src: TomlSource,
    /// The vehicle file's text.
    pub vehicle_src: TomlSource,
    /// Whether the base scenario names its vehicle by `vehicle.file` (else `builtin`).
    pub vehicle_is_file: bool,
    /// The validated base scenario.
    pub base: Scenario,
    /// Master seed.
    pub seed: u64,
    /// Runs per grid point.
    pub runs_per_point: u64,
    /// Every grid point sees the same draws (`paired = true`).
    pub paired: bool,
    /// How the dispersions spread over a grid point's runs.
    pub sampling: Sampling,
    /// Grid axes (slowest first).
    pub axes: Vec<Axis>,
    /// Dispersions, in drawing order.
    pub draws: Vec<Draw>,
    /// Number of runs.
    pub total: u64,
    /// Times of the depth-error envelope \[s\].
    pub envelope_times: Vec<f64>,
    base_dir: PathBuf,
    base_value: toml::Value,
    /// The base's vehicle file, parsed once for every run that does not perturb it.
    vehicle_file: VehicleFile,
    vehicle_value: toml::Value,
    /// The base's reference and environment over time, for every run they fit.
    time_table: crate::scenario::SharedTimeTable,
}

/// What one run sets: (key, value) pairs.
pub type Assignments = Vec<(KeyPath, toml::Value)>;

/// The base scenario's text: a file relative to the sweep file, else a built-in name.
fn base_source(src: &TomlSource, dir: &Path, base: &str) -> Result<(TomlSource, PathBuf)> {
    let path = dir.join(base);
    if path.is_file() {
        let s = TomlSource::read(&path)?;
        let bdir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        return Ok((s, bdir));
    }
    if let Some((n, text)) = BUILTIN_SCENARIOS.iter().find(|(n, _)| *n == base) {
        return Ok((
            TomlSource::new(format!("<built-in scenario {n}>"), *text),
            PathBuf::from("."),
        ));
    }
    let known: Vec<_> = BUILTIN_SCENARIOS.iter().map(|b| b.0).collect();
    Err(src.invalid(
        "base",
        format!("{base:?}"),
        &format!(
            "is neither a file ({}) nor a built-in scenario ({})",
            path.display(),
            known.join(", ")
        ),
    ))
}

impl Plan {
    /// The base scenario's notes, and one for each part of the sweep that sets a gain of the
    /// robust controller in its flat, deprecated form: a key (`controller.gains.k1`) or a grid
    /// value that is a controller or a gains table.
    pub fn notes(&self) -> Vec<String> {
        use auvdive_core::controllers::NnBacksteppingRobustGains;
        let mut notes = self.base.notes.clone();
        let base_robust = matches!(
            self.base.file.controller.law,
            crate::scenario::file::ControllerSection::NnBacksteppingRobust { .. }
        );
        let robust = crate::key_path::is_robust_table;
        for (a, axis) in self.axes.iter().enumerate() {
            for j in 0..axis.len() {
                let value = axis.value(j);
                let gains = match axis.key.full.as_str() {
                    "controller" if robust(&value) => value.get("gains"),
                    "controller.gains" if base_robust => Some(&value),
                    _ => None,
                };
                let names = gains
                    .and_then(toml::Value::as_table)
                    .into_iter()
                    .flat_map(|g| g.keys());
                for name in names {
                    if let Some(table) = NnBacksteppingRobustGains::table_of(name) {
                        notes.push(format!(
                            "{}: grid.{a}.values.{j}: gains key `{name}` is deprecated: write it \
                             in the `{table}` table (`gains.{table}.{name}`; the flat key is read \
                             until the next release)",
                            self.sweep_src.location(&format!("grid.{a}.values.{j}")),
                        ));
                    }
                }
            }
        }
        let keys = self.axes.iter().map(|a| &a.key);
        for key in keys.chain(self.draws.iter().map(|d| &d.key)) {
            let Some(name) = key.full.strip_prefix("controller.gains.") else {
                continue;
            };
            if let Some(table) = NnBacksteppingRobustGains::table_of(name).filter(|_| base_robust) {
                notes.push(format!(
                    "{}: sweep key `{}` is deprecated: its key is `controller.gains.{table}.{name}` \
                     now (the flat key is read until the next release; runs.csv names the column \
                     by the key as written)",
                    self.sweep_src.name, key.full
                ));
            }
        }
        notes
    }

    /// Load and validate a sweep file, its base scenario and vehicle; the first grid point,
    /// every grid value and run 0 are validated as scenarios, so a key path outside the
    /// schema fails here, before any run.
    pub fn load(path: &Path) -> Result<Self> {
        let src = TomlSource::read(path)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_source(src, &dir)
    }

    /// [`Self::load`] from text; `dir` resolves the base path.
    pub fn from_source(src: TomlSource, dir: &Path) -> Result<Self> {
        let f: SweepFile = parse_toml(&src)?;
        crate::scenario::check_name(&src, &f.name)?;
        let (base_src, base_dir) = base_source(&src, dir, &f.base)?;
        let base = Scenario::from_source(&base_src, &base_dir)?;
        let (vehicle_src, vehicle_is_file) = vehicle_source(&base, &base_dir)?;
        let vfile = VehicleFile::parse(&vehicle_src)?;
        let materialize = |what: &str, r: std::result::Result<toml::Value, toml::ser::Error>| {
            r.map_err(|e| src.invalid("base", what, &format!("cannot be re-encoded: {e}")))
        };
        let base_value = materialize("scenario", toml::Value::try_from(&base.file))?;
        let vehicle_value = materialize("vehicle", toml::Value::try_from(&vfile))?;

        let axes = f
            .grid
            .iter()
            .enumerate()
            .map(|(a, g)| {
                axis(&src, a, g).map(|mut axis| {
                    axis.key = axis.key.resolve_flat_gains(&base_value);
                    axis
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let mut draws = Vec::new();
        for (d, disp) in f.dispersion.iter().enumerate() {
            draws.extend(dispersion(&src, d, disp, &base_value, &vehicle_value)?);
        }
        if axes.is_empty() && draws.is_empty() {
            return Err(src.invalid(
                "grid",
                "[]",
                "a sweep needs at least one [[grid]] axis or [[dispersion]]",
            ));
        }
        check_varied_once(&src, &axes, &draws)?;
        let (runs_per_point, total) = run_counts(&src, f.runs, &axes, &draws)?;
        if !(2..=MAX_ENVELOPE_POINTS).contains(&f.envelope_points) {
            return Err(src.invalid(
                "envelope_points",
                f.envelope_points,
                &format!("must be in [2, {MAX_ENVELOPE_POINTS}]"),
            ));
        }
        sampling::check(&src, f.sampling, &draws, runs_per_point)?;
        let tf = base.settings.t_final;
        let np = f.envelope_points;
        let envelope_times = (0..np).map(|k| tf * k as f64 / (np - 1) as f64).collect();
        let plan = Self {
            name: f.name,
            description: f.description,
            sweep_src: src,
            base_src,
            vehicle_src,
            vehicle_is_file,
            base,
            seed: f.seed,
            runs_per_point,
            paired: f.paired,
            sampling: f.sampling,
            axes,
            draws,
            total,
            envelope_times,
            base_dir,
            base_value,
            vehicle_value,
            vehicle_file: vfile,
            time_table: Default::default(),
        };
        plan.check_upfront()?;
        Ok(plan)
    }

    /// Validate the grid values (every one of an axis of at most [`MAX_CHECKED_PER_AXIS`],
    /// else that many evenly spaced ones; the other axes at their first value, dispersions as
    /// drawn for run 0) and run 0 itself.
    fn check_upfront(&self) -> Result<()> {
        let first: Vec<u64> = vec![0; self.axes.len()];
        let draws = self.draw_values(0);
        for (a, axis) in self.axes.iter().enumerate() {
            for j in axis.checked_indices() {
                let mut idx = first.clone();
                idx[a] = j;
                let assign = self.grid_assignments(&idx).into_iter().chain(draws.clone());
                if let Err(e) = self.build(assign.collect(), "check") {
                    // A schema error (unknown key, wrong type) is the key's fault; a range
                    // error the value's.
                    let values_key = format!("grid.{a}.values.{j}");
                    let key = if matches!(e, Error::Parse { .. })
                        || self.sweep_src.locate(&values_key).is_none()
                    {
                        format!("grid.{a}.key")
                    } else {
                        values_key
                    };
                    let mut buf = ryu::Buffer::new();
                    return Err(self.sweep_src.invalid(
                        &key,
                        format!("{} = {}", axis.key.full, cell(&axis.value(j), &mut buf)),
                        &format!("the base scenario rejects it: {}", inner(&e)),
                    ));
                }
            }
        }
        // Every option of a `choice` (templates at their low end) with run 0's other values.
        let mut k = 0;
        for d in &self.draws {
            let n = if matches!(d.dist, Distribution::Horizontal { .. }) {
                3
            } else {
                1
            };
            if let Distribution::Choice(options) = &d.dist {
                for (c, option) in options.iter().enumerate() {
                    let mut assign = self.grid_assignments(&first);
                    let mut run0 = draws.clone();
                    run0[k].1 = fill(option, &mut |lo, _| lo);
                    assign.extend(run0);
                    if let Err(e) = self.build(assign, "check") {
                        return Err(self.sweep_src.invalid(
                            &format!("dispersion.{}.choice.{c}", d.entry),
                            "{..}",
                            &format!("the base scenario rejects it: {}", inner(&e)),
                        ));
                    }
                }
            }
            k += n;
        }
        if let Err(e) = self.scenario(0) {
            let entry = self.draws.first().map_or(0, |d| d.entry);
            return Err(self.sweep_src.invalid(
                &format!("dispersion.{entry}"),
                "(run 0)",
                &format!("the base scenario rejects run 0's draws: {}", inner(&e)),
            ));
        }
        Ok(())
    }
}

/// The base scenario's vehicle text, and whether it is a file (else a built-in).
fn vehicle_source(base: &Scenario, base_dir: &Path) -> Result<(TomlSource, bool)> {
    Ok(
        match (&base.file.vehicle.builtin, &base.file.vehicle.file) {
            (_, Some(p)) => (TomlSource::read(&base_dir.join(p))?, true),
            (Some(n), None) => {
                let text = BUILTIN_VEHICLES
                    .iter()
                    .find(|(b, _)| b == n)
                    .map(|b| b.1)
                    .unwrap_or_default();
                (
                    TomlSource::new(format!("<built-in vehicle {n}>"), text),
                    false,
                )
            }
            (None, None) => unreachable!("validated by Scenario::from_source"),
        },
    )
}

/// Each key is varied by one grid axis or dispersion only.
fn check_varied_once(src: &TomlSource, axes: &[Axis], draws: &[Draw]) -> Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    for (k, where_) in axes
        .iter()
        .enumerate()
        .map(|(a, x)| (&x.key.full, format!("grid.{a}.key")))
        .chain(
            draws
                .iter()
                .map(|d| (&d.key.full, format!("dispersion.{}", d.entry))),
        )
    {
        if seen.contains(&k.as_str()) {
            return Err(src.invalid(
                &where_,
                format!("{k:?}"),
                "is varied twice (each key may appear in one grid axis or dispersion)",
            ));
        }
        seen.push(k);
    }
    Ok(())
}

/// Runs per grid point and in all, checked against [`MAX_RUNS`].
fn run_counts(
    src: &TomlSource,
    runs: Option<u64>,
    axes: &[Axis],
    draws: &[Draw],
) -> Result<(u64, u64)> {
    let runs_per_point = match (runs, axes.is_empty()) {
        (None, false) => 1,
        (None, true) => {
            return Err(src.invalid(
                "runs",
                "(missing)",
                "is required for a sweep without a grid (the number of random runs)",
            ));
        }
        (Some(0), _) => return Err(src.invalid("runs", 0, "must be >= 1")),
        (Some(n), _) if n > MAX_RUNS => {
            return Err(src.invalid("runs", n, &format!("must be <= {MAX_RUNS}")));
        }
        (Some(n), _) if n > 1 && draws.is_empty() => {
            return Err(src.invalid(
                "runs",
                n,
                "repeats identical runs: runs > 1 needs a [[dispersion]]",
            ));
        }
        (Some(n), _) => n,
    };
    let total = axes
        .iter()
        .try_fold(runs_per_point, |acc, a| acc.checked_mul(a.len()))
        .filter(|t| *t <= MAX_RUNS)
        .ok_or_else(|| {
            src.invalid(
                "runs",
                runs_per_point,
                &format!(
                    "times the grid size ({}) exceeds {MAX_RUNS} runs",
                    axes.iter()
                        .map(|a| a.len().to_string())
                        .collect::<Vec<_>>()
                        .join(" x ")
                ),
            )
        })?;
    Ok((runs_per_point, total))
}

#[cfg(test)]
mod tests;
