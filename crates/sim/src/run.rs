//! One run of a scenario with its recorder and metrics, and the `summary.json` that describes
//! it: one definition for `auvdive run`, the replay of a sweep's run and Python's `run`, so
//! each reports the same fields.

use crate::events::{Event, FaultOutcome};
use crate::executor::{self, Outcome, RunReport};
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::recorder::TimeSeries;
use crate::scenario::Scenario;
use serde::Serialize;
use std::time::Instant;

/// What a run gives: its recorded series, metrics, report and wall time.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The recorded rows (every `output.every`-th step and the last).
    pub series: TimeSeries,
    /// The metrics of `summary.json`.
    pub metrics: Metrics,
    /// How it ended, steps, events.
    pub report: RunReport,
    /// Wall time of the simulation \[s\].
    pub wall_time_s: f64,
}

/// Run `scenario` with its own controller, recorder and metrics; `progress` gets the step
/// index every 10,000 steps.
pub fn simulate(scenario: &Scenario, progress: &mut dyn FnMut(u64)) -> RunOutput {
    let names = scenario.diagnostic_names(&scenario.controller);
    let series = TimeSeries::new(scenario.settings.record_every, &names);
    let metrics = MetricsAccumulator::for_scenario(scenario);
    let mut observers = (series, metrics);
    let start = Instant::now();
    let report = executor::run(scenario, &mut observers, progress);
    let wall_time_s = start.elapsed().as_secs_f64();
    let (mut series, metrics) = observers;
    series.finish();
    RunOutput {
        series,
        metrics: metrics.metrics(),
        report,
        wall_time_s,
    }
}

/// `summary.json` of a run.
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
    /// Simulated time reached \[s\].
    pub simulated_time_s: f64,
    /// Plant steps taken.
    pub steps: u64,
    /// Rows in timeseries.csv.
    pub rows: usize,
    /// Wall time of the simulation \[s\].
    pub wall_time_s: f64,
    /// Fault starts/ends and controller fallbacks, with their times.
    pub events: &'a [Event],
    /// With faults: tolerated, degraded (which fallback, when) or aborted (why).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault_outcome: Option<FaultOutcome>,
    /// False when a fin was commanded past ±90° (an unlimited fin): the data are kept, but
    /// they are not a vehicle's.
    pub feasible: bool,
}

impl<'a> Summary<'a> {
    /// The summary of a run of `scenario`: its report, metrics, the rows it recorded and its
    /// wall time \[s\] (the parts of a [`RunOutput`]).
    pub fn new(
        scenario: &'a Scenario,
        report: &'a RunReport,
        metrics: Metrics,
        rows: usize,
        wall_time_s: f64,
    ) -> Self {
        Self {
            scenario: scenario.name(),
            source: &scenario.source,
            scenario_hash: scenario.hash(),
            seed: scenario.file.seed,
            auvdive_version: env!("CARGO_PKG_VERSION"),
            vehicle: &scenario.vehicle.name,
            controller: scenario.controller.name(),
            outcome: &report.outcome,
            outcome_description: report.outcome.describe(),
            metrics,
            simulated_time_s: report.t_end,
            steps: report.steps,
            rows,
            wall_time_s,
            events: &report.events.events,
            fault_outcome: (!scenario.faults.is_empty()).then(|| {
                report.events.classify(
                    &report.outcome,
                    metrics.max_depth_error,
                    scenario.file.metrics.tolerated_depth_error,
                )
            }),
            feasible: report.events.feasible(),
        }
    }

    /// As summary.json holds it: pretty JSON with a final newline.
    pub fn to_json(&self) -> Vec<u8> {
        let mut json = serde_json::to_vec_pretty(self).unwrap_or_default();
        json.push(b'\n');
        json
    }
}
