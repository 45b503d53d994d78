//! The report of a run directory (`auvdive run`): zoomable depth, depth error, pitch, fins,
//! the controller's errors and adaptation, and the summary.

use super::{
    Columns, chart, deg, depth_chart, metric_rows, read_json, read_timeseries, series, value_text,
};
use auvdive_plot::html::{HtmlChart, HtmlReport, HtmlSeries};
use auvdive_plot::trajectory3d::HtmlTrajectory;
use auvdive_sim::error::Error;
use std::path::Path;

/// Diagnostics drawn in the "errors" chart: (column, label).
const ERRORS: &[(&str, &str)] = &[
    ("x1", "x₁ = z − z_d [m]"),
    ("x2", "x₂ = θ − α₁ [rad]"),
    ("x3", "x₃ = q − α₂ [rad/s]"),
];
/// Diagnostics drawn in the "adaptation" chart.
const ADAPTATION: &[&str] = &["c_hat_z", "c_hat_z2", "c_hat_b", "c_hat_q", "w_hat_norm"];

/// The summary table rows from `summary.json` (what it has; nothing when absent).
fn table(summary: &serde_json::Value) -> Vec<(String, String)> {
    let s = |k: &str| summary.get(k).map(value_text);
    let mut rows = Vec::new();
    for (key, label) in [
        ("scenario", "scenario"),
        ("source", "source"),
        ("vehicle", "vehicle"),
        ("controller", "controller"),
        ("outcome_description", "outcome"),
        ("simulated_time_s", "simulated time [s]"),
        ("steps", "plant steps"),
        ("rows", "rows"),
        ("wall_time_s", "wall time of the simulation [s]"),
        ("seed", "seed"),
        ("auvdive_version", "auvdive version"),
        ("scenario_hash", "scenario hash"),
    ] {
        if let Some(v) = s(key) {
            rows.push((label.to_owned(), v));
        }
    }
    if let Some(m) = summary.get("metrics") {
        rows.extend(metric_rows(m));
    }
    rows
}

/// Where and why the run stopped early, from `summary.json`'s outcome, worded as the PNG
/// markers are ([`crate::figures::outcome_marker`]); `None` when it ran to the end.
fn end_marker(summary: &serde_json::Value) -> Option<(f64, String)> {
    let o = summary.get("outcome")?;
    let t = o.get("t")?.as_f64()?;
    let why = match o.get("kind")?.as_str()? {
        "diverged" => {
            let v = o.get("variable").and_then(|v| v.as_str()).unwrap_or("?");
            return Some((t, format!("diverged at {t:.1} s ({v})")));
        }
        "envelope-violated" => {
            let what = o.get("what")?;
            match what.get("kind")?.as_str()? {
                "non-finite" => format!(
                    "{} non-finite",
                    what.get("variable").and_then(|v| v.as_str()).unwrap_or("?")
                ),
                "pitch-limit" => "pitch limit".into(),
                "depth-limit" => "depth limit".into(),
                other => other.to_owned(),
            }
        }
        _ => return None,
    };
    Some((t, format!("{why} at {t:.1} s")))
}

/// Length the 3-D view draws the vehicle with \[m\] (about a REMUS 100's 1.33 m; the view
/// draws it larger on long paths).
const DRAWN_LENGTH: f64 = 1.5;

/// The 3-D view of the path and attitude, when the time series has them.
pub(super) fn trajectory(ts: &super::Columns, t: &[f64]) -> Option<HtmlTrajectory> {
    let col = |n: &str| ts.get(n).map(<[f64]>::to_vec);
    Some(HtmlTrajectory {
        title: "Trajectory in 3-D (north, east, depth down) and attitude".into(),
        t: t.to_vec(),
        x: col("x")?,
        y: col("y")?,
        z: col("z")?,
        z_d: col("z_d"),
        phi: col("phi")?,
        theta: col("theta")?,
        psi: col("psi")?,
        length: DRAWN_LENGTH,
    })
}

