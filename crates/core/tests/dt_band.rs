//! Issue 14 item 9: one step with dt = 1e308 set the depth PID's integrator to -inf for good
//! while health stayed ok; open loop reported ok for dt ≤ 0 or NaN. Every controller now
//! refuses a dt outside [MIN_DT, MAX_DT] with health 2 (held bad dt) and its state stays finite.

mod frames;

use auvdive_core::controllers::{
    Controller, DepthPid, DepthPidGains, Diagnostics, Health, MAX_DT, MIN_DT, OpenLoop,
    OpenLoopSegment,
};
use auvdive_core::state::Actuators;

#[test]
fn depth_pid_refuses_a_huge_dt_and_its_integrator_stays_finite() {
    let mut c = DepthPid::new(DepthPidGains::default()).unwrap();
    let (m, r, _) = frames::good(0);
    // A depth error so the integrator would move.
    let mut m = m;
    m.eta[2] += 3.0;
    for dt in [1e308, MAX_DT * 1.5, MIN_DT / 2.0] {
        let out = c.step(&m, &r, dt);
        assert_eq!(out.health, Health::HeldBadDt, "dt = {dt}");
        assert_eq!(out.health.code(), 2.0);
    }
    let out = c.step(&m, &r, 0.01);
    assert_eq!(out.health, Health::Ok);
    let mut v = [0.0; 2];
    out.diagnostics.write_values(&mut v);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
    // A depth error that overflows (extreme but finite inputs) never reaches the integrator.
    let mut m2 = m;
    m2.eta[2] = 1e308;
    let mut r2 = r;
    r2.z_d[0] = -1e308;
    c.step(&m2, &r2, MAX_DT);
    let out = c.step(&m, &r, 0.01);
    let mut v = [0.0; 2];
    out.diagnostics.write_values(&mut v);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
}

#[test]
fn open_loop_reports_a_bad_dt_like_the_others() {
    let seg = OpenLoopSegment {
        t_start: 0.0,
        command: Actuators {
            delta_s: 0.1,
            delta_r: 0.0,
            n: 1500.0,
        },
    };
    let mut c = OpenLoop::new(&[seg]).unwrap();
    let (m, r, _) = frames::good(0);
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY, 1e308] {
        assert_eq!(c.step(&m, &r, dt).health.code(), 2.0, "dt = {dt}");
    }
    assert_eq!(c.step(&m, &r, 0.01).health, Health::Ok);
}
