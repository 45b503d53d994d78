//! Fuzzing the scenario parser on stable, under `cargo test` (proptest).
//!
//! - arbitrary bytes (raw bytes, TOML token soup, byte-level edits of real scenarios) →
//!   `Scenario::from_source` never panics;
//! - structured: every scenario in `scenarios/` and every built-in, parsed to a TOML tree,
//!   with random key paths set to hostile values (nan, ±inf, 0, negatives, huge, wrong types,
//!   empty strings, huge arrays), deleted, or joined by unknown keys → `from_source` never
//!   panics and returns Ok or an error naming the file; a scenario that validates also runs
//!   a few steps without panicking;
//! - round trip: every text that parses to `ScenarioFile` survives `toml::to_string` → parse
//!   unchanged.
//!
//! The sweep parser (`Plan::from_source`, then run 0's scenario) gets the byte-level and the
//! structured properties too; `SweepFile` has no `Serialize`, so it has no round trip.
//!
//! Case counts: `AUVDIVE_FUZZ_CASES` is the total number of parser inputs, split evenly
//! between the four properties (default 2,000). The long run: `AUVDIVE_FUZZ_CASES=1000000
//! cargo test -p auvdive-sim --release --test fuzz_parsers -- --nocapture`, which prints each
//! property's count and time.
//!
//! Memory: a mutated tree is capped at [`MAX_TREE_VALUES`] values per `Repeat` (a huge array
//! repeated 10,000 times was 10⁹ values, and a run reached 22.7 GB); the capped trees still
//! serialize past the parser's input limit, which refuses them before parsing.

use auvdive_sim::executor;
use auvdive_sim::metrics::MetricsAccumulator;
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::file::ScenarioFile;
use auvdive_sim::scenario::{BUILTIN_SCENARIOS, Scenario};
use auvdive_sim::sweep::Plan;
use auvdive_sim::toml_input::{MAX_INPUT_BYTES, TomlSource};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

/// The name every fuzzed source is reported under; errors must name it.
const SRC_NAME: &str = "fuzz-case.toml";

/// Total parser inputs across the two fuzz properties.
fn total_cases() -> u32 {
    std::env::var("AUVDIVE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2_000)
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        // Shrinking a hostile TOML tree can take long; the failing input is printed anyway.
        max_shrink_iters: 256,
        failure_persistence: None,
        ..Config::default()
    })
}

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// (name, text) of every input file under `scenarios/` and every built-in scenario, split
/// into scenarios and sweep files (those with a top-level `base`).
/// (name, text) of every scenario seed and every sweep seed.
type Seeds = (Vec<(String, String)>, Vec<(String, String)>);

fn all_seeds() -> &'static Seeds {
    static SEEDS: OnceLock<Seeds> = OnceLock::new();
    SEEDS.get_or_init(|| {
        fn walk(dir: &Path, out: &mut Vec<(String, String)>) {
            let mut entries: Vec<_> = std::fs::read_dir(dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.unwrap().path())
                .collect();
            entries.sort();
            for p in entries {
                if p.is_dir() {
                    walk(&p, out);
                } else if p.extension().is_some_and(|e| e == "toml") {
                    let text = std::fs::read_to_string(&p).unwrap();
                    out.push((p.display().to_string(), text));
                }
            }
        }
        let mut files = Vec::new();
        walk(&scenarios_dir(), &mut files);
        let (mut scenarios, sweeps): (Vec<_>, Vec<_>) = files.into_iter().partition(|(n, t)| {
            !t.parse::<toml::Table>()
                .unwrap_or_else(|e| panic!("{n}: {e}"))
                .contains_key("base")
        });
        assert!(
            scenarios.len() >= 5,
            "found {} scenario files",
            scenarios.len()
        );
        assert!(!sweeps.is_empty(), "found no sweep files");
        for (n, text) in BUILTIN_SCENARIOS {
            scenarios.push((format!("<built-in {n}>"), (*text).to_owned()));
        }
        (scenarios, sweeps)
    })
}

