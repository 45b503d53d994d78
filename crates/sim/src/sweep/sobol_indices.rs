//! First-order and total Sobol indices of a `sampling = "saltelli"` sweep: how much of each
//! metric's variance each dispersion explains alone (S₁) and with its interactions (S_T), per
//! grid point.
//!
//! With the design's blocks A, B and A_B^j (see [`super::plan::Sampling::Saltelli`]) and f the
//! metric of a run, over the base rows m where every run completed:
//! - V = the variance of f over the rows of A and B together;
//! - S₁ⱼ = mean_m f_B (f_{A_B^j} − f_A) / V (Saltelli et al. 2010, as SALib's `sobol.analyze`);
//! - S_Tⱼ = mean_m (f_A − f_{A_B^j})² / (2V) (Jansen 1999).
//!
//! Both are estimates: S₁ can come out slightly negative for a factor without effect, and
//! their error shrinks as 1/√N.

use super::aggregate::each_record;
use super::plan::{Plan, Sampling};
use super::row::{METRIC_COLUMNS, OUTCOME_COLUMNS};
use super::store::RUNS_CSV;
use crate::error::Result;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// How the indices are computed, as written in summary.json.
pub const METHOD: &str = "Saltelli design A, B, A_B^j; first order S1 = mean(f_B (f_AB - f_A)) / V \
                          (Saltelli 2010), total ST = mean((f_A - f_AB)^2) / 2V (Jansen); V over \
                          A and B; base rows where every run completed";

/// Most runs read into memory for the indices (9 metrics, 8 bytes each).
pub const MAX_SOBOL_INDEX_RUNS: u64 = 2_000_000;

/// One factor's indices, by metric column (`None` where the metric has no variance or too few
/// rows).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FactorIndices {
    /// The dispersion's key (with the keys of the dispersions linked to it).
    pub key: String,
    /// S₁ by metric.
    pub first_order: BTreeMap<&'static str, Option<f64>>,
    /// S_T by metric.
    pub total: BTreeMap<&'static str, Option<f64>>,
}

impl FactorIndices {
    /// S₁ of `metric`, if defined.
    pub fn first(&self, metric: &str) -> Option<f64> {
        self.first_order.get(metric).copied().flatten()
    }

    /// S_T of `metric`, if defined.
    pub fn total_of(&self, metric: &str) -> Option<f64> {
        self.total.get(metric).copied().flatten()
    }
}

/// The indices of one grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointIndices {
    /// Grid point index (0 without a grid).
    pub point: u64,
    /// The point's grid values, as runs.csv writes them.
    pub grid: Vec<String>,
    /// Base rows with every run completed (of N).
    pub rows: u64,
    /// One entry per factor, in the sweep's order.
    pub factors: Vec<FactorIndices>,
}

/// The Sobol indices of a Saltelli sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolIndices {
    /// How they are computed.
    pub method: &'static str,
    /// N, the base rows per grid point.
    pub base_rows: u64,
    /// Per grid point.
    pub points: Vec<PointIndices>,
    /// Why nothing was computed, when so.
    pub note: Option<String>,
}

/// (S₁, S_T) of one factor, `None` where undefined.
pub type Pair = (Option<f64>, Option<f64>);

