//! Every committed scenario survives `to_texts` → `from_texts` (what an FMU carries and a
//! pickled Python scenario holds): the same file, the same vehicle, the same run.

use auvdive_sim::executor::run;
use auvdive_sim::metrics::MetricsAccumulator;
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

fn scenario_files() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut out = Vec::new();
    let mut dirs = vec![root];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() && !p.ends_with("sweeps") {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_scenario_reads_back_the_same_from_its_texts() {
    let files = scenario_files();
    assert!(files.len() > 30, "{} scenario files found", files.len());
    for path in files {
        let s = Scenario::load(&path).unwrap();
        let (text, vehicle) = s
            .to_texts()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let back = Scenario::from_texts(
            &TomlSource::new("s", text.as_str()),
            &TomlSource::new("v", vehicle.as_str()),
        )
        .unwrap();
        assert_eq!(back.file, s.file, "{}", path.display());
        assert_eq!(back.vehicle.file, s.vehicle.file, "{}", path.display());
    }
}

#[test]
fn a_scenario_from_its_texts_runs_the_same() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/faults/fin-stuck.toml");
    let s = Scenario::load(&path).unwrap();
    let (text, vehicle) = s.to_texts().unwrap();
    let back = Scenario::from_texts(
        &TomlSource::new("s", text.as_str()),
        &TomlSource::new("v", vehicle.as_str()),
    )
    .unwrap();
    let (mut a, mut b) = (
        MetricsAccumulator::for_scenario(&s),
        MetricsAccumulator::for_scenario(&back),
    );
    let (ra, rb) = (
        run(&s, &mut a, &mut |_| {}),
        run(&back, &mut b, &mut |_| {}),
    );
    assert_eq!(ra, rb);
    assert_eq!(format!("{:?}", a.metrics()), format!("{:?}", b.metrics()));
}

/// A sweep's run is set in the base's parsed value and read from it, not from its text
/// (`TomlSource::encoded`): both must give the same file and text, every committed scenario
/// included.
#[test]
fn every_scenario_reads_the_same_from_its_value_as_from_its_text() {
    use auvdive_sim::scenario::file::ScenarioFile;
    use auvdive_sim::toml_input::parse_toml;
    for path in scenario_files() {
        let s = Scenario::load(&path).unwrap();
        let value = toml::Table::try_from(&s.file).unwrap();
        let text = TomlSource::new("s", toml::to_string(&value).unwrap());
        let encoded = TomlSource::encoded("s", value);
        let from_text: ScenarioFile = parse_toml(&text).unwrap();
        let from_value: ScenarioFile = parse_toml(&encoded).unwrap();
        assert_eq!(from_value, from_text, "{}", path.display());
        assert_eq!(from_value, s.file, "{}", path.display());
        assert_eq!(encoded.text(), text.text(), "{}", path.display());
    }
}

/// A value that does not fit the schema is reported as its text would be, with its line.
#[test]
fn a_value_that_does_not_fit_gives_the_texts_error() {
    use auvdive_sim::scenario::file::ScenarioFile;
    use auvdive_sim::toml_input::parse_toml;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/faults/fin-stuck.toml");
    let s = Scenario::load(&path).unwrap();
    let mut value = toml::Table::try_from(&s.file).unwrap();
    value["timing"]["t_final"] = toml::Value::String("long".into());
    let text = TomlSource::new("s", toml::to_string(&value).unwrap());
    let encoded = TomlSource::encoded("s", value);
    let from_value = parse_toml::<ScenarioFile>(&encoded).unwrap_err();
    let from_text = parse_toml::<ScenarioFile>(&text).unwrap_err();
    assert_eq!(from_value.to_string(), from_text.to_string());
    assert!(from_value.to_string().starts_with("s:"), "{from_value}");
}

