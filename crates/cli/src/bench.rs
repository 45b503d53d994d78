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

/// Whole-scenario speed over `repeat` runs: (min, median, max) plant steps per second.
fn scenario_rate(s: &Scenario, repeat: u32) -> (f64, f64, f64) {
    let mut rates: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let start = Instant::now();
            let report = executor::run(s, &mut Discard, &mut |_| {});
            report.steps as f64 / start.elapsed().as_secs_f64()
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    (rates[0], rates[rates.len() / 2], rates[rates.len() - 1])
}

/// One run of `s`, nothing observed: what the instruction count covers (not inlined, so
/// callgrind can switch its count on and off at this function).
#[inline(never)]
fn whole_once(s: &Scenario) -> u64 {
    executor::run(s, &mut Discard, &mut |_| {}).steps
}

/// Instructions per plant step of one run of `arg` (`None`: the default scenario), counted
/// by callgrind in a child `bench --count-one-run`; or why there is no figure.
fn instructions_per_step(arg: Option<&str>, steps: u64) -> Result<f64, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this binary: {e}"))?;
    let out = std::env::temp_dir().join(format!("auvdive-bench-{}.callgrind", std::process::id()));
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
    let status = cmd.stdout(Stdio::null()).stderr(Stdio::null()).status();
    let total = match status {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err("valgrind is not installed".into());
        }
        Err(e) => return Err(format!("cannot start valgrind: {e}")),
        Ok(s) if !s.success() => Err(format!("valgrind exited with {s}")),
        Ok(_) => callgrind_total(&out),
    };
    let _ = std::fs::remove_file(&out);
    Ok(total? as f64 / steps.max(1) as f64)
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

fn print_instructions(label: &str, arg: Option<&str>, steps: u64) {
    match instructions_per_step(arg, steps) {
        Ok(n) => println!("  {label:<44} {n:>12.0} instructions per step (callgrind)"),
        Err(why) => println!("  {label:<44} instructions per step: no figure ({why})"),
    }
}

fn print_rate(label: &str, s: &Scenario, repeat: u32) {
    let (min, median, max) = scenario_rate(s, repeat);
    println!(
        "  {label:<44} {median:>12.0} steps/s median ({min:.0} min, {max:.0} max, {repeat} runs of {} steps)",
        s.settings.steps
    );
}

/// Run the benchmark; returns the exit code. `count_one_run`: only run the scenario once,
/// for [`instructions_per_step`]'s child under callgrind.
pub fn bench(
    arg: Option<&str>,
    repeat: u32,
    count_one_run: bool,
) -> Result<i32, auvdive_sim::Error> {
    let scenario = crate::load_scenario(arg, &[])?;
    if count_one_run {
        black_box(whole_once(&scenario));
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
    print_instructions("whole scenario", arg, scenario.settings.steps);
    if arg.is_none() {
        // The peer-equivalent work of issue #3: PVS REMUS 100 with its depth and heading
        // autopilots, forward Euler at 0.02 s in the peer's order, 10,000 steps; and RK4.
        if let Some(Ok(pvs)) = Scenario::builtin("pvs-remus100-depth") {
            println!(
                "peer-equivalent work (PythonVehicleSimulator's bare loop: ~11,000 steps/s on these machines):"
            );
            print_rate("pvs-remus100-depth, peer Euler h = 0.02 s", &pvs, repeat);
            print_instructions(
                "pvs-remus100-depth, peer Euler h = 0.02 s",
                Some("pvs-remus100-depth"),
                pvs.settings.steps,
            );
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
