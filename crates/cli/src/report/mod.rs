//! `auvdive report DIR` (and `--html` on `run`, `compare` and `sweep`): one self-contained
//! interactive HTML page (`DIR/report.html`, plotly.js and the data inside) of a result
//! directory. What the directory holds decides the view: a run (`timeseries.csv`), a
//! comparison (`compare.csv`) or a sweep (`runs.csv`).

mod compare;
mod reproduce;
mod run;
mod sensitivity;
mod sweep;

use auvdive_plot::html::{ChartKind, HtmlChart, HtmlReport, HtmlSeries, render};
use auvdive_sim::error::{Error, Location};
pub use auvdive_sim::output::REPORT_FILE;
use auvdive_sim::output::write_atomic;
use std::path::{Path, PathBuf};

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
        quoted: None,
    }
}

/// The text of `path`; a missing file is bad input naming `what` should have written it.
fn read_text(path: &Path, what: &str) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            bad(path, None, format!("no such file (written by {what})"))
        } else if e.kind() == std::io::ErrorKind::InvalidData {
            // Not UTF-8: not a file auvdive wrote, so bad input rather than an I/O failure.
            bad(
                path,
                None,
                format!("is not UTF-8 text (not written by {what})"),
            )
        } else {
            Error::io(path, e)
        }
    })
}

fn read_timeseries(path: &Path) -> Result<Columns, Error> {
    read_columns(path, "`auvdive run` or `auvdive compare`", false)
}

/// A CSV of numbers with a `t` column first (written by `what`); with `gaps`, an empty cell is
/// a gap (NaN), as `figures.csv` writes a value the run did not have.
fn read_columns(path: &Path, what: &str, gaps: bool) -> Result<Columns, Error> {
    let text = read_text(path, what)?;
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
            let v = match c.parse::<f64>() {
                Ok(v) => v,
                Err(_) if gaps && c.is_empty() => f64::NAN,
                Err(_) => {
                    return Err(bad(
                        path,
                        Some((i + 2, col)),
                        format!("not a number: {c:?}"),
                    ));
                }
            };
            values[j].push(v);
            col += c.len() + 1;
        }
    }
    Ok(Columns { names, values })
}

/// `summary.json`, or JSON null when there is none (the report shows what it has).
fn read_json(path: &Path) -> Result<serde_json::Value, Error> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str::<serde_json::Value>(&text).map_err(|e| {
            bad(
                path,
                Some((e.line(), e.column())),
                format!("not valid JSON: {e}"),
            )
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(serde_json::Value::Null),
        Err(e) => Err(Error::io(path, e)),
    }
}

/// A JSON value as table text: a float to 4 significant digits (integers, such as seeds and
/// counts, in full), a string as it is, null as "-".
fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Null => "-".into(),
        serde_json::Value::Number(n) if n.is_f64() => n
            .as_f64()
            .map_or_else(|| n.to_string(), auvdive_plot::four_digits),
        other => other.to_string(),
    }
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// How the run metrics of summary.json are shown, in this order: key, label with the display
/// unit, and the factor from the SI value (radians are shown in degrees, fractions in per
/// cent). The keys of `step_info` are python-control's.
const METRIC_DISPLAY: &[(&str, &str, f64)] = &[
    ("transient", "depth-error window from [s]", 1.0),
    ("rms_depth_error", "RMS depth error [m]", 1.0),
    ("max_depth_error", "max depth error [m]", 1.0),
    ("settling_time", "settling time, |z − z_d| ≤ 0.1 m [s]", 1.0),
    ("max_abs_theta", "max |θ| [deg]", DEG),
    ("saturation_fraction", "stern plane at its limit [%]", 100.0),
    ("control_effort", "control effort, RMS δₛ [deg]", DEG),
    (
        "delta_s_total_variation",
        "total variation of δₛ [deg]",
        DEG,
    ),
    ("max_abs_delta_s", "max |δₛ| [deg]", DEG),
    ("max_abs_delta_s_cmd", "max |δₛ command| [deg]", DEG),
    ("rms_heading_error", "RMS heading error [deg]", DEG),
    ("max_heading_error", "max heading error [deg]", DEG),
    ("iae_depth", "IAE depth [m·s]", 1.0),
    ("ise_depth", "ISE depth [m²·s]", 1.0),
    ("itae_depth", "ITAE depth [m·s²]", 1.0),
    ("iae_heading", "IAE heading [deg·s]", DEG),
    ("ise_heading", "ISE heading [deg²·s]", DEG * DEG),
    ("itae_heading", "ITAE heading [deg·s²]", DEG),
    ("RiseTime", "step: rise time, 10–90 % [s]", 1.0),
    ("SettlingTime", "step: settling time, 2 % band [s]", 1.0),
    ("SettlingMin", "step: settling min (from z0) [m]", 1.0),
    ("SettlingMax", "step: settling max (from z0) [m]", 1.0),
    ("Overshoot", "step: overshoot [%]", 1.0),
    ("Undershoot", "step: undershoot [%]", 1.0),
    ("Peak", "step: peak (from z0) [m]", 1.0),
    ("PeakTime", "step: peak time [s]", 1.0),
    ("SteadyStateValue", "step: size of the step [m]", 1.0),
];

