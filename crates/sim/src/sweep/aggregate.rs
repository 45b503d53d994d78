//! Summaries of a sweep directory, computed by streaming `runs.csv` and `depth_error.csv`
//! from disk (a few passes, memory flat in the number of runs), so a finished sweep, a
//! resumed one and merged shards give the same figures.
//!
//! Metric percentiles are exact (numpy's default linear interpolation between order
//! statistics): a histogram pass finds the bins holding the wanted order statistics and a
//! last pass collects only those bins' values. The depth-error envelope's percentiles are
//! interpolated inside [`ENVELOPE_BINS`] bins between each time's min and max.

use super::plan::Plan;
use super::quantiles::Quantiles;
use super::row::{
    CONTROL_METRIC_COLUMNS, FEASIBLE_COLUMN, INVALID, METRIC_COLUMNS, NO_TRIM_COLUMN,
    OUTCOME_COLUMNS,
};
use super::store::{ERRORS_CSV, RUNS_CSV, bad};
use crate::error::{Error, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The percentiles reported.
pub const PERCENTILES: [f64; 3] = [0.05, 0.5, 0.95];
/// Histogram bins of the exact metric percentiles.
pub const METRIC_BINS: usize = 4096;
/// Histogram bins per time of the envelope percentiles.
pub const ENVELOPE_BINS: usize = 512;
/// Most values handed to the RMS histogram (every k-th completed run beyond this).
pub const MAX_HISTOGRAM_SAMPLE: u64 = 100_000;
/// Most failed run indices listed in the summary.
pub const MAX_LISTED_FAILURES: usize = 100;

/// Percentiles of one metric over the completed runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Runs counted.
    pub n: u64,
    /// Smallest.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
    /// Mean (summed in run order).
    pub mean: f64,
}

/// Runs per outcome.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counts {
    /// Ran to the end inside the envelope.
    pub completed: u64,
    /// Diverged.
    pub diverged: u64,
    /// Left the envelope.
    #[serde(rename = "envelope-violated")]
    pub envelope_violated: u64,
    /// Ran to the end with the controller held on every update (no closed-loop result).
    pub held: u64,
    /// Drawn scenario rejected by validation.
    pub invalid: u64,
}

/// Per grid point: fraction of completed runs and mean RMS depth error over them.
#[derive(Debug, Clone, PartialEq)]
pub struct GridCells {
    /// Axis sizes (slowest first).
    pub shape: Vec<usize>,
    /// Runs seen per cell.
    pub runs: Vec<u64>,
    /// Fraction completed per cell (NaN without runs).
    pub fraction_bounded: Vec<f64>,
    /// Mean RMS depth error of the completed runs (NaN when none completed).
    pub mean_rms: Vec<f64>,
}

/// The depth-error band over time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EnvelopeBand {
    /// Times \[s\].
    pub t: Vec<f64>,
    /// Runs with a sample at each time.
    pub n: Vec<u64>,
    /// Smallest z − z_d \[m\] (NaN without samples).
    pub min: Vec<f64>,
    /// 5th percentile.
    pub p5: Vec<f64>,
    /// Median.
    pub p50: Vec<f64>,
    /// 95th percentile.
    pub p95: Vec<f64>,
    /// Largest.
    pub max: Vec<f64>,
}

/// What a sweep directory's runs add up to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Aggregate {
    /// Rows in runs.csv.
    pub runs: u64,
    /// Runs per outcome.
    pub outcomes: Counts,
    /// Completed / runs.
    pub fraction_bounded: f64,
    /// Metric percentiles over the completed runs, by runs.csv column.
    pub metrics: BTreeMap<&'static str, Option<Stats>>,
    /// The first failed runs (replay: `auvdive run --from-sweep DIR --run I`).
    pub failed_runs: Vec<u64>,
    /// Runs (of any outcome) that commanded a fin past ±90°: their rows are kept, and
    /// counted here besides their outcome.
    pub infeasible_runs: u64,
    /// Runs whose vehicle has no steady flight for their reference (`no_trim` = true in
    /// runs.csv), counted besides their outcome.
    pub no_trim_runs: u64,
    /// Grid cells (with a grid).
    #[serde(skip)]
    pub grid: Option<GridCells>,
    /// RMS depth errors of (a deterministic subsample of) the completed runs.
    #[serde(skip)]
    pub rms_sample: Vec<f64>,
    /// Depth-error band.
    #[serde(skip)]
    pub envelope: EnvelopeBand,
}

/// Stream the records of a CSV file (after its header) through `f`.
pub fn each_record(path: &Path, f: &mut dyn FnMut(&csv::StringRecord) -> Result<()>) -> Result<()> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_path(path)
        .map_err(|e| bad(path, &e.to_string()))?;
    let mut rec = csv::StringRecord::new();
    loop {
        match r.read_record(&mut rec) {
            Ok(true) => f(&rec)?,
            Ok(false) => return Ok(()),
            Err(e) => return Err(bad(path, &e.to_string())),
        }
    }
}

