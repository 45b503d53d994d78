//! The report of a sweep directory (`auvdive sweep`, `auvdive merge`): the outcome and RMS
//! maps over a 2-D grid (points over a 1-D grid), histograms of the metrics of the completed
//! runs, the depth-error band across runs, outcome counts and the summary. The figures come
//! from the same streaming aggregate as `summary.json`, so the page agrees with it and its
//! size does not grow with the number of runs.

use super::{bad, chart, metric_label, read_json, value_text};
use auvdive_plot::html::{ChartKind, HtmlChart, HtmlHeatmap, HtmlReport, HtmlSeries, HtmlTable};
use auvdive_sim::error::Error;
use auvdive_sim::sweep::aggregate::{Aggregate, GridCells, Stats, aggregate, each_record};
use auvdive_sim::sweep::label::axis_title;
use auvdive_sim::sweep::plan::{Axis, Plan, cell};
use auvdive_sim::sweep::row::{METRIC_COLUMNS, OUTCOME_COLUMNS};
use auvdive_sim::sweep::sensitivity::{Sensitivity, sensitivity};
use auvdive_sim::sweep::store::{RUNS_CSV, SUMMARY, SWEEP_FILE};
use std::path::Path;

/// Bars per metric histogram.
const BINS: usize = 40;

fn stats_or_none(agg: &Aggregate, c: usize) -> Option<Stats> {
    agg.metrics.get(METRIC_COLUMNS[c]).copied().flatten()
}

/// A histogram: bin centres and counts.
type Bins = (Vec<f64>, Vec<f64>);

/// Counts of the completed runs' metric values in [`BINS`] equal bins between each metric's
/// min and max (from the aggregate), by one more pass over `runs.csv`.
fn histograms(dir: &Path, plan: &Plan, agg: &Aggregate) -> Result<Vec<Bins>, Error> {
    let path = dir.join(RUNS_CSV);
    let c_outcome = 1 + plan.value_columns().len();
    let c_metrics = c_outcome + OUTCOME_COLUMNS.len();
    let ranges: Vec<Option<(f64, f64)>> = (0..METRIC_COLUMNS.len())
        .map(|c| stats_or_none(agg, c).map(|s| (s.min, s.max)))
        .collect();
    let mut counts = vec![vec![0u64; BINS]; METRIC_COLUMNS.len()];
    each_record(&path, &mut |rec| {
        if rec.get(c_outcome) != Some("completed") {
            return Ok(());
        }
        for (c, range) in ranges.iter().enumerate() {
            let (Some((lo, hi)), Some(v)) = (
                range,
                rec.get(c_metrics + c).and_then(|s| s.parse::<f64>().ok()),
            ) else {
                continue;
            };
            let k = if hi > lo {
                auvdive_plot::bin_index(v, (*lo, *hi), BINS)
            } else {
                0
            };
            counts[c][k] += 1;
        }
        Ok(())
    })?;
    Ok(ranges
        .iter()
        .zip(counts)
        .map(|(range, n)| match range {
            Some((lo, hi)) if hi > lo => {
                let w = (hi - lo) / BINS as f64;
                let x = (0..BINS).map(|k| lo + (k as f64 + 0.5) * w).collect();
                (x, n.iter().map(|&k| k as f64).collect())
            }
            // Every run gave the same value: stated by the caller, not drawn as a bar.
            Some(_) => (Vec::new(), Vec::new()),
            None => (Vec::new(), Vec::new()),
        })
        .collect())
}

fn heatmap(title: String, x: (&str, &[String]), y: (&str, &[String]), h: HtmlHeatmap) -> HtmlChart {
    HtmlChart {
        title,
        x_label: x.0.to_owned(),
        y_label: y.0.to_owned(),
        series: Vec::new(),
        kind: ChartKind::Heatmap(HtmlHeatmap {
            x: x.1.to_vec(),
            y: y.1.to_vec(),
            ..h
        }),
        link_x: false,
        y_down: false,
        markers: Vec::new(),
    }
}

fn points(
    title: &str,
    x_label: &str,
    y_label: &str,
    name: &str,
    x: &[f64],
    y: &[f64],
) -> HtmlChart {
    HtmlChart {
        title: title.to_owned(),
        x_label: x_label.to_owned(),
        y_label: y_label.to_owned(),
        series: vec![HtmlSeries {
            name: name.to_owned(),
            x: x.to_vec(),
            y: y.to_vec(),
            dashed: false,
            color: None,
        }],
        kind: ChartKind::Markers,
        link_x: false,
        y_down: false,
        markers: Vec::new(),
    }
}

