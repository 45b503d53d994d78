//! `auvdive sweep`, `auvdive merge` and `auvdive run --from-sweep`: Monte Carlo runs and
//! parameter sweeps (see docs/sweeps.md).

use auvdive_sim::output::{prepare_dir, write_atomic};
use auvdive_sim::sweep::aggregate::Aggregate;
use auvdive_sim::sweep::plan::Plan;
use auvdive_sim::sweep::row::{RunResult, run_line, runs_header};
use auvdive_sim::sweep::runner::run_sweep;
use auvdive_sim::sweep::sensitivity::Sensitivity;
use auvdive_sim::sweep::store::{self, RUNS_CSV, Shard};
use auvdive_sim::sweep::summary::{Timing, summarize, write_summary};
use auvdive_sim::sweep::{Keep, RunConfig};
use std::path::{Path, PathBuf};

pub(crate) mod plots;
use plots::write_plots;

/// `--keep-timeseries`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum KeepArg {
    /// Runs that diverged or left the envelope.
    Failed,
    /// Every run.
    All,
    /// None.
    None,
}

/// Options of `auvdive sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Sweep file (see docs/sweeps.md).
    pub sweep: PathBuf,
    /// Output directory [default: out/sweep-<name>/, or out/sweep-<name>/shard-I-of-N/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: the number of cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only the indices i with i % N == I.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Which runs keep their time series in DIR/runs/run-NNNNNN/.
    #[arg(long, value_enum, default_value_t = KeepArg::Failed)]
    pub keep_timeseries: KeepArg,
    /// Continue an interrupted sweep in DIR without redoing finished runs.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Overwrite existing results in DIR.
    #[arg(long)]
    pub force: bool,
    /// Stop after this many runs (the sweep stays resumable).
    #[arg(long)]
    pub max_runs: Option<u64>,
    /// Also write report.html when the sweep is complete: the interactive report of
    /// `auvdive report`.
    #[arg(long)]
    pub html: bool,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s)
}

fn report(agg: &Aggregate, sens: &Sensitivity) {
    let o = &agg.outcomes;
    println!(
        "outcomes: {} completed, {} diverged, {} envelope-violated, {} held, {} invalid; fraction bounded {:.4}",
        o.completed, o.diverged, o.envelope_violated, o.held, o.invalid, agg.fraction_bounded
    );
    if let Some(Some(s)) = agg.metrics.get("rms_depth_error") {
        println!(
            "rms depth error of completed runs: p5 {:.4} m, p50 {:.4} m, p95 {:.4} m (max {:.4} m)",
            s.p5, s.p50, s.p95, s.max
        );
    }
    if let Some(i) = agg.failed_runs.first() {
        println!("first failed run: {i} (replay: auvdive run --from-sweep DIR --run {i})");
    }
    if agg.infeasible_runs > 0 {
        println!(
            "infeasible: {} runs commanded a fin beyond +-90 deg (column feasible = false in runs.csv)",
            agg.infeasible_runs
        );
    }
    if agg.no_trim_runs > 0 {
        println!(
            "no trim: {} runs ask for steady flight their vehicle cannot give (column no_trim = true in runs.csv; the event says why)",
            agg.no_trim_runs
        );
    }
    crate::sensitivity::print_sensitivity(sens);
}

/// `auvdive sweep`; returns the exit code.
pub fn sweep(a: SweepArgs) -> Result<i32, auvdive_sim::Error> {
    let plan = Plan::load(&a.sweep)?;
    crate::print_notes(&plan.notes());
    let shard = a.shard.unwrap_or(Shard::ALL);
    let threads = threads(a.threads)?;
    let dir = a.out.unwrap_or_else(|| {
        let d = PathBuf::from("out").join(format!("sweep-{}", plan.name));
        if shard.count > 1 {
            d.join(format!("shard-{}-of-{}", shard.index, shard.count))
        } else {
            d
        }
    });
    // Holds the directory's lock until the command returns (summary and plots included).
    let mut prepared = store::prepare(&dir, &plan, shard, a.force, a.resume)?;
    let shard_total = shard.len(plan.total);
    eprintln!(
        "sweep {}: {} runs ({}{} per point) on base {}; shard {shard}: {} runs, {} done; {threads} threads -> {}",
        plan.name,
        plan.total,
        plan.axes
            .iter()
            .map(|x| format!("{} x ", x.len()))
            .collect::<String>(),
        plan.runs_per_point,
        plan.base.name(),
        shard_total,
        prepared.done,
        dir.display()
    );
    let bar = progress_bar(shard_total, prepared.done);
    let cfg = RunConfig {
        threads,
        shard,
        keep: match a.keep_timeseries {
            KeepArg::Failed => Keep::Failed,
            KeepArg::All => Keep::All,
            KeepArg::None => Keep::None,
        },
        max_runs: a.max_runs,
    };
    let stats = match run_sweep(&plan, &dir, &mut prepared, cfg, &mut |done, _| {
        bar.set_position(done)
    }) {
        Ok(s) => s,
        Err(e) => {
            bar.abandon();
            return Err(e);
        }
    };
    bar.finish_and_clear();
    let rate = stats.ran as f64 / stats.wall_time_s.max(1e-9);
    println!(
        "ran {} runs in {:.3} s: {:.1} runs/s on {threads} threads",
        stats.ran, stats.wall_time_s, rate
    );
    if !stats.complete() {
        println!(
            "stopped with {} of {} runs done; continue with --resume",
            stats.done, stats.shard_total
        );
        return Ok(0);
    }
    let (agg, sens) = summarize(&dir, &plan)?;
    let timing = Timing {
        wall_time_s: Some(stats.wall_time_s),
        runs_timed: Some(stats.ran),
        runs_per_second: Some(rate),
        threads: Some(threads),
        merged_shards: None,
    };
    write_summary(&dir, &plan, shard, &agg, timing, &sens)
        .and_then(|()| write_plots(&dir, &plan, &agg))
        .and_then(|()| crate::sensitivity::write_figures(&dir, &sens))?;
    crate::report::finish_results(&dir, prepared.lock, a.html)?;
    report(&agg, &sens);
    println!("wrote {}", dir.display());
    Ok(0)
}

