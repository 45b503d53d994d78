//! What lanes gain on the paper scenario (issue #18, item 3), as ratios measured in one run:
//! the simulator's scalar `RunState` (guard, supervisor, envelope, no observer) against the
//! lane kernel with 1, 2, 4 and 8 lanes, on the same 8 runs of 20,000 steps, in interleaved
//! rounds. `cargo run --release -p auvdive-lanes --example bench [ROUNDS]`.

use auvdive_lanes::paper::PaperLanes;
use auvdive_sim::executor::{Observer, Row, RunState};
use auvdive_sim::scenario::Scenario;
use std::path::Path;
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
    let base = Scenario::load(&path).unwrap();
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
    let scenarios: Vec<Scenario> = depths
        .iter()
        .map(|&z| {
            let mut s = base.clone();
            s.initial.eta[2] = z;
            s
        })
        .collect();
    let steps = base.settings.steps;
    let names = [
        "scalar RunState",
        "lanes L=1",
        "lanes L=2",
        "lanes L=4",
        "lanes L=8",
    ];
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut check = vec![Vec::new(); names.len()];
    for _ in 0..rounds {
        for (i, t) in times.iter_mut().enumerate() {
            let start = Instant::now();
            check[i] = match i {
                0 => scalar(&scenarios),
                1 => lanes::<1>(&base, &scenarios, steps),
                2 => lanes::<2>(&base, &scenarios, steps),
                3 => lanes::<4>(&base, &scenarios, steps),
                _ => lanes::<8>(&base, &scenarios, steps),
            };
            t.push(start.elapsed().as_secs_f64());
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let total_steps = (MEMBERS as u64 * steps) as f64;
    let reference = median(&mut times[0].clone());
    println!(
        "{MEMBERS} paper runs of {steps} steps, {rounds} interleaved rounds, median (every final depth the same in all five: {})",
        check.iter().all(|c| *c == check[0])
    );
    for (name, t) in names.iter().zip(&mut times) {
        let m = median(t);
        println!(
            "  {name:<16} {:>8.1} ns per run-step   x{:.2} of scalar RunState",
            m / total_steps * 1e9,
            reference / m
        );
    }
}
