//! The scenario files `scenarios/pvs-remus100-{step,depth}.toml` reproduce Fossen's
//! PythonVehicleSimulator reference runs (shipped in `crates/core/tests/reference_data/`) through the
//! whole auvdive stack: scenario parsing, the executor's peer stepping, the recorder. Every
//! state, command and actuator column within 1e-6 at every row (the core's own reference
//! tests show the model agrees to ~1e-13).

use auvdive_sim::executor::{self, Outcome};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use std::path::PathBuf;

#[path = "../../core/tests/reference_data/mod.rs"]
mod reference_data;

/// Header and rows of the reference file `name`.
fn reference(name: &str) -> Option<(Vec<String>, Vec<Vec<f64>>)> {
    let (text, _) = reference_data::read(name);
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    Some((header, rows))
}

fn check(scenario: &str, reference_file: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(scenario);
    let s = Scenario::load(&path).unwrap();
    let mut series = TimeSeries::new(1, &s.diagnostic_names(&s.controller));
    let report = executor::run(&s, &mut series, &mut |_| {});
    series.finish();
    assert_eq!(report.outcome, Outcome::Completed);
    let Some((header, rows)) = reference(reference_file) else {
        return;
    };
    assert_eq!(series.rows(), rows.len(), "row count");
    let mut worst = Vec::new();
    for (j, col) in header.iter().enumerate().skip(1).take(18) {
        let ours = series
            .column(col)
            .unwrap_or_else(|| panic!("no column {col}"));
        let max = rows
            .iter()
            .zip(&ours)
            .map(|(r, o)| (r[j] - o).abs())
            .fold(0.0f64, f64::max);
        worst.push(format!("{col} {max:.1e}"));
        assert!(max <= 1e-6, "{scenario}: column {col} differs by {max:e}");
    }
    // The autopilot's internal states (depth run only; the filtered z_d is `z_d_lp` here).
    for (j, col) in header.iter().enumerate().skip(19) {
        let ours_name = if col == "z_d" { "z_d_lp" } else { col.as_str() };
        let ours = series
            .column(ours_name)
            .unwrap_or_else(|| panic!("no column {ours_name}"));
        let max = rows
            .iter()
            .zip(&ours)
            .map(|(r, o)| (r[j] - o).abs())
            .fold(0.0f64, f64::max);
        worst.push(format!("{col} {max:.1e}"));
        assert!(max <= 1e-6, "{scenario}: column {col} differs by {max:e}");
    }
    println!(
        "{scenario}: worst |difference| per column: {}",
        worst.join(", ")
    );
}

#[test]
fn step_scenario_reproduces_the_peer() {
    check("pvs-remus100-step.toml", "pvs_remus100_step.csv");
}

#[test]
fn depth_autopilot_scenario_reproduces_the_peer() {
    check("pvs-remus100-depth.toml", "pvs_remus100_depth_vert.csv");
}
