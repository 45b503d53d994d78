//! Running a sweep: workers on a rayon pool take run indices in order, run them, and send
//! their lines to the calling thread, which writes them in run-index order through a reorder
//! buffer. Workers never run more than [`WINDOW_PER_THREAD`] runs per thread ahead of the
//! writer, so memory is flat in the number of runs.

use super::plan::Plan;
use super::row::{ErrorSampler, RunResult, errors_line, run_line};
use super::store::{ERRORS_CSV, Prepared, RUNS_CSV, Shard, append_line, run_dir};
use crate::error::{Error, Result};
use crate::executor::{Outcome, RunReport, run};
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::output::{timeseries_csv, write_atomic};
use crate::recorder::TimeSeries;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Condvar, Mutex, mpsc};
use std::time::Instant;

/// How far (in runs per thread) workers may run ahead of the writer.
pub const WINDOW_PER_THREAD: u64 = 64;

/// Which runs keep their time series in `DIR/runs/run-NNNNNN/timeseries.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Keep {
    /// None.
    None,
    /// Runs that did not complete (re-run with a recorder; runs are deterministic).
    #[default]
    Failed,
    /// Every run.
    All,
}

/// How to run a sweep.
#[derive(Debug, Clone, Copy)]
pub struct RunConfig {
    /// Worker threads.
    pub threads: usize,
    /// Which runs.
    pub shard: Shard,
    /// Which time series to keep.
    pub keep: Keep,
    /// Stop after this many runs (the sweep stays resumable).
    pub max_runs: Option<u64>,
}

/// What [`run_sweep`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Runs done in this call.
    pub ran: u64,
    /// Runs of the shard in runs.csv now.
    pub done: u64,
    /// Runs in the shard.
    pub shard_total: u64,
    /// Wall time of this call \[s\].
    pub wall_time_s: f64,
}

impl RunStats {
    /// Whether every run of the shard is in runs.csv.
    pub fn complete(&self) -> bool {
        self.done == self.shard_total
    }
}

/// One run and its lines.
#[derive(Debug)]
pub struct Executed {
    /// runs.csv line.
    pub run: String,
    /// depth_error.csv line.
    pub errors: String,
    /// Whether it did not complete.
    pub failed: bool,
}

/// Simulate scenario `s` with metrics, error sampling and (optionally) a recorder.
pub fn simulate(
    plan: &Plan,
    s: &crate::scenario::Scenario,
    record: bool,
) -> (RunReport, Metrics, Vec<f64>, Option<TimeSeries>) {
    let metrics = MetricsAccumulator::for_scenario(s);
    let sampler = ErrorSampler::new(&plan.envelope_times, s.settings.h);
    if record {
        let series = TimeSeries::new(s.settings.record_every, &s.diagnostic_names(&s.controller));
        let mut obs = ((metrics, sampler), series);
        let report = run(s, &mut obs, &mut |_| {});
        let ((m, e), mut series) = obs;
        series.finish();
        (report, m.metrics(), e.values, Some(series))
    } else {
        let mut obs = (metrics, sampler);
        let report = run(s, &mut obs, &mut |_| {});
        (report, obs.0.metrics(), obs.1.values, None)
    }
}

/// Run `i` of `plan`; kept time series go under `dir`.
pub fn execute(plan: &Plan, i: u64, keep: Keep, dir: &Path) -> Result<Executed> {
    let s = match plan.scenario(i) {
        Ok(s) => s,
        Err(e) => {
            return Ok(Executed {
                run: run_line(plan, i, RunResult::Invalid(&e)),
                errors: errors_line(i, &vec![f64::NAN; plan.envelope_times.len()]),
                failed: true,
            });
        }
    };
    let (report, metrics, errors, mut series) = simulate(plan, &s, keep == Keep::All);
    let failed = report.outcome != Outcome::Completed;
    if failed && keep == Keep::Failed {
        series = simulate(plan, &s, true).3;
    }
    if let Some(series) = series {
        let d = run_dir(dir, i);
        std::fs::create_dir_all(&d).map_err(|e| Error::io(&d, e))?;
        write_atomic(&d.join("timeseries.csv"), &timeseries_csv(&series))?;
    }
    Ok(Executed {
        run: run_line(plan, i, RunResult::Ran(&report, &metrics)),
        errors: errors_line(i, &errors),
        failed,
    })
}

