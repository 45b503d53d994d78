//! What lanes gain on the paper scenario (issue #18, item 3), as ratios measured in one run:
//! the simulator's scalar `RunState` (guard, supervisor, envelope, no observer, the sweep's
//! time table), the same law and plant called without them, and the lane kernel with 1, 2, 4
//! and 8 lanes, on the same 8 runs of 20,000 steps, in interleaved
//! rounds. `cargo run --release -p auvdive-lanes --example bench [ROUNDS [ONLY]]`, where
//! ONLY (0 to 5) times one configuration alone (for an instruction count under callgrind).

use auvdive_core::controllers::{AnyController, Controller, Measurement};
use auvdive_core::state::Actuators;
use auvdive_lanes::paper::{PaperLanes, members};
use auvdive_sim::executor::{Observer, Row, RunState, step_plant_tabulated};
use auvdive_sim::scenario::{Scenario, TimeTable};
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

struct Nothing;

impl Observer for Nothing {
    fn observe(&mut self, _: &Row<'_>) {}
    fn wants_values(&self) -> bool {
        false
    }
}

const MEMBERS: usize = 8;

/// The final depths' bits, run by run.
fn scalar(scenarios: &[Scenario]) -> Vec<u64> {
    let mut depths = Vec::new();
    for s in scenarios {
        let mut run = RunState::new(s, s.controller.clone());
        while run.visit(&mut Nothing) {
            run.advance();
        }
        depths.push(run.state().eta[2].to_bits());
    }
    depths
}

/// The scalar law and plant alone, as `RunState` calls them (the law's `step_checked`, then
/// the executor's plant step over the time table), without the guard, the supervisor, the
/// envelope and the event log around them.
fn kernel(scenarios: &[Scenario]) -> Vec<u64> {
    let mut depths = Vec::new();
    for s in scenarios {
        let AnyController::NnBackstepping(mut c) = s.controller.clone() else {
            panic!("the paper scenario's controller is nn-backstepping");
        };
        let (st, table) = (&s.settings, s.fitting_time_table());
        let (mut x, mut command) = (s.initial, Actuators::default());
        for k in 0..st.steps {
            let t = k as f64 * st.h;
            if k.is_multiple_of(st.control_every) {
                let m = Measurement::still_water(t, x.eta, x.nu);
                command = c.step_checked(&m, &s.reference_at(table, k), st.ts).command;
            }
            x = step_plant_tabulated(s, table, k, &x, &command, t);
        }
        depths.push(x.eta[2].to_bits());
    }
    depths
}

fn lanes<const L: usize>(base: &Scenario, scenarios: &[Scenario], steps: u64) -> Vec<u64> {
    let mut depths = Vec::new();
    for group in scenarios.chunks_exact(L) {
        let initial = core::array::from_fn(|l| group[l].initial);
        let mut run = PaperLanes::<L>::new(base, initial).unwrap();
        for _ in 0..steps {
            run.step().unwrap();
        }
        depths.extend((0..L).map(|l| run.state(l).eta[2].to_bits()));
    }
    depths
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .map_or(5, |a| a.parse().expect("ROUNDS: a whole number"));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.toml");
    let mut base = Scenario::load(&path).unwrap();
    // As a sweep runs them: the reference and Δq's time factor tabulated once for all runs.
    base.time_table = TimeTable::for_scenario(&base).map(Arc::new);
    let depths = [
        6.881489413238261,
        6.603533138648743,
        6.87615776127854,
        7.164188423945617,
        6.845463954121742,
        6.853892943795157,
        6.796598404207831,
        6.798747202102195,
    ];
    let scenarios = members(&base, &depths);
    let steps = base.settings.steps;
    let names = [
        "scalar RunState",
        "scalar kernel",
        "lanes L=1",
        "lanes L=2",
        "lanes L=4",
        "lanes L=8",
    ];
    let only: Option<usize> = std::env::args()
        .nth(2)
        .map(|a| a.parse().expect("ONLY: 0 to 5"));
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut check = vec![Vec::new(); names.len()];
    for _ in 0..rounds {
        for (i, t) in times.iter_mut().enumerate() {
            if only.is_some_and(|o| o != i) {
                continue;
            }
            let start = Instant::now();
            check[i] = match i {
                0 => scalar(&scenarios),
                1 => kernel(&scenarios),
                2 => lanes::<1>(&base, &scenarios, steps),
                3 => lanes::<2>(&base, &scenarios, steps),
                4 => lanes::<4>(&base, &scenarios, steps),
                _ => lanes::<8>(&base, &scenarios, steps),
            };
            t.push(start.elapsed().as_secs_f64());
        }
    }
    let median = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let total_steps = (MEMBERS as u64 * steps) as f64;
    if let Some(o) = only {
        let m = median(&times[o]);
        println!(
            "  {:<16} {:>8.1} ns per run-step",
            names[o],
            m / total_steps * 1e9
        );
        return;
    }
    assert!(
        check.iter().all(|c| *c == check[0]),
        "the six ways ended at different depths: {check:?}"
    );
    let reference = median(&times[0]);
    println!(
        "{MEMBERS} paper runs of {steps} steps, {rounds} interleaved rounds, median; \
         the same final depths, bit for bit, all six ways"
    );
    for (name, t) in names.iter().zip(&times) {
        let m = median(t);
        println!(
            "  {name:<16} {:>8.1} ns per run-step   x{:.2} of scalar RunState",
            m / total_steps * 1e9,
            reference / m
        );
    }
}