fn num(path: &Path, s: &str) -> Result<Option<f64>> {
    if s.is_empty() {
        return Ok(None);
    }
    s.parse::<f64>()
        .map(Some)
        .map_err(|_| bad(path, &format!("`{s}` is not a number")))
}

/// Where the columns an aggregate reads are in runs.csv.
struct Columns {
    outcome: usize,
    rms: usize,
    feasible: usize,
    no_trim: usize,
    /// The metrics and their columns: the first nine, then the control metrics appended
    /// after `feasible` (absent from directories written before them).
    metrics: Vec<(usize, &'static str)>,
}

impl Columns {
    fn of(plan: &Plan) -> Self {
        let outcome = 1 + plan.value_columns().len();
        let c_metrics = outcome + OUTCOME_COLUMNS.len();
        let feasible = c_metrics + METRIC_COLUMNS.len();
        let metrics = METRIC_COLUMNS
            .iter()
            .enumerate()
            .map(|(c, name)| (c_metrics + c, *name))
            .chain(
                CONTROL_METRIC_COLUMNS
                    .iter()
                    .enumerate()
                    .map(|(c, name)| (feasible + 1 + c, *name)),
            )
            .collect();
        Self {
            outcome,
            rms: c_metrics,
            feasible,
            no_trim: feasible + 1 + CONTROL_METRIC_COLUMNS.len(),
            metrics,
        }
    }

    /// Metric `c`'s cell of `rec` ("" where the column is absent).
    fn metric<'r>(&self, rec: &'r csv::StringRecord, c: usize) -> &'r str {
        rec.get(self.metrics[c].0).unwrap_or_default()
    }
}

/// What the first pass counts: outcomes, flags, failed runs and the grid's cells.
struct Tally {
    rows: u64,
    counts: Counts,
    infeasible_runs: u64,
    no_trim_runs: u64,
    failed_runs: Vec<u64>,
    grid_runs: Vec<u64>,
    grid_ok: Vec<u64>,
    grid_rms: Vec<f64>,
}

impl Tally {
    fn new(plan: &Plan) -> Self {
        let cells: usize = plan.axes.iter().map(|a| a.len() as usize).product();
        let cells = if plan.axes.is_empty() { 0 } else { cells };
        Self {
            rows: 0,
            counts: Counts::default(),
            infeasible_runs: 0,
            no_trim_runs: 0,
            failed_runs: Vec::new(),
            grid_runs: vec![0; cells],
            grid_ok: vec![0; cells],
            grid_rms: vec![0.0; cells],
        }
    }

    /// Count one record; true when the run completed.
    fn add(
        &mut self,
        rec: &csv::StringRecord,
        cols: &Columns,
        plan: &Plan,
        path: &Path,
    ) -> Result<bool> {
        self.rows += 1;
        let i: u64 = rec[0]
            .parse()
            .map_err(|_| bad(path, &format!("`{}` is not a run index", &rec[0])))?;
        if i >= plan.total {
            return Err(bad(
                path,
                &format!("run {i} is beyond the sweep's {} runs", plan.total),
            ));
        }
        let kind = &rec[cols.outcome];
        let counts = &mut self.counts;
        match kind {
            "completed" => counts.completed += 1,
            "diverged" => counts.diverged += 1,
            "envelope-violated" => counts.envelope_violated += 1,
            "held" => counts.held += 1,
            k if k == INVALID => counts.invalid += 1,
            other => return Err(bad(path, &format!("unknown outcome `{other}`"))),
        }
        // A directory written before a column existed has no such cell (None).
        let flag = |c: usize, name: &str| match rec.get(c).unwrap_or_default() {
            "" => Ok(None),
            "true" => Ok(Some(true)),
            "false" => Ok(Some(false)),
            other => Err(bad(
                path,
                &format!("`{other}` in column {name} is not true or false"),
            )),
        };
        if flag(cols.feasible, FEASIBLE_COLUMN)? == Some(false) {
            self.infeasible_runs += 1;
        }
        if flag(cols.no_trim, NO_TRIM_COLUMN)? == Some(true) {
            self.no_trim_runs += 1;
        }
        let ok = kind == "completed";
        if !ok && self.failed_runs.len() < MAX_LISTED_FAILURES {
            self.failed_runs.push(i);
        }
        if !self.grid_runs.is_empty() {
            let cell = (i / plan.runs_per_point) as usize;
            self.grid_runs[cell] += 1;
            if ok {
                self.grid_ok[cell] += 1;
                self.grid_rms[cell] += num(path, &rec[cols.rms])?.unwrap_or(f64::NAN);
            }
        }
        Ok(ok)
    }

