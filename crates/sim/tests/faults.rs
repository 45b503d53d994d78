//! Every fault kind has a scenario in `scenarios/faults/`, and each ends in exactly one
//! recorded outcome. The controller sees only the fault's effect: the input guard catches a
//! frozen or NaN depth sensor within 0.5 s, and raises no false alarm over an hour of nominal
//! running with sensor noise.

use auvdive_core::controllers::Health;
use auvdive_sim::executor::{self, Observer, Row};
use auvdive_sim::faults::FaultOutcome;
use auvdive_sim::metrics::MetricsAccumulator;
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/faults")
}

fn run(s: &Scenario) -> (FaultOutcome, Option<(f64, String)>) {
    let mut m = MetricsAccumulator::new(s.settings.transient, {
        use auvdive_core::vehicles::Plant;
        s.plant.actuators().stern_plane
    });
    let report = executor::run(s, &mut m, &mut |_| {});
    let o = report.events.classify(
        &report.outcome,
        m.metrics().max_depth_error,
        s.file.metrics.tolerated_depth_error,
    );
    (o, report.events.first_fallback.clone())
}

/// (file, expected outcome kind, fallback must engage within this long after the fault).
const EXPECTED: &[(&str, &str, Option<f64>)] = &[
    ("sensor-off", "degraded", Some(0.5)),
    ("sensor-stuck", "degraded", Some(0.5)),
    ("sensor-nan", "degraded", Some(0.5)),
    ("sensor-glitch", "tolerated", None),
    ("sensor-delayed", "tolerated", None),
    ("fin-stuck", "degraded", None),
    ("fin-jammed", "degraded", None),
    ("fin-slow", "degraded", None),
    ("fin-weak", "tolerated", None),
    ("propeller-loss", "degraded", None),
    ("current-step", "tolerated", None),
    ("buoyancy-step", "tolerated", None),
];

#[test]
fn every_fault_kind_has_a_scenario_with_one_outcome() {
    let mut files: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| {
            e.unwrap()
                .path()
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    files.sort();
    let mut expected: Vec<String> = EXPECTED.iter().map(|e| e.0.to_owned()).collect();
    expected.sort();
    assert_eq!(
        files, expected,
        "scenarios/faults/ and this table must list the same faults"
    );
    for (name, kind, detect_within) in EXPECTED {
        let s = Scenario::load(&dir().join(format!("{name}.toml"))).unwrap();
        assert_eq!(s.faults.len(), 1, "{name}");
        let t_fault = s.faults[0].t_start;
        let (outcome, fallback) = run(&s);
        let got = match &outcome {
            FaultOutcome::Tolerated => "tolerated",
            FaultOutcome::Degraded { .. } => "degraded",
            FaultOutcome::Aborted { .. } => "aborted",
        };
        assert_eq!(got, *kind, "{name}: {outcome:?}");
        if let Some(limit) = detect_within {
            let (t, what) = fallback.unwrap_or_else(|| panic!("{name}: no fallback engaged"));
            assert!(
                t >= t_fault && t - t_fault <= *limit,
                "{name}: detected at {t} s ({what}), fault at {t_fault} s"
            );
        }
    }
}

/// Counts frames the guard refused.
struct Alarms(u64);

impl Observer for Alarms {
    fn observe(&mut self, row: &Row<'_>) {
        if row.health != Health::Ok {
            self.0 += 1;
        }
    }
}

#[test]
fn no_false_alarm_over_an_hour_with_sensor_noise() {
    let text = std::fs::read_to_string(dir().join("sensor-glitch.toml")).unwrap();
    let start = text.find("[[faults]]").unwrap();
    let end = text.find("[timing]").unwrap();
    let nominal = format!("{}{}", &text[..start], &text[end..])
        .replace("t_final = 120.0", "t_final = 3600.0");
    let s = Scenario::from_source(&TomlSource::new("nominal.toml", nominal), &dir()).unwrap();
    assert!(s.faults.is_empty());
    let mut alarms = Alarms(0);
    let report = executor::run(&s, &mut alarms, &mut |_| {});
    assert_eq!(report.outcome, auvdive_sim::executor::Outcome::Completed);
    assert_eq!(report.steps, 360_000);
    assert_eq!(alarms.0, 0, "false alarms in an hour of nominal running");
}