/// The runs handed to workers: the next run to take, and how far ahead of the last run written
/// a worker may go (a bounded window, so memory stays flat however slow one run is).
struct Window {
    next: AtomicU64,
    written: Mutex<u64>,
    advanced: Condvar,
    aborted: AtomicBool,
    size: u64,
}

impl Window {
    fn new(first: u64, size: u64) -> Self {
        Self {
            next: AtomicU64::new(first),
            written: Mutex::new(first),
            advanced: Condvar::new(),
            aborted: AtomicBool::new(false),
            size,
        }
    }

    /// The next run below `end` once it is inside the window; `None` when none is left or
    /// the sweep was aborted.
    fn take(&self, end: u64) -> Option<u64> {
        let k = self.next.fetch_add(1, Ordering::Relaxed);
        if k >= end {
            return None;
        }
        let mut w = self.written.lock().unwrap_or_else(|p| p.into_inner());
        while k >= *w + self.size && !self.aborted.load(Ordering::Relaxed) {
            w = self.advanced.wait(w).unwrap_or_else(|p| p.into_inner());
        }
        drop(w);
        (!self.aborted.load(Ordering::Relaxed)).then_some(k)
    }

    /// Runs below `w` are written: the window moves on.
    fn written(&self, w: u64) {
        *self.written.lock().unwrap_or_else(|p| p.into_inner()) = w;
        self.advanced.notify_all();
    }

    /// Stop handing out runs and wake every waiting worker.
    fn abort(&self) {
        self.aborted.store(true, Ordering::Relaxed);
        self.advanced.notify_all();
    }
}

/// Append each executed run's lines to depth_error.csv and runs.csv (`files`, in that order:
/// resumption keeps the rows both files hold) in run order, as results come in in any order.
/// Returns the runs written so far.
fn write_in_order(
    rx: &mpsc::Receiver<(u64, Result<Executed>)>,
    span: std::ops::Range<u64>,
    window: &Window,
    files: [(&mut std::fs::File, &Path); 2],
    progress: &mut dyn FnMut(u64),
) -> Result<u64> {
    let [(errors, errors_p), (runs, runs_p)] = files;
    let mut pending: BTreeMap<u64, Executed> = BTreeMap::new();
    let mut w = span.start;
    while w < span.end {
        let Ok((k, r)) = rx.recv() else {
            return Err(Error::io(
                errors_p.parent().unwrap_or(errors_p),
                std::io::Error::other("a sweep worker stopped unexpectedly"),
            ));
        };
        pending.insert(k, r?);
        while let Some(x) = pending.remove(&w) {
            append_line(errors, errors_p, &x.errors)?;
            append_line(runs, runs_p, &x.run)?;
            w += 1;
            window.written(w);
            progress(w);
        }
    }
    Ok(w)
}

/// Run the shard's remaining runs into `dir` (prepared by [`super::store::prepare`]);
/// `progress(done, shard_total)` is called on the calling thread after each written run.
pub fn run_sweep(
    plan: &Plan,
    dir: &Path,
    prepared: &mut Prepared,
    cfg: RunConfig,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunStats> {
    let start = Instant::now();
    let shard_total = cfg.shard.len(plan.total);
    let first = prepared.done;
    let end = match cfg.max_runs {
        Some(m) => first.saturating_add(m).min(shard_total),
        None => shard_total,
    };
    let threads = cfg.threads.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::io(dir, std::io::Error::other(e.to_string())))?;
    let window = Window::new(first, WINDOW_PER_THREAD * threads as u64);
    let (tx, rx) = mpsc::channel::<(u64, Result<Executed>)>();
    let Prepared { runs, errors, .. } = prepared;
    let runs_p = dir.join(RUNS_CSV);
    let errors_p = dir.join(ERRORS_CSV);

    let result = pool.in_place_scope(|scope| {
        for _ in 0..threads {
            let (tx, window) = (tx.clone(), &window);
            scope.spawn(move |_| {
                while let Some(k) = window.take(end) {
                    let r = execute(plan, cfg.shard.run_index(k), cfg.keep, dir);
                    if tx.send((k, r)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let files = [
            (&mut *errors, errors_p.as_path()),
            (&mut *runs, runs_p.as_path()),
        ];
        write_in_order(&rx, first..end, &window, files, &mut |w| {
            progress(w, shard_total)
        })
        .inspect_err(|_| window.abort())
    });
    let done = result?;
    runs.sync_all().map_err(|e| Error::io(&runs_p, e))?;
    errors.sync_all().map_err(|e| Error::io(&errors_p, e))?;
    Ok(RunStats {
        ran: done - first,
        done,
        shard_total,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
