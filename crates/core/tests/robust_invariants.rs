//! Invariants of the controllers beside the paper's (`nn-backstepping-robust`, `sliding-mode`,
//! `backstepping`, `depth-pid`, `pvs-autopilot`): finite in → finite, in-limit out over
//! 100,000 random cases each (random gains, two frames of any finite values; the peer's
//! autopilot has no fin limit of its own, so only finite); a NaN/±inf in any single input field, or a bad dt,
//! gives the held command with the Health flag; one bad frame does not poison later outputs
//! (bit-identical to a twin that never saw it).

use auvdive_core::controllers::{
    Backstepping, BacksteppingGains, Controller, DepthPid, DepthPidGains, Diagnostics, Health,
    Measurement, NnBacksteppingRobust, NnBacksteppingRobustGains, NnBacksteppingRobustOptions,
    PvsAutopilot, PvsAutopilotGains, Reference, SlidingMode, SlidingModeGains,
};
use auvdive_core::nalgebra::Vector6;
use proptest::prelude::*;

mod frames;
use frames::{FIELDS, bad_values, good, poisoned};

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -20.0..20.0f64,
        1 => proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
    ]
}

fn frame() -> impl Strategy<Value = (Measurement, Reference)> {
    (
        finite(),
        proptest::array::uniform6(finite()),
        proptest::array::uniform6(finite()),
        proptest::array::uniform4(finite()),
        finite(),
        finite(),
    )
        .prop_map(|(t, eta, nu, z_d, psi_d, n_d)| {
            (
                Measurement::still_water(t, Vector6::from(eta), Vector6::from(nu)),
                Reference {
                    z_d,
                    psi_d,
                    r_d: [0.0; 2],
                    n_d,
                },
            )
        })
}

fn robust(choice: u8, k: f64, sigma: f64, limit: f64) -> NnBacksteppingRobust {
    let g = {
        let mut g = NnBacksteppingRobustGains::default();
        g.design.k1 = k;
        g.design.k2 = 2.0 * k;
        g.design.k3 = 30.0 * k;
        g.adaptation.sigma_z = sigma;
        g.adaptation.sigma_q = sigma;
        g.adaptation.sigma_b = sigma;
        g.design.fin_limit = limit;
        g.design.fin_rate_limit = if choice & 1 != 0 { Some(0.5) } else { None };
        g.command_filter.saturation_compensation = choice & 2 == 0;
        g.prefilter.reference_prefilter = choice & 4 == 0;
        g.design.schedule_speed = choice & 8 == 0;
        g.heave.heave_filter_tc = if choice & 16 != 0 { 0.0 } else { 1.0 };
        g
    };
    NnBacksteppingRobust::new(g, NnBacksteppingRobustOptions::default()).unwrap()
}

fn sliding(k: f64, sigma: f64, limit: f64) -> SlidingMode {
    SlidingMode::new(SlidingModeGains {
        k_z: k,
        lambda: 3.0 * k,
        boundary_layer: sigma,
        fin_limit: limit,
        ..Default::default()
    })
    .unwrap()
}

fn backstepping(k: f64, limit: f64) -> Backstepping {
    Backstepping::new(BacksteppingGains {
        k1: k,
        k2: 2.0 * k,
        k3: 3.0 * k,
        fin_limit: limit,
        ..Default::default()
    })
    .unwrap()
}

fn depth_pid(k: f64, limit: f64) -> DepthPid {
    DepthPid::new(DepthPidGains {
        kp_z: k,
        kp_theta: 3.0 * k,
        fin_limit: limit,
        ..Default::default()
    })
    .unwrap()
}

fn pvs(k: f64) -> PvsAutopilot {
    PvsAutopilot::new(PvsAutopilotGains {
        kp_z: 0.1 * k,
        kp_theta: 5.0 * k,
        ..Default::default()
    })
    .unwrap()
}

