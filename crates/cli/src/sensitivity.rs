//! The sensitivity of a sweep on stdout (`auvdive sweep` and `merge`): the Spearman ranks
//! and, for a Saltelli design, the Sobol indices; summary.json holds every figure.

use auvdive_sim::sweep::sensitivity::Sensitivity;
use auvdive_sim::sweep::sobol_indices::{FactorIndices, SobolIndices};

/// Most parameters listed by [`print_sensitivity`] (all of them are in summary.json).
const PRINTED_PARAMETERS: usize = 12;

/// The sensitivity table on stdout: the parameters by |ρ| with the RMS depth error.
pub fn print_sensitivity(s: &Sensitivity) {
    if let Some(n) = &s.note {
        println!("sensitivity: {n}");
        return;
    }
    if s.parameters.is_empty() {
        return;
    }
    let mut order: Vec<usize> = (0..s.parameters.len()).collect();
    let key = |i: &usize| {
        s.rho(*i, "rms_depth_error")
            .map_or(f64::NEG_INFINITY, f64::abs)
    };
    order.sort_by(|a, b| key(b).total_cmp(&key(a)));
    let w = s
        .parameters
        .iter()
        .map(|p| p.key.chars().count())
        .max()
        .unwrap_or(0)
        .max(9);
    println!(
        "sensitivity: Spearman rank correlation over {} completed runs (all metrics in summary.json):",
        s.runs
    );
    println!("  {:<w$}  rms_depth_error  max_depth_error", "parameter");
    let rho = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |r| format!("{r:+.3}"));
    for &i in order.iter().take(PRINTED_PARAMETERS) {
        println!(
            "  {:<w$}  {:>15}  {:>15}",
            s.parameters[i].key,
            rho(s.rho(i, "rms_depth_error")),
            rho(s.rho(i, "max_depth_error"))
        );
    }
    if order.len() > PRINTED_PARAMETERS {
        println!(
            "  ({} more in summary.json)",
            order.len() - PRINTED_PARAMETERS
        );
    }
    if let Some(sobol) = &s.sobol_indices {
        print_sobol_indices(sobol);
    }
}

/// Grid points whose Sobol indices are printed (all are in summary.json).
const PRINTED_POINTS: usize = 8;

/// The Sobol indices of the RMS depth error, per grid point, largest S_T first.
fn print_sobol_indices(s: &SobolIndices) {
    if let Some(n) = &s.note {
        println!("Sobol indices: {n}");
        return;
    }
    const METRIC: &str = "rms_depth_error";
    println!(
        "Sobol indices of {METRIC} (Saltelli design, {} base rows per point; S1 alone, ST with interactions):",
        s.base_rows
    );
    let idx = |v: Option<&Option<f64>>| {
        v.copied()
            .flatten()
            .map_or_else(|| "n/a".to_owned(), |x| format!("{x:.3}"))
    };
    for p in s.points.iter().take(PRINTED_POINTS) {
        let at = if p.grid.is_empty() {
            String::new()
        } else {
            format!(" at {}", p.grid.join(", "))
        };
        println!("  point {}{at} ({} rows complete):", p.point, p.rows);
        let mut order: Vec<&_> = p.factors.iter().collect();
        let st = |f: &&FactorIndices| {
            f.total
                .get(METRIC)
                .copied()
                .flatten()
                .unwrap_or(f64::NEG_INFINITY)
        };
        order.sort_by(|a, b| st(b).total_cmp(&st(a)));
        for f in order.into_iter().take(PRINTED_PARAMETERS) {
            println!(
                "    {:<40}  S1 {:>7}  ST {:>7}",
                f.key,
                idx(f.first_order.get(METRIC)),
                idx(f.total.get(METRIC))
            );
        }
    }
    if s.points.len() > PRINTED_POINTS {
        println!(
            "  ({} more points in summary.json)",
            s.points.len() - PRINTED_POINTS
        );
    }
}