fn seeds() -> &'static [(String, String)] {
    &all_seeds().0
}

fn sweep_seeds() -> &'static [(String, String)] {
    &all_seeds().1
}

fn sweeps_dir() -> PathBuf {
    scenarios_dir().join("sweeps")
}

/// Parse and validate `text` with `parse`; a panic fails the property (catch_unwind only to
/// report the input), and so does an error that does not name the file. Returns the parsed
/// value if valid.
fn no_panic<T>(
    text: &str,
    parse: impl Fn(&TomlSource) -> auvdive_sim::Result<T>,
) -> Result<Option<T>, TestCaseError> {
    let src = TomlSource::new(SRC_NAME, text);
    match catch_unwind(AssertUnwindSafe(|| parse(&src))) {
        Ok(Ok(s)) => Ok(Some(s)),
        Ok(Err(e)) => {
            let msg = e.to_string();
            prop_assert!(
                msg.contains(SRC_NAME),
                "error does not name the file: {msg}\ninput:\n{text}"
            );
            Ok(None)
        }
        Err(_) => Err(TestCaseError::fail(format!(
            "the parser panicked on input:\n{text:?}"
        ))),
    }
}

fn parse_scenario(src: &TomlSource) -> auvdive_sim::Result<Scenario> {
    Scenario::from_source(src, &scenarios_dir())
}

/// A sweep plan and the scenario of its run 0 (expanding a run validates its values).
fn parse_sweep(src: &TomlSource) -> auvdive_sim::Result<Scenario> {
    Plan::from_source(src.clone(), &sweeps_dir())?.scenario(0)
}

/// A scenario that validated must also run: a few steps, no panic, and every recorded cell
/// and every metric of `summary.json` finite whatever the outcome (issue 14: the executor ends
/// a run with a named outcome before it would record a non-finite value; serde_json would
/// write a non-finite metric as a silent `null`).
fn run_a_little(mut s: Scenario, text: &str) -> Result<(), TestCaseError> {
    s.settings.steps = s.settings.steps.min(20);
    // So the depth-error metrics are computed over these few steps.
    s.settings.transient = 0.0;
    let r = catch_unwind(AssertUnwindSafe(|| {
        let mut obs = (
            TimeSeries::new(1, &s.diagnostic_names(&s.controller)),
            MetricsAccumulator::for_scenario(&s),
        );
        executor::run(&s, &mut obs, &mut |_| {});
        obs.0.finish();
        (obs.0, obs.1.metrics())
    }));
    prop_assert!(
        r.is_ok(),
        "a scenario that validated panicked when run:\n{text}"
    );
    let (series, m) = r.unwrap();
    let h = m.heading_step_info;
    let metrics = [
        ("transient", Some(m.transient)),
        ("rms_depth_error", m.rms_depth_error),
        ("max_depth_error", m.max_depth_error),
        ("max_abs_theta", Some(m.max_abs_theta)),
        ("saturation_fraction", Some(m.saturation_fraction)),
        ("control_effort", Some(m.control_effort)),
        ("delta_s_total_variation", Some(m.delta_s_total_variation)),
        ("max_abs_delta_s", Some(m.max_abs_delta_s)),
        ("max_abs_delta_s_cmd", Some(m.max_abs_delta_s_cmd)),
        ("settling_time", m.settling_time),
        ("rms_heading_error", m.rms_heading_error),
        ("max_heading_error", m.max_heading_error),
        ("iae_depth", m.iae_depth),
        ("ise_depth", m.ise_depth),
        ("itae_depth", m.itae_depth),
        ("iae_heading", m.iae_heading),
        ("ise_heading", m.ise_heading),
        ("itae_heading", m.itae_heading),
        ("step_info.RiseTime", m.step_info.and_then(|i| i.rise_time)),
        (
            "step_info.SettlingTime",
            m.step_info.and_then(|i| i.settling_time),
        ),
        (
            "step_info.SettlingMin",
            m.step_info.and_then(|i| i.settling_min),
        ),
        (
            "step_info.SettlingMax",
            m.step_info.and_then(|i| i.settling_max),
        ),
        ("step_info.Overshoot", m.step_info.map(|i| i.overshoot)),
        ("step_info.Undershoot", m.step_info.map(|i| i.undershoot)),
        ("step_info.Peak", m.step_info.map(|i| i.peak)),
        ("step_info.PeakTime", m.step_info.map(|i| i.peak_time)),
        (
            "step_info.SteadyStateValue",
            m.step_info.map(|i| i.steady_state_value),
        ),
        ("heading_step_info.RiseTime", h.and_then(|i| i.rise_time)),
        (
            "heading_step_info.SettlingTime",
            h.and_then(|i| i.settling_time),
        ),
        (
            "heading_step_info.SettlingMin",
            h.and_then(|i| i.settling_min),
        ),
        (
            "heading_step_info.SettlingMax",
            h.and_then(|i| i.settling_max),
        ),
        ("heading_step_info.Overshoot", h.map(|i| i.overshoot)),
        ("heading_step_info.Undershoot", h.map(|i| i.undershoot)),
        ("heading_step_info.Peak", h.map(|i| i.peak)),
        ("heading_step_info.PeakTime", h.map(|i| i.peak_time)),
        (
            "heading_step_info.SteadyStateValue",
            h.map(|i| i.steady_state_value),
        ),
        ("rms_speed_error", m.rms_speed_error),
        ("max_speed_error", m.max_speed_error),
    ];
    // A metric added to summary.json must be added here too. The speed metrics are left out of
    // it when no speed law runs.
    let fields = serde_json::to_value(m).map_or(0, |v| v.as_object().map_or(0, |o| o.len()));
    let left_out = if m.rms_speed_error.is_none() { 2 } else { 0 };
    prop_assert_eq!(
        fields + 16 + left_out,
        metrics.len(),
        "Metrics has fields this check skips"
    );
    let bad_metric = metrics
        .iter()
        .find(|(_, v)| v.is_some_and(|v| !v.is_finite()));
    prop_assert!(
        bad_metric.is_none(),
        "a non-finite metric {bad_metric:?}:\n{text}"
    );
    let bad = series.data.iter().position(|v| !v.is_finite());
    prop_assert!(
        bad.is_none(),
        "a non-finite value was recorded in column {:?}:\n{text}",
        bad.map(|i| &series.columns[i % series.columns.len()])
    );
    Ok(())
}

