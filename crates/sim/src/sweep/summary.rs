//! summary.json of a sweep directory: the plan (grid, dispersions), the aggregate of runs.csv,
//! the sensitivity ranking and how the runs were done. Written by `auvdive sweep` and `merge`
//! and by Python's `SweepWriter`, so every path leaves the same directory.

use super::aggregate::{Aggregate, aggregate};
use super::distribution::Distribution;
use super::plan::Plan;
use super::sensitivity::{Sensitivity, sensitivity};
use super::store::{SUMMARY, Shard};
use crate::error::Result;
use crate::output::write_atomic;
use serde::Serialize;
use std::path::Path;

/// The aggregate and the sensitivity of the runs of `plan` in `dir` (read from disk).
pub fn summarize(dir: &Path, plan: &Plan) -> Result<(Aggregate, Sensitivity)> {
    let agg = aggregate(dir, plan)?;
    let sens = sensitivity(dir, plan, agg.outcomes.completed)?;
    Ok((agg, sens))
}

/// A grid axis as summary.json lists it.
#[derive(Debug, Serialize)]
struct AxisInfo<'a> {
    key: &'a str,
    values: &'a super::plan::AxisValues,
}

/// A dispersion as summary.json lists it.
#[derive(Debug, Serialize)]
struct DispersionInfo {
    key: String,
    distribution: String,
}

/// How the runs of a sweep directory were done (summary.json's `timing`).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timing {
    /// Wall time of this invocation \[s\] (of the runs it did, when resumed).
    pub wall_time_s: Option<f64>,
    /// Runs done by this invocation.
    pub runs_timed: Option<u64>,
    /// Runs per second of wall time.
    pub runs_per_second: Option<f64>,
    /// Worker threads.
    pub threads: Option<usize>,
    /// Shard directories merged.
    pub merged_shards: Option<usize>,
}

/// summary.json of a sweep directory.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    sweep: &'a str,
    description: &'a str,
    base_scenario: &'a str,
    auvdive_version: &'static str,
    seed: u64,
    runs_in_sweep: u64,
    runs_per_point: u64,
    shard: String,
    grid: Vec<AxisInfo<'a>>,
    dispersions: Vec<DispersionInfo>,
    #[serde(flatten)]
    aggregate: &'a Aggregate,
    timing: Timing,
    /// Appended after `timing`: the keys before it keep their order.
    sensitivity: &'a Sensitivity,
    /// How the dispersions were spread (`random`, `lhs`, `sobol`); appended last.
    sampling: &'static str,
}

/// A distribution in words.
fn describe(d: &Distribution) -> String {
    match d {
        Distribution::Uniform { lo, hi } => format!("uniform [{lo}, {hi})"),
        Distribution::Relative { base, frac } => {
            format!("uniform within +-{} % of {base}", frac * 100.0)
        }
        Distribution::Normal { mean, std } => format!("normal mean {mean} std {std}"),
        Distribution::Horizontal { lo, hi } => {
            format!("horizontal vector, speed uniform [{lo}, {hi}) m/s, direction uniform")
        }
        Distribution::Choice(options) => format!(
            "one of {} options, equally likely (numbers written {{ uniform = [lo, hi] }} drawn)",
            options.len()
        ),
    }
}

/// Write `dir/summary.json` for the runs of `plan` in `dir` (`shard` of them), their
/// aggregate and sensitivity, and how they were run.
pub fn write_summary(
    dir: &Path,
    plan: &Plan,
    shard: Shard,
    agg: &Aggregate,
    timing: Timing,
    sens: &Sensitivity,
) -> Result<()> {
    let s = Summary {
        sweep: &plan.name,
        description: &plan.description,
        base_scenario: plan.base.name(),
        auvdive_version: env!("CARGO_PKG_VERSION"),
        seed: plan.seed,
        runs_in_sweep: plan.total,
        runs_per_point: plan.runs_per_point,
        shard: shard.to_string(),
        grid: plan
            .axes
            .iter()
            .map(|a| AxisInfo {
                key: &a.key.full,
                values: &a.values,
            })
            .collect(),
        dispersions: plan
            .draws
            .iter()
            .map(|d| DispersionInfo {
                key: d.key.full.clone(),
                distribution: describe(&d.dist),
            })
            .collect(),
        aggregate: agg,
        timing,
        sensitivity: sens,
        sampling: plan.sampling.name(),
    };
    let mut json = serde_json::to_vec_pretty(&s).unwrap_or_default();
    json.push(b'\n');
    write_atomic(&dir.join(SUMMARY), &json)
}
