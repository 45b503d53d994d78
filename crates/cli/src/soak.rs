//! `auvdive soak`: many hours of simulated time on one scenario (the paper's by default),
//! reporting non-finite values, the range of the adaptive estimates and the process's memory
//! at 1 h and at the end. A benchmark: it prints figures and asserts nothing, except that a
//! non-finite value (exit 1) or a run that ends before its time (exit 3) is not a pass.

use auvdive_sim::controller::AnyController;
use auvdive_sim::executor::{self, Observer, Outcome, Row, RunReport, Violation};
use auvdive_sim::reference::DepthTrajectory;
use auvdive_sim::scenario::Scenario;
use clap::Args;
use std::io::IsTerminal;
use std::time::Instant;

/// Arguments of `auvdive soak`.
#[derive(Args, Debug)]
pub struct SoakArgs {
    /// Simulated hours.
    #[arg(long, default_value_t = 24.0)]
    hours: f64,
    /// Scenario file or built-in name.
    #[arg(long, default_value = "paper")]
    scenario: String,
}

/// Simulated time of the first memory reading [s].
const FIRST_READING_S: f64 = 3600.0;

/// Smallest and largest value seen.
#[derive(Debug, Clone, Copy)]
struct Range {
    min: f64,
    max: f64,
}

impl Range {
    const EMPTY: Self = Self {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };

    fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
    }
}

/// Names of the adaptive estimates, in the order of [`estimates`].
const ESTIMATES: [&str; 5] = ["c_hat_z", "c_hat_z2", "c_hat_b", "c_hat_q", "|W_hat|"];

/// The adaptive estimates of the paper's controller (None for other controllers).
fn estimates(c: &AnyController) -> Option<[f64; 5]> {
    match c {
        AnyController::NnBackstepping(c) => {
            let w = c.w_hat().iter().map(|w| w * w).sum::<f64>().sqrt();
            Some([c.c_hat_z(), c.c_hat_z2(), c.c_hat_b(), c.c_hat_q(), w])
        }
        _ => None,
    }
}

/// VmRSS of this process [kB], from /proc/self/status (None where there is no /proc).
fn vm_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

struct Soak {
    non_finite: u64,
    held: u64,
    ranges: [Range; 5],
    at_1h: Option<(f64, Option<u64>, Option<[f64; 5]>)>,
    last: Option<[f64; 5]>,
}

impl Observer for Soak {
    fn observe(&mut self, row: &Row<'_>) {
        // Every recorded value, and the reference values that have no column.
        let r = row.reference;
        let finite = row
            .values
            .iter()
            .chain(&[r.z_d[2], r.z_d[3], r.n_d])
            .all(|v| v.is_finite());
        if !finite {
            self.non_finite += 1;
        }
        if row.health.code() != 0.0 {
            self.held += 1;
        }
        let est = estimates(row.controller);
        if let Some(e) = est {
            for (r, v) in self.ranges.iter_mut().zip(e) {
                if v.is_finite() {
                    r.add(v);
                } else {
                    self.non_finite += 1;
                }
            }
        }
        self.last = est;
        if self.at_1h.is_none() && row.t >= FIRST_READING_S {
            self.at_1h = Some((row.t, vm_rss_kb(), est));
        }
    }
}

fn kb(v: Option<u64>) -> String {
    v.map_or_else(|| "n/a".to_owned(), |v| format!("{v} kB"))
}

fn values(e: Option<[f64; 5]>) -> String {
    e.map_or_else(
        || "n/a".to_owned(),
        |e| {
            ESTIMATES
                .iter()
                .zip(e)
                .map(|(n, v)| format!("{n} {v:.6e}"))
                .collect::<Vec<_>>()
                .join(", ")
        },
    )
}