/// The grid charts: two maps over a 2-D grid, points over a 1-D grid, none otherwise (with
/// the reason for the page's subtitle).
fn grid_charts(plan: &Plan, agg: &Aggregate) -> (Vec<HtmlChart>, Option<String>) {
    let Some(g) = &agg.grid else {
        return (Vec::new(), None);
    };
    // Single-value axes do not change the cells' row-major order: map over the others.
    let varied: Vec<_> = plan.axes.iter().filter(|a| a.len() > 1).collect();
    match varied.as_slice() {
        [rows, cols] => (grid_maps(g, rows, cols), None),
        [axis] => (grid_points(g, axis), None),
        [] => (Vec::new(), None),
        more => (
            Vec::new(),
            Some(format!(
                "The grid varies {} keys: no map (a map needs exactly 2).",
                more.len()
            )),
        ),
    }
}

/// Two varied axes: the outcome and RMS maps (rows the first axis, columns the second).
fn grid_maps(g: &GridCells, rows: &Axis, cols: &Axis) -> Vec<HtmlChart> {
    let mut buf = ryu::Buffer::new();
    let mut labels =
        |a: &Axis| -> Vec<String> { (0..a.len()).map(|j| cell(&a.value(j), &mut buf)).collect() };
    let (y, x) = (labels(rows), labels(cols));
    let grid = |v: &[f64]| -> Vec<Vec<f64>> { v.chunks(x.len()).map(<[f64]>::to_vec).collect() };
    let (xt, yt) = (axis_title(&cols.key.full), axis_title(&rows.key.full));
    let xs = (xt.as_str(), x.as_slice());
    let ys = (yt.as_str(), y.as_slice());
    vec![
        heatmap(
            "Outcome map: fraction of runs completed".into(),
            xs,
            ys,
            HtmlHeatmap {
                z: grid(&g.fraction_bounded),
                value_label: "completed fraction".into(),
                range: Some((0.0, 1.0)),
                ..HtmlHeatmap::default()
            },
        ),
        heatmap(
            "RMS depth error of the completed runs (blank: none completed)".into(),
            xs,
            ys,
            HtmlHeatmap {
                z: grid(&g.mean_rms),
                value_label: "RMS z - z_d [m]".into(),
                range: None,
                ..HtmlHeatmap::default()
            },
        ),
    ]
}

/// One varied axis: the completed fraction and the mean RMS error over it, as points.
fn grid_points(g: &GridCells, axis: &Axis) -> Vec<HtmlChart> {
    // Numeric values on a numeric axis; anything else by index.
    let nums: Option<Vec<f64>> = (0..axis.len())
        .map(|j| {
            let v = axis.value(j);
            v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
        })
        .collect();
    let (x, label) = match nums {
        Some(n) => (n, axis_title(&axis.key.full)),
        None => (
            (0..axis.len()).map(|i| i as f64).collect(),
            format!("index of {}", axis_title(&axis.key.full)),
        ),
    };
    vec![
        points(
            "Fraction of runs completed",
            &label,
            "completed fraction",
            "completed",
            &x,
            &g.fraction_bounded,
        ),
        points(
            "Mean RMS depth error of the completed runs",
            &label,
            "RMS z - z_d [m]",
            "RMS",
            &x,
            &g.mean_rms,
        ),
    ]
}

/// A table number: 4 significant digits (runs.csv keeps every digit), "n/a" if not finite.
fn fmt(v: f64) -> String {
    if v.is_finite() {
        auvdive_plot::four_digits(v)
    } else {
        "n/a".into()
    }
}