/// `text` parses to a `ScenarioFile` → serialize → parse gives the same file.
fn round_trip(text: &str) -> Result<bool, TestCaseError> {
    // The product never parses a text over the limit (`parse_toml` refuses it unread).
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Ok(false);
    }
    let Ok(f) = toml::from_str::<ScenarioFile>(text) else {
        return Ok(false);
    };
    let out = toml::to_string(&f);
    prop_assert!(out.is_ok(), "cannot serialize {f:?}: {:?}", out.err());
    let out = out.unwrap();
    let back = toml::from_str::<ScenarioFile>(&out);
    prop_assert!(
        back.is_ok(),
        "serialized file does not parse: {:?}\n{out}",
        back.err()
    );
    let back = back.unwrap();
    // NaN != NaN, so a file holding `nan` compares by its exact Debug text instead.
    prop_assert!(
        back == f || format!("{back:?}") == format!("{f:?}"),
        "round trip changed the file:\nbefore {f:?}\nafter  {back:?}\ntext:\n{out}"
    );
    Ok(true)
}

/// Words of the scenario schema and its values, for token soup and key/value mutations.
const WORDS: &[&str] = &[
    "name",
    "description",
    "seed",
    "vehicle",
    "builtin",
    "file",
    "plant",
    "diving",
    "surge",
    "heave",
    "kinematics",
    "stern_plane",
    "rudder",
    "limit_deg",
    "unlimited",
    "rate_limit_deg_s",
    "time_constant_s",
    "buoyancy_error_n",
    "initial",
    "z",
    "u",
    "theta_deg",
    "q_deg_s",
    "n_rpm",
    "controller",
    "kind",
    "gains",
    "mode",
    "bounding",
    "basis",
    "schedule",
    "t",
    "delta_s_deg",
    "rpm",
    "reference",
    "depth",
    "z0",
    "z1",
    "t_step",
    "z_end",
    "rate",
    "t_start",
    "offset",
    "terms",
    "amplitude",
    "omega",
    "phase",
    "psi_deg",
    "environment",
    "current_ned",
    "force_body",
    "moment_body",
    "pitch_disturbance",
    "gain",
    "timing",
    "t_final",
    "h",
    "ts",
    "integrator",
    "output",
    "every",
    "envelope",
    "max_pitch_deg",
    "min_z",
    "max_z",
    "max_depth_error",
    "max_speed",
    "max_rate_deg_s",
    "metrics",
    "transient",
    "kp_z",
    "k1",
    "gamma",
    "sigma",
    // sweep files
    "base",
    "runs",
    "grid",
    "dispersion",
    "key",
    "keys",
    "values",
    "linspace",
    "start",
    "stop",
    "n",
    "normal",
    "uniform",
    "mean",
    "std",
    "relative",
    "linked",
    "envelope_points",
    "horizontal_speed",
];