/// `auvdive soak`; returns the exit code.
pub fn soak(args: SoakArgs) -> Result<i32, auvdive_sim::Error> {
    let mut scenario = crate::load_scenario(Some(&args.scenario), &[])?;
    let h = scenario.settings.h;
    let t_final = args.hours * 3600.0;
    let steps = (t_final / h).round();
    if !(args.hours.is_finite() && args.hours > 0.0 && (1.0..=1e10).contains(&steps)) {
        return Err(auvdive_sim::Error::usage(format!(
            "--hours {}: must be finite and > 0, and at most 1e10 steps of h = {h} s",
            args.hours
        )));
    }
    scenario.settings.t_final = t_final;
    scenario.settings.steps = steps as u64;
    // The paper's z_d = 5 + sin 0.3t + 2 cos 0.1t has period 20*pi s: extending t_final
    // keeps exciting the adaptation. Steps and ramps end constant.
    let reference = match &scenario.reference.depth {
        DepthTrajectory::Paper {} => "paper (periodic, 20*pi s)",
        DepthTrajectory::Sines { .. } => "sines (periodic)",
        DepthTrajectory::Constant { .. } => "constant",
        DepthTrajectory::Step { .. } => "step (constant after its step)",
        DepthTrajectory::Ramp { .. } => "ramp (constant after its end)",
    };
    println!(
        "soak: {} ({}), {} h simulated = {} steps of h = {h} s, controller {}, reference {reference}",
        scenario.name(),
        scenario.source,
        args.hours,
        scenario.settings.steps,
        scenario.controller.kind(),
    );
    let bar = progress_bar(scenario.settings.steps);
    let mut obs = Soak {
        non_finite: 0,
        held: 0,
        ranges: [Range::EMPTY; 5],
        at_1h: None,
        last: None,
    };
    let rss_start = vm_rss_kb();
    let start = Instant::now();
    let report = executor::run(&scenario, &mut obs, &mut |k| bar.set_position(k));
    let wall = start.elapsed().as_secs_f64();
    let rss_end = vm_rss_kb();
    bar.finish_and_clear();
    if matches!(
        report.outcome,
        Outcome::EnvelopeViolated {
            what: Violation::NonFinite { .. },
            ..
        }
    ) {
        obs.non_finite += 1;
    }
    print_report(&scenario, &report, &obs, wall, (rss_start, rss_end));
    Ok(if obs.non_finite > 0 {
        1
    } else if report.outcome != Outcome::Completed {
        3
    } else {
        0
    })
}

/// The progress of the simulated time (hidden when stderr is not a terminal).
fn progress_bar(steps: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(steps);
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {percent:>3}% of simulated time, {elapsed} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// The soak's findings: outcome, speed, non-finite values, held steps, the adaptive
/// estimates' ranges and the resident memory at start, 1 h and end.
fn print_report(
    scenario: &Scenario,
    report: &RunReport,
    obs: &Soak,
    wall: f64,
    (rss_start, rss_end): (Option<u64>, Option<u64>),
) {
    println!("outcome: {}", report.outcome.describe());
    println!(
        "simulated {:.1} s ({:.3} h) in {wall:.1} s wall ({:.0} steps/s)",
        report.t_end,
        report.t_end / 3600.0,
        report.steps as f64 / wall
    );
    println!("non-finite values: {}", obs.non_finite);
    println!("steps with a held command (health != ok): {}", obs.held);
    if obs.last.is_some() {
        println!("adaptive estimates over the run (min .. max):");
        for (n, r) in ESTIMATES.iter().zip(&obs.ranges) {
            println!("  {n:<9} {:+.6e} .. {:+.6e}", r.min, r.max);
        }
        println!("  at 1 h: {}", values(obs.at_1h.and_then(|(_, _, e)| e)));
        println!("  at end: {}", values(obs.last));
    } else {
        println!(
            "adaptive estimates: none ({} has none)",
            scenario.controller.kind()
        );
    }
    let rss_1h = obs.at_1h.and_then(|(_, r, _)| r);
    println!(
        "memory (VmRSS): start {}, at 1 h {}, at end {}{}",
        kb(rss_start),
        kb(rss_1h),
        kb(rss_end),
        match (rss_1h, rss_end) {
            (Some(a), Some(b)) => format!(" (1 h -> end: {:+} kB)", b as i64 - a as i64),
            _ => String::new(),
        }
    );
}
