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