/// `--threads`, by default the number of cores; 1 to 1024.
fn threads(threads: Option<usize>) -> Result<usize, auvdive_sim::Error> {
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 || threads > 1024 {
        return Err(auvdive_sim::Error::usage(format!(
            "--threads {threads}: must be in [1, 1024]"
        )));
    }
    Ok(threads)
}

/// The progress bar of a sweep's runs, starting at those already done.
fn progress_bar(total: u64, done: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {per_sec}, ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_position(done);
    bar
}

/// `auvdive merge`; returns the exit code.
pub fn merge(
    dirs: &[PathBuf],
    out: Option<PathBuf>,
    force: bool,
) -> Result<i32, auvdive_sim::Error> {
    let out = match out {
        Some(o) => o,
        None => match dirs
            .first()
            .and_then(|d| Plan::load(&d.join(store::SWEEP_FILE)).ok())
        {
            Some(p) => PathBuf::from("out").join(format!("sweep-{}", p.name)),
            None => PathBuf::from("out").join("sweep-merged"),
        },
    };
    // The lock on `out` is held until the merged set is complete (summary and plots included).
    let (plan, lock) = auvdive_sim::sweep::merge::merge(dirs, &out, force)?;
    let (agg, sens) = summarize(&out, &plan)?;
    let timing = Timing {
        wall_time_s: None,
        runs_timed: None,
        runs_per_second: None,
        threads: None,
        merged_shards: Some(dirs.len()),
    };
    write_summary(&out, &plan, Shard::ALL, &agg, timing, &sens)
        .and_then(|()| write_plots(&out, &plan, &agg))
        .and_then(|()| crate::sensitivity::write_figures(&out, &sens))
        .and_then(|()| lock.finish())?;
    report(&agg, &sens);
    println!("merged {} shards into {}", dirs.len(), out.display());
    Ok(0)
}

/// `auvdive run --from-sweep DIR --run I`: run `I` alone, with the time series, summary
/// and plots of `auvdive run`, plus `row.csv` (its runs.csv line, recomputed) and the run as
/// `scenario.toml` with `vehicle.toml` (to edit, `trim` or run again on their own).
pub fn replay(
    dir: &Path,
    index: u64,
    out: Option<PathBuf>,
    force: bool,
) -> Result<i32, auvdive_sim::Error> {
    let plan = Plan::load(&dir.join(store::SWEEP_FILE))?;
    if index >= plan.total {
        return Err(auvdive_sim::Error::usage(format!(
            "--run {index}: the sweep in {} has runs 0 to {}",
            dir.display(),
            plan.total - 1
        )));
    }
    let scenario = match plan.scenario(index) {
        Ok(s) => s,
        Err(e) => {
            // Not an error of this command: the sweep recorded the run as invalid.
            eprintln!("run {index} is invalid: {e}");
            return Ok(e.exit_code());
        }
    };
    let out = out.unwrap_or_else(|| dir.join("replay").join(format!("run-{index:06}")));
    let mut files = crate::run::RESULT_FILES.to_vec();
    files.extend([
        "row.csv",
        auvdive_sim::scenario::STANDALONE_SCENARIO,
        auvdive_sim::scenario::STANDALONE_VEHICLE,
    ]);
    // Held until the results are complete: another writer into `out` would mix them.
    let lock = prepare_dir(&out, &files, force)?;
    let (series, metrics, rep, wall) = crate::run::simulate(&scenario);
    let line = run_line(&plan, index, RunResult::Ran(&rep, &metrics));
    let row = format!("{}{line}", runs_header(&plan));
    crate::run::write_results(&out, &scenario, &series, metrics, &rep, wall)
        .and_then(|()| write_atomic(&out.join("row.csv"), row.as_bytes()))
        .and_then(|()| scenario.write_standalone(&out))
        .and_then(|()| lock.finish())?;
    // Its stored line, read line by line (runs.csv may be large).
    let prefix = format!("{index},");
    let stored = std::fs::File::open(dir.join(RUNS_CSV)).ok().and_then(|f| {
        use std::io::BufRead;
        std::io::BufReader::new(f)
            .lines()
            .skip(1)
            .map_while(Result::ok)
            .find(|l| l.starts_with(&prefix))
            .map(|l| format!("{l}\n"))
    });
    println!("run {index}: {}", rep.outcome.describe());
    match stored {
        Some(s) if s == line => println!("identical to its line in runs.csv"),
        Some(_) => {
            eprintln!("warning: differs from its line in runs.csv (another auvdive version?)")
        }
        None => {}
    }
    println!("wrote {}", out.display());
    Ok(match rep.outcome {
        auvdive_sim::executor::Outcome::Completed => 0,
        _ => 3,
    })
}