fn check<C: Controller>(
    c: &mut C,
    frames: [((Measurement, Reference), f64); 2],
    limit: f64,
) -> Result<(), TestCaseError> {
    for ((m, r), dt) in frames {
        let o = c.step(&m, &r, dt);
        prop_assert!(o.command.is_finite(), "{:?}", o.command);
        prop_assert!(o.command.delta_s.abs() <= limit, "{:?}", o.command);
        let mut d = [0.0; 64];
        o.diagnostics.write_values(&mut d);
        prop_assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100_000))]

    #[test]
    fn finite_in_finite_in_limit_out(
        choice in any::<u8>(),
        k in 0.01..10.0f64,
        sigma in 1e-4..10.0f64,
        limit in 0.01..1.0f64,
        f1 in frame(),
        f2 in frame(),
        dt1 in 1e-4..1.0f64,
        dt2 in 1e-4..1.0f64,
    ) {
        let frames = [(f1, dt1), (f2, dt2)];
        let mut r = robust(choice, k, sigma, limit);
        check(&mut r, frames, limit)?;
        prop_assert!(r.w_hat().iter().all(|w| w.is_finite()));
        prop_assert!(r.w_hat_norm() <= r.gains().adaptation.w_max + 1e-9);
        let g = *r.gains();
        prop_assert!((0.0..=g.adaptation.c_z_max).contains(&r.c_hat_z()));
        prop_assert!((0.0..=g.adaptation.c_b_max).contains(&r.c_hat_b()));
        prop_assert!((0.0..=g.adaptation.c_q_max).contains(&r.c_hat_q()));
        check(&mut sliding(k, sigma, limit), frames, limit)?;
        check(&mut backstepping(k, limit), frames, limit)?;
        check(&mut depth_pid(k, limit), frames, limit)?;
        check(&mut pvs(k), frames, f64::INFINITY)?;
    }
}

fn bad_frames_are_held_flagged_and_forgotten<C: Controller + Clone>(make: impl Fn() -> C) {
    let mut cases = 0;
    for field in 0..FIELDS {
        for &bad in bad_values(field) {
            let mut c = make();
            let mut twin = make();
            let mut last = None;
            for k in 0..100 {
                let (m, r, dt) = good(k);
                last = Some(c.step(&m, &r, dt));
                twin.step(&m, &r, dt);
            }
            let last = last.unwrap();
            let (m, r, dt) = poisoned(100, field, bad);
            let o = c.step(&m, &r, dt);
            let expect = if field == FIELDS - 1 {
                Health::HeldBadDt
            } else {
                Health::HeldBadInput
            };
            assert_eq!(o.health, expect, "field {field} = {bad}");
            assert_eq!(o.command, last.command, "field {field} = {bad}: not held");
            assert!(o.command.is_finite());
            // Recovery: the next 50 outputs equal the twin's, which never saw the bad frame.
            for k in 101..151 {
                let (m, r, dt) = good(k);
                let a = c.step(&m, &r, dt);
                let b = twin.step(&m, &r, dt);
                assert_eq!(a.health, Health::Ok);
                assert_eq!(
                    a.command, b.command,
                    "field {field} = {bad}: poisoned at {k}"
                );
            }
            cases += 1;
        }
    }
    assert_eq!(cases, (FIELDS - 1) * 3 + bad_values(FIELDS - 1).len());
}

#[test]
fn robust_bad_frames() {
    bad_frames_are_held_flagged_and_forgotten(|| {
        NnBacksteppingRobust::new(Default::default(), NnBacksteppingRobustOptions::default())
            .unwrap()
    });
}

#[test]
fn sliding_mode_bad_frames() {
    bad_frames_are_held_flagged_and_forgotten(|| SlidingMode::new(Default::default()).unwrap());
}

#[test]
fn backstepping_bad_frames() {
    bad_frames_are_held_flagged_and_forgotten(|| Backstepping::new(Default::default()).unwrap());
}

#[test]
fn depth_pid_bad_frames() {
    bad_frames_are_held_flagged_and_forgotten(|| DepthPid::new(Default::default()).unwrap());
}

#[test]
fn pvs_autopilot_bad_frames() {
    bad_frames_are_held_flagged_and_forgotten(|| PvsAutopilot::new(Default::default()).unwrap());
}

#[test]
fn robust_overflow_inside_the_law_is_held() {
    let mut c =
        NnBacksteppingRobust::new(Default::default(), NnBacksteppingRobustOptions::default())
            .unwrap();
    let (m, r, dt) = good(0);
    let first = c.step(&m, &r, dt);
    assert_eq!(first.health, Health::Ok);
    let mut m2 = m;
    m2.nu[0] = 1e300; // u² overflows inside the basis
    m2.nu[2] = 1e300;
    let o = c.step(&m2, &r, dt);
    assert_eq!(o.health, Health::HeldBadOutput);
    assert_eq!(o.command, first.command);
}
