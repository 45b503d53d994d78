//! The lanes give every run the bits of its scalar run: the state at every step and every
//! command, against the simulator's own `RunState` on the paper scenario (eq. 43) from several
//! initial depths. The variants cover what the lanes implement themselves: the sweep's time
//! table or none, RK4 and Euler, a controller period of two plant steps, a fin limit that
//! saturates, the v̇ low-pass, a law that holds its command, and 2, 3 and 4 lanes.

use auvdive_lanes::paper::{PaperLanes, members};
use auvdive_sim::executor::{Observer, Row, RunState};
use auvdive_sim::scenario::{Override, Scenario, TimeTable};
use std::path::Path;
use std::sync::Arc;

struct Nothing;

impl Observer for Nothing {
    fn observe(&mut self, _: &Row<'_>) {}
    fn wants_values(&self) -> bool {
        false
    }
}

/// The paper scenario with `overrides` (`--set KEY=VALUE`).
fn paper(overrides: &[&str]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.toml");
    let set: Vec<Override> = overrides
        .iter()
        .map(|o| Override::parse(o).unwrap())
        .collect();
    Scenario::from_arg(path.to_str().unwrap(), &set).unwrap()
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

/// What [`check`] saw.
#[derive(Debug, Default)]
struct Seen {
    /// Steps compared, over all lanes.
    compared: u64,
    /// Controller steps at which a lane held its command.
    held: u64,
}

/// Up to `steps` steps of L runs of `base` from `depths`, with the sweep's time table or
/// without: every state, command and hold compared, each lane until its scalar run ends.
fn check<const L: usize>(mut base: Scenario, depths: [f64; L], steps: u64, table: bool) -> Seen {
    if table {
        base.time_table = TimeTable::for_scenario(&base).map(Arc::new);
        assert!(base.time_table.as_ref().is_some_and(|t| t.fits(&base)));
    }
    let scenarios = members(&base, &depths);
    let mut runs: Vec<RunState<'_>> = scenarios
        .iter()
        .map(|s| RunState::new(s, s.controller.clone()))
        .collect();
    let initial = core::array::from_fn(|l| scenarios[l].initial);
    let mut lanes = PaperLanes::<L>::new(&base, initial).unwrap();
    let mut live = [true; L];
    let mut seen = Seen::default();
    for k in 0..=steps {
        for (l, run) in runs.iter_mut().enumerate() {
            if live[l] {
                assert_eq!(
                    bits(lanes.state(l)),
                    bits(run.state()),
                    "state, lane {l}, step {k}"
                );
                seen.compared += 1;
                live[l] = k < steps && run.visit(&mut Nothing);
            }
        }
        if !live.contains(&true) {
            break;
        }
        lanes.step().unwrap();
        let controlled = k.is_multiple_of(base.settings.control_every);
        for (l, run) in runs.iter_mut().enumerate() {
            if !live[l] {
                continue;
            }
            let (a, b) = (lanes.command(l), run.control().command());
            assert_eq!(
                [a.delta_s, a.delta_r, a.n].map(f64::to_bits),
                [b.delta_s, b.delta_r, b.n].map(f64::to_bits),
                "command, lane {l}, step {k}"
            );
            let scalar_held = run.control().health() != auvdive_core::controllers::Health::Ok;
            assert_eq!(
                lanes.held(l),
                controlled && scalar_held,
                "hold, lane {l}, step {k}"
            );
            seen.held += u64::from(lanes.held(l));
            run.advance();
        }
    }
    seen
}

const DEPTHS: [f64; 4] = [
    6.881489413238261,
    6.603533138648743,
    6.87615776127854,
    7.164188423945617,
];

#[test]
fn four_lanes_are_four_scalar_runs_bit_for_bit_with_the_sweeps_time_table() {
    let seen = check(paper(&[]), DEPTHS, 20_000, true);
    assert_eq!(seen.compared, 4 * 20_001);
}

#[test]
fn two_lanes_are_two_scalar_runs_bit_for_bit_without_a_time_table() {
    let seen = check(paper(&[]), [7.0, 6.845463954121742], 5_000, false);
    assert_eq!(seen.compared, 2 * 5_001);
}

#[test]
fn euler_a_slower_controller_a_fin_limit_and_the_nu_dot_filter_keep_the_bits() {
    let base = paper(&[
        "timing.integrator=\"euler\"",
        "timing.ts=0.02",
        "controller.gains.fin_limit=0.2",
        "controller.gains.nu_dot_filter_tc=0.05",
    ]);
    assert_eq!(base.settings.control_every, 2);
    let seen = check(base, [DEPTHS[0], DEPTHS[1], DEPTHS[3]], 20_000, true);
    assert!(seen.compared > 3 * 1_000, "{seen:?}");
}

#[test]
fn a_law_that_holds_holds_on_its_lane_as_in_its_scalar_run() {
    // A weight gain so large that Ŵ overflows within a few steps: the law holds its command.
    let seen = check(
        paper(&["controller.gains.gamma_w=1e300"]),
        [DEPTHS[0], DEPTHS[2]],
        2_000,
        true,
    );
    assert!(seen.held > 0, "no lane held: {seen:?}");
}

#[test]
fn a_six_dof_scenario_and_fallbacks_are_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-6dof-level.toml");
    let s = Scenario::load(&path).unwrap();
    let err = PaperLanes::<2>::new(&s, [s.initial; 2]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the lane prototype does not cover a six-dof plant"
    );
    let s = paper(&["fallbacks.surface={ after_held = 1.0 }"]);
    let err = PaperLanes::<2>::new(&s, [s.initial; 2]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the lane prototype does not cover supervisor fallbacks"
    );
}