    /// The grid's cells (None without a grid).
    fn grid(&self, plan: &Plan) -> Option<GridCells> {
        (!plan.axes.is_empty()).then(|| GridCells {
            shape: plan.axes.iter().map(|a| a.len() as usize).collect(),
            fraction_bounded: self
                .grid_runs
                .iter()
                .zip(&self.grid_ok)
                .map(|(&n, &k)| {
                    if n == 0 {
                        f64::NAN
                    } else {
                        k as f64 / n as f64
                    }
                })
                .collect(),
            mean_rms: self
                .grid_ok
                .iter()
                .zip(&self.grid_rms)
                .map(|(&k, &s)| if k == 0 { f64::NAN } else { s / k as f64 })
                .collect(),
            runs: self.grid_runs.clone(),
        })
    }
}

/// Aggregate `dir`'s runs.csv and depth_error.csv.
pub fn aggregate(dir: &Path, plan: &Plan) -> Result<Aggregate> {
    let runs_p = dir.join(RUNS_CSV);
    let cols = Columns::of(plan);
    let mut tally = Tally::new(plan);
    let mut q = Quantiles::new(cols.metrics.len(), METRIC_BINS);
    // Every metric of a completed run through `f(channel, value)`.
    let each_metric = |rec: &csv::StringRecord, f: &mut dyn FnMut(usize, f64)| -> Result<()> {
        for c in 0..cols.metrics.len() {
            if let Some(v) = num(&runs_p, cols.metric(rec, c))? {
                f(c, v);
            }
        }
        Ok(())
    };

    // Pass 1: counts, grid cells, min/max of each metric over completed runs.
    each_record(&runs_p, &mut |rec| {
        if tally.add(rec, &cols, plan, &runs_p)? {
            each_metric(rec, &mut |c, v| q.pass1(c, v))?;
        }
        Ok(())
    })?;
    // Pass 2: histograms, and the RMS sample.
    q.start_pass2();
    let stride = q.n[0].div_ceil(MAX_HISTOGRAM_SAMPLE).max(1);
    let mut rms_sample = Vec::new();
    let mut seen_ok = 0u64;
    each_record(&runs_p, &mut |rec| {
        if &rec[cols.outcome] != "completed" {
            return Ok(());
        }
        each_metric(rec, &mut |c, v| {
            q.pass2(c, v);
            if c == 0 {
                if seen_ok.is_multiple_of(stride) {
                    rms_sample.push(v);
                }
                seen_ok += 1;
            }
        })
    })?;
    // Pass 3: the values of the bins holding the wanted order statistics.
    q.start_pass3();
    each_record(&runs_p, &mut |rec| {
        if &rec[cols.outcome] != "completed" {
            return Ok(());
        }
        each_metric(rec, &mut |c, v| q.pass3(c, v))
    })?;
    let metrics = cols
        .metrics
        .iter()
        .enumerate()
        .map(|(c, (_, name))| (*name, q.exact(c)))
        .collect();
    let rows = tally.rows;
    Ok(Aggregate {
        runs: rows,
        fraction_bounded: if rows == 0 {
            f64::NAN
        } else {
            tally.counts.completed as f64 / rows as f64
        },
        grid: tally.grid(plan),
        outcomes: tally.counts,
        metrics,
        failed_runs: tally.failed_runs,
        infeasible_runs: tally.infeasible_runs,
        no_trim_runs: tally.no_trim_runs,
        rms_sample,
        envelope: envelope(dir, plan)?,
    })
}

/// The depth-error band of `dir`'s depth_error.csv (two passes).
pub fn envelope(dir: &Path, plan: &Plan) -> Result<EnvelopeBand> {
    let p = dir.join(ERRORS_CSV);
    let nt = plan.envelope_times.len();
    let mut q = Quantiles::new(nt, ENVELOPE_BINS);
    let check = |rec: &csv::StringRecord| -> Result<()> {
        if rec.len() != nt + 1 {
            return Err(bad(
                &p,
                &format!("a line has {} fields, expected {}", rec.len(), nt + 1),
            ));
        }
        Ok(())
    };
    each_record(&p, &mut |rec| {
        check(rec)?;
        for c in 0..nt {
            if let Some(v) = num(&p, &rec[c + 1])? {
                q.pass1(c, v);
            }
        }
        Ok(())
    })?;
    q.start_pass2();
    each_record(&p, &mut |rec| {
        for c in 0..nt {
            if let Some(v) = num(&p, &rec[c + 1])? {
                q.pass2(c, v);
            }
        }
        Ok(())
    })?;
    let mut band = EnvelopeBand {
        t: plan.envelope_times.clone(),
        ..EnvelopeBand::default()
    };
    for c in 0..nt {
        let has = q.n[c] > 0;
        let [p5, p50, p95] = q.binned(c);
        band.n.push(q.n[c]);
        band.min.push(if has { q.lo[c] } else { f64::NAN });
        band.max.push(if has { q.hi[c] } else { f64::NAN });
        band.p5.push(p5);
        band.p50.push(p50);
        band.p95.push(p95);
    }
    Ok(band)
}

/// An [`Error`] for CLI use when a directory holds no sweep.
pub fn not_a_sweep(dir: &Path) -> Error {
    bad(dir, "holds no sweep (no runs.csv)")
}