/// A run whose text would exceed the input limit is refused as that text is, even though it
/// is read from its value.
#[test]
fn a_value_whose_text_is_over_the_limit_is_refused_as_its_text() {
    use auvdive_sim::scenario::file::ScenarioFile;
    use auvdive_sim::toml_input::{MAX_INPUT_BYTES, parse_toml};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/faults/fin-stuck.toml");
    let s = Scenario::load(&path).unwrap();
    let mut value = toml::Table::try_from(&s.file).unwrap();
    value.insert(
        "description".into(),
        toml::Value::String("x".repeat(MAX_INPUT_BYTES as usize - 200)),
    );
    let text = TomlSource::new("s", toml::to_string(&value).unwrap());
    assert!(text.text().len() as u64 > MAX_INPUT_BYTES);
    let encoded = TomlSource::encoded("s", value);
    let from_value = parse_toml::<ScenarioFile>(&encoded).unwrap_err();
    let from_text = parse_toml::<ScenarioFile>(&text).unwrap_err();
    assert_eq!(from_value.to_string(), from_text.to_string());
    assert!(
        from_value.to_string().contains("input files are limited"),
        "{from_value}"
    );
}

/// The borrowed reader on its own (`parse_toml` would hide a refusal by reading the text).
#[test]
fn every_builtin_scenario_reads_from_its_borrowed_value_as_from_its_text() {
    use auvdive_sim::scenario::BUILTIN_SCENARIOS;
    use auvdive_sim::scenario::file::ScenarioFile;
    use auvdive_sim::toml_input::borrowed::Borrowed;
    use serde::Deserialize;
    for (name, text) in BUILTIN_SCENARIOS {
        let value: toml::Value = toml::from_str(text).unwrap();
        let from_value = ScenarioFile::deserialize(Borrowed(&value)).unwrap();
        let from_text: ScenarioFile = toml::from_str(text).unwrap();
        assert_eq!(from_value, from_text, "{name}");
    }
}

/// The bound on a value's text holds it, and stays near it (so no ordinary run is read from
/// its text only because the bound is loose).
#[test]
fn the_text_bound_holds_the_text() {
    use auvdive_sim::scenario::BUILTIN_SCENARIOS;
    use auvdive_sim::toml_input::borrowed::text_bound;
    for (name, text) in BUILTIN_SCENARIOS {
        let value: toml::Value = toml::from_str(text).unwrap();
        let written = toml::to_string(&value).unwrap();
        let b = text_bound(&value);
        assert!(b >= written.len(), "{name}: bound {b} < {}", written.len());
        assert!(
            b < 64 * written.len(),
            "{name}: bound {b} for {}",
            written.len()
        );
    }
    let mut v: toml::Value = toml::from_str(BUILTIN_SCENARIOS[0].1).unwrap();
    let t = v.as_table_mut().unwrap();
    t.insert(
        "description".into(),
        toml::Value::String("\u{1}\"\\é".repeat(50)),
    );
    t.insert(
        "extra".into(),
        toml::Value::Array(vec![
            toml::Value::Table(toml::Table::from_iter([(
                "a b".to_owned(),
                toml::Value::Float(-1.797_693_134_862_315_7e308),
            )])),
            toml::Value::Table(toml::Table::new()),
        ]),
    );
    let written = toml::to_string(&v).unwrap();
    assert!(text_bound(&v) >= written.len());
}

/// Core's `PitchDisturbance::None`, set in code, is written as no disturbance (a file says
/// none by leaving the table out; serde has no form for that variant).
#[test]
fn a_scenario_with_no_pitch_disturbance_set_in_code_writes_its_texts() {
    use auvdive_core::environment::PitchDisturbance;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.toml");
    let mut s = Scenario::load(&path).unwrap();
    s.file.environment.pitch_disturbance = PitchDisturbance::None;
    let (text, vehicle) = s.to_texts().unwrap();
    let back = Scenario::from_texts(
        &TomlSource::new("s", text.as_str()),
        &TomlSource::new("v", vehicle.as_str()),
    )
    .unwrap();
    assert_eq!(
        back.file.environment.pitch_disturbance,
        PitchDisturbance::None
    );
    assert_eq!(back.environment.pitch_disturbance, PitchDisturbance::None);
    assert!(!text.contains("pitch_disturbance"), "{text}");
}
