//! `auvdive report DIR` (and `auvdive run --html`): one self-contained interactive HTML page
//! (`DIR/report.html`, plotly.js and the data inside) of a run's results: zoomable depth,
//! depth error, pitch, fins, the controller's errors and adaptation, and the summary.

use auvdive_plot::html::{HtmlChart, HtmlReport, HtmlSeries, render};
use auvdive_sim::error::{Error, Location};
use auvdive_sim::output::write_atomic;
use std::path::{Path, PathBuf};

/// The report's file name inside the run directory.
pub const REPORT_FILE: &str = "report.html";

/// Diagnostics drawn in the "errors" chart: (column, label).
const ERRORS: &[(&str, &str)] = &[
    ("x1", "x1 = z - z_d [m]"),
    ("x2", "x2 = theta - alpha1 [rad]"),
    ("x3", "x3 = q - alpha2 [rad/s]"),
];
/// Diagnostics drawn in the "adaptation" chart.
const ADAPTATION: &[&str] = &["c_hat_z", "c_hat_z2", "c_hat_b", "c_hat_q", "w_hat_norm"];

/// A parsed `timeseries.csv`.
struct Columns {
    names: Vec<String>,
    values: Vec<Vec<f64>>,
}

impl Columns {
    fn get(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.values[i])
    }
}

fn bad(path: &Path, line_col: Option<(usize, usize)>, message: String) -> Error {
    Error::Parse {
        location: Location {
            file: path.display().to_string(),
            line_col,
        },
        message,
    }
}

fn read_timeseries(path: &Path) -> Result<Columns, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            bad(
                path,
                None,
                "no such file (not a result directory of `auvdive run`)".into(),
            )
        } else {
            Error::io(path, e)
        }
    })?;
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_owned)
        .collect();
    if names.first().map(String::as_str) != Some("t") {
        return Err(bad(
            path,
            Some((1, 1)),
            "the header does not start with `t`".into(),
        ));
    }
    let mut values = vec![Vec::new(); names.len()];
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(bad(
                path,
                Some((i + 2, 1)),
                format!("{} cells, the header has {}", cells.len(), names.len()),
            ));
        }
        let mut col = 1;
        for (j, c) in cells.iter().enumerate() {
            let v = c
                .parse::<f64>()
                .map_err(|_| bad(path, Some((i + 2, col)), format!("not a number: {c:?}")))?;
            values[j].push(v);
            col += c.len() + 1;
        }
    }
    Ok(Columns { names, values })
}

fn series(name: &str, x: &[f64], y: Vec<f64>, dashed: bool) -> HtmlSeries {
    HtmlSeries {
        name: name.to_owned(),
        x: x.to_vec(),
        y,
        dashed,
    }
}

fn chart(title: &str, y_label: &str, series: Vec<HtmlSeries>) -> HtmlChart {
    HtmlChart {
        title: title.to_owned(),
        x_label: "time t [s]".to_owned(),
        y_label: y_label.to_owned(),
        series,
        markers: false,
        link_x: true,
    }
}

fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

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
        ("wall_time_s", "wall time [s]"),
        ("seed", "seed"),
        ("auvdive_version", "auvdive version"),
        ("scenario_hash", "scenario hash"),
    ] {
        if let Some(v) = s(key) {
            rows.push((label.to_owned(), v));
        }
    }
    if let Some(m) = summary.get("metrics").and_then(|m| m.as_object()) {
        for (k, v) in m {
            rows.push((format!("metrics.{k}"), value_text(v)));
        }
    }
    rows
}

fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Null => "-".into(),
        other => other.to_string(),
    }
}

/// The report of the run whose results are in `dir`.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    let ts = read_timeseries(&dir.join("timeseries.csv"))?;
    let summary_path = dir.join("summary.json");
    let summary = match std::fs::read_to_string(&summary_path) {
        Ok(text) => serde_json::from_str::<serde_json::Value>(&text).map_err(|e| {
            bad(
                &summary_path,
                Some((e.line(), e.column())),
                format!("not valid JSON: {e}"),
            )
        })?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => serde_json::Value::Null,
        Err(e) => return Err(Error::io(&summary_path, e)),
    };
    let t = ts.get("t").unwrap_or_default();
    let col = |n: &str| ts.get(n).map(<[f64]>::to_vec);
    let mut charts = Vec::new();
    let (z, z_d) = (col("z"), col("z_d"));
    if let (Some(z), Some(z_d)) = (&z, &z_d) {
        charts.push(chart(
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
            "z - z_d [m]",
            vec![series("z - z_d", t, e, false)],
        ));
    }
    let mut pitch = Vec::new();
    if let Some(th) = ts.get("theta") {
        pitch.push(series("theta", t, deg(th), false));
    }
    if let Some(a) = ts.get("alpha1") {
        pitch.push(series("alpha1 (pitch command)", t, deg(a), true));
    }
    if !pitch.is_empty() {
        charts.push(chart("Pitch", "[deg]", pitch));
    }
    let fins: Vec<HtmlSeries> = [
        ("delta_s_cmd", true),
        ("delta_s", false),
        ("delta_r_cmd", true),
        ("delta_r", false),
    ]
    .iter()
    .filter_map(|(n, dashed)| ts.get(n).map(|v| series(n, t, deg(v), *dashed)))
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
    // The remaining diagnostics (after `health`), whatever the controller.
    let first_diag = ts.names.iter().position(|n| n == "health").map(|i| i + 1);
    let shown: Vec<&str> = ERRORS
        .iter()
        .map(|e| e.0)
        .chain(ADAPTATION.iter().copied())
        .chain(["alpha1"])
        .collect();
    if let Some(k) = first_diag {
        let rest: Vec<HtmlSeries> = ts.names[k..]
            .iter()
            .zip(&ts.values[k..])
            .filter(|(n, _)| !shown.contains(&n.as_str()))
            .map(|(n, v)| series(n, t, v.clone(), false))
            .collect();
        if !rest.is_empty() {
            charts.push(chart(
                "Other controller diagnostics (click the legend to show or hide)",
                "[SI]",
                rest,
            ));
        }
    }
    let name = summary
        .get("scenario")
        .and_then(|v| v.as_str())
        .map_or_else(|| dir.display().to_string(), str::to_owned);
    Ok(HtmlReport {
        title: format!("auvdive run: {name}"),
        subtitle: summary
            .get("outcome_description")
            .and_then(|v| v.as_str())
            .map(|o| format!("Outcome: {o}. {} recorded rows.", t.len()))
            .unwrap_or_default(),
        table: table(&summary),
        charts,
    })
}

/// Write `dir/report.html`; returns its path.
pub fn write_report(dir: &Path) -> Result<PathBuf, Error> {
    let report = build(dir)?;
    let path = dir.join(REPORT_FILE);
    write_atomic(&path, render(&report).as_bytes())?;
    Ok(path)
}

/// `auvdive report DIR`; returns the exit code.
pub fn report(dir: &Path) -> i32 {
    match write_report(dir) {
        Ok(p) => {
            println!("wrote {}", p.display());
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
