//! Two cases of the realistic Monte Carlo's development seed (7; the committed sweep's own seed
//! is held out) that chose this session's defaults, each run with the defaults before and after
//! (docs/robust-controller.md and docs/heading.md):
//! - case 463, a 1.2 m/s vehicle on a 0.2 m/s ramp: with k₃ = 20, κ_q = 0.3 and a 1 s heave
//!   filter the robust form sat in a 5 s pitch limit cycle, the fin between its limits;
//! - case 112, a 1.8 m/s vehicle holding its heading: with the heading PID's k_p = 1, k_d = 2,
//!   k_i = 0.05 it swung ±9° in a 12 s limit cycle.

use auvdive_sim::executor;
use auvdive_sim::metrics::{Metrics, MetricsAccumulator};
use auvdive_sim::sweep::plan::Plan;
use auvdive_sim::toml_input::TomlSource;
use std::path::PathBuf;

/// Run `case` of `realistic-mc.toml` on the development seed with `controller` as its only
/// grid value; the metrics of `runs.csv`.
fn dev_case(case: u64, controller: &str) -> Metrics {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let text = std::fs::read_to_string(dir.join("realistic-mc.toml")).unwrap();
    let text = text.replace("seed = 20261216", "seed = 7");
    let start = text.find("values = [\n").expect("the controller grid");
    let end = start + text[start..].find("\n]\n").unwrap() + 3;
    let text = format!(
        "{}values = [{controller}]\n{}",
        &text[..start],
        &text[end..]
    );
    let plan = Plan::from_source(TomlSource::new("dev.toml", text), &dir).unwrap();
    let s = plan.scenario(case).unwrap();
    let mut m = MetricsAccumulator::for_scenario(&s);
    let report = executor::run(&s, &mut m, &mut |_| {});
    assert_eq!(report.outcome, executor::Outcome::Completed, "case {case}");
    m.metrics()
}

#[test]
fn the_slow_ramp_limit_cycle_is_gone() {
    let old = dev_case(
        463,
        r#"{ kind = "nn-backstepping-robust", gains = { k3 = 20.0, q_limit_fin_fraction = 0.3, heave_filter_tc = 1.0 } }"#,
    );
    let new = dev_case(463, r#"{ kind = "nn-backstepping-robust" }"#);
    let rms = |m: &Metrics| m.rms_depth_error.unwrap();
    eprintln!(
        "case 463: former defaults RMS {:.4} m, fin total variation {:.1} rad; defaults {:.4} m, {:.1} rad",
        rms(&old),
        old.delta_s_total_variation,
        rms(&new),
        new.delta_s_total_variation
    );
    // Measured: 0.110 m and 55 rad with the former depth gains, 0.045 m and 4.9 rad now.
    assert!(old.delta_s_total_variation > 30.0 && rms(&old) > 0.08);
    assert!(new.delta_s_total_variation < 10.0 && rms(&new) < 0.06);
}

#[test]
fn the_fast_heading_limit_cycle_is_gone() {
    let old = dev_case(
        112,
        r#"{ kind = "nn-backstepping-robust", heading = { kind = "pid", kp = 1.0, kd = 2.0, ki = 0.05 } }"#,
    );
    let new = dev_case(112, r#"{ kind = "nn-backstepping-robust" }"#);
    let deg = |m: &Metrics| m.rms_heading_error.unwrap().to_degrees();
    eprintln!(
        "case 112: heading RMS after 60 s {:.3} deg with the former PID gains, {:.3} deg now",
        deg(&old),
        deg(&new)
    );
    // Measured: 6.58 deg before, 0.002 deg now; the issue's target is 2 deg on holds.
    assert!(deg(&old) > 4.0);
    assert!(deg(&new) < 0.5);
}
