//! The lanes give every run the bits of its scalar run: the state at every step and every
//! command, against the simulator's own `RunState` on the paper scenario (eq. 43) from four
//! initial depths, for 2 and 4 lanes, with and without the sweep's time table.

use auvdive_lanes::paper::{PaperLanes, members};
use auvdive_sim::executor::{Observer, Row, RunState};
use auvdive_sim::scenario::{Scenario, TimeTable};
use std::path::Path;
use std::sync::Arc;

struct Nothing;

impl Observer for Nothing {
    fn observe(&mut self, _: &Row<'_>) {}
    fn wants_values(&self) -> bool {
        false
    }
}

fn paper() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.toml");
    Scenario::load(&path).unwrap()
}

fn bits(x: &auvdive_core::state::PlantState) -> Vec<u64> {
    let a = &x.actuators;
    x.eta
        .iter()
        .chain(x.nu.iter())
        .chain([a.delta_s, a.delta_r, a.n].iter())
        .map(|v| v.to_bits())
        .collect()
}

/// `steps` steps of L runs from `depths`, with the sweep's time table or without.
fn check<const L: usize>(depths: [f64; L], steps: u64, table: bool) {
    let mut base = paper();
    if table {
        base.time_table = TimeTable::for_scenario(&base).map(Arc::new);
        assert!(base.time_table.is_some());
    }
    let scenarios = members(&base, &depths);
    let mut runs: Vec<RunState<'_>> = scenarios
        .iter()
        .map(|s| RunState::new(s, s.controller.clone()))
        .collect();
    let initial = core::array::from_fn(|l| scenarios[l].initial);
    let mut lanes = PaperLanes::<L>::new(&base, initial).unwrap();
    for k in 0..steps {
        for (l, run) in runs.iter_mut().enumerate() {
            assert_eq!(
                bits(lanes.state(l)),
                bits(run.state()),
                "state, lane {l}, step {k}"
            );
            assert!(run.visit(&mut Nothing), "run {l} ended at step {k}");
        }
        lanes.step().unwrap();
        for (l, run) in runs.iter_mut().enumerate() {
            let (a, b) = (lanes.command(l), run.control().command());
            assert_eq!(
                [a.delta_s, a.delta_r, a.n].map(f64::to_bits),
                [b.delta_s, b.delta_r, b.n].map(f64::to_bits),
                "command, lane {l}, step {k}"
            );
            assert!(!lanes.held(l));
            run.advance();
        }
    }
}

#[test]
fn four_lanes_are_four_scalar_runs_bit_for_bit_with_the_sweeps_time_table() {
    check(
        [
            6.881489413238261,
            6.603533138648743,
            6.87615776127854,
            7.164188423945617,
        ],
        20_000,
        true,
    );
}

#[test]
fn two_lanes_are_two_scalar_runs_bit_for_bit_without_a_time_table() {
    check([7.0, 6.845463954121742], 5_000, false);
}

#[test]
fn a_six_dof_scenario_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-6dof-level.toml");
    let s = Scenario::load(&path).unwrap();
    let err = PaperLanes::<2>::new(&s, [s.initial; 2]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the lane prototype does not cover a six-dof plant"
    );
}