/// How `heading_step_info` is shown: python-control's key, label, factor from SI (radians in
/// degrees).
const HEADING_STEP_DISPLAY: &[(&str, &str, f64)] = &[
    ("RiseTime", "heading step: rise time, 10–90 % [s]", 1.0),
    (
        "SettlingTime",
        "heading step: settling time, 2 % band [s]",
        1.0,
    ),
    (
        "SettlingMin",
        "heading step: settling min (from ψ0) [deg]",
        DEG,
    ),
    (
        "SettlingMax",
        "heading step: settling max (from ψ0) [deg]",
        DEG,
    ),
    ("Overshoot", "heading step: overshoot [%]", 1.0),
    ("Undershoot", "heading step: undershoot [%]", 1.0),
    ("Peak", "heading step: peak (from ψ0) [deg]", DEG),
    ("PeakTime", "heading step: peak time [s]", 1.0),
    (
        "SteadyStateValue",
        "heading step: size of the step [deg]",
        DEG,
    ),
];

/// The label (with its display unit) and the factor from SI of a metric, by its summary.json
/// key or its `compare.csv` column (`step_rise_time` is the step's `RiseTime`, ...;
/// `heading_step_rise_time` the heading step's).
fn metric_label(key: &str) -> Option<(&'static str, f64)> {
    let (table, key) = match key.strip_prefix("heading_") {
        Some(k) if k.starts_with("step_") => (HEADING_STEP_DISPLAY, k),
        _ => (METRIC_DISPLAY, key),
    };
    let key = match key {
        "step_rise_time" => "RiseTime",
        "step_settling_time" => "SettlingTime",
        "step_overshoot" => "Overshoot",
        other => other,
    };
    table
        .iter()
        .find(|(k, ..)| *k == key)
        .map(|(_, label, scale)| (*label, *scale))
}

/// A metric's value in its display unit (`scale` from SI) to four significant digits, or its
/// JSON text when it is not a number.
fn shown(v: &serde_json::Value, scale: f64) -> String {
    match v.as_f64() {
        Some(x) => auvdive_plot::four_digits(x * scale),
        None => value_text(v),
    }
}

