//! The comparison table: every scenario of `robust::Scenario::all()` (full 6-DOF REMUS 100,
//! ideal actuators, h = Ts = 0.01 s RK4) for `nn-backstepping-robust`, the paper's form
//! (`nn-backstepping`, paper mode, fin limit known), the sliding-mode and plain-backstepping
//! baselines and the peer's PID autopilot. Prints RMS(z − z_d) after 60 s, max |δs|
//! commanded (overall and in the first second) and the outcome.
//!
//! `CARGO_TARGET_DIR=/work/target-robust cargo test --release -p auvdive-core --features serde
//!  --test robust_scenarios -- --ignored --nocapture`
//!
//! Asserted (the table is a report; the target itself is in `robust_target.rs`): every
//! controller's command is finite and within the stern-plane limit of the scenario it was
//! configured for, on every run.
mod common;
mod robust;

use auvdive_core::controllers::{
    Backstepping, BacksteppingGains, Controller, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions, NnBacksteppingRobust, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, PvsAutopilot, PvsAutopilotGains, SlidingMode, SlidingModeGains,
};
use auvdive_core::vehicles::RigidBodyModel;
use robust::{Outcome, Scenario};

fn row(s: &Scenario, name: &str, limit: f64, o: &Outcome) {
    println!(
        "| {:<24} | {:<22} | {:>10} | {:>8.2} | {:>8.2} | {} |",
        s.name,
        name,
        if o.rms_after_60.is_finite() {
            format!("{:.4}", o.rms_after_60)
        } else {
            "-".to_string()
        },
        o.max_cmd_delta_s.to_degrees(),
        o.max_cmd_delta_s_first_s.to_degrees(),
        o.describe(),
    );
    assert!(
        !o.non_finite_command,
        "{}/{name}: non-finite command",
        s.name
    );
    assert!(
        o.max_cmd_delta_s <= limit + 1e-12,
        "{}/{name}: commanded beyond the limit",
        s.name
    );
}

fn go<C: Controller>(s: &Scenario, name: &str, limit: f64, mut c: C) {
    let o = robust::run(s, &mut c);
    row(s, name, limit, &o);
}

#[test]
#[ignore = "report: run in release with --ignored --nocapture"]
fn comparison_table() {
    println!(
        "| scenario | controller | RMS e (t>=60 s) [m] | max |δs| cmd [deg] | max |δs| first 1 s [deg] | outcome |"
    );
    println!("|---|---|---|---|---|---|");
    for s in Scenario::all() {
        let limit = s.fin_limit_deg.to_radians();
        let m = robust::vehicle(&s).params().m_uu_ds;
        go(
            &s,
            "nn-backstepping-robust",
            limit,
            NnBacksteppingRobust::new(
                {
                    let mut g = NnBacksteppingRobustGains::default();
                    g.design.fin_limit = limit;
                    g.design.m_uu_delta_s = m;
                    g
                },
                NnBacksteppingRobustOptions::default(),
            )
            .unwrap(),
        );
        go(
            &s,
            "nn-backstepping (paper)",
            limit,
            NnBackstepping::new(
                NnBacksteppingGains {
                    fin_limit: Some(limit),
                    m_uu_delta_s: m,
                    ..Default::default()
                },
                NnBacksteppingOptions::default(),
            )
            .unwrap(),
        );
        let mut sm = SlidingModeGains {
            fin_limit: limit,
            ..Default::default()
        };
        sm.model.m_uu_delta_s = m;
        go(&s, "sliding-mode", limit, SlidingMode::new(sm).unwrap());
        let mut bs = BacksteppingGains {
            fin_limit: limit,
            ..Default::default()
        };
        bs.model.m_uu_delta_s = m;
        go(&s, "backstepping", limit, Backstepping::new(bs).unwrap());
        let pid = PvsAutopilotGains {
            rudder_sign: robust::vehicle(&s).n_uu_delta_r().signum(),
            ..PvsAutopilotGains::default()
        };
        go(
            &s,
            "pvs-autopilot (PID)",
            f64::INFINITY,
            PvsAutopilot::new(pid).unwrap(),
        );
    }
}
