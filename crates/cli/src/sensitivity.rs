//! The sensitivity of a sweep on stdout (`auvdive sweep` and `merge`) and as figures
//! (`sensitivity.png/svg`, `sobol_indices.png/svg`): the Spearman ranks and, for a Saltelli
//! design, the Sobol indices; summary.json holds every figure.

use auvdive_plot::Bars;
use auvdive_sim::sweep::label::bar_names;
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
    let order = s.by_rms_rho();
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
    let idx = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |x| format!("{x:.3}"));
    for p in s.points.iter().take(PRINTED_POINTS) {
        let at = if p.grid.is_empty() {
            String::new()
        } else {
            format!(" at {}", p.grid.join(", "))
        };
        println!("  point {}{at} ({} rows complete):", p.point, p.rows);
        let mut order: Vec<&_> = p.factors.iter().collect();
        let st = |f: &&FactorIndices| f.total_of(METRIC).unwrap_or(f64::NEG_INFINITY);
        order.sort_by(|a, b| st(b).total_cmp(&st(a)));
        for f in order.into_iter().take(PRINTED_PARAMETERS) {
            println!(
                "    {:<40}  S1 {:>7}  ST {:>7}",
                f.key,
                idx(f.first(METRIC)),
                idx(f.total_of(METRIC))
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

/// `sensitivity.png/svg` (ρ of the parameters with the largest |ρ| with the RMS depth error,
/// with the RMS and the largest depth error) and, for a Saltelli sweep, `sobol_indices.png/svg`
/// (S₁ and S_T of the RMS depth error at the first grid point). Nothing without parameters.
pub fn write_figures(dir: &std::path::Path, s: &Sensitivity) -> Result<(), auvdive_sim::Error> {
    if !s.parameters.is_empty() {
        let mut order = s.by_rms_rho();
        order.truncate(PRINTED_PARAMETERS);
        let keys: Vec<&str> = order
            .iter()
            .map(|&i| s.parameters[i].key.as_str())
            .collect();
        let series = ["rms_depth_error", "max_depth_error"]
            .iter()
            .map(|m| {
                let v = order
                    .iter()
                    .map(|&i| s.rho(i, m).unwrap_or(f64::NAN))
                    .collect();
                (format!("ρ with {m}"), v)
            })
            .collect();
        let bars = Bars {
            title: format!(
                "Sensitivity: Spearman ρ over {} completed runs (largest |ρ| with the RMS depth error)",
                s.runs
            ),
            x_label: "parameter".into(),
            y_label: "Spearman ρ [-]".into(),
            categories: bar_names(&keys),
            series,
            y_range: Some((-1.0, 1.0)),
            width: 1100,
            height: 550,
        };
        crate::sweep::plots::save(dir, "sensitivity", bars.render_png(), bars.render_svg())?;
    }
    let Some(p) = s.sobol_indices.as_ref().and_then(|x| x.points.first()) else {
        return Ok(());
    };
    let keys: Vec<&str> = p.factors.iter().map(|f| f.key.as_str()).collect();
    const METRIC: &str = "rms_depth_error";
    let bars = Bars {
        title: format!(
            "Sobol indices of the RMS depth error ({} of {} base rows complete)",
            p.rows,
            s.sobol_indices.as_ref().map_or(0, |x| x.base_rows)
        ),
        x_label: "parameter".into(),
        y_label: "Sobol index [-]".into(),
        categories: bar_names(&keys),
        series: vec![
            (
                "S₁ (alone)".into(),
                p.factors
                    .iter()
                    .map(|f| f.first(METRIC).unwrap_or(f64::NAN))
                    .collect(),
            ),
            (
                "S_T (with interactions)".into(),
                p.factors
                    .iter()
                    .map(|f| f.total_of(METRIC).unwrap_or(f64::NAN))
                    .collect(),
            ),
        ],
        y_range: None,
        width: 1100,
        height: 550,
    };
    crate::sweep::plots::save(dir, "sobol_indices", bars.render_png(), bars.render_svg())
}
