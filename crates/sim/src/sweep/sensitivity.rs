//! Which varied parameter drives which metric: the Spearman rank correlation of every numeric
//! varied value (dispersions and grid axes) with every metric column of `runs.csv`, over the
//! completed runs.
//!
//! Ranks need every value of a column at once, so unlike [`super::aggregate`] this reads
//! `runs.csv` once into memory (the numeric varied columns and the metrics of the completed
//! runs, 8 bytes a cell); above [`MAX_SENSITIVITY_RUNS`] completed runs it is skipped with a
//! note instead.

use super::aggregate::each_record;
use super::plan::Plan;
use super::row::{METRIC_COLUMNS, OUTCOME_COLUMNS};
use super::store::RUNS_CSV;
use crate::error::Result;
use serde::Serialize;
use serde::ser::SerializeMap;
use std::path::Path;

/// Most completed runs the sensitivity is computed over (memory: 8 bytes per run and column).
pub const MAX_SENSITIVITY_RUNS: u64 = 1_000_000;

/// Fewest pairs a correlation is reported for.
pub const MIN_PAIRS: usize = 3;

/// The method, as written in summary.json.
pub const METHOD: &str = "spearman rank correlation over the completed runs (average ranks for ties, \
                          as scipy.stats.spearmanr; a run with an empty metric cell is left out of \
                          that metric's pairs)";

/// One varied parameter's correlations.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSensitivity {
    /// The runs.csv column (a key path; `KEY.0`, `KEY.1` for a horizontal vector).
    pub key: String,
    /// Spearman ρ with each metric, in [`METRIC_COLUMNS`] order; `None` when undefined (the
    /// metric is constant, or fewer than [`MIN_PAIRS`] pairs).
    pub spearman: Vec<Option<f64>>,
}

impl Serialize for ParameterSensitivity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        struct ByMetric<'a>(&'a [Option<f64>]);
        impl Serialize for ByMetric<'_> {
            fn serialize<S: serde::Serializer>(
                &self,
                s: S,
            ) -> std::result::Result<S::Ok, S::Error> {
                s.collect_map(METRIC_COLUMNS.iter().zip(self.0))
            }
        }
        let mut m = s.serialize_map(Some(2))?;
        m.serialize_entry("key", &self.key)?;
        m.serialize_entry("spearman", &ByMetric(&self.spearman))?;
        m.end()
    }
}

/// A varied column left out, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Skipped {
    /// The runs.csv column.
    pub key: String,
    /// Why (not numeric, one value only).
    pub reason: String,
}

/// The sensitivity table of a sweep directory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// How the figures are computed.
    pub method: &'static str,
    /// Completed runs used.
    pub runs: u64,
    /// One entry per numeric varied column, in runs.csv order.
    pub parameters: Vec<ParameterSensitivity>,
    /// Varied columns without a correlation.
    pub skipped: Vec<Skipped>,
    /// Why nothing was computed, when so.
    pub note: Option<String>,
    /// First-order and total Sobol indices, for a `sampling = "saltelli"` sweep (appended
    /// last in summary.json).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sobol_indices: Option<super::sobol_indices::SobolIndices>,
}

impl Sensitivity {
    /// Indices into [`Self::parameters`], the largest |ρ| with the RMS depth error first
    /// (undefined ρ last): the order every table and chart lists them in.
    pub fn by_rms_rho(&self) -> Vec<usize> {
        let key = |i: &usize| {
            self.rho(*i, "rms_depth_error")
                .map_or(f64::NEG_INFINITY, f64::abs)
        };
        let mut order: Vec<usize> = (0..self.parameters.len()).collect();
        order.sort_by(|a, b| key(b).total_cmp(&key(a)));
        order
    }

    /// ρ of `param` (index into [`Self::parameters`]) with metric column `metric`.
    pub fn rho(&self, param: usize, metric: &str) -> Option<f64> {
        let c = METRIC_COLUMNS.iter().position(|m| *m == metric)?;
        self.parameters
            .get(param)?
            .spearman
            .get(c)
            .copied()
            .flatten()
    }
}

/// Ranks 1..=n of `v` (finite values), ties given their average rank.
pub fn average_ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i + 1;
        // `==`, not total_cmp: −0 and +0 tie (they sort next to each other).
        while j < idx.len() && v[idx[j]] == v[idx[i]] {
            j += 1;
        }
        let avg = (i + j + 1) as f64 / 2.0;
        for &k in &idx[i..j] {
            r[k] = avg;
        }
        i = j;
    }
    r
}

