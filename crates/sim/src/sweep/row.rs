//! The lines of `runs.csv` and `depth_error.csv`: one run each, formatted with the shortest
//! round-trip text of every float, so a line is a pure function of the run.

use super::plan::Plan;
use crate::error::Error;
use crate::executor::RunReport;
use crate::metrics::Metrics;
use crate::observer::{Observer, Row};
use crate::outcome::{Outcome, Violation};
use crate::output::fmt_f64;

/// The metric columns of `runs.csv`, in order.
pub const METRIC_COLUMNS: [&str; 9] = [
    "rms_depth_error",
    "max_depth_error",
    "max_abs_theta",
    "saturation_fraction",
    "control_effort",
    "delta_s_total_variation",
    "max_abs_delta_s",
    "rms_heading_error",
    "max_heading_error",
];

/// The outcome columns of `runs.csv`, after the varied values.
pub const OUTCOME_COLUMNS: [&str; 4] = ["outcome", "detail", "event_t", "t_end"];

/// The last column of `runs.csv`: `true`, or `false` when a fin was commanded past ±90°
/// ([`crate::events::MAX_FEASIBLE_FIN`]); empty for an invalid run. Appended after the
/// metrics, so the columns before it keep their places.
pub const FEASIBLE_COLUMN: &str = "feasible";

/// The control metrics of `runs.csv`, appended after [`FEASIBLE_COLUMN`] so the columns
/// before them keep their places: the integral criteria of the depth and heading errors
/// after the transient (SI, rad) and, for a `step` depth reference, python-control's rise
/// time \[s\], settling time \[s\] and overshoot [%] (empty for other references).
pub const CONTROL_METRIC_COLUMNS: [&str; 9] = [
    "iae_depth",
    "ise_depth",
    "itae_depth",
    "iae_heading",
    "ise_heading",
    "itae_heading",
    "step_rise_time",
    "step_settling_time",
    "step_overshoot",
];

/// Appended after [`CONTROL_METRIC_COLUMNS`]: `true` when the run's vehicle has no steady flight
/// for its reference at its initial speed with its buoyancy error (the event of
/// [`crate::scenario::Scenario::no_trim_note`]: a fin or propeller limit, or a constant-thrust
/// vehicle that slows down), else `false`; empty for an invalid run. Such a run cannot hold the
/// reference whatever the controller: tables report it apart.
pub const NO_TRIM_COLUMN: &str = "no_trim";

/// The values of [`CONTROL_METRIC_COLUMNS`] (NaN, written empty, where a run has none).
pub fn control_metric_values(m: &Metrics) -> [f64; 9] {
    let step = m.step_info;
    [
        m.iae_depth.unwrap_or(f64::NAN),
        m.ise_depth.unwrap_or(f64::NAN),
        m.itae_depth.unwrap_or(f64::NAN),
        m.iae_heading.unwrap_or(f64::NAN),
        m.ise_heading.unwrap_or(f64::NAN),
        m.itae_heading.unwrap_or(f64::NAN),
        step.and_then(|i| i.rise_time).unwrap_or(f64::NAN),
        step.and_then(|i| i.settling_time).unwrap_or(f64::NAN),
        step.map_or(f64::NAN, |i| i.overshoot),
    ]
}

/// Outcome kind of a run whose drawn scenario failed validation.
pub const INVALID: &str = "invalid";

/// How a run ended, for its line.
#[derive(Debug)]
pub enum RunResult<'a> {
    /// It ran.
    Ran(&'a RunReport, &'a Metrics),
    /// Its scenario was rejected.
    Invalid(&'a Error),
}

/// The values of one metrics record, in [`METRIC_COLUMNS`] order.
pub fn metric_values(m: &Metrics) -> [f64; 9] {
    [
        // None (the run ended before the transient) is written as an empty cell.
        m.rms_depth_error.unwrap_or(f64::NAN),
        m.max_depth_error.unwrap_or(f64::NAN),
        m.max_abs_theta,
        m.saturation_fraction,
        m.control_effort,
        m.delta_s_total_variation,
        m.max_abs_delta_s,
        m.rms_heading_error.unwrap_or(f64::NAN),
        m.max_heading_error.unwrap_or(f64::NAN),
    ]
}

