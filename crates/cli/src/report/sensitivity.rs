//! The sensitivity views of a sweep's page: the Spearman table and bars and, for a Saltelli
//! design, the Sobol indices.

use auvdive_plot::html::{ChartKind, HtmlChart, HtmlSeries, HtmlTable};
use auvdive_sim::sweep::label::bar_names;
use auvdive_sim::sweep::row::METRIC_COLUMNS;
use auvdive_sim::sweep::sensitivity::Sensitivity;
use auvdive_sim::sweep::sobol_indices::{PointIndices, SobolIndices};

/// The sensitivity table (parameters by |ρ| with the RMS depth error) and its bar chart of
/// ρ with the RMS and the largest depth error.
pub(super) fn sensitivity_views(s: &Sensitivity) -> Option<(HtmlTable, HtmlChart)> {
    if s.parameters.is_empty() {
        return None;
    }
    let order = s.by_rms_rho();
    let rho = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |r| format!("{r:+.3}"));
    let mut header = vec!["parameter".to_owned()];
    header.extend(METRIC_COLUMNS.iter().map(|m| format!("ρ {m}")));
    let table = HtmlTable {
        caption: format!(
            "Sensitivity: Spearman rank correlation ρ [-] of each varied parameter with each \
             metric over the {} completed runs (±1: the metric rises or falls with it; n/a: \
             a constant metric)",
            s.runs
        ),
        header,
        rows: order
            .iter()
            .map(|&i| {
                let p = &s.parameters[i];
                let mut r = vec![p.key.clone()];
                r.extend(p.spearman.iter().map(|v| rho(*v)));
                r
            })
            .collect(),
    };
    let series = ["rms_depth_error", "max_depth_error"]
        .iter()
        .enumerate()
        .map(|(k, m)| HtmlSeries {
            name: format!("ρ with {m}"),
            x: Vec::new(),
            y: order
                .iter()
                .map(|&i| s.rho(i, m).unwrap_or(f64::NAN))
                .collect(),
            dashed: false,
            color: Some(k),
        })
        .collect();
    // Bars are labelled by the parameters' short names (the table has the keys).
    let keys: Vec<&str> = order
        .iter()
        .map(|&i| s.parameters[i].key.as_str())
        .collect();
    let names = bar_names(&keys);
    let chart = HtmlChart {
        title: "Sensitivity: Spearman ρ of each varied parameter with the depth error".into(),
        x_label: "parameter".into(),
        y_label: "Spearman ρ [-]".into(),
        series,
        kind: ChartKind::CategoryBars(names),
        link_x: false,
        y_down: false,
        markers: Vec::new(),
    };
    Some((table, chart))
}

/// Grid points whose Sobol indices get bars (the table has them all).
const SOBOL_BAR_POINTS: usize = 4;

/// The Sobol indices of a Saltelli sweep: a table (every point and factor, the RMS and the
/// largest depth error) and bars of S₁ and S_T of the RMS depth error.
pub(super) fn sobol_views(s: &SobolIndices) -> Option<(HtmlTable, HtmlChart)> {
    let first = s.points.first()?;
    let table = sobol_table(s);
    let series = sobol_series(s);
    let chart = HtmlChart {
        title: "Sobol indices of the RMS depth error".into(),
        x_label: "parameter".into(),
        y_label: "Sobol index [-]".into(),
        series,
        kind: ChartKind::CategoryBars(bar_names(
            &first
                .factors
                .iter()
                .map(|f| f.key.as_str())
                .collect::<Vec<_>>(),
        )),
        link_x: false,
        y_down: false,
        markers: Vec::new(),
    };
    Some((table, chart))
}

/// A grid point's name in the tables and legends ("all" without a grid).
fn point_label(p: &PointIndices) -> String {
    if p.grid.is_empty() {
        "all".to_owned()
    } else {
        p.grid.join(", ")
    }
}

/// S₁ and S_T of both depth metrics for each parameter at each grid point.
fn sobol_table(s: &SobolIndices) -> HtmlTable {
    let cell = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |x| format!("{x:.3}"));
    let metrics = ["rms_depth_error", "max_depth_error"];
    let mut header = vec!["grid point".to_owned(), "parameter".to_owned()];
    for m in metrics {
        header.push(format!("S₁ {m}"));
        header.push(format!("S_T {m}"));
    }
    let rows = s
        .points
        .iter()
        .flat_map(|p| {
            p.factors.iter().map(move |f| {
                let mut r = vec![point_label(p), f.key.clone()];
                for m in metrics {
                    r.push(cell(f.first(m)));
                    r.push(cell(f.total_of(m)));
                }
                r
            })
        })
        .collect();
    HtmlTable {
        caption: format!(
            "Sobol indices [-] (Saltelli design, {} base rows per grid point): S₁ the share of \
             the metric's variance a parameter explains alone, S_T with its interactions",
            s.base_rows
        ),
        header,
        rows,
    }
}

/// The chart's bars: S₁ and S_T of the RMS depth error at the first grid points.
fn sobol_series(s: &SobolIndices) -> Vec<HtmlSeries> {
    let mut series = Vec::new();
    for (k, p) in s.points.iter().take(SOBOL_BAR_POINTS).enumerate() {
        let at = if s.points.len() > 1 {
            format!(" ({})", point_label(p))
        } else {
            String::new()
        };
        for (which, name) in [(0, "S₁"), (1, "S_T")] {
            series.push(HtmlSeries {
                name: format!("{name}{at}"),
                x: Vec::new(),
                y: p.factors
                    .iter()
                    .map(|f| {
                        let v = if which == 0 {
                            f.first("rms_depth_error")
                        } else {
                            f.total_of("rms_depth_error")
                        };
                        v.unwrap_or(f64::NAN)
                    })
                    .collect(),
                dashed: false,
                color: Some(2 * k + which),
            });
        }
    }
    series
}
