//! `auvdive bench`: speed figures, single thread.

use auvdive_core::controllers::Measurement;
use auvdive_core::vehicles::Plant;
use auvdive_sim::executor::{self, Observer, Row};
use std::hint::black_box;
use std::time::Instant;

struct Discard;

impl Observer for Discard {
    fn observe(&mut self, row: &Row<'_>) {
        black_box(row.t);
    }
}

/// Time `f` over `n` calls, best of 5 batches; ns per call.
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

/// Run the benchmark; returns the exit code.
pub fn bench(arg: Option<&str>, repeat: u32) -> i32 {
    let scenario = match crate::load_scenario(arg) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return e.exit_code();
        }
    };
    let plant = &scenario.plant;
    let env = &scenario.environment;
    let mut x = scenario.initial;
    x.nu[0] = x.nu[0].max(1.0);
    let h = scenario.settings.h;
    let deriv = ns_per_call(200_000, |i| {
        let mut s = x;
        s.eta[2] += (i % 7) as f64 * 1e-3;
        black_box(plant.derivative(black_box(i as f64 * h), black_box(&s), env));
    });
    let rk4 = ns_per_call(100_000, |i| {
        black_box(scenario.settings.integrator.step(
            |t, s| plant.derivative(t, s, env),
            i as f64 * h,
            black_box(&x),
            h,
        ));
    });
    let mut controller = scenario.controller.clone();
    let mut diag = vec![0.0; controller.diagnostic_names().len()];
    let reference = scenario.reference.sample(0.0);
    let ctrl = ns_per_call(200_000, |i| {
        let m = Measurement {
            t: i as f64 * h,
            eta: x.eta,
            nu: x.nu,
        };
        black_box(controller.step(black_box(&m), &reference, scenario.settings.ts, &mut diag));
    });
    let mut rates = Vec::new();
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        let report = executor::run(&scenario, &mut Discard, &mut |_| {});
        rates.push(report.steps as f64 / start.elapsed().as_secs_f64());
    }
    rates.sort_by(f64::total_cmp);
    println!(
        "auvdive bench: scenario {} ({} steps, {:?}), single thread",
        scenario.name(),
        scenario.settings.steps,
        scenario.settings.integrator
    );
    println!("  plant derivative            {deriv:>10.1} ns");
    println!("  integrator step (plant)     {rk4:>10.1} ns");
    println!(
        "  controller step ({})  {ctrl:>10.1} ns",
        scenario.controller.kind()
    );
    println!(
        "  whole scenario              {:>10.0} steps/s median, {:.0} min, {:.0} max over {} runs",
        rates[rates.len() / 2],
        rates[0],
        rates[rates.len() - 1],
        rates.len()
    );
    0
}
