//! `auvdive bench`: speed figures, single thread. Prints; asserts nothing (speed is shown by
//! a benchmark, never by a timed test).

use auvdive_core::controllers::Measurement;
use auvdive_core::integrators::Integrator;
use auvdive_core::vehicles::Plant;
use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::{Scenario, Stepping};
use std::hint::black_box;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

struct Discard;

impl Observer for Discard {
    fn observe(&mut self, row: &Row<'_>) {
        black_box(row.t);
    }
}

/// Best of 5 batches of `n` calls of `f`: ns per call.
fn ns_per_call(n: u64, mut f: impl FnMut(u64)) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for i in 0..n {
            f(i);
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / n as f64);
    }
    best
}

/// Whole-scenario speed over `repeat` runs: (min, median, max) plant steps per second, and
/// the steps a run made (fewer than the scenario's when it stops early).
fn scenario_rate(s: &Scenario, repeat: u32) -> (f64, f64, f64, u64) {
    let mut steps = 0;
    let mut rates: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let start = Instant::now();
            let report = executor::run(s, &mut Discard, &mut |_| {});
            steps = report.steps;
            report.steps as f64 / start.elapsed().as_secs_f64()
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    (
        rates[0],
        rates[rates.len() / 2],
        rates[rates.len() - 1],
        steps,
    )
}

/// One run of `s`, nothing observed: what the instruction count covers (not inlined, so
/// callgrind can switch its count on and off at this function).
#[inline(never)]
fn whole_once(s: &Scenario) -> u64 {
    executor::run(s, &mut Discard, &mut |_| {}).steps
}

/// Instructions per plant step of one run of `arg` (`None`: the default scenario), counted
/// by callgrind in a child `bench --count-one-run` (which prints the steps it ran); or why
/// there is no figure.
fn instructions_per_step(arg: Option<&str>) -> Result<f64, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this binary: {e}"))?;
    // A directory of our own (creating it fails if the name is taken), so nobody else's file
    // or link is written through.
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let dir = std::env::temp_dir().join(format!("auvdive-bench-{}-{nanos}", std::process::id()));
    std::fs::create_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let out = dir.join("callgrind.out");
    let mut cmd = Command::new("valgrind");
    cmd.args([
        "--tool=callgrind",
        "--collect-atstart=no",
        "--toggle-collect=*bench::whole_once*",
    ])
    .arg(format!("--callgrind-out-file={}", out.display()))
    .arg(exe)
    .arg("bench");
    cmd.args(arg).arg("--count-one-run");
    let result = match cmd.stdin(Stdio::null()).output() {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err("valgrind is not installed".to_owned())
        }
        Err(e) => Err(format!("cannot start valgrind: {e}")),
        Ok(o) if !o.status.success() => Err(format!(
            "valgrind exited with {}: {}",
            o.status,
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .last()
                .unwrap_or("")
        )),
        Ok(o) => {
            let steps: Result<u64, String> = String::from_utf8_lossy(&o.stdout)
                .trim()
                .parse()
                .map_err(|_| "the counted run printed no step count".to_owned());
            match (callgrind_total(&out), steps) {
                (Ok(0), _) => Err("callgrind counted nothing (no symbol bench::whole_once: \
                                   a stripped binary?)"
                    .to_owned()),
                (Ok(_), Ok(0)) => Err("the counted run made no step".to_owned()),
                (Ok(total), Ok(steps)) => Ok(total as f64 / steps as f64),
                (Err(e), _) | (_, Err(e)) => Err(e),
            }
        }
    };
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// The instruction total of a callgrind output file.
fn callgrind_total(path: &Path) -> Result<u64, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    text.lines()
        .find_map(|l| {
            l.strip_prefix("summary:")
                .or_else(|| l.strip_prefix("totals:"))
        })
        .and_then(|v| v.trim().parse().ok())
        .ok_or_else(|| format!("{}: no instruction total", path.display()))
}