/// The rows of summary.json's `metrics`, each labelled with its unit and shown in it, in the
/// order of [`METRIC_DISPLAY`] (the step characteristics expanded); keys it does not know
/// follow with their name and SI value.
fn metric_rows(metrics: &serde_json::Value) -> Vec<(String, String)> {
    let Some(m) = metrics.as_object() else {
        return Vec::new();
    };
    let step = m.get("step_info").and_then(|v| v.as_object());
    let get = |k: &str| m.get(k).or_else(|| step.and_then(|s| s.get(k)));
    let mut rows: Vec<(String, String)> = METRIC_DISPLAY
        .iter()
        .filter_map(|(k, label, scale)| Some(((*label).to_owned(), shown(get(k)?, *scale))))
        .collect();
    if let Some(h) = m.get("heading_step_info").and_then(|v| v.as_object()) {
        for (k, label, scale) in HEADING_STEP_DISPLAY {
            if let Some(v) = h.get(*k) {
                rows.push(((*label).to_owned(), shown(v, *scale)));
            }
        }
    }
    for (k, v) in m {
        let known = ["step_info", "heading_step_info"].contains(&k.as_str());
        if !known && !METRIC_DISPLAY.iter().any(|(d, ..)| d == k) {
            rows.push((format!("metrics.{k} [SI]"), value_text(v)));
        }
    }
    rows
}

fn series(name: &str, x: &[f64], y: Vec<f64>, dashed: bool) -> HtmlSeries {
    HtmlSeries {
        name: name.to_owned(),
        x: x.to_vec(),
        y,
        dashed,
        color: None,
    }
}

/// A time-series chart, its x zoom linked with the others.
fn chart(title: &str, y_label: &str, series: Vec<HtmlSeries>) -> HtmlChart {
    HtmlChart {
        title: title.to_owned(),
        x_label: "time t [s]".to_owned(),
        y_label: y_label.to_owned(),
        series,
        kind: ChartKind::Lines,
        link_x: true,
        y_down: false,
        markers: Vec::new(),
    }
}

/// A time-series chart of a depth (z positive down): deeper is drawn lower.
fn depth_chart(title: &str, y_label: &str, series: Vec<HtmlSeries>) -> HtmlChart {
    HtmlChart {
        y_down: true,
        ..chart(title, y_label, series)
    }
}

fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

/// The report of the result directory `dir`, by what it holds.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    if !dir.is_dir() {
        return Err(bad(dir, None, "no such directory".into()));
    }
    if dir.join(reproduce::FIGURES_CSV).exists() && dir.join("timeseries.csv").exists() {
        reproduce::build(dir)
    } else if dir.join("timeseries.csv").exists() {
        run::build(dir)
    } else if dir.join(compare::COMPARE_CSV).exists() {
        compare::build(dir)
    } else if dir.join(auvdive_sim::sweep::store::RUNS_CSV).exists() {
        sweep::build(dir)
    } else {
        Err(bad(
            dir,
            None,
            "holds no results: no timeseries.csv (`auvdive run`), compare.csv \
             (`auvdive compare`) or runs.csv (`auvdive sweep`)"
                .into(),
        ))
    }
}

/// Write `dir/report.html` (atomically); returns its path.
pub fn write_report(dir: &Path) -> Result<PathBuf, Error> {
    let report = build(dir)?;
    let path = dir.join(REPORT_FILE);
    write_atomic(&path, render(&report).as_bytes())?;
    Ok(path)
}

/// End a command's result set in `dir`: its report.html first when `html` (a view of the files
/// just written), then the manifest that marks the set complete.
pub fn finish_results(
    dir: &Path,
    lock: auvdive_sim::output::DirLock,
    html: bool,
) -> Result<(), Error> {
    if html {
        write_report(dir)?;
    }
    lock.finish()
}

/// `auvdive report DIR`; returns the exit code.
pub fn report(dir: &Path) -> Result<i32, auvdive_sim::Error> {
    // A directory being written (a sweep still running) would be rendered half done. The
    // lock is taken only on an existing directory: `report` never creates one.
    let _lock = dir
        .is_dir()
        .then(|| auvdive_sim::output::lock_dir(dir))
        .transpose()?;
    // A set its writer never finished would be rendered as if it were the whole result.
    auvdive_sim::output::check_complete(dir)?;
    println!("wrote {}", write_report(dir)?.display());
    Ok(0)
}