const VALUE_WORDS: &[&str] = &[
    "paper",
    "complete",
    "abs",
    "nn-backstepping",
    "depth-pid",
    "open-loop",
    "pvs-autopilot",
    "remus100",
    "remus100-fossen",
    "diving",
    "six-dof",
    "rk4",
    "euler",
    "peer-euler",
    "held",
    "dynamic",
    "full",
    "step",
    "constant",
    "ramp",
    "sines",
    "q-cos",
    "paper-69",
    "unique-34",
    "v",
    "v_dot",
    "v_unique",
    "b3",
    "../vehicles/remus100.toml",
    "../vehicles/remus100-fossen.toml",
    "no-such-vehicle.toml",
    "paper-sines-base.toml",
    "timing.t_final",
    "reference.depth.terms.0.amplitude",
    "vehicle_file.hydrodynamics.m_uu_ds",
    "initial.z",
    "/",
    ".",
    "",
];

const PUNCTUATION: &[&str] = &[
    "\n",
    " ",
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "{",
    "}",
    ",",
    ".",
    "\"",
    "'",
    "\"\"\"",
    "#",
    "nan",
    "+inf",
    "-inf",
    "inf",
    "0",
    "-1",
    "1e308",
    "-0.0",
    "0.01",
    "200.0",
    "true",
    "false",
    "1979-05-27T07:32:00Z",
    "0x1f",
    "1_000",
    "\\u0000",
    "\u{feff}",
    "\r\n",
];

fn token_soup() -> impl Strategy<Value = String> {
    let word = prop_oneof![
        prop::sample::select(WORDS),
        prop::sample::select(VALUE_WORDS),
        prop::sample::select(PUNCTUATION),
        prop::sample::select(PUNCTUATION),
    ];
    prop::collection::vec(word, 0..200).prop_map(|w| w.concat())
}

/// Byte-level edits of a real scenario: near-valid TOML reaches the validation code.
fn edited_seed(seeds: &'static [(String, String)]) -> impl Strategy<Value = String> {
    let edit = (any::<prop::sample::Index>(), 0u8..3, any::<u8>());
    (
        any::<prop::sample::Index>(),
        prop::collection::vec(edit, 1..8),
    )
        .prop_map(move |(seed, edits)| {
            let mut bytes = seeds[seed.index(seeds.len())].1.clone().into_bytes();
            for (at, op, b) in edits {
                let i = at.index(bytes.len() + 1);
                match op {
                    0 => bytes.insert(i, b),
                    1 if i < bytes.len() => {
                        bytes.remove(i);
                    }
                    _ if i < bytes.len() => bytes[i] = b,
                    _ => bytes.push(b),
                }
            }
            String::from_utf8_lossy(&bytes).into_owned()
        })
}