/// A CSV field, quoted when it must be (messages of invalid runs).
pub fn csv_field(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

fn push_f64(line: &mut String, v: f64, buf: &mut ryu::Buffer) {
    if v.is_finite() {
        line.push_str(fmt_f64(v, buf));
    }
}

/// The `runs.csv` header line (with its newline).
pub fn runs_header(plan: &Plan) -> String {
    let mut cols = vec!["run".to_owned()];
    cols.extend(plan.value_columns().into_iter().map(|c| csv_field(&c)));
    cols.extend(OUTCOME_COLUMNS.iter().map(|s| (*s).to_owned()));
    cols.extend(METRIC_COLUMNS.iter().map(|s| (*s).to_owned()));
    cols.push(FEASIBLE_COLUMN.to_owned());
    cols.extend(CONTROL_METRIC_COLUMNS.iter().map(|s| (*s).to_owned()));
    cols.push(NO_TRIM_COLUMN.to_owned());
    let mut s = cols.join(",");
    s.push('\n');
    s
}

/// Short name of what ended a run early.
pub fn detail(o: &Outcome) -> String {
    match o {
        Outcome::Completed => String::new(),
        Outcome::Diverged { variable, .. } => (*variable).to_owned(),
        Outcome::Held { health } => (*health).to_owned(),
        Outcome::EnvelopeViolated { what, .. } => match what {
            Violation::NonFinite { variable } => format!("non-finite-{variable}"),
            Violation::Surfaced { .. } => "surfaced".into(),
            Violation::PitchLimit { .. } => "pitch-limit".into(),
            Violation::DepthLimit { .. } => "depth-limit".into(),
        },
    }
}

/// Run `i`'s `runs.csv` line (with its newline).
pub fn run_line(plan: &Plan, i: u64, result: RunResult<'_>) -> String {
    let mut buf = ryu::Buffer::new();
    let mut line = i.to_string();
    for c in plan.value_cells(i) {
        line.push(',');
        line.push_str(&csv_field(&c));
    }
    match result {
        RunResult::Ran(report, metrics) => {
            line.push(',');
            line.push_str(report.outcome.kind());
            line.push(',');
            line.push_str(&detail(&report.outcome));
            line.push(',');
            match report.outcome {
                Outcome::Completed | Outcome::Held { .. } => {}
                Outcome::Diverged { t, .. } | Outcome::EnvelopeViolated { t, .. } => {
                    push_f64(&mut line, t, &mut buf)
                }
            }
            line.push(',');
            push_f64(&mut line, report.t_end, &mut buf);
            for v in metric_values(metrics) {
                line.push(',');
                push_f64(&mut line, v, &mut buf);
            }
            line.push(',');
            line.push_str(if report.events.feasible() {
                "true"
            } else {
                "false"
            });
            for v in control_metric_values(metrics) {
                line.push(',');
                push_f64(&mut line, v, &mut buf);
            }
            line.push(',');
            line.push_str(if report.events.no_trim {
                "true"
            } else {
                "false"
            });
        }
        RunResult::Invalid(e) => {
            line.push(',');
            line.push_str(INVALID);
            line.push(',');
            line.push_str(&csv_field(&super::plan::inner(e)));
            line.push_str(",,");
            for _ in METRIC_COLUMNS.iter().chain(&CONTROL_METRIC_COLUMNS) {
                line.push(',');
            }
            // `feasible` and `no_trim`.
            line.push_str(",,");
        }
    }
    line.push('\n');
    line
}

/// The `depth_error.csv` header: `run` and the envelope times.
pub fn errors_header(plan: &Plan) -> String {
    let mut buf = ryu::Buffer::new();
    let mut s = "run".to_owned();
    for t in &plan.envelope_times {
        s.push(',');
        push_f64(&mut s, *t, &mut buf);
    }
    s.push('\n');
    s
}

/// Run `i`'s `depth_error.csv` line: z − z_d at the envelope times (empty after the run ended).
pub fn errors_line(i: u64, samples: &[f64]) -> String {
    let mut buf = ryu::Buffer::new();
    let mut s = i.to_string();
    for v in samples {
        s.push(',');
        push_f64(&mut s, *v, &mut buf);
    }
    s.push('\n');
    s
}

/// Samples z − z_d at the envelope times (the first plant step at or past each, within h/2).
#[derive(Debug, Clone)]
pub struct ErrorSampler<'a> {
    times: &'a [f64],
    half_h: f64,
    next: usize,
    /// The samples; NaN where the run never got.
    pub values: Vec<f64>,
}

impl<'a> ErrorSampler<'a> {
    /// A sampler at `times` for a run with plant step `h`.
    pub fn new(times: &'a [f64], h: f64) -> Self {
        Self {
            times,
            half_h: 0.5 * h,
            next: 0,
            values: vec![f64::NAN; times.len()],
        }
    }
}

impl Observer for ErrorSampler<'_> {
    fn wants_values(&self) -> bool {
        false
    }

    fn observe(&mut self, row: &Row<'_>) {
        let e = row.state.eta[2] - row.reference.z_d[0];
        while self.next < self.times.len() && row.t >= self.times[self.next] - self.half_h {
            self.values[self.next] = e;
            self.next += 1;
        }
    }
}
