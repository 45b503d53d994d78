//! `auvdive`: simulate AUV depth control from scenario files.
//!
//! Exit codes: 0 completed, 3 diverged or envelope violated (results still written),
//! 2 bad input, 4 I/O error.

mod bench;
mod compare;
mod figures;
mod fmu;
mod report;
mod reproduce;
mod run;
mod sensitivity;
mod soak;
mod sweep;
mod trim;

use auvdive_sim::scenario::{BUILTIN_SCENARIOS, Override, Scenario};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(name = "auvdive", version, about = "Simulate AUVs and control their depth", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario (the built-in default when none is given) and write its results.
    Run {
        /// Scenario file, or the name of a built-in scenario (see `auvdive list`).
        scenario: Option<String>,
        /// Output directory [default: out/<scenario name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing results in the output directory.
        #[arg(long)]
        force: bool,
        /// Replay one run of the sweep in this directory (with --run) instead of a scenario
        /// [default output: DIR/replay/run-NNNNNN/].
        #[arg(
            long,
            value_name = "DIR",
            requires = "run",
            conflicts_with = "scenario"
        )]
        from_sweep: Option<PathBuf>,
        /// The run index to replay (with --from-sweep).
        #[arg(long, value_name = "I", requires = "from_sweep")]
        run: Option<u64>,
        /// Also write report.html: the interactive report of `auvdive report`.
        #[arg(long, conflicts_with = "from_sweep")]
        html: bool,
        /// Change one value of the scenario: a dotted key path as in sweeps and a TOML value
        /// (a bare word is a string), e.g. `--set controller.gains.k1=0.3`. Repeatable;
        /// validated like the file.
        #[arg(long = "set", value_name = "KEY=VALUE", conflicts_with = "from_sweep")]
        set: Vec<String>,
    },
    /// Write DIR/report.html: one self-contained interactive HTML page of the results in
    /// DIR: a run (time series, summary), a comparison (overlays, metrics table) or a sweep
    /// (outcome and RMS maps, histograms, outcome counts, summary).
    Report {
        /// A result directory of `auvdive run`, `auvdive compare` or `auvdive sweep`.
        dir: PathBuf,
    },
    /// Run a Monte Carlo or parameter sweep (see docs/sweeps.md).
    Sweep(sweep::SweepArgs),
    /// Merge sweep shard directories into the results of one unsharded sweep.
    Merge {
        /// Shard directories (each from `auvdive sweep --shard I/N`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory [default: out/sweep-<name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing results in the output directory.
        #[arg(long)]
        force: bool,
    },
    /// Run one scenario with several controllers: a metrics table and overlay plots.
    Compare {
        /// Scenario file or built-in name.
        scenario: String,
        /// Comma-separated controller kinds (see `auvdive list`); the scenario's own kind runs
        /// with the scenario's gains, the others with their defaults. `pvs-autopilot:none` /
        /// `pvs-autopilot:peer` choose the peer autopilot's depth reference form.
        #[arg(long)]
        controllers: String,
        /// Output directory [default: out/compare-<scenario name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing results in the output directory.
        #[arg(long)]
        force: bool,
        /// Also write report.html: the interactive report of `auvdive report`.
        #[arg(long)]
        html: bool,
        /// Change one value of the scenario: a dotted key path as in sweeps and a TOML value
        /// (a bare word is a string), e.g. `--set controller.gains.k1=0.3`. Repeatable;
        /// validated like the file.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Reproduce the paper: its scenario, Figures 3-6, the theorem's bounds, the same
    /// controller on the full 6-DOF REMUS, and the basis/derivative-mode comparison.
    Reproduce {
        /// Output directory [default: out/paper-reproduction/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing results in the output directory.
        #[arg(long)]
        force: bool,
        /// Also write report.html: Figures 3-6, the Lyapunov function and the 6-DOF runs in
        /// one interactive page (the view `auvdive report` gives of this directory).
        #[arg(long)]
        html: bool,
    },
    /// Validate scenario files without running them.
    Check {
        /// Scenario files (or built-in names).
        #[arg(required = true)]
        scenarios: Vec<String>,
        /// Change one value of the scenario: a dotted key path as in sweeps and a TOML value
        /// (a bare word is a string), e.g. `--set controller.gains.k1=0.3`. Repeatable;
        /// validated like the file.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// List the built-in vehicles, controllers and scenarios.
    List,
    /// Soak: many hours of simulated time; reports non-finite values, the adaptive
    /// estimates' range and memory at 1 h and at the end.
    Soak(soak::SoakArgs),
    /// Solve steady flight of a scenario's vehicle (6-DOF, vertical plane): pitch, heave,
    /// stern plane and rpm (or thrust); exit 3 when no trim exists within the fin limit.
    Trim {
        /// Scenario file or built-in name.
        scenario: String,
        #[command(flatten)]
        trim: TrimArgs,
    },
    /// Linearise a scenario's vehicle at its trim: A, B (12 states and pitch/heave/depth) and
    /// eigenvalues into linearization.json, A.csv, B.csv, A_longitudinal.csv, B_longitudinal.csv.
    Linearize {
        /// Scenario file or built-in name.
        scenario: String,
        #[command(flatten)]
        trim: TrimArgs,
        /// Output directory [default: out/linearize-<scenario name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite existing results in the output directory.
        #[arg(long)]
        force: bool,
    },
    /// Write an FMI 3.0 FMU of a scenario: its controller (co-simulation), its vehicle (model
    /// exchange and co-simulation) or the closed loop (co-simulation). See docs/fmi.md.
    Fmu {
        /// Scenario file or built-in name.
        scenario: String,
        /// What the FMU holds: controller, vehicle or closed-loop.
        #[arg(long, value_name = "KIND", default_value = "closed-loop")]
        what: String,
        /// The .fmu file to write [default: out/<scenario name>-<KIND>.fmu].
        #[arg(long, value_name = "FILE.fmu")]
        out: Option<PathBuf>,
        /// Overwrite an existing FMU file.
        #[arg(long)]
        force: bool,
        /// The FMU library of this build [default: libauvdive_fmi.so beside the auvdive
        /// executable; `cargo build --release` puts it there].
        #[arg(long, value_name = "PATH")]
        library: Option<PathBuf>,
        /// Change one value of the scenario before export (as for `run`). Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Measure the speed of the plant derivative, the RK4 step and a whole scenario.
    Bench {
        /// Scenario to time [default: the built-in default].
        scenario: Option<String>,
        /// Repetitions of the whole-scenario timing (at least 1: a median of none is no figure).
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
        repeat: u32,
        /// Skip the instruction count (one run under valgrind, about 50× slower than the run).
        #[arg(long)]
        no_instructions: bool,
        /// Run the scenario once and print its steps: what `bench` counts under callgrind.
        #[arg(long, hide = true)]
        count_one_run: bool,
    },
}

/// The steady flight `trim` and `linearize` solve for.
#[derive(clap::Args, Debug)]
struct TrimArgs {
    /// Speed through water U [m/s] [default: the scenario's initial u].
    #[arg(long, value_name = "U", allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Dive rate W = z_dot [m/s], positive down [default: 0].
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    dive_rate: Option<f64>,
    /// Buoyancy error B - W [N] [default: the scenario's vehicle.buoyancy_error_n].
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    buoyancy_error: Option<f64>,
}

impl TrimArgs {
    fn request(&self) -> auvdive_sim::analysis::trim::TrimRequest {
        auvdive_sim::analysis::trim::TrimRequest {
            speed: self.speed,
            dive_rate: self.dive_rate,
            buoyancy_error: self.buoyancy_error,
        }
    }
}

/// The scenario `auvdive run` uses when given none.
pub const DEFAULT_SCENARIO: &str = BUILTIN_SCENARIOS[0].0;

/// A scenario from a path, or a built-in name when no such file exists, with `sets`
/// (`--set KEY=VALUE`) applied. Its notes (deprecated keys) go to stderr.
pub fn load_scenario(arg: Option<&str>, sets: &[String]) -> Result<Scenario, auvdive_sim::Error> {
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let scenario = Scenario::from_arg(arg.unwrap_or(DEFAULT_SCENARIO), &overrides)?;
    print_notes(&scenario.notes);
    Ok(scenario)
}

/// What a file should say differently, once, on stderr.
pub fn print_notes(notes: &[String]) {
    for n in notes {
        eprintln!("note: {n}");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Every command returns its exit code (0, or 3 for a run that diverged) or the error that
    // stopped it; the error is printed here, once.
    let result = match cli.command {
        Command::Run {
            scenario,
            out,
            force,
            from_sweep,
            run,
            html,
            set,
        } => match (from_sweep, run) {
            (Some(dir), Some(i)) => sweep::replay(&dir, i, out, force),
            (None, None) => run::run(scenario.as_deref(), &set, out, force, html),
            // clap's `requires` between the two is not enforced both ways: say it here.
            _ => Err(auvdive_sim::Error::usage(
                "--run I and --from-sweep DIR go together (replay run I of DIR)",
            )),
        },
        Command::Report { dir } => report::report(&dir),
        Command::Sweep(args) => sweep::sweep(args),
        Command::Merge { dirs, out, force } => sweep::merge(&dirs, out, force),
        Command::Reproduce { out, force, html } => reproduce::reproduce(out, force, html),
        Command::Compare {
            scenario,
            controllers,
            out,
            force,
            html,
            set,
        } => compare::compare(&scenario, &set, &controllers, out, force, html),
        Command::Check { scenarios, set } => check(&scenarios, &set),
        Command::List => {
            list();
            Ok(0)
        }
        Command::Soak(args) => soak::soak(args),
        Command::Trim { scenario, trim } => trim::trim(&scenario, trim.request()),
        Command::Linearize {
            scenario,
            trim,
            out,
            force,
        } => trim::linearize(&scenario, trim.request(), out, force),
        Command::Bench {
            scenario,
            repeat,
            no_instructions,
            count_one_run,
        } => bench::bench(scenario.as_deref(), repeat, count_one_run, !no_instructions),
        Command::Fmu {
            scenario,
            what,
            out,
            force,
            library,
            set,
        } => fmu::fmu(&scenario, &what, &set, out, force, library),
    };
    let code = result.unwrap_or_else(|e| {
        eprintln!("error: {e}");
        e.exit_code()
    });
    ExitCode::from(code as u8)
}

/// Checks every file and reports each bad one (so its errors are printed here, not by `main`).
fn check(paths: &[String], sets: &[String]) -> Result<i32, auvdive_sim::Error> {
    let mut code = 0;
    for p in paths {
        match load_scenario(Some(p), sets) {
            Ok(s) => println!(
                "{p}: ok ({}, {} steps of {} s, controller {})",
                s.name(),
                s.settings.steps,
                s.settings.h,
                s.controller.kind()
            ),
            Err(e) => {
                eprintln!("error: {e}");
                code = code.max(e.exit_code());
            }
        }
    }
    Ok(code)
}

fn list() {
    println!("vehicles:");
    for (name, text) in auvdive_sim::vehicle::BUILTIN_VEHICLES {
        let desc = text
            .lines()
            .find_map(|l| l.strip_prefix("description = "))
            .unwrap_or("")
            .trim_matches('"');
        println!("  {name:<24} {desc}");
    }
    println!(
        "plants:\n  six-dof                  all six equations of motion\n  diving                   reduced diving model (paper eq. 2/40)"
    );
    println!("controllers:");
    for kind in auvdive_sim::controller::ControllerKind::ALL {
        println!("  {:<24} {}", kind.name(), kind.summary());
    }
    println!("scenarios (built in; `auvdive run NAME`):");
    for (name, text) in BUILTIN_SCENARIOS {
        let desc = text
            .lines()
            .find_map(|l| l.strip_prefix("description = "))
            .unwrap_or("")
            .trim_matches('"');
        let default = if *name == DEFAULT_SCENARIO {
            " [default]"
        } else {
            ""
        };
        println!("  {name:<24} {desc}{default}");
    }
}
