//! A validated sweep: the base scenario and vehicle as TOML values, the grid axes and the
//! dispersions, and the expansion of a run index into its values and its [`Scenario`].
//!
//! Run `i` is a pure function of (sweep, seed, i): grid point `i / runs_per_point` (the last
//! axis fastest) and, for the dispersions, a ChaCha8 stream keyed by the master seed with
//! stream number `i`, placed by the sweep's [`Sampling`] design (row `i % runs_per_point`).
//! Thread count, sharding and resumption cannot change it.

mod axis;
mod dispersion;
mod sampling;

use axis::axis;
pub use axis::{Axis, AxisValues, MAX_CHECKED_PER_AXIS};
pub use dispersion::Draw;
use dispersion::{dispersion, unit};
pub use sampling::{MAX_SOBOL_DIMENSIONS, MAX_SOBOL_RUNS, Sampling};

// The axis and dispersion modules take these imports through `use super::*`.
use super::distribution::{Distribution, MAX_CHOICES, check_templates, fill};
use super::file::{Dispersion, GridAxis, SweepFile};
use crate::error::{Error, Result};
use crate::key_path::{KeyPath, Target, get, set};
use crate::output::fmt_f64;
use crate::scenario::file::ScenarioFile;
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
    vehicle_value: toml::Value,
}

/// What one run sets: (key, value) pairs.
pub type Assignments = Vec<(KeyPath, toml::Value)>;