fn arbitrary_text(seeds: &'static [(String, String)]) -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..1024)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        token_soup(),
        edited_seed(seeds),
    ]
}

/// How long each property took and how many inputs it saw.
fn report(what: &str, inputs: u64, extra: &str, start: Instant) {
    eprintln!(
        "{what}: {inputs} parser inputs in {:.2} s, no panic{extra}",
        start.elapsed().as_secs_f64()
    );
}

/// `cases` arbitrary texts (raw bytes, token soup, edits of `seeds`) → `parse` never panics.
fn bytes_property(
    what: &str,
    seeds: &'static [(String, String)],
    parse: impl Fn(&TomlSource) -> auvdive_sim::Result<Scenario>,
) {
    let cases = total_cases().div_ceil(4);
    let start = Instant::now();
    let (n, ok) = (Cell::new(0u64), Cell::new(0u64));
    runner(cases)
        .run(&arbitrary_text(seeds), |text| {
            n.set(n.get() + 1);
            ok.set(ok.get() + u64::from(no_panic(&text, &parse)?.is_some()));
            Ok(())
        })
        .unwrap();
    let (n, ok) = (n.get(), ok.get());
    assert!(n >= u64::from(cases), "ran {n} of {cases} cases");
    report(what, n, &format!(" ({ok} validated)"), start);
}

#[test]
fn scenario_parser_arbitrary_bytes_never_panic() {
    bytes_property("scenario, arbitrary bytes", seeds(), parse_scenario);
}

#[test]
fn sweep_parser_arbitrary_bytes_never_panic() {
    bytes_property("sweep, arbitrary bytes", sweep_seeds(), parse_sweep);
}

/// One change to a TOML tree. `path` picks a child at each level (modulo its size).
#[derive(Debug, Clone)]
struct Mutation {
    path: Vec<prop::sample::Index>,
    op: Op,
}

#[derive(Debug, Clone)]
enum Op {
    /// Replace the value found.
    Set(toml::Value),
    /// Remove the key (or array element) found.
    Delete,
    /// Add a key to the table found (a schema word or an unknown key).
    Add(String, toml::Value),
    /// Grow the array found to `n` copies of its first element (huge arrays).
    Repeat(usize),
}

fn hostile_value() -> impl Strategy<Value = toml::Value> {
    use toml::Value as V;
    let leaf = prop_oneof![
        Just(V::Float(f64::NAN)),
        Just(V::Float(f64::INFINITY)),
        Just(V::Float(f64::NEG_INFINITY)),
        Just(V::Float(0.0)),
        Just(V::Float(-0.0)),
        Just(V::Float(-1.0)),
        Just(V::Float(1e308)),
        Just(V::Float(-1e308)),
        Just(V::Float(5e-324)),
        Just(V::Float(1e-12)),
        any::<f64>().prop_map(V::Float),
        (-1e4..1e4f64).prop_map(V::Float),
        Just(V::Integer(0)),
        Just(V::Integer(-1)),
        Just(V::Integer(i64::MAX)),
        Just(V::Integer(i64::MIN)),
        any::<i64>().prop_map(V::Integer),
        (0i64..100).prop_map(V::Integer),
        any::<bool>().prop_map(V::Boolean),
        Just(V::String(String::new())),
        prop::sample::select(VALUE_WORDS).prop_map(|s| V::String(s.to_owned())),
        "\\PC{0,24}".prop_map(V::String),
        Just(V::Datetime("1979-05-27T07:32:00Z".parse().unwrap())),
        Just(V::Array(Vec::new())),
        Just(V::Table(toml::Table::new())),
        prop_oneof![9 => Just(1_000usize), 1 => Just(100_000usize)]
            .prop_map(|n| V::Array(vec![V::Float(1.0); n])),
        (1usize..1_000).prop_map(|n| V::Array(vec![V::String("v".into()); n])),
    ];
    leaf.prop_recursive(2, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(toml::Value::Array),
            prop::collection::vec((prop::sample::select(WORDS), inner), 0..4).prop_map(|kv| {
                toml::Value::Table(kv.into_iter().map(|(k, v)| (k.to_owned(), v)).collect())
            }),
        ]
    })
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(WORDS).prop_map(str::to_owned),
        1 => "[a-z_]{1,12}",
        1 => Just(String::new()),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let op = prop_oneof![
        5 => hostile_value().prop_map(Op::Set),
        2 => Just(Op::Delete),
        2 => (key(), hostile_value()).prop_map(|(k, v)| Op::Add(k, v)),
        1 => prop_oneof![8 => 0usize..4, 2 => Just(1_000), 1 => Just(10_000)].prop_map(Op::Repeat),
    ];
    (
        prop::collection::vec(any::<prop::sample::Index>(), 0..4),
        op,
    )
        .prop_map(|(path, op)| Mutation { path, op })
}

