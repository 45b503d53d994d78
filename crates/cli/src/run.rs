//! `auvdive run`: one scenario, its time series, summary and plots.

use crate::figures;
use auvdive_sim::executor::{self, Outcome, RunReport};
use auvdive_sim::metrics::{Metrics, MetricsAccumulator};
use auvdive_sim::output::{prepare_dir, timeseries_csv, write_atomic};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// `summary.json`.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Scenario file (or built-in name).
    pub source: &'a str,
    /// SHA-256 of the scenario and vehicle texts.
    pub scenario_hash: &'a str,
    /// Master seed.
    pub seed: u64,
    /// auvdive version.
    pub auvdive_version: &'static str,
    /// Vehicle name.
    pub vehicle: &'a str,
    /// Controller kind.
    pub controller: &'static str,
    /// How the run ended.
    pub outcome: &'a Outcome,
    /// One sentence on the outcome.
    pub outcome_description: String,
    /// Metrics.
    pub metrics: Metrics,
    /// Simulated time reached [s].
    pub simulated_time_s: f64,
    /// Plant steps taken.
    pub steps: u64,
    /// Rows in timeseries.csv.
    pub rows: usize,
    /// Wall time of the simulation [s].
    pub wall_time_s: f64,
    /// Fault starts/ends and controller fallbacks, with their times.
    pub events: &'a [auvdive_sim::events::Event],
    /// With faults: tolerated, degraded (which fallback, when) or aborted (why).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault_outcome: Option<auvdive_sim::events::FaultOutcome>,
    /// False when a fin was commanded past ±90° (an unlimited fin): the data are kept, but
    /// they are not a vehicle's.
    pub feasible: bool,
}

/// Run a scenario with its recorder and metrics; returns the series, metrics, report and wall
/// time. Shows a progress bar on a terminal for runs longer than 100,000 steps.
pub fn simulate(scenario: &Scenario) -> (TimeSeries, Metrics, RunReport, f64) {
    let names = scenario.diagnostic_names(&scenario.controller);
    let series = TimeSeries::new(scenario.settings.record_every, &names);
    let metrics = MetricsAccumulator::for_scenario(scenario);
    let mut observers = (series, metrics);
    let bar = if scenario.settings.steps > 100_000 {
        indicatif::ProgressBar::new(scenario.settings.steps)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% simulated, ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    let report = executor::run(scenario, &mut observers, &mut |k| bar.set_position(k));
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let (mut series, metrics) = observers;
    series.finish();
    (series, metrics.metrics(), report, wall)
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
    let summary = Summary {
        scenario: scenario.name(),
        source: &scenario.source,
        scenario_hash: &scenario.hash,
        seed: scenario.file.seed,
        auvdive_version: env!("CARGO_PKG_VERSION"),
        vehicle: &scenario.vehicle.name,
        controller: scenario.controller.name(),
        outcome: &report.outcome,
        outcome_description: report.outcome.describe(),
        metrics,
        simulated_time_s: report.t_end,
        steps: report.steps,
        rows: series.rows(),
        wall_time_s: wall,
        events: &report.events.events,
        fault_outcome: (!scenario.faults.is_empty()).then(|| {
            report.events.classify(
                &report.outcome,
                metrics.max_depth_error,
                scenario.file.metrics.tolerated_depth_error,
            )
        }),
        feasible: report.events.feasible(),
    };
    let mut json = serde_json::to_vec_pretty(&summary).unwrap_or_default();
    json.push(b'\n');
    write_atomic(&dir.join("summary.json"), &json)?;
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