/// The report of the run whose results are in `dir`.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    let ts = read_timeseries(&dir.join("timeseries.csv"))?;
    let summary = read_json(&dir.join("summary.json"))?;
    let t = ts.get("t").unwrap_or_default();
    let mut charts = state_charts(&ts, t);
    charts.extend(other_diagnostics(&ts, t));
    // A run that stopped early: its end marked on every time series.
    if let Some(m) = end_marker(&summary) {
        for c in &mut charts {
            c.markers = vec![m.clone()];
        }
    }
    let name = summary
        .get("scenario")
        .and_then(|v| v.as_str())
        .map_or_else(|| dir.display().to_string(), str::to_owned);
    let trajectory = trajectory(&ts, t);
    Ok(HtmlReport {
        trajectory,
        title: format!("auvdive run: {name}"),
        subtitle: summary
            .get("outcome_description")
            .and_then(|v| v.as_str())
            .map(|o| format!("Outcome: {o}. {} recorded rows.", t.len()))
            .unwrap_or_default(),
        table: table(&summary),
        tables: Vec::new(),
        charts,
        charts_first: false,
    })
}

/// Depth, depth error, pitch, fins, the backstepping errors and the adaptation, where the run
/// recorded them.
fn state_charts(ts: &Columns, t: &[f64]) -> Vec<HtmlChart> {
    let col = |n: &str| ts.get(n).map(<[f64]>::to_vec);
    let mut charts = Vec::new();
    let (z, z_d) = (col("z"), col("z_d"));
    if let (Some(z), Some(z_d)) = (&z, &z_d) {
        charts.push(depth_chart(
            "Depth",
            "z [m] (positive down)",
            vec![
                series("z", t, z.clone(), false),
                series("z_d", t, z_d.clone(), true),
            ],
        ));
        let e = z.iter().zip(z_d).map(|(a, b)| a - b).collect();
        charts.push(chart(
            "Depth error",
            "z − z_d [m]",
            vec![series("z − z_d", t, e, false)],
        ));
    }
    let mut pitch = Vec::new();
    if let Some(th) = ts.get("theta") {
        pitch.push(series("θ", t, deg(th), false));
    }
    if let Some(a) = ts.get("alpha1") {
        pitch.push(series("α₁ (pitch command)", t, deg(a), true));
    }
    if !pitch.is_empty() {
        charts.push(chart("Pitch", "[deg]", pitch));
    }
    let fins: Vec<HtmlSeries> = [
        ("delta_s_cmd", "δₛ command", true),
        ("delta_s", "δₛ", false),
        ("delta_r_cmd", "δᵣ command", true),
        ("delta_r", "δᵣ", false),
    ]
    .iter()
    .filter_map(|(n, label, dashed)| ts.get(n).map(|v| series(label, t, deg(v), *dashed)))
    .collect();
    if !fins.is_empty() {
        charts.push(chart("Fins", "[deg]", fins));
    }
    let errors: Vec<HtmlSeries> = ERRORS
        .iter()
        .filter_map(|(n, label)| ts.get(n).map(|v| series(label, t, v.to_vec(), false)))
        .collect();
    if !errors.is_empty() {
        charts.push(chart("Backstepping errors", "[SI]", errors));
    }
    let adaptation: Vec<HtmlSeries> = ADAPTATION
        .iter()
        .filter_map(|n| ts.get(n).map(|v| series(n, t, v.to_vec(), false)))
        .collect();
    if !adaptation.is_empty() {
        charts.push(chart(
            "Adaptation (estimates and network weight norm)",
            "[-]",
            adaptation,
        ));
    }
    charts
}

/// The diagnostics after `health` that no other chart shows, whatever the controller.
fn other_diagnostics(ts: &Columns, t: &[f64]) -> Option<HtmlChart> {
    let first_diag = ts.names.iter().position(|n| n == "health").map(|i| i + 1);
    let shown: Vec<&str> = ERRORS
        .iter()
        .map(|e| e.0)
        .chain(ADAPTATION.iter().copied())
        .chain(["alpha1"])
        .collect();
    let k = first_diag?;
    let rest: Vec<HtmlSeries> = ts.names[k..]
        .iter()
        .zip(&ts.values[k..])
        .filter(|(n, _)| !shown.contains(&n.as_str()))
        .map(|(n, v)| series(n, t, v.clone(), false))
        .collect();
    (!rest.is_empty()).then(|| {
        chart(
            "Other controller diagnostics (click the legend to show or hide)",
            "[SI]",
            rest,
        )
    })
}