/// Most TOML values a mutated tree may grow to by one `Repeat`: about 15 MB of text, beyond
/// the parser's 4 MiB input limit.
const MAX_TREE_VALUES: usize = 3_000_000;

/// Number of TOML values in `v` (itself included).
fn values_in(v: &toml::Value) -> usize {
    match v {
        toml::Value::Array(a) => 1 + a.iter().map(values_in).sum::<usize>(),
        toml::Value::Table(t) => 1 + t.values().map(values_in).sum::<usize>(),
        _ => 1,
    }
}

/// Apply `m` to `doc`: walk `m.path` down tables and arrays, then change what is there.
fn apply(doc: &mut toml::Value, m: &Mutation) {
    use toml::Value as V;
    let mut node = doc;
    for (depth, idx) in m.path.iter().enumerate() {
        let last = depth + 1 == m.path.len();
        // At the last step the op acts on the child of `node` (set/delete need the parent).
        if last {
            match (node, &m.op) {
                (V::Table(t), Op::Set(v)) if !t.is_empty() => {
                    let k = t.keys().nth(idx.index(t.len())).unwrap().clone();
                    t.insert(k, v.clone());
                }
                (V::Table(t), Op::Delete) if !t.is_empty() => {
                    let k = t.keys().nth(idx.index(t.len())).unwrap().clone();
                    t.remove(&k);
                }
                (V::Array(a), Op::Set(v)) if !a.is_empty() => {
                    let i = idx.index(a.len());
                    a[i] = v.clone();
                }
                (V::Array(a), Op::Delete) if !a.is_empty() => {
                    a.remove(idx.index(a.len()));
                }
                (V::Table(t), Op::Add(k, v)) => {
                    t.insert(k.clone(), v.clone());
                }
                (V::Array(a), Op::Repeat(n)) if !a.is_empty() => {
                    let first = a[0].clone();
                    // A 100,000-value array repeated 10,000 times is 10⁹ values (tens of GB
                    // before the parser sees a byte); capped, the tree still serializes past
                    // the parser's size limit, so that refusal is exercised.
                    let n = (*n).min(MAX_TREE_VALUES / values_in(&first).max(1));
                    a.resize(n.max(1), first);
                }
                (V::Array(a), Op::Add(_, v)) => a.push(v.clone()),
                _ => {}
            }
            return;
        }
        node = match node {
            V::Table(t) if !t.is_empty() => {
                let i = idx.index(t.len());
                t.iter_mut().nth(i).unwrap().1
            }
            V::Array(a) if !a.is_empty() => {
                let i = idx.index(a.len());
                &mut a[i]
            }
            _ => return,
        };
    }
    // An empty path acts on the root table.
    if let (V::Table(t), Op::Add(k, v)) = (node, &m.op) {
        t.insert(k.clone(), v.clone());
    }
}