/// Pearson correlation; `None` when either side is constant or there are fewer than
/// [`MIN_PAIRS`] pairs.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < MIN_PAIRS {
        return None;
    }
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let my = y[..n].iter().sum::<f64>() / n as f64;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in x[..n].iter().zip(&y[..n]) {
        let (dx, dy) = (a - mx, b - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's ρ of finite pairs: the Pearson correlation of their average ranks.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&average_ranks(x), &average_ranks(y))
}

/// A numeric column being read: its values, or why it is not one.
struct Column {
    key: String,
    values: Vec<f64>,
    not_numeric: Option<String>,
}

/// The sensitivity of `dir`'s completed runs (`completed` of them, from the aggregate): the
/// rank correlations and, for a Saltelli design, the Sobol indices.
pub fn sensitivity(dir: &Path, plan: &Plan, completed: u64) -> Result<Sensitivity> {
    let mut out = rank_correlations(dir, plan, completed)?;
    out.sobol_indices = super::sobol_indices::sobol_indices(dir, plan)?;
    Ok(out)
}

fn rank_correlations(dir: &Path, plan: &Plan, completed: u64) -> Result<Sensitivity> {
    let mut out = Sensitivity {
        method: METHOD,
        runs: completed,
        parameters: Vec::new(),
        skipped: Vec::new(),
        note: None,
        sobol_indices: None,
    };
    let names = plan.value_columns();
    if names.is_empty() {
        return Ok(out);
    }
    if completed > MAX_SENSITIVITY_RUNS {
        out.note = Some(format!(
            "not computed: {completed} completed runs, more than the {MAX_SENSITIVITY_RUNS} \
             this reads into memory"
        ));
        return Ok(out);
    }
    let (params, metrics) = read_columns(dir, names, completed)?;
    // Ranks of the metrics without an empty cell, computed once.
    let full_ranks: Vec<Option<Vec<f64>>> = metrics
        .iter()
        .map(|m| m.iter().all(|v| v.is_finite()).then(|| average_ranks(m)))
        .collect();
    for col in params {
        if let Some(reason) = col.not_numeric {
            out.skipped.push(Skipped {
                key: col.key,
                reason,
            });
            continue;
        }
        if col.values.windows(2).all(|w| w[0] == w[1]) {
            out.skipped.push(Skipped {
                key: col.key,
                reason: "one value over the completed runs".into(),
            });
            continue;
        }
        let ranks = average_ranks(&col.values);
        let spearman = metrics
            .iter()
            .zip(&full_ranks)
            .map(|(m, full)| match full {
                Some(mr) => pearson(&ranks, mr),
                None => {
                    let (x, y): (Vec<f64>, Vec<f64>) = col
                        .values
                        .iter()
                        .zip(m)
                        .filter(|(_, v)| v.is_finite())
                        .map(|(a, b)| (*a, *b))
                        .unzip();
                    self::spearman(&x, &y)
                }
            })
            .collect();
        out.parameters.push(ParameterSensitivity {
            key: col.key,
            spearman,
        });
    }
    Ok(out)
}

/// The varied values (`names`, in runs.csv order) and the metrics of the completed runs; a
/// parameter with a cell that is not a finite number is marked and its values dropped.
fn read_columns(
    dir: &Path,
    names: Vec<String>,
    completed: u64,
) -> Result<(Vec<Column>, Vec<Vec<f64>>)> {
    let c_outcome = 1 + names.len();
    let c_metrics = c_outcome + OUTCOME_COLUMNS.len();
    let mut params: Vec<Column> = names
        .into_iter()
        .map(|key| Column {
            key,
            values: Vec::with_capacity(completed as usize),
            not_numeric: None,
        })
        .collect();
    let mut metrics = vec![Vec::with_capacity(completed as usize); METRIC_COLUMNS.len()];
    let path = dir.join(RUNS_CSV);
    each_record(&path, &mut |rec| {
        if rec.get(c_outcome) != Some("completed") {
            return Ok(());
        }
        for (c, col) in params.iter_mut().enumerate() {
            if col.not_numeric.is_some() {
                continue;
            }
            let s = rec.get(1 + c).unwrap_or_default();
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => col.values.push(v),
                _ => {
                    col.not_numeric = Some(format!("not numeric (`{s}`)"));
                    col.values = Vec::new();
                }
            }
        }
        for (c, m) in metrics.iter_mut().enumerate() {
            let v = rec.get(c_metrics + c).and_then(|s| s.parse::<f64>().ok());
            m.push(v.filter(|v| v.is_finite()).unwrap_or(f64::NAN));
        }
        Ok(())
    })?;
    Ok((params, metrics))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        assert_eq!(
            average_ranks(&[3.0, 1.0, 3.0, 2.0, 3.0, -0.0, 0.0]),
            [6.0, 3.0, 6.0, 4.0, 6.0, 1.5, 1.5]
        );
    }

    #[test]
    fn spearman_with_ties_by_hand() {
        // x ranks: [1.5, 1.5, 3, 4, 5]; y ranks: [2, 1, 4, 4, 4].
        // Means 3 and 3; dx = [-1.5, -1.5, 0, 1, 2], dy = [-1, -2, 1, 1, 1]:
        // Sxy = 1.5 + 3 + 0 + 1 + 2 = 7.5, Sxx = 2.25·2 + 0 + 1 + 4 = 9.5, Syy = 1 + 4 + 1·3 = 8.
        let x = [1.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.2, 0.1, 0.5, 0.5, 0.5];
        let want = 7.5 / (9.5f64 * 8.0).sqrt();
        let got = spearman(&x, &y).unwrap();
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        assert!(
            (want - 0.860_309_002_014_606_6).abs() < 1e-15,
            "scipy.stats.spearmanr gives 0.8603090020146066"
        );
        // A monotone transform changes nothing; reversing one side flips the sign.
        let y3: Vec<f64> = y.iter().map(|v: &f64| v.powi(3) + 7.0).collect();
        assert_eq!(spearman(&x, &y3), Some(got));
        let neg: Vec<f64> = y.iter().map(|v| -v).collect();
        assert!((spearman(&x, &neg).unwrap() + got).abs() < 1e-15);
    }

    #[test]
    fn undefined_for_constant_or_too_few() {
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[5.0, 5.0, 5.0]), None);
        assert_eq!(spearman(&[1.0, 2.0], &[1.0, 2.0]), None);
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
    }
}