/// A TOML scalar as a runs.csv cell. A string that a spreadsheet would run as a formula
/// (`=`, `+`, `-`, `@`, tab or CR first) gets a leading `'`; numbers are written as numbers.
pub fn cell(v: &toml::Value, buf: &mut ryu::Buffer) -> String {
    match v {
        toml::Value::Float(f) if f.is_finite() => fmt_f64(*f, buf).to_owned(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) if s.starts_with(['=', '+', '-', '@', '\t', '\r']) => {
            format!("'{s}")
        }
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// An error of a generated scenario without its (meaningless) location.
pub fn inner(e: &Error) -> String {
    match e {
        Error::Parse { message, .. } => match message.find(" (at `") {
            Some(i) => message[..i].to_owned(),
            None => message.clone(),
        },
        Error::Invalid {
            key,
            value,
            message,
            location,
        } => {
            let file = if location.file.starts_with("<vehicle") {
                "vehicle_file."
            } else {
                ""
            };
            format!("key `{file}{key}` = {value}: {message}")
        }
        other => other.to_string(),
    }
}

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
        let (vehicle_src, vehicle_is_file) =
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
            };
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
            .map(|(a, g)| axis(&src, a, g))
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
        let runs_per_point = match (f.runs, axes.is_empty()) {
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
        if !(2..=MAX_ENVELOPE_POINTS).contains(&f.envelope_points) {
            return Err(src.invalid(
                "envelope_points",
                f.envelope_points,
                &format!("must be in [2, {MAX_ENVELOPE_POINTS}]"),
            ));
        }
        let factors = draws.iter().filter(|d| !d.linked).count();
        if f.sampling == Sampling::Saltelli {
            let block = factors as u64 + 2;
            if factors == 0 || runs_per_point % block != 0 || runs_per_point / block < 2 {
                let lo = (runs_per_point / block).max(2) * block;
                return Err(src.invalid(
                    "runs",
                    runs_per_point,
                    &format!(
                        "a Saltelli design of {factors} dispersions that draw on their own needs \
                         runs = N x ({factors} + 2) with N >= 2 base rows per grid point \
                         (e.g. {lo} or {})",
                        lo + block
                    ),
                ));
            }
        }
        if matches!(f.sampling, Sampling::Sobol | Sampling::Saltelli) {
            let (dims, rows) = if f.sampling == Sampling::Saltelli {
                (4 * factors, runs_per_point / (factors as u64 + 2))
            } else {
                (2 * factors, runs_per_point)
            };
            if rows > MAX_SOBOL_RUNS {
                return Err(src.invalid(
                    "sampling",
                    "\"sobol\"",
                    &format!(
                        "a Sobol design holds at most {MAX_SOBOL_RUNS} rows per grid point, \
                         this sweep has {rows} (use \"lhs\" or fewer runs)"
                    ),
                ));
            }
            if dims > MAX_SOBOL_DIMENSIONS {
                return Err(src.invalid(
                    "sampling",
                    "\"sobol\"",
                    &format!(
                        "a Sobol design has at most {MAX_SOBOL_DIMENSIONS} coordinates (two per \
                         dispersion that draws on its own, four with saltelli), this sweep needs \
                         {dims}"
                    ),
                ));
            }
        }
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

    /// Directory the base scenario's relative paths resolve against.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// The runs.csv columns of the varied values, in order.
    pub fn value_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.axes.iter().map(|a| a.key.full.clone()).collect();
        for d in &self.draws {
            match d.dist {
                Distribution::Horizontal { .. } => {
                    cols.push(d.key.child(0).full);
                    cols.push(d.key.child(1).full);
                }
                _ => cols.push(d.key.full.clone()),
            }
        }
        cols
    }

    /// Grid index of each axis for run `i`.
    pub fn grid_index(&self, i: u64) -> Vec<u64> {
        let mut g = i / self.runs_per_point;
        let mut idx = vec![0; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.len();
            idx[a] = g % n;
            g /= n;
        }
        idx
    }

    fn grid_assignments(&self, idx: &[u64]) -> Assignments {
        self.axes
            .iter()
            .zip(idx)
            .map(|(a, &j)| (a.key.clone(), a.value(j)))
            .collect()
    }

    /// The dispersed values of run `i`, drawn from stream `i` of the master seed.
    pub fn draw_values(&self, i: u64) -> Assignments {
        if self.draws.is_empty() {
            return Vec::new();
        }
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&self.seed.to_le_bytes());
        let mut rng = ChaCha8Rng::from_seed(key);
        // Paired: every grid point draws the same cases (run r of each point, stream r).
        rng.set_stream(if self.paired {
            i % self.runs_per_point
        } else {
            i
        });
        let mut out = Vec::with_capacity(self.draws.len());
        let mut u = [0.0; 2];
        // Row r of the grid point's design (one design for all points when paired).
        let (r, n) = (i % self.runs_per_point, self.runs_per_point);
        let point = if self.paired {
            0
        } else {
            i / self.runs_per_point + 1
        };
        let design = self.seed ^ point.wrapping_mul(0xD6E8_FEB8_6659_FD93);
        let factors = self.draws.iter().filter(|d| !d.linked).count();
        let n_base = n / (factors as u64 + 2);
        // Saltelli: each factor draws from its own stream (see `sampling`), also inside a
        // `choice` option; otherwise everything comes from the run's stream.
        let mut factor_rng: Option<ChaCha8Rng> = None;
        let (mut dim, mut factor) = (0, 0);
        for d in &self.draws {
            if !d.linked {
                if self.sampling == Sampling::Saltelli {
                    let (m, from_b) = sampling::saltelli_source(r, n_base, factor);
                    let mut f = ChaCha8Rng::from_seed(key);
                    f.set_stream(sampling::saltelli_stream(point, m, factor, from_b));
                    let first = if from_b { 2 * factors } else { 0 } + 2 * factor;
                    u = [unit(&mut f), unit(&mut f)];
                    for (c, v) in u.iter_mut().enumerate() {
                        *v = sampling::place(self.sampling, *v, m, n_base, first + c, design);
                    }
                    factor_rng = Some(f);
                } else {
                    u = [unit(&mut rng), unit(&mut rng)].map(|v| {
                        dim += 1;
                        sampling::place(self.sampling, v, r, n, dim - 1, design)
                    });
                }
                factor += 1;
            }
            let rng = factor_rng.as_mut().unwrap_or(&mut rng);
            match d.dist {
                Distribution::Choice(ref options) => {
                    let k = ((u[0] * options.len() as f64) as usize).min(options.len() - 1);
                    let v = fill(&options[k], &mut |lo, hi| lo + (hi - lo) * unit(rng));
                    out.push((d.key.clone(), v));
                }
                Distribution::Uniform { lo, hi } => {
                    out.push((d.key.clone(), toml::Value::Float(lo + (hi - lo) * u[0])));
                }
                Distribution::Relative { base, frac } => {
                    let v = base * (1.0 + frac * (2.0 * u[0] - 1.0));
                    out.push((d.key.clone(), toml::Value::Float(v)));
                }
                Distribution::Normal { mean, std } => {
                    let z = libm::sqrt(-2.0 * libm::log(1.0 - u[0]))
                        * libm::cos(2.0 * std::f64::consts::PI * u[1]);
                    out.push((d.key.clone(), toml::Value::Float(mean + std * z)));
                }
                Distribution::Horizontal { lo, hi } => {
                    let s = lo + (hi - lo) * u[0];
                    let a = 2.0 * std::f64::consts::PI * u[1];
                    out.push((d.key.child(0), toml::Value::Float(s * libm::cos(a))));
                    out.push((d.key.child(1), toml::Value::Float(s * libm::sin(a))));
                    out.push((d.key.child(2), toml::Value::Float(0.0)));
                }
            }
        }
        out
    }

    /// Everything run `i` sets: grid values, then dispersions.
    pub fn assignments(&self, i: u64) -> Assignments {
        let mut a = self.grid_assignments(&self.grid_index(i));
        a.extend(self.draw_values(i));
        a
    }

    /// The runs.csv cells of run `i`'s varied values (see [`Self::value_columns`]).
    pub fn value_cells(&self, i: u64) -> Vec<String> {
        let mut buf = ryu::Buffer::new();
        let mut cells: Vec<String> = self
            .grid_assignments(&self.grid_index(i))
            .iter()
            .map(|(_, v)| cell(v, &mut buf))
            .collect();
        let draws = self.draw_values(i);
        // Horizontal vectors contribute their first two entries (the third is always 0).
        let mut k = 0;
        for d in &self.draws {
            let n = if matches!(d.dist, Distribution::Horizontal { .. }) {
                cells.push(cell(&draws[k].1, &mut buf));
                cells.push(cell(&draws[k + 1].1, &mut buf));
                3
            } else {
                cells.push(cell(&draws[k].1, &mut buf));
                1
            };
            k += n;
        }
        cells
    }

    /// The scenario of run `i`.
    pub fn scenario(&self, i: u64) -> Result<Scenario> {
        self.build(self.assignments(i), &format!("run {i}"))
    }

    fn build(&self, assign: Assignments, label: &str) -> Result<Scenario> {
        let mut scen = self.base_value.clone();
        let mut veh: Option<toml::Value> = None;
        for (k, v) in assign {
            let root = match k.target {
                Target::Scenario => &mut scen,
                Target::Vehicle => veh.get_or_insert_with(|| self.vehicle_value.clone()),
            };
            set(root, &k.parts, v).map_err(|m| Error::Invalid {
                location: self.sweep_src.location(""),
                key: k.full.clone(),
                value: "(varied)".into(),
                message: m,
            })?;
        }
        let encode = |v: &toml::Value, what: &str| {
            toml::to_string(v).map_err(|e| Error::Invalid {
                location: self.sweep_src.location(""),
                key: what.into(),
                value: label.into(),
                message: format!("cannot be encoded: {e}"),
            })
        };
        let vehicle_varied = self.vary_vehicle(&mut scen, veh.is_some())?;
        let vsrc = match veh {
            Some(v) => Some(TomlSource::new(
                format!("<vehicle of sweep {} {label}>", self.name),
                encode(&v, "vehicle_file")?,
            )),
            // A varied vehicle is resolved from its name as `run` does (and validated there).
            None if vehicle_varied => None,
            None => Some(self.vehicle_src.clone()),
        };
        let src = TomlSource::new(
            format!("<scenario of sweep {} {label}>", self.name),
            encode(&scen, "scenario")?,
        );
        let file: ScenarioFile = parse_toml(&src)?;
        Scenario::from_file_with_vehicle(&src, &self.base_dir, file, vsrc.as_ref())
    }

    /// Whether the run's `vehicle.builtin` differs from the base's; a new builtin replaces
    /// the base's `vehicle.file`. A varied `vehicle.file` is refused: the sweep directory
    /// stores one vehicle file, and a run must replay from the directory alone. So is a new
    /// vehicle together with `vehicle_file.` keys, which address the base's vehicle.
    fn vary_vehicle(&self, scen: &mut toml::Value, perturbed: bool) -> Result<bool> {
        let key = |k: &str| ["vehicle".to_owned(), k.to_owned()];
        let builtin = get(scen, &key("builtin")).cloned();
        let file = get(scen, &key("file")).cloned();
        let base_file = get(&self.base_value, &key("file"));
        let varied = builtin.as_ref() != get(&self.base_value, &key("builtin"));
        let refuse = |k: &str, v: &toml::Value, m: &str| Error::Invalid {
            location: self.sweep_src.location(""),
            key: format!("vehicle.{k}"),
            value: v.to_string(),
            message: m.into(),
        };
        if let Some(f) = &file
            && Some(f) != base_file
        {
            return Err(refuse(
                "file",
                f,
                "cannot be varied by a sweep (the sweep directory stores one vehicle file); \
                 vary `vehicle.builtin`, or the coefficients with `vehicle_file.` keys",
            ));
        }
        if !varied {
            return Ok(false);
        }
        if let Some(b) = &builtin {
            if perturbed {
                return Err(refuse(
                    "builtin",
                    b,
                    "cannot be varied together with `vehicle_file.` keys (they address the \
                     base scenario's vehicle)",
                ));
            }
            if let Some(toml::Value::Table(v)) = scen.get_mut("vehicle") {
                v.remove("file");
            }
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 14 item 18: a user string that a spreadsheet would run as a formula is
    /// neutralised in runs.csv; negative numbers stay numbers.
    #[test]
    fn formula_like_strings_are_neutralised_and_numbers_kept() {
        let mut buf = ryu::Buffer::new();
        let s = |t: &str| cell(&toml::Value::String(t.into()), &mut ryu::Buffer::new());
        assert_eq!(s("=HYPERLINK(\"x\")"), "'=HYPERLINK(\"x\")");
        assert_eq!(s("+1"), "'+1");
        assert_eq!(s("@SUM(A1)"), "'@SUM(A1)");
        assert_eq!(s("-x"), "'-x");
        assert_eq!(s("remus100"), "remus100");
        assert_eq!(cell(&toml::Value::Float(-0.5), &mut buf), "-0.5");
        assert_eq!(cell(&toml::Value::Integer(-3), &mut buf), "-3");
    }
    use crate::reference::DepthTrajectory;

    fn plan(body: &str) -> Plan {
        let text = format!("name = \"u\"\nbase = \"depth-pid-step\"\n{body}");
        Plan::from_source(TomlSource::new("u.toml", text), Path::new(".")).unwrap()
    }

    #[test]
    fn runs_are_pure_functions_of_seed_and_index() {
        let body = "seed = 3\nruns = 50\n\
            [[dispersion]]\nkeys = [\"vehicle_file.hydrodynamics.y_rdot\", \"vehicle_file.hydrodynamics.n_vdot\"]\nrelative = 20\nlinked = true\n\
            [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.1, 0.5]\n\
            [[dispersion]]\nkey = \"initial.theta_deg\"\nnormal = { mean = 1.0, std = 2.0 }\n";
        let p = plan(body);
        let q = plan(body);
        let other = plan(&body.replace("seed = 3", "seed = 4"));
        assert_eq!(p.total, 50);
        let mut thetas = Vec::new();
        for i in (0..50).rev() {
            let v = p.value_cells(i);
            assert_eq!(v, q.value_cells(i));
            assert_ne!(v, other.value_cells(i));
            let f: Vec<f64> = v.iter().map(|c| c.parse().unwrap()).collect();
            assert_eq!(f[0], f[1], "linked keys share the draw");
            assert!((1.93 * 0.8..=1.93 * 1.2).contains(&f[0]), "{f:?}");
            let speed = f[2].hypot(f[3]);
            assert!((0.1..=0.5).contains(&speed), "{speed}");
            thetas.push(f[4]);
            // The scenario really carries the values.
            let s = p.scenario(i).unwrap();
            assert_eq!(s.environment.current_ned.x, f[2]);
            assert_eq!(s.initial.eta[4], f[4].to_radians());
        }
        let mean = thetas.iter().sum::<f64>() / 50.0;
        let sd = (thetas.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / 49.0).sqrt();
        assert!(
            (mean - 1.0).abs() < 1.0 && (sd - 2.0).abs() < 0.8,
            "{mean} {sd}"
        );
    }

    /// `sampling`: a Latin hypercube and a Sobol design put one run of a grid point in each of
    /// its N strata of every dispersed value (random draws do not); `random` is the default
    /// and draws exactly what a sweep without the key draws; a paired grid repeats one design
    /// at every point, an unpaired one draws a design per point.
    #[test]
    fn sampling_designs_stratify_each_grid_point() {
        let body = |sampling: &str| {
            format!(
                "seed = 11\nruns = 64\n{sampling}\n\
                 [[grid]]\nkey = \"controller.gains.kp_z\"\nvalues = [0.1, 0.2]\n\
                 [[dispersion]]\nkey = \"initial.theta_deg\"\nuniform = [-8.0, 8.0]\n\
                 [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.0, 0.5]\n"
            )
        };
        // Strata of θ(0) (16 deg over 64 runs) hit by grid point `point`'s runs.
        let strata = |p: &Plan, point: u64| {
            let mut hit = vec![0u32; 64];
            for r in 0..64 {
                let theta: f64 = p.value_cells(point * 64 + r)[1].parse().unwrap();
                hit[((theta + 8.0) / 16.0 * 64.0) as usize] += 1;
            }
            hit
        };
        let random = plan(&body(""));
        assert_eq!(random.sampling, Sampling::Random);
        let explicit = plan(&body("sampling = \"random\""));
        assert!((0..128).all(|i| random.value_cells(i) == explicit.value_cells(i)));
        assert!(strata(&random, 0).iter().any(|&c| c != 1));
        for name in ["lhs", "sobol"] {
            let p = plan(&body(&format!("sampling = \"{name}\"")));
            for point in [0, 1] {
                assert!(strata(&p, point).iter().all(|&c| c == 1), "{name}");
            }
            assert_ne!(p.value_cells(3)[1], p.value_cells(64 + 3)[1], "{name}");
            let paired = plan(&body(&format!("sampling = \"{name}\"\npaired = true")));
            assert_eq!(paired.value_cells(3)[1..], paired.value_cells(64 + 3)[1..]);
            // The run's scenario carries the placed value.
            let theta: f64 = p.value_cells(5)[1].parse().unwrap();
            assert_eq!(p.scenario(5).unwrap().initial.eta[4], theta.to_radians());
        }
        let text = format!(
            "name = \"u\"\nbase = \"depth-pid-step\"\n{}",
            body("sampling = \"sobol\"").replace("runs = 64", "runs = 70000")
        );
        let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("sampling") && e.contains("65536"), "{e}");
    }

    /// A Saltelli design: block A_B^j repeats A's row exactly except in factor j, which is B's;
    /// A and B differ in every factor; a `choice` option's inner numbers follow their factor;
    /// `runs` must be N(k + 2).
    #[test]
    fn saltelli_blocks_swap_one_factor_at_a_time() {
        let body = "seed = 2\nruns = 40\nsampling = \"saltelli\"\n\
            [[dispersion]]\nkey = \"initial.theta_deg\"\nuniform = [-5.0, 5.0]\n\
            [[dispersion]]\nkey = \"reference.depth\"\nchoice = [{ kind = \"constant\", z = { uniform = [5.0, 9.0] } }, { kind = \"constant\", z = { uniform = [11.0, 15.0] } }]\n\
            [[dispersion]]\nkey = \"environment.current_ned\"\nhorizontal_speed = [0.0, 0.5]\n";
        let p = plan(body);
        // k = 3 factors, N = 40 / 5 = 8; the current is one factor of two columns (north,
        // east).
        let n = 8;
        let cols = |i: u64| p.value_cells(i);
        assert_eq!(cols(0).len(), 4, "{:?}", cols(0));
        let factor_cols: [&[usize]; 3] = [&[0], &[1], &[2, 3]];
        for m in 0..n {
            let (a, b) = (cols(m), cols(n + m));
            assert!(a[0] != b[0] && a[2] != b[2] && a[3] != b[3], "{a:?} {b:?}");
            for (j, f) in factor_cols.iter().enumerate() {
                let ab = cols((2 + j as u64) * n + m);
                for c in 0..4 {
                    let want = if f.contains(&c) { &b[c] } else { &a[c] };
                    assert_eq!(&ab[c], want, "row {m}, factor {j}, column {c}");
                }
            }
        }
        let e = Plan::from_source(
            TomlSource::new(
                "u.toml",
                format!(
                    "name = \"u\"\nbase = \"depth-pid-step\"\n{}",
                    body.replace("runs = 40", "runs = 42")
                ),
            ),
            Path::new("."),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("runs") && e.contains("N x (3 + 2)"), "{e}");
    }

    #[test]
    fn grids_expand_last_axis_fastest() {
        let p = plan(
            "[[grid]]\nkey = \"controller.gains.kp_z\"\nvalues = [0.1, 0.2]\n\
             [[grid]]\nkey = \"timing.integrator\"\nvalues = [\"rk4\", \"euler\"]\n",
        );
        assert_eq!(p.total, 4);
        assert_eq!(p.value_cells(3), ["0.2", "euler"]);
        assert_eq!(p.grid_index(2), [1, 0]);
        // "rk4x" is not an integrator: found before any run.
        let text = "name = \"u\"\nbase = \"depth-pid-step\"\n[[grid]]\nkey = \"timing.integrator\"\nvalues = [\"rk4\", \"rk4x\"]\n";
        let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("u.toml:4:1") && e.contains("rk4x"), "{e}");
    }

    #[test]
    fn choices_draw_whole_tables_linked_and_paired() {
        let body = "seed = 5\nruns = 30\npaired = true\n\
            [[grid]]\nkey = \"controller\"\nvalues = [{ kind = \"depth-pid\" }, { kind = \"sliding-mode\" }]\n\
            [[dispersion]]\nkey = \"reference.depth\"\nchoice = [{ kind = \"constant\", z = 10.0 }, \
              { kind = \"step\", z0 = 10.0, z1 = { uniform = [12.0, 20.0] }, t_step = 5.0 }]\n\
            [[dispersion]]\nkey = \"initial.z\"\nlinked = true\nchoice = [{ uniform = [9.0, 11.0] }, 30.0]\n";
        let p = plan(body);
        assert_eq!(p.total, 60);
        let mut kinds = [0; 2];
        for i in 0..30 {
            let s = p.scenario(i).unwrap();
            let z0 = s.initial.eta[2];
            match s.reference.depth {
                DepthTrajectory::Constant { z } => {
                    assert_eq!(z, 10.0);
                    assert!((9.0..11.0).contains(&z0), "linked option 0: {z0}");
                    kinds[0] += 1;
                }
                DepthTrajectory::Step { z1, .. } => {
                    assert!((12.0..20.0).contains(&z1), "template drawn: {z1}");
                    assert_eq!(z0, 30.0, "linked option 1");
                    kinds[1] += 1;
                }
                ref other => panic!("{other:?}"),
            }
            // Paired: the second controller sees the same case.
            let t = p.scenario(30 + i).unwrap();
            assert_eq!(
                (t.reference.depth.clone(), t.initial),
                (s.reference.depth, s.initial)
            );
            assert_eq!(t.controller.name(), "sliding-mode");
        }
        assert!(kinds[0] > 5 && kinds[1] > 5, "{kinds:?}");
        // An option the scenario rejects, and a bad template, are found before any run.
        for bad in [
            r#"{ kind = "step", z0 = 10.0 }"#,
            r#"{ kind = "constant", z = { uniform = [3.0, 1.0] } }"#,
        ] {
            let text = format!(
                "name = \"u\"\nbase = \"depth-pid-step\"\nruns = 2\n[[dispersion]]\n\
                 key = \"reference.depth\"\nchoice = [{{ kind = \"paper\" }}, {bad}]\n"
            );
            let e = Plan::from_source(TomlSource::new("u.toml", text), Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(e.contains("dispersion.0.choice.1"), "{e}");
        }
    }
}