/// `cases` mutated trees of `seeds` → `parse` never panics and its errors name the file; a
/// result that validates runs 20 steps; texts that deserialize as `ScenarioFile` round-trip
/// (`round_trips`: scenarios only; `SweepFile` has no `Serialize`).
fn structured_property(
    what: &str,
    seeds: &'static [(String, String)],
    parse: impl Fn(&TomlSource) -> auvdive_sim::Result<Scenario>,
    round_trips: bool,
) {
    let parsed: Vec<toml::Value> = seeds
        .iter()
        .map(|(n, t)| {
            toml::Value::Table(
                t.parse::<toml::Table>()
                    .unwrap_or_else(|e| panic!("{n}: {e}")),
            )
        })
        .collect();
    let cases = total_cases().div_ceil(4);
    let start = Instant::now();
    let [n, ok, file_ok, unserializable, oversized] = [(); 5].map(|_| Cell::new(0u64));
    let inc = |c: &Cell<u64>| c.set(c.get() + 1);
    let strategy = (
        any::<prop::sample::Index>(),
        prop::collection::vec(mutation(), 1..5),
    );
    runner(cases)
        .run(&strategy, |(seed, mutations)| {
            let mut doc = parsed[seed.index(parsed.len())].clone();
            for m in &mutations {
                apply(&mut doc, m);
            }
            // Some trees have no TOML text (e.g. a table inside an array after a value); those
            // are not parser inputs.
            let Ok(text) = toml::to_string(&doc) else {
                inc(&unserializable);
                return Ok(());
            };
            inc(&n);
            if text.len() as u64 > MAX_INPUT_BYTES {
                inc(&oversized);
            }
            if let Some(s) = no_panic(&text, &parse)? {
                inc(&ok);
                run_a_little(s, &text)?;
            }
            if round_trips && round_trip(&text)? {
                inc(&file_ok);
            }
            Ok(())
        })
        .unwrap();
    let [n, ok, file_ok, unserializable, oversized] =
        [n, ok, file_ok, unserializable, oversized].map(Cell::into_inner);
    assert!(
        n >= u64::from(cases) * 9 / 10,
        "only {n} of {cases} mutated trees were TOML"
    );
    // The mutations must leave some inputs valid, or the property tests only the rejections.
    assert!(
        cases < 100 || ok > 0,
        "no mutated input validated in {n} inputs"
    );
    report(
        what,
        n,
        &format!(
            " ({ok} validated and ran 20 steps; {file_ok} parsed as ScenarioFile and \
             round-tripped; {oversized} over the input limit; {unserializable} trees had no TOML text)"
        ),
        start,
    );
}

#[test]
fn scenario_parser_structured_mutations() {
    structured_property("scenario, structured", seeds(), parse_scenario, true);
}

#[test]
fn sweep_parser_structured_mutations() {
    structured_property("sweep, structured", sweep_seeds(), parse_sweep, false);
}

#[test]
fn every_scenario_round_trips() {
    for (name, text) in seeds() {
        let f: ScenarioFile =
            toml::from_str(text).unwrap_or_else(|e| panic!("{name} does not parse: {e}"));
        let out = toml::to_string(&f).unwrap_or_else(|e| panic!("{name}: {e}"));
        let back: ScenarioFile =
            toml::from_str(&out).unwrap_or_else(|e| panic!("{name} re-parse: {e}\n{out}"));
        assert_eq!(back, f, "{name}: round trip changed the file:\n{out}");
        // And the re-serialized text validates like the original.
        // A vehicle `file` is relative to the scenario's own directory.
        let dir = Path::new(name.as_str())
            .parent()
            .filter(|d| d.is_dir())
            .map_or_else(scenarios_dir, Path::to_path_buf);
        let src = TomlSource::new(name.as_str(), out);
        Scenario::from_source(&src, &dir)
            .unwrap_or_else(|e| panic!("{name}: re-serialized file rejected: {e}"));
    }
}

#[test]
fn non_utf8_and_empty_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    for (i, bytes) in [
        &b""[..],
        &b"\xff\xfe\x00name = \"x\""[..],
        &b"name = \"\xc3\x28\"\n"[..],
    ]
    .iter()
    .enumerate()
    {
        let p = dir.path().join(format!("bad-{i}.toml"));
        std::fs::write(&p, bytes).unwrap();
        let e = Scenario::load(&p)
            .expect_err("bad file accepted")
            .to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
    }
}
