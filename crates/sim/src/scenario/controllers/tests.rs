//! The robust controller's gains as a file writes them: in tables, flat (deprecated), mixed;
//! and what a bad key or value says.

use super::super::Scenario;
use crate::controller::AnyController;
use crate::toml_input::TomlSource;
use auvdive_core::controllers::NnBacksteppingRobustGains;
use std::path::Path;

const BASE: &str = include_str!("../../../../../scenarios/robust/remus-paper-15deg.toml");
const GAINS_LINE: &str = "gains.design = { fin_limit = 0.2617993877991494 }  # 15 deg in rad";

/// The base scenario with its gains line replaced by `gains`.
fn scenario(gains: &str) -> crate::error::Result<Scenario> {
    assert!(
        BASE.contains(GAINS_LINE),
        "the base scenario's gains line moved"
    );
    let text = BASE.replace(GAINS_LINE, gains);
    Scenario::from_source(&TomlSource::new("g.toml", text.as_str()), Path::new("."))
}

fn gains(s: &Scenario) -> NnBacksteppingRobustGains {
    match &s.controller {
        AnyController::NnBacksteppingRobust(c) => *c.gains(),
        other => panic!("not the robust controller: {}", other.kind()),
    }
}

#[test]
fn tables_flat_and_mixed_read_the_same_gains() {
    let mut want = NnBacksteppingRobustGains::default();
    want.design.k1 = 0.5;
    want.limits.q_min = 0.04;
    want.adaptation.trim_bias = false;
    let tables = scenario(
        "gains.design = { k1 = 0.5 }\ngains.limits = { q_min = 0.04 }\n\
         gains.adaptation.trim_bias = false",
    )
    .unwrap();
    let flat = scenario("gains = { k1 = 0.5, q_min = 0.04, trim_bias = false }").unwrap();
    let mixed =
        scenario("gains.design = { k1 = 0.5 }\ngains.q_min = 0.04\ngains.trim_bias = false")
            .unwrap();
    assert_eq!(gains(&tables), want);
    assert_eq!(gains(&flat), want);
    assert_eq!(gains(&mixed), want);
    // Only the flat keys are noted, each with its new key and its line.
    assert!(tables.notes.is_empty(), "{:?}", tables.notes);
    assert_eq!(flat.notes.len(), 3, "{:?}", flat.notes);
    assert_eq!(mixed.notes.len(), 2, "{:?}", mixed.notes);
    assert!(
        mixed.notes[0].starts_with("g.toml:19:7: `controller.gains.q_min` is deprecated")
            && mixed.notes[0].contains("`controller.gains.limits.q_min`"),
        "{}",
        mixed.notes[0]
    );
}

#[test]
fn every_field_is_in_exactly_one_table() {
    // The tables as serde writes them against TABLES (what the file form reads).
    let mut g = NnBacksteppingRobustGains::default();
    g.design.fin_rate_limit = Some(0.5); // serde leaves `None` out
    let written = toml::Value::try_from(g).unwrap();
    let written = written.as_table().unwrap();
    let names: Vec<_> = written.keys().map(String::as_str).collect();
    assert_eq!(names.len(), NnBacksteppingRobustGains::TABLES.len());
    for (table, fields) in NnBacksteppingRobustGains::TABLES {
        let mut keys: Vec<_> = written[*table]
            .as_table()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        let mut listed: Vec<_> = fields.iter().map(|f| f.to_string()).collect();
        keys.sort();
        listed.sort();
        assert_eq!(keys, listed, "table {table}");
        for f in *fields {
            assert_eq!(NnBacksteppingRobustGains::table_of(f), Some(*table));
        }
    }
    let total: usize = NnBacksteppingRobustGains::TABLES
        .iter()
        .map(|t| t.1.len())
        .sum();
    assert_eq!(total, 64);
}

#[test]
fn the_text_form_round_trips() {
    let s = scenario("gains = { k1 = 0.5, q_min = 0.04 }").unwrap();
    let (text, vehicle) = s.to_texts().unwrap();
    assert!(text.contains("[controller.gains.limits]"), "{text}");
    let back = Scenario::from_texts(
        &TomlSource::new("back.toml", text.as_str()),
        &TomlSource::new("vehicle.toml", vehicle.as_str()),
    )
    .unwrap();
    assert_eq!(gains(&back), gains(&s));
    assert!(back.notes.is_empty());
}

#[test]
fn bad_gains_name_the_key() {
    let cases = [
        (
            "gains.design = { fin_limit = 0.26 }\ngains.fin_limit = 0.3",
            "`fin_limit` is given twice: as a flat key and in the `design` table",
        ),
        (
            "gains.design = { q_min = 1.0 }",
            "unknown key `q_min` in the gains' `design` table: it belongs in `limits`",
        ),
        (
            "gains = { k9 = 1.0 }",
            "unknown field `k9`, expected one of `design`",
        ),
        (
            "gains.design = { k1 = \"a\" }",
            "gains `design.k1`: invalid type: string \"a\", expected f64",
        ),
        // Range errors: located where the file has the key, in its table or flat.
        (
            "gains.limits = { q_min = 1.0 }",
            "g.toml:18:18: key `controller.gains.limits.q_min` = 1: must be < q_max",
        ),
        (
            "gains = { q_min = 1.0 }",
            "g.toml:18:11: key `controller.gains.q_min` = 1: must be < q_max",
        ),
        // A relation broken by a default value names the table it is in.
        (
            "gains.design = { inertia_nominal = 50.0 }",
            "key `controller.gains.adaptation.w_max` = 40: must be > inertia_nominal",
        ),
    ];
    for (gains, want) in cases {
        let e = scenario(gains).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(want), "{gains}: {e}");
    }
}

#[test]
fn a_flat_set_reaches_the_field_in_its_table() {
    // `--set controller.gains.fin_limit=…` on a file that has `gains.design.fin_limit`.
    let set = crate::scenario::Override::parse("controller.gains.fin_limit=0.3").unwrap();
    let text = BASE.to_owned();
    let s = Scenario::from_source_with(
        &TomlSource::new("g.toml", text.as_str()),
        Path::new("."),
        &[set],
    )
    .unwrap();
    assert_eq!(gains(&s).design.fin_limit, 0.3);
}