/// The sweep report of `dir`.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    let plan_path = dir.join(SWEEP_FILE);
    if !plan_path.exists() {
        return Err(bad(
            &plan_path,
            None,
            "no such file (runs.csv is here, but a sweep directory also holds the sweep.toml \
             that `auvdive sweep` copies into it)"
                .into(),
        ));
    }
    let plan = Plan::load(&plan_path)?;
    let agg = aggregate(dir, &plan)?;
    let summary = read_json(&dir.join(SUMMARY))?;
    let sens = sensitivity(dir, &plan, agg.outcomes.completed)?;
    let (mut charts, grid_note) = grid_charts(&plan, &agg);
    let sens_views = super::sensitivity::sensitivity_views(&sens);
    if let Some((_, c)) = &sens_views {
        charts.push(c.clone());
    }
    let sobol_views = sens
        .sobol_indices
        .as_ref()
        .and_then(super::sensitivity::sobol_views);
    if let Some((_, c)) = &sobol_views {
        charts.push(c.clone());
    }

    let (histograms, single) = histogram_charts(dir, &plan, &agg)?;
    charts.extend(histograms);
    charts.extend(envelope_chart(&plan, &agg));
    let o = &agg.outcomes;
    let table = run_table(&plan, &agg, &summary, &sens);
    let mut subtitle = format!(
        "{} runs: {} completed, {} diverged, {} envelope-violated, {} invalid.",
        agg.runs, o.completed, o.diverged, o.envelope_violated, o.invalid
    );
    if let Some(n) = grid_note {
        subtitle.push(' ');
        subtitle.push_str(&n);
    }
    let single = (!single.is_empty()).then(|| HtmlTable {
        caption: "Metrics with one value over the completed runs (no histogram)".into(),
        header: vec!["metric".into(), "value".into()],
        rows: single,
    });
    Ok(HtmlReport {
        trajectory: None,
        title: format!("auvdive sweep: {}", plan.name),
        subtitle,
        table,
        tables: [
            Some(outcomes_table(&agg)),
            single,
            sens_views.map(|v| v.0),
            sobol_views.map(|v| v.0),
            Some(metrics_table(&agg)),
        ]
        .into_iter()
        .flatten()
        .collect(),
        charts,
        charts_first: true,
    })
}

/// A histogram of each metric over the completed runs, and the rows of the metrics that took
/// one value only (no histogram to draw).
fn histogram_charts(
    dir: &Path,
    plan: &Plan,
    agg: &Aggregate,
) -> Result<(Vec<HtmlChart>, Vec<Vec<String>>), Error> {
    let mut charts = Vec::new();
    let mut single = Vec::new();
    for (c, (x, y)) in histograms(dir, plan, agg)?.into_iter().enumerate() {
        // The table's labels and display units (one table for every page).
        let (label, scale) = metric_label(METRIC_COLUMNS[c]).unwrap_or((METRIC_COLUMNS[c], 1.0));
        if let Some(s) = stats_or_none(agg, c).filter(|s| s.min == s.max) {
            single.push(vec![
                METRIC_COLUMNS[c].to_owned(),
                auvdive_plot::single_value_text(s.n as usize, s.min * scale, label)
                    .replacen("values", "runs", 1),
            ]);
            continue;
        }
        if x.is_empty() {
            continue;
        }
        charts.push(HtmlChart {
            title: format!("Histogram of {} (completed runs)", METRIC_COLUMNS[c]),
            x_label: label.to_owned(),
            y_label: "runs".into(),
            series: vec![HtmlSeries {
                name: "runs".into(),
                x: x.iter().map(|v| v * scale).collect(),
                y,
                dashed: false,
                color: None,
            }],
            kind: ChartKind::Bars,
            link_x: false,
            y_down: false,
            markers: Vec::new(),
        });
    }
    Ok((charts, single))
}

/// The depth-error band across the runs (only with dispersions: percentiles across a grid's
/// points mean nothing).
fn envelope_chart(plan: &Plan, agg: &Aggregate) -> Option<HtmlChart> {
    let e = &agg.envelope;
    if e.t.is_empty() || plan.draws.is_empty() {
        return None;
    }
    // The colours of the PNG envelope: median 0, 5–95 % 1, min/max 2.
    let s = |name: &str, y: &[f64], dashed, color| HtmlSeries {
        name: name.to_owned(),
        x: e.t.clone(),
        y: y.to_vec(),
        dashed,
        color: Some(color),
    };
    Some(chart(
        &format!("Depth error across the {} runs", agg.runs),
        "z − z_d [m]",
        vec![
            s("max", &e.max, true, 2),
            s("95 %", &e.p95, false, 1),
            s("median", &e.p50, false, 0),
            s("5 %", &e.p5, false, 1),
            s("min", &e.min, true, 2),
        ],
    ))
}

