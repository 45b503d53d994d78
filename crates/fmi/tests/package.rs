//! The FMU file itself: its entries, its determinism, and the scenarios each kind refuses.
//! (The FMUs' behaviour is tested through FMPy: tests/test_fmpy.py.)

use auvdive_fmi::package::{parse_token, token, write_fmu};
use auvdive_fmi::variables::{Causality, FmuKind, Slot, variables};
use auvdive_sim::scenario::Scenario;
use std::collections::HashSet;
use std::path::Path;

fn scenario(path: &str) -> Scenario {
    Scenario::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(path),
    )
    .unwrap()
}

fn entries(fmu: &Path) -> Vec<String> {
    let bytes = std::fs::read(fmu).unwrap();
    let zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    (0..zip.len())
        .map(|i| zip.name_for_index(i).unwrap().unwrap().to_string())
        .collect()
}

#[test]
fn an_fmu_holds_its_description_library_and_scenario_and_is_the_same_bytes_twice() {
    let dir = tempfile::tempdir().unwrap();
    let library = dir.path().join("libstand-in.so");
    std::fs::write(&library, b"not a library: write_fmu only copies it").unwrap();
    let s = scenario("scenarios/robust/remus-paper-20deg.toml");
    let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
    write_fmu(&s, FmuKind::Controller, &library, &a).unwrap();
    write_fmu(&s, FmuKind::Controller, &library, &b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let names = entries(&a);
    let platform = auvdive_fmi::package::platform_tuple();
    for want in [
        "modelDescription.xml".to_owned(),
        format!(
            "binaries/{platform}/auvdive{}",
            std::env::consts::DLL_SUFFIX
        ),
        "resources/scenario.toml".to_owned(),
        "resources/vehicle.toml".to_owned(),
    ] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
}

#[test]
fn the_token_names_the_kind_and_the_scenario_hash() {
    let s = scenario("scenarios/paper.toml");
    for kind in [FmuKind::Controller, FmuKind::Vehicle, FmuKind::ClosedLoop] {
        let t = token(kind, s.hash());
        assert_eq!(parse_token(&t), Some((kind, s.hash())));
    }
    assert_eq!(parse_token("auvdive:plant:abc"), None);
    assert_eq!(parse_token("{8c4e810f-3df3-4a00-8276-176fa3c9f000}"), None);
}

#[test]
fn variable_names_and_value_references_are_unique_and_time_is_zero() {
    for path in [
        "scenarios/paper.toml",
        "scenarios/pvs-remus100-demo.toml",
        "scenarios/robust/remus-paper-20deg.toml",
    ] {
        let s = scenario(path);
        for kind in [FmuKind::Controller, FmuKind::Vehicle, FmuKind::ClosedLoop] {
            let vars = variables(kind, &s);
            let names: HashSet<_> = vars.iter().map(|v| v.name.as_str()).collect();
            assert_eq!(names.len(), vars.len(), "{path} {kind:?}");
            assert!(vars.iter().enumerate().all(|(i, v)| v.vr == i as u32));
            assert_eq!(vars[0].slot, Slot::Time);
            let parameters = vars.iter().filter(|v| v.causality == Causality::Parameter);
            assert_eq!(
                parameters.count() > 0,
                kind != FmuKind::Vehicle,
                "{path} {kind:?}"
            );
        }
    }
}

#[test]
fn a_controller_fmu_refuses_fallbacks_and_a_vehicle_fmu_refuses_faults() {
    let dir = tempfile::tempdir().unwrap();
    let library = dir.path().join("lib.so");
    std::fs::write(&library, b"x").unwrap();
    let out = dir.path().join("x.fmu");
    let s = scenario("scenarios/faults/sensor-off-dead-reckoning.toml");
    let e = write_fmu(&s, FmuKind::Controller, &library, &out).unwrap_err();
    assert!(e.to_string().contains("fallbacks"), "{e}");
    let s = scenario("scenarios/faults/fin-stuck.toml");
    let e = write_fmu(&s, FmuKind::Vehicle, &library, &out).unwrap_err();
    assert!(e.to_string().contains("faults"), "{e}");
    assert!(!out.exists(), "a refused FMU left a file");
    write_fmu(&s, FmuKind::ClosedLoop, &library, &out).unwrap();
}
