//! Zero heap allocations per controller step after construction, and a bounded number per
//! whole executor run (independent of its length).
//!
//! The counting allocator is `allocation_counter`'s `#[global_allocator]`, a wrapper of
//! `System` that counts per thread (so parallel tests and the harness do not pollute a
//! measurement); the workspace forbids `unsafe`, which writing our own `GlobalAlloc` needs.

use auvdive_core::controllers::Measurement;
use auvdive_sim::controller::{AnyController, ControllerKind};
use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::scenario::{BUILTIN_SCENARIOS, Scenario};
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

/// The scenario a controller kind without a built-in scenario is tried on, with its defaults.
const FALLBACK_BASE: &str = "paper-6dof-on-reference";

/// One scenario per controller kind: the first built-in scenario using it, else
/// [`FALLBACK_BASE`] with `[controller] kind = KIND` and default gains. The kinds are those of
/// the registry (`ControllerKind::ALL`, the one list of kinds), so a controller added later
/// is covered without editing this test — or fails here if its defaults do not validate.
fn one_scenario_per_controller() -> Vec<(&'static str, Scenario)> {
    let mut out: Vec<(&'static str, Scenario)> = Vec::new();
    for (name, _) in BUILTIN_SCENARIOS {
        let s = Scenario::builtin(name).unwrap().unwrap();
        let kind = s.controller.name();
        if !out.iter().any(|(k, _)| *k == kind) {
            out.push((kind, s));
        }
    }
    let (_, base) = BUILTIN_SCENARIOS
        .iter()
        .find(|(n, _)| *n == FALLBACK_BASE)
        .unwrap();
    for kind in ControllerKind::ALL.iter().map(|k| k.name()) {
        if out.iter().any(|(k, _)| *k == kind) {
            continue;
        }
        let mut doc: toml::Table = base.parse().unwrap();
        let mut c = toml::Table::new();
        c.insert("kind".into(), kind.into());
        doc.insert("controller".into(), c.into());
        let src = TomlSource::new(format!("<{FALLBACK_BASE} with {kind}>"), doc.to_string());
        let s = Scenario::from_source(&src, Path::new("."))
            .unwrap_or_else(|e| panic!("controller kind {kind} with its defaults: {e}"));
        assert_eq!(s.controller.name(), kind);
        out.push((kind, s));
    }
    out
}

#[test]
fn the_counting_allocator_is_active() {
    // Without this the zero counts below could pass vacuously.
    let info = allocation_counter::measure(|| {
        std::hint::black_box(vec![1.0f64; 16]);
    });
    assert_eq!(info.count_total, 1);
}

#[test]
fn controller_steps_do_not_allocate() {
    const STEPS: u64 = 10_000;
    for (kind, s) in one_scenario_per_controller() {
        // Construction (and the diagnostics buffer) may allocate; stepping may not.
        let mut c: AnyController = s.controller.clone();
        let mut diagnostics = vec![0.0; c.diagnostic_names().len()];
        let (mut x, h) = (s.initial, s.settings.h);
        let mut allocations = 0;
        let mut bad = 0;
        for k in 0..STEPS {
            let t = k as f64 * h;
            let r = s.reference.sample(t);
            let mut m = Measurement::still_water(t, x.eta, x.nu);
            // Every 997th frame a NaN in one field: the held-command path must not allocate
            // either.
            if k % 997 == 500 {
                m.nu[(k as usize / 997) % 6] = f64::NAN;
                bad += 1;
            }
            let mut command = Default::default();
            let info = allocation_counter::measure(|| {
                (command, _) = c.step(&m, &r, s.settings.ts, &mut diagnostics);
            });
            allocations += info.count_total;
            let next = executor::step_plant(&s, &x, &command, t);
            // Keep the plant inside sane values so the controller sees realistic input.
            if next.eta.iter().chain(next.nu.iter()).all(|v| v.is_finite()) {
                x = next;
            }
        }
        eprintln!(
            "{kind}: {allocations} allocations in {STEPS} controller steps ({bad} with a NaN input)"
        );
        assert_eq!(allocations, 0, "{kind}: controller steps allocated");
    }
}

/// An observer that allocates nothing: it keeps the depth range.
struct DepthRange {
    min: f64,
    max: f64,
}

impl Observer for DepthRange {
    fn observe(&mut self, row: &Row<'_>) {
        self.min = self.min.min(row.state.eta[2]);
        self.max = self.max.max(row.state.eta[2]);
    }
}

fn run_counting(s: &Scenario, steps: u64) -> (u64, u64) {
    let mut s = s.clone();
    s.settings.steps = steps;
    // Wide limits, so that open-loop runs are not ended by their envelope.
    let e = &mut s.settings.envelope;
    (e.min_z, e.max_z, e.max_depth_error) = (-1e9, 1e9, 1e9);
    (e.max_speed, e.max_rate) = (1e9, 1e9);
    let c = s.controller.clone();
    let mut obs = DepthRange {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };
    let mut report = None;
    let info = allocation_counter::measure(|| {
        report = Some(executor::run_with(&s, c, &mut obs, &mut |_| {}));
    });
    let report = report.unwrap();
    assert!(obs.min <= obs.max);
    (info.count_total, report.steps)
}

#[test]
fn executor_allocations_do_not_grow_with_the_run() {
    for (kind, s) in one_scenario_per_controller() {
        let (short, n_short) = run_counting(&s, 1_000);
        let (long, n_long) = run_counting(&s, 10_000);
        assert_eq!(
            (n_short, n_long),
            (1_000, 10_000),
            "{kind}: a run ended early, so the comparison would not cover 10,000 steps"
        );
        eprintln!(
            "{kind}: run_with allocates {short} times in 1,000 steps, {long} in 10,000 \
             ({:.4} per step after the first)",
            (long - short) as f64 / 9_000.0
        );
        assert_eq!(
            short, long,
            "{kind}: the executor's allocations grow with the number of steps"
        );
    }
}
