//! Every fault kind has a scenario in `scenarios/faults/`, and each ends in exactly one
//! recorded outcome. The controller sees only the fault's effect: the input guard catches a
//! frozen or NaN depth sensor within 0.5 s, and raises no false alarm over an hour of nominal
//! running with sensor noise.

use auvdive_core::controllers::Health;
use auvdive_sim::events::FaultOutcome;
use auvdive_sim::executor::{self, Observer, Row};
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

/// (file, expected outcome kind, fallback must engage within this long after the fault, and
/// its name must start with this).
type Detection = Option<(f64, &'static str)>;
const EXPECTED: &[(&str, &str, Detection)] = &[
    ("sensor-off", "degraded", Some((0.5, "hold-last-command"))),
    (
        "sensor-off-dead-reckoning",
        "degraded",
        Some((0.0, "depth-dead-reckoning")),
    ),
    (
        "sensor-off-surface",
        "aborted",
        Some((0.5, "hold-last-command")),
    ),
    ("sensor-stuck", "degraded", Some((0.5, "hold-last-command"))),
    (
        "sensor-stuck-dead-reckoning",
        "degraded",
        Some((0.5, "depth-dead-reckoning")),
    ),
    (
        "sensor-stuck-attitude",
        "degraded",
        Some((1.0, "hold-last-command (frozen attitude")),
    ),
    (
        "sensor-stuck-rates",
        "degraded",
        Some((1.0, "hold-last-command (frozen rates")),
    ),
    (
        "sensor-stuck-velocity",
        "degraded",
        Some((5.0, "hold-last-command (frozen velocity")),
    ),
    ("sensor-nan", "degraded", Some((0.5, "hold-last-command"))),
    ("sensor-glitch", "tolerated", None),
    ("sensor-delayed", "tolerated", None),
    ("fin-stuck", "degraded", None),
    ("fin-jammed", "degraded", None),
    ("fin-jammed-surface", "aborted", Some((2.5, "surface"))),
    ("fin-slow", "degraded", None),
    ("fin-weak", "tolerated", None),
    ("propeller-loss", "degraded", None),
    ("current-step", "tolerated", None),
    ("buoyancy-step", "tolerated", None),
    (
        "water-track-off",
        "degraded",
        Some((0.0, "u_r from the current estimate")),
    ),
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
        eprintln!("{name}: {outcome:?}, first fallback {fallback:?}");
        assert_eq!(got, *kind, "{name}: {outcome:?}");
        if let Some((limit, prefix)) = detect_within {
            let (t, what) = fallback.unwrap_or_else(|| panic!("{name}: no fallback engaged"));
            assert!(
                t >= t_fault && t - t_fault <= *limit + 1e-9,
                "{name}: detected at {t} s ({what}), fault at {t_fault} s"
            );
            assert!(what.starts_with(prefix), "{name}: fallback {what}");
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

/// The sensor tables of the hour-long nominal runs: noise on every channel; and noise-free
/// channels quantized and sampled at 10 Hz, so that attitude, rates and velocity repeat their
/// readings bitwise for 0.1 s and longer and only the consistency checks keep them from
/// being called frozen.
const NOMINAL_SENSORS: &[&str] = &[
    "[sensors]\ndepth = { noise_std = 0.005 }\nattitude = { noise_std = 0.0005 }\n\
     rates = { noise_std = 0.0005 }\nvelocity = { noise_std = 0.01 }\n",
    "[sensors]\ndepth = { noise_std = 0.005 }\n\
     attitude = { quantization = 0.001, rate_hz = 10.0 }\n\
     rates = { quantization = 0.001, rate_hz = 10.0 }\n\
     velocity = { quantization = 0.01, rate_hz = 10.0 }\n",
];

#[test]
fn no_false_alarm_over_an_hour_with_sensor_noise() {
    let text = std::fs::read_to_string(dir().join("sensor-glitch.toml")).unwrap();
    let start = text.find("[sensors]").unwrap();
    let end = text.find("[timing]").unwrap();
    for sensors in NOMINAL_SENSORS {
        // Every fallback armed, so a false engagement would show as an event.
        let nominal = format!(
            "{}{sensors}\n[fallbacks]\ndepth_dead_reckoning = {{}}\nsurface = {{}}\n\n{}",
            &text[..start],
            &text[end..]
        )
        .replace("t_final = 120.0", "t_final = 3600.0");
        let s = Scenario::from_source(&TomlSource::new("nominal.toml", nominal), &dir()).unwrap();
        assert!(s.faults.is_empty());
        assert!(s.fallbacks.surface.is_some() && s.fallbacks.depth_dead_reckoning.is_some());
        let mut alarms = Alarms(0);
        let report = executor::run(&s, &mut alarms, &mut |_| {});
        assert_eq!(report.outcome, auvdive_sim::executor::Outcome::Completed);
        assert_eq!(report.steps, 360_000);
        assert_eq!(
            alarms.0, 0,
            "false alarms in an hour of nominal running with\n{sensors}"
        );
        assert!(
            report.events.events.is_empty(),
            "{:?}\nwith\n{sensors}",
            report.events.events
        );
    }
}

/// The negative control of the hour above: the quantized 10 Hz channels do repeat themselves
/// for longer than `frozen_time`, so with the consistency margins near zero the guard calls
/// them frozen — it is the margins, not a lack of repeated readings, that keep it quiet.
#[test]
fn repeated_readings_do_occur_in_the_quantized_hour() {
    let text = std::fs::read_to_string(dir().join("sensor-glitch.toml")).unwrap();
    let start = text.find("[sensors]").unwrap();
    let end = text.find("[timing]").unwrap();
    let strict = format!(
        "{}{}\n[guard]\nfrozen_attitude_margin = 1e-9\nfrozen_rates_margin = 1e-9\n\
         frozen_velocity_margin = 1e-9\n\n{}",
        &text[..start],
        NOMINAL_SENSORS[1],
        &text[end..]
    )
    .replace("t_final = 120.0", "t_final = 600.0");
    let s = Scenario::from_source(&TomlSource::new("strict.toml", strict), &dir()).unwrap();
    let mut alarms = Alarms(0);
    executor::run(&s, &mut alarms, &mut |_| {});
    assert!(alarms.0 > 0, "no reading repeated for frozen_time");
}

/// Largest |z − z_d| [m] in [from, to) s.
struct WindowError {
    from: f64,
    to: f64,
    max: f64,
}

impl Observer for WindowError {
    fn observe(&mut self, row: &Row<'_>) {
        if row.t >= self.from && row.t < self.to {
            self.max = self
                .max
                .max((row.state.eta[2] - row.reference.z_d[0]).abs());
        }
    }
}

fn without_fallbacks(name: &str) -> Scenario {
    let text = std::fs::read_to_string(dir().join(format!("{name}.toml"))).unwrap();
    let start = text.find("[fallbacks]").unwrap();
    let end = text.find("[timing]").unwrap();
    let plain = format!("{}{}", &text[..start], &text[end..]);
    let s = Scenario::from_source(&TomlSource::new("plain.toml", plain), &dir()).unwrap();
    assert_eq!(s.fallbacks, Default::default());
    s
}

#[test]
fn dead_reckoning_keeps_tracking_through_a_lost_depth_sensor() {
    let name = "sensor-off-dead-reckoning";
    let with = Scenario::load(&dir().join(format!("{name}.toml"))).unwrap();
    let mut e_with = WindowError {
        from: 60.0,
        to: 90.0,
        max: 0.0,
    };
    let report = executor::run(&with, &mut e_with, &mut |_| {});
    assert_eq!(report.outcome, executor::Outcome::Completed);
    let what: Vec<(f64, &str)> = report
        .events
        .events
        .iter()
        .map(|e| (e.t, e.what.as_str()))
        .collect();
    let engaged = what
        .iter()
        .find(|(_, w)| w.starts_with("supervisor fallback engaged: depth-dead-reckoning"))
        .unwrap_or_else(|| panic!("{what:?}"));
    let ended = what
        .iter()
        .find(|(_, w)| w.starts_with("supervisor fallback ended: depth-dead-reckoning"))
        .unwrap_or_else(|| panic!("{what:?}"));
    assert_eq!((engaged.0, ended.0), (60.0, 90.0), "{what:?}");
    // The controller kept running: no held frame in the whole run.
    assert!(
        !what.iter().any(|(_, w)| w.contains("hold-last-command")),
        "{what:?}"
    );
    let mut e_without = WindowError {
        from: 60.0,
        to: 90.0,
        max: 0.0,
    };
    executor::run(&without_fallbacks(name), &mut e_without, &mut |_| {});
    eprintln!(
        "depth sensor lost 60-90 s: max |z - z_d| {:.3} m dead-reckoned, {:.3} m holding the last command",
        e_with.max, e_without.max
    );
    assert!(e_with.max < 0.5, "dead-reckoned error {} m", e_with.max);
    assert!(
        e_without.max > 2.0 * e_with.max,
        "holding: {} m, dead reckoning: {} m",
        e_without.max,
        e_with.max
    );
}

#[test]
fn surfacing_aborts_where_holding_would_go_on_forever() {
    let name = "sensor-off-surface";
    let s = Scenario::load(&dir().join(format!("{name}.toml"))).unwrap();
    let (outcome, _) = run(&s);
    let FaultOutcome::Aborted { reason } = &outcome else {
        panic!("{outcome:?}");
    };
    assert!(
        reason.starts_with("surface: the controller was held for 5.00 s (at t = 64.99 s)")
            && reason.contains("surfaced"),
        "{reason}"
    );
    // Without the fallback the vehicle holds its last fin angle to the end of the run.
    let (outcome, fallback) = run(&without_fallbacks(name));
    assert!(
        matches!(outcome, FaultOutcome::Degraded { .. }),
        "{outcome:?} {fallback:?}"
    );
}

#[test]
fn a_lost_water_track_is_an_event_and_its_return_another() {
    let s = Scenario::load(&dir().join("water-track-off.toml")).unwrap();
    let mut m = MetricsAccumulator::new(s.settings.transient, {
        use auvdive_core::vehicles::Plant;
        s.plant.actuators().stern_plane
    });
    let report = executor::run(&s, &mut m, &mut |_| {});
    assert_eq!(report.outcome, executor::Outcome::Completed);
    let at = |what: &str| {
        report
            .events
            .events
            .iter()
            .find(|e| e.what == what)
            .map(|e| e.t)
    };
    assert_eq!(
        at("water-track lost: u_r from the current estimate"),
        Some(60.0),
        "{:?}",
        report.events.events
    );
    assert_eq!(at("water-track recovered: u_r measured"), Some(80.0));
    // The frame is not refused: the controller never held its command.
    assert!(
        !report
            .events
            .events
            .iter()
            .any(|e| e.what.contains("hold-last-command")),
        "{:?}",
        report.events.events
    );
}
