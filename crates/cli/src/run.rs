//! `auvdive run`: one scenario, its time series, summary and plots.

use crate::figures;
use auvdive_sim::executor::{Outcome, RunReport};
use auvdive_sim::metrics::Metrics;
use auvdive_sim::output::{prepare_dir, timeseries_csv, write_atomic};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::run::Summary;
use auvdive_sim::scenario::Scenario;
use std::path::{Path, PathBuf};

/// The result files of a run, in the order they are written.
#[cfg(not(feature = "pdf"))]
pub const RESULT_FILES: &[&str] = &[
    "timeseries.csv",
    "summary.json",
    "depth.png",
    "depth.svg",
    "pitch.png",
    "pitch.svg",
    "fins.png",
    "fins.svg",
    "heading.png",
    "heading.svg",
    "track.png",
    "track.svg",
];

/// The result files of a run, in the order they are written (PDF output built in).
#[cfg(feature = "pdf")]
pub const RESULT_FILES: &[&str] = &[
    "timeseries.csv",
    "summary.json",
    "depth.png",
    "depth.svg",
    "depth.pdf",
    "pitch.png",
    "pitch.svg",
    "pitch.pdf",
    "fins.png",
    "fins.svg",
    "fins.pdf",
    "heading.png",
    "heading.svg",
    "heading.pdf",
    "track.png",
    "track.svg",
    "track.pdf",
];

/// Run a scenario with its recorder and metrics (`auvdive_sim::run::simulate`); returns the
/// series, metrics, report and wall time. Shows a progress bar on a terminal for runs longer
/// than 100,000 steps.
pub fn simulate(scenario: &Scenario) -> (TimeSeries, Metrics, RunReport, f64) {
    let bar = if scenario.settings.steps > 100_000 {
        indicatif::ProgressBar::new(scenario.settings.steps)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% simulated, ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let out = auvdive_sim::run::simulate(scenario, &mut |k| bar.set_position(k));
    bar.finish_and_clear();
    (out.series, out.metrics, out.report, out.wall_time_s)
}

/// Write the result files of a run into `dir` (already prepared).
pub fn write_results(
    dir: &Path,
    scenario: &Scenario,
    series: &TimeSeries,
    metrics: Metrics,
    report: &RunReport,
    wall: f64,
) -> Result<(), auvdive_sim::Error> {
    write_atomic(&dir.join("timeseries.csv"), &timeseries_csv(series))?;
    let summary = Summary::new(scenario, report, metrics, series.rows(), wall);
    write_atomic(&dir.join("summary.json"), &summary.to_json())?;
    figures::write_run_figures(dir, scenario, series, &report.outcome)
}

/// One line of the headline metrics.
pub fn metrics_line(m: &Metrics) -> String {
    let depth = match (m.rms_depth_error, m.max_depth_error) {
        (Some(rms), Some(max)) => format!(
            "rms depth error after {} s: {rms:.4} m, max {max:.4} m",
            m.transient
        ),
        _ => format!(
            "no depth-error metrics (the run ended before t = {} s)",
            m.transient
        ),
    };
    format!(
        "{depth}; max |theta| {:.2} deg; max |delta_s| {:.2} deg; fin saturated {:.1} % of the time",
        m.max_abs_theta.to_degrees(),
        m.max_abs_delta_s.to_degrees(),
        100.0 * m.saturation_fraction
    )
}

/// `auvdive run` (with `html`, also `report.html`); returns the exit code.
pub fn run(
    arg: Option<&str>,
    sets: &[String],
    out: Option<PathBuf>,
    force: bool,
    html: bool,
) -> Result<i32, auvdive_sim::Error> {
    let scenario = crate::load_scenario(arg, sets)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(scenario.name()));
    let mut files = RESULT_FILES.to_vec();
    if html {
        files.push(crate::report::REPORT_FILE);
    }
    // Held until the results are complete: another writer into `dir` would mix them.
    let lock = prepare_dir(&dir, &files, force)?;
    eprintln!(
        "running {} ({} s, h = {} s, Ts = {} s, {} on {})",
        scenario.name(),
        scenario.settings.t_final,
        scenario.settings.h,
        scenario.settings.ts,
        scenario.controller.kind(),
        scenario.vehicle.name
    );
    let (series, metrics, report, wall) = simulate(&scenario);
    write_results(&dir, &scenario, &series, metrics, &report, wall)?;
    crate::report::finish_results(&dir, lock, html)?;
    println!("outcome: {}", report.outcome.describe());
    if let Some((t, what)) = &report.events.infeasible {
        println!("{what} (t = {t:.2} s); summary.json says feasible: false");
    }
    println!("{}", metrics_line(&metrics));
    println!(
        "wrote {} ({} rows) in {:.3} s of simulation",
        dir.display(),
        series.rows(),
        wall
    );
    Ok(match report.outcome {
        Outcome::Completed => 0,
        _ => 3,
    })
}