/// How the runs ended.
fn outcomes_table(agg: &Aggregate) -> HtmlTable {
    let o = &agg.outcomes;
    let frac = |n: u64| fmt(n as f64 / agg.runs.max(1) as f64);
    HtmlTable {
        caption: "Outcomes".into(),
        header: vec!["outcome".into(), "runs".into(), "fraction".into()],
        rows: [
            ("completed", o.completed),
            ("diverged", o.diverged),
            ("envelope-violated", o.envelope_violated),
            ("invalid (drawn scenario rejected)", o.invalid),
            // Not an outcome of its own: these runs are also counted in the rows above.
            (
                "infeasible (a fin commanded beyond ±90°; also counted above)",
                agg.infeasible_runs,
            ),
            (
                "no trim (no steady flight for the reference at the run's speed; also counted above)",
                agg.no_trim_runs,
            ),
        ]
        .iter()
        .map(|(k, n)| vec![(*k).to_owned(), n.to_string(), frac(*n)])
        .collect(),
    }
}

/// Percentiles of each metric over the completed runs, in display units.
fn metrics_table(agg: &Aggregate) -> HtmlTable {
    HtmlTable {
        caption: "Metrics of the completed runs (angles in degrees, fractions in per cent; \
                  runs.csv keeps SI and radians)"
            .into(),
        header: ["metric", "n", "min", "p5", "median", "p95", "max", "mean"]
            .map(String::from)
            .into(),
        rows: METRIC_COLUMNS
            .iter()
            .enumerate()
            .map(|(c, name)| {
                let (label, k) = metric_label(name).unwrap_or((name, 1.0));
                match stats_or_none(agg, c) {
                    Some(s) => vec![
                        label.to_owned(),
                        s.n.to_string(),
                        fmt(s.min * k),
                        fmt(s.p5 * k),
                        fmt(s.p50 * k),
                        fmt(s.p95 * k),
                        fmt(s.max * k),
                        fmt(s.mean * k),
                    ],
                    None => {
                        let mut r = vec![label.to_owned(), "0".into()];
                        r.extend(std::iter::repeat_n("n/a".to_owned(), 6));
                        r
                    }
                }
            })
            .collect(),
    }
}

/// The key–value table at the top of the page: the sweep, its grid and dispersions, failed
/// runs, timing, sensitivity notes and the version.
fn run_table(
    plan: &Plan,
    agg: &Aggregate,
    summary: &serde_json::Value,
    sens: &Sensitivity,
) -> Vec<(String, String)> {
    let mut buf = ryu::Buffer::new();
    let mut table = vec![
        ("sweep".into(), plan.name.clone()),
        ("description".into(), plan.description.clone()),
        ("base scenario".into(), plan.base.name().to_owned()),
        ("seed".into(), plan.seed.to_string()),
        ("runs in the sweep".into(), plan.total.to_string()),
        ("runs in runs.csv".into(), agg.runs.to_string()),
        ("runs per point".into(), plan.runs_per_point.to_string()),
        ("fraction completed".into(), fmt(agg.fraction_bounded)),
    ];
    for a in &plan.axes {
        let v: Vec<String> = (0..a.len()).map(|j| cell(&a.value(j), &mut buf)).collect();
        table.push((format!("grid {}", a.key.full), v.join(", ")));
    }
    for d in summary
        .get("dispersions")
        .and_then(|d| d.as_array())
        .into_iter()
        .flatten()
    {
        if let (Some(k), Some(dist)) = (d.get("key"), d.get("distribution")) {
            table.push((format!("dispersion {}", value_text(k)), value_text(dist)));
        }
    }
    if !agg.failed_runs.is_empty() {
        let listed: Vec<String> = agg.failed_runs.iter().map(u64::to_string).collect();
        table.push((
            "failed runs (first 100)".into(),
            format!(
                "{} (replay one: auvdive run --from-sweep DIR --run I)",
                listed.join(", ")
            ),
        ));
    }
    if let Some(t) = summary.get("timing").and_then(|t| t.as_object()) {
        for (k, v) in t.iter().filter(|(_, v)| !v.is_null()) {
            table.push((format!("timing.{k}"), value_text(v)));
        }
    }
    if let Some(n) = &sens.note {
        table.push(("sensitivity".into(), n.clone()));
    }
    for k in &sens.skipped {
        table.push((format!("sensitivity: {} left out", k.key), k.reason.clone()));
    }
    if let Some(v) = summary.get("auvdive_version") {
        table.push(("auvdive version".into(), value_text(v)));
    }
    table
}