fn print_instructions(label: &str, arg: Option<&str>) {
    match instructions_per_step(arg) {
        Ok(n) => println!("  {label:<44} {n:>12.0} instructions per step (callgrind)"),
        Err(why) => println!("  {label:<44} instructions per step: no figure ({why})"),
    }
}

fn print_rate(label: &str, s: &Scenario, repeat: u32) {
    let (min, median, max, steps) = scenario_rate(s, repeat);
    println!(
        "  {label:<44} {median:>12.0} steps/s median ({min:.0} min, {max:.0} max, {repeat} runs of {steps} steps)"
    );
}

/// Run the benchmark; returns the exit code. `count_one_run`: only run the scenario once,
/// for [`instructions_per_step`]'s child under callgrind; `instructions`: count them.
pub fn bench(
    arg: Option<&str>,
    repeat: u32,
    count_one_run: bool,
    instructions: bool,
) -> Result<i32, auvdive_sim::Error> {
    let scenario = crate::load_scenario(arg, &[])?;
    if count_one_run {
        println!("{}", whole_once(&scenario));
        return Ok(0);
    }
    let plant = &scenario.plant;
    let env = &scenario.environment;
    let mut x = scenario.initial;
    x.nu[0] = x.nu[0].max(1.0);
    let h = scenario.settings.h;
    println!(
        "auvdive bench (single thread, release build recommended: cargo run --release -- bench)"
    );
    println!("scenario {} ({}):", scenario.name(), scenario.vehicle.name);
    let deriv = ns_per_call(200_000, |i| {
        let mut s = x;
        s.eta[2] += (i % 7) as f64 * 1e-3;
        black_box(plant.derivative(black_box(i as f64 * h), black_box(&s), env));
    });
    println!("  {:<44} {deriv:>12.1} ns", "plant derivative");
    let rk4 = ns_per_call(100_000, |i| {
        black_box(Integrator::Rk4.step(
            |t, s| plant.derivative(t, s, env),
            i as f64 * h,
            black_box(&x),
            h,
        ));
    });
    println!("  {:<44} {rk4:>12.1} ns", "RK4 step (4 derivatives)");
    let mut controller = scenario.controller.clone();
    let mut diag = vec![0.0; controller.diagnostic_names().len()];
    let reference = scenario.reference.sample(0.0);
    let ctrl = ns_per_call(200_000, |i| {
        let m = Measurement::still_water(i as f64 * h, x.eta, x.nu);
        black_box(controller.step(black_box(&m), &reference, scenario.settings.ts, &mut diag));
    });
    println!(
        "  {:<44} {ctrl:>12.1} ns",
        format!("controller step ({})", scenario.controller.kind())
    );
    print_rate("whole scenario", &scenario, repeat);
    if instructions {
        print_instructions("whole scenario", arg);
    }
    if arg.is_none() {
        // The peer-equivalent work of issue #3: PVS REMUS 100 with its depth and heading
        // autopilots, forward Euler at 0.02 s in the peer's order, 10,000 steps; and RK4.
        if let Some(Ok(pvs)) = Scenario::builtin("pvs-remus100-depth") {
            println!(
                "peer-equivalent work (PythonVehicleSimulator's bare loop: ~11,000 steps/s on these machines):"
            );
            print_rate("pvs-remus100-depth, peer Euler h = 0.02 s", &pvs, repeat);
            if instructions {
                print_instructions(
                    "pvs-remus100-depth, peer Euler h = 0.02 s",
                    Some("pvs-remus100-depth"),
                );
            }
            let mut rk = pvs.clone();
            rk.settings.stepping = Stepping::Integrate(Integrator::Rk4);
            rk.settings.h = 0.01;
            rk.settings.ts = 0.01;
            rk.settings.t_final = 0.01 * pvs.settings.steps as f64;
            print_rate("pvs-remus100-depth, RK4 h = 0.01 s", &rk, repeat);
        }
    }
    Ok(0)
}
