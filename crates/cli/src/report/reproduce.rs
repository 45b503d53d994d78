//! The report of a paper reproduction (`auvdive reproduce`): the paper's Figures 3–6 from
//! `figures.csv`, the Lyapunov function, the summary of the paper run, and the 6-DOF runs.

use super::{Columns, chart, deg, read_columns, read_json, read_timeseries, series, value_text};
use auvdive_plot::html::{HtmlChart, HtmlReport, HtmlTable};
use auvdive_plot::trajectory3d::HtmlTrajectory;
use auvdive_sim::error::Error;
use std::path::Path;

/// The data of Figures 3–6, every 10th control step (written by `reproduce`).
pub const FIGURES_CSV: &str = "figures.csv";

/// The report of the reproduction in `dir`.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    let fig = read_columns(&dir.join(FIGURES_CSV), "`auvdive reproduce`", true)?;
    let ts = read_timeseries(&dir.join("timeseries.csv"))?;
    let summary = read_json(&dir.join("summary.json"))?;
    let charts = paper_charts(&fig, &ts);
    let table = summary_table(&summary);
    let (trajectory, tables) = six_dof_runs(dir)?;
    Ok(HtmlReport {
        trajectory,
        title: "auvdive reproduce: Li, Lee & Jun (2004), sec. 4.2".into(),
        subtitle: "The paper's scenario (eqs. 40–43) on REMUS 100 (the paper's ASUM \
                   coefficients are not published; docs/paper-reproduction.md). Figures 3–6 \
                   from figures.csv, every 10th control step."
            .into(),
        table,
        tables,
        charts,
        // The paper's figures are what the page is for.
        charts_first: true,
    })
}

/// Figures 3–6 of the paper (and V₃) from figures.csv and the run's time series.
fn paper_charts(fig: &Columns, ts: &Columns) -> Vec<HtmlChart> {
    let t = fig.get("t").unwrap_or_default();
    let col = |n: &str| fig.get(n).map(<[f64]>::to_vec).unwrap_or_default();
    let mut charts = vec![
        chart(
            "Figure 3: the true F and the network's approximation Ŵᵀφ",
            "F [N·m]",
            vec![
                series("true F", t, col("f_true"), false),
                series("Ŵᵀφ", t, col("w_phi"), true),
            ],
        ),
        chart(
            "Figure 4: the backstepping errors",
            "x₁ [m], x₂ [rad], x₃ [rad/s]",
            vec![
                series("x₁ = z − z_d", t, col("x1"), false),
                series("x₂ = θ − α₁", t, col("x2"), false),
                series("x₃ = q − α₂", t, col("x3"), false),
            ],
        ),
    ];
    if let (Some(tt), Some(ds)) = (ts.get("t"), ts.get("delta_s")) {
        charts.push(chart(
            "Figure 5: the stern plane",
            "δₛ [deg]",
            vec![series("δₛ", tt, deg(ds), false)],
        ));
    }
    // figures.csv names the weights `w_hat_K`; the legend gives the basis term as the PNG does.
    let basis = auvdive_sim::scenario::Scenario::builtin("paper")
        .and_then(Result::ok)
        .and_then(|s| match &s.controller {
            auvdive_sim::controller::AnyController::NnBackstepping(c) => Some(c.options().basis),
            _ => None,
        });
    let weights = fig
        .names
        .iter()
        .zip(&fig.values)
        .filter_map(|(n, v)| {
            let k: usize = n.strip_prefix("w_hat_")?.parse().ok()?;
            Some(series(
                &crate::reproduce::weight_label(basis.as_ref(), k),
                t,
                v.clone(),
                false,
            ))
        })
        .collect::<Vec<_>>();
    if !weights.is_empty() {
        charts.push(chart(
            "Figure 6: the network weights largest at the end",
            "Ŵ [-]",
            weights,
        ));
    }
    let v3 = col("v3");
    if v3.iter().any(|v| v.is_finite()) {
        charts.push(chart(
            "The Lyapunov function V₃ (eqs. 31–39; its bound μ = ρ/λ is in report.md)",
            "V₃ [-]",
            vec![series("V₃", t, v3, false)],
        ));
    }
    charts
}

/// The run's key facts from its summary.json.
fn summary_table(summary: &serde_json::Value) -> Vec<(String, String)> {
    let mut table = Vec::new();
    for (key, label) in [
        ("scenario", "scenario"),
        (
            "vehicle",
            "vehicle (REMUS 100 in place of the paper's ASUM)",
        ),
        ("controller", "controller"),
        ("outcome_description", "outcome"),
        ("simulated_time_s", "simulated time [s]"),
        ("auvdive_version", "auvdive version"),
    ] {
        if let Some(v) = summary.get(key) {
            table.push((label.to_owned(), value_text(v)));
        }
    }
    if let Some(m) = summary.get("metrics") {
        for (key, label) in [
            ("rms_depth_error", "RMS depth error after the transient [m]"),
            ("max_depth_error", "max depth error after the transient [m]"),
        ] {
            if let Some(v) = m.get(key) {
                table.push((label.to_owned(), value_text(v)));
            }
        }
    }
    table
}

/// The 6-DOF runs beside the paper's (one subdirectory each): the first one's 3-D view, and
/// a table of them all.
fn six_dof_runs(dir: &Path) -> Result<(Option<HtmlTrajectory>, Vec<HtmlTable>), Error> {
    let mut six_dof = Vec::new();
    let mut subdirs: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.join("summary.json").is_file())
        .collect();
    subdirs.sort();
    // The first 6-DOF run in 3-D (each run's own page has its view too).
    let mut trajectory = None;
    if let Some(d) = subdirs.first() {
        let ts = read_timeseries(&d.join("timeseries.csv"))?;
        let name = d
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        trajectory = super::run::trajectory(&ts, ts.get("t").unwrap_or_default()).map(|mut v| {
            v.title = format!("The 6-DOF run {name} in 3-D (north, east, depth down) and attitude");
            v
        });
    }
    for d in subdirs {
        let s = read_json(&d.join("summary.json"))?;
        let metric = |k: &str| {
            s.get("metrics")
                .and_then(|m| m.get(k))
                .map_or("-".into(), value_text)
        };
        six_dof.push(vec![
            d.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            s.get("outcome_description").map_or("-".into(), value_text),
            metric("rms_depth_error"),
            metric("saturation_fraction"),
        ]);
    }
    let tables = if six_dof.is_empty() {
        Vec::new()
    } else {
        vec![HtmlTable {
            caption: "The same controller on the full 6-DOF REMUS (20° fins); each run's own \
                      report: `auvdive report DIR/NAME`"
                .into(),
            header: vec![
                "run".into(),
                "outcome".into(),
                "RMS depth error after the transient [m]".into(),
                "fin saturated (fraction of the time)".into(),
            ],
            rows: six_dof,
        }]
    };
    Ok((trajectory, tables))
}