/// (S₁, S_T) of each factor from the metric of the blocks: `a`, `b` and `ab[j]` hold f over the
/// base rows (NaN where a run did not complete; such rows are left out of every factor).
pub fn estimate(a: &[f64], b: &[f64], ab: &[Vec<f64>]) -> (u64, Vec<Pair>) {
    let rows: Vec<usize> = (0..a.len())
        .filter(|&m| {
            a[m].is_finite() && b[m].is_finite() && ab.iter().all(|col| col[m].is_finite())
        })
        .collect();
    let n = rows.len() as f64;
    let none = || vec![(None, None); ab.len()];
    if rows.len() < 2 {
        return (rows.len() as u64, none());
    }
    let mean = rows.iter().map(|&m| a[m] + b[m]).sum::<f64>() / (2.0 * n);
    let var = rows
        .iter()
        .map(|&m| (a[m] - mean).powi(2) + (b[m] - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n - 1.0);
    // A constant metric (or a NaN variance) has no shares to give.
    if var.is_nan() || var <= 0.0 {
        return (rows.len() as u64, none());
    }
    let indices = ab
        .iter()
        .map(|col| {
            let s1 = rows.iter().map(|&m| b[m] * (col[m] - a[m])).sum::<f64>() / n / var;
            let st = rows.iter().map(|&m| (a[m] - col[m]).powi(2)).sum::<f64>() / (2.0 * n * var);
            (Some(s1), Some(st))
        })
        .collect();
    (rows.len() as u64, indices)
}

/// The factor names: each dispersion that draws on its own, with those linked to it.
fn factor_keys(plan: &Plan) -> Vec<String> {
    let mut keys: Vec<String> = Vec::new();
    for d in &plan.draws {
        match keys.last_mut() {
            Some(k) if d.linked => {
                k.push_str(" + ");
                k.push_str(&d.key.full);
            }
            _ => keys.push(d.key.full.clone()),
        }
    }
    keys
}

/// The indices of `dir`'s runs, or `None` when the sweep is not a Saltelli design.
pub fn sobol_indices(dir: &Path, plan: &Plan) -> Result<Option<SobolIndices>> {
    if plan.sampling != Sampling::Saltelli {
        return Ok(None);
    }
    let keys = factor_keys(plan);
    let k = keys.len();
    let n_base = plan.runs_per_point / (k as u64 + 2);
    let mut out = SobolIndices {
        method: METHOD,
        base_rows: n_base,
        points: Vec::new(),
        note: None,
    };
    if plan.total > MAX_SOBOL_INDEX_RUNS {
        out.note = Some(format!(
            "not computed: {} runs, more than the {MAX_SOBOL_INDEX_RUNS} this reads into memory",
            plan.total
        ));
        return Ok(Some(out));
    }
    let nv = plan.value_columns().len();
    let c_outcome = 1 + nv;
    let c_metrics = c_outcome + OUTCOME_COLUMNS.len();
    // f[metric][run]; NaN for a run that did not complete (or is missing, in a shard).
    let mut f = vec![vec![f64::NAN; plan.total as usize]; METRIC_COLUMNS.len()];
    each_record(&dir.join(RUNS_CSV), &mut |rec| {
        let Some(i) = rec.get(0).and_then(|s| s.parse::<u64>().ok()) else {
            return Ok(());
        };
        if i >= plan.total || rec.get(c_outcome) != Some("completed") {
            return Ok(());
        }
        for (c, col) in f.iter_mut().enumerate() {
            if let Some(v) = rec.get(c_metrics + c).and_then(|s| s.parse::<f64>().ok()) {
                col[i as usize] = v;
            }
        }
        Ok(())
    })?;
    let points = plan.total / plan.runs_per_point;
    for point in 0..points {
        let start = (point * plan.runs_per_point) as usize;
        let block = |col: &[f64], b: usize| {
            let s = start + b * n_base as usize;
            col[s..s + n_base as usize].to_vec()
        };
        let mut factors: Vec<FactorIndices> = keys
            .iter()
            .map(|key| FactorIndices {
                key: key.clone(),
                first_order: BTreeMap::new(),
                total: BTreeMap::new(),
            })
            .collect();
        let mut rows = 0;
        for (metric, col) in METRIC_COLUMNS.iter().zip(&f) {
            let ab: Vec<Vec<f64>> = (0..k).map(|j| block(col, 2 + j)).collect();
            let (used, est) = estimate(&block(col, 0), &block(col, 1), &ab);
            rows = rows.max(used);
            for (fac, (s1, st)) in factors.iter_mut().zip(est) {
                fac.first_order.insert(metric, s1);
                fac.total.insert(metric, st);
            }
        }
        out.points.push(PointIndices {
            point,
            grid: plan.value_cells(point * plan.runs_per_point)[..plan.axes.len()].to_vec(),
            rows,
            factors,
        });
    }
    Ok(Some(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f = 4 x₁ + 2 x₂ + 0·x₃ with independent uniforms: V₁ = 16/12, V₂ = 4/12, so S₁ = S_T =
    /// 0.8, 0.2 and 0; the estimates from 4,096 pseudo-random base rows are within 0.05.
    #[test]
    fn the_estimator_recovers_a_linear_models_indices() {
        let mut state = 12345u64;
        let mut unif = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 4096;
        let (xa, xb): (Vec<[f64; 3]>, Vec<[f64; 3]>) = (0..n)
            .map(|_| ([unif(), unif(), unif()], [unif(), unif(), unif()]))
            .unzip();
        let f = |x: &[f64; 3]| 4.0 * x[0] + 2.0 * x[1];
        let a: Vec<f64> = xa.iter().map(f).collect();
        let b: Vec<f64> = xb.iter().map(f).collect();
        let ab: Vec<Vec<f64>> = (0..3)
            .map(|j| {
                (0..n)
                    .map(|m| {
                        let mut x = xa[m];
                        x[j] = xb[m][j];
                        f(&x)
                    })
                    .collect()
            })
            .collect();
        let (rows, est) = estimate(&a, &b, &ab);
        assert_eq!(rows, n as u64);
        for (j, want) in [0.8, 0.2, 0.0].into_iter().enumerate() {
            let (s1, st) = (est[j].0.unwrap(), est[j].1.unwrap());
            assert!((s1 - want).abs() < 0.05, "S1[{j}] = {s1}");
            assert!((st - want).abs() < 0.05, "ST[{j}] = {st}");
        }
        // A failed run drops its row from every factor; a constant metric has no indices.
        let mut a2 = a.clone();
        a2[7] = f64::NAN;
        assert_eq!(estimate(&a2, &b, &ab).0, n as u64 - 1);
        let flat = vec![1.0; n];
        assert_eq!(
            estimate(&flat, &flat, std::slice::from_ref(&flat)).1,
            vec![(None, None)]
        );
    }
}
