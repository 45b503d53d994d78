//! Anti-windup and bounded adaptation of `nn-backstepping-robust` on the full 6-DOF REMUS 100:
//! - the stern plane loses authority (limit 1°, known to the controller through
//!   `set_fin_limit`) for 20 s in the middle of the paper trajectory: the fin sits at its limit
//!   ≥ 10 s, the estimates stay within their bounds and drift little, and tracking recovers
//!   once the 20° limit returns; the same run with the saturation compensation switched off
//!   winds up (the weights drift far more and the recovery is worse) — asserted, so the test
//!   can fail;
//! - a long run with no excitation (level hold) keeps ‖Ŵ‖ ≤ W_max at every step, even with
//!   σ-modification off and a tiny W_max so the projection must act.
mod common;
mod robust;

use auvdive_core::actuators::ActuatorParams;
use auvdive_core::controllers::{
    Controller, Measurement, NnBacksteppingRobust, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, Reference,
};
use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{Plant, Prestero, SixDof};
use robust::Scenario;

const LOW: f64 = 1.0; // deg
const T_LOSS: (f64, f64) = (40.0, 60.0);

#[derive(Debug)]
struct Windup {
    /// Seconds with the fin at its (low) limit.
    saturated_s: f64,
    /// max ‖Ŵ − W₀‖ over the run.
    max_w_drift: f64,
    /// max ‖Ŵ‖.
    max_w: f64,
    max_c: [f64; 3],
    /// RMS(z − z_d) over 100–200 s.
    rms_recovered: f64,
    /// max |z − z_d| over 60–100 s.
    max_err_recovery: f64,
    diverged: bool,
}

fn plant(limit_deg: f64) -> SixDof<Prestero> {
    let mut a = common::actuators(20.0);
    a.stern_plane = ActuatorParams::ideal(limit_deg.to_radians());
    SixDof::new(Prestero::new(common::remus100_params(), a).unwrap())
}

fn windup_run(compensation: bool) -> (Windup, NnBacksteppingRobustGains) {
    let gains = {
        let mut g = NnBacksteppingRobustGains::default();
        g.command_filter.saturation_compensation = compensation;
        g
    };
    let mut c = NnBacksteppingRobust::new(gains, NnBacksteppingRobustOptions::default()).unwrap();
    let (normal, weak) = (plant(20.0), plant(LOW));
    let env = Environment::default();
    let h = 0.01;
    let mut x = PlantState::default();
    x.eta[2] = robust::paper_reference(0.0).z_d[0];
    x.nu[0] = 1.5;
    let w0: Vec<f64> = c.w0().to_vec();
    let mut r = Windup {
        saturated_s: 0.0,
        max_w_drift: 0.0,
        max_w: 0.0,
        max_c: [0.0; 3],
        rms_recovered: 0.0,
        max_err_recovery: 0.0,
        diverged: false,
    };
    let (mut sum, mut n) = (0.0, 0);
    for k in 0..20_000 {
        let t = k as f64 * h;
        let lost = t >= T_LOSS.0 && t < T_LOSS.1;
        let p = if lost { &weak } else { &normal };
        c.set_fin_limit(if lost { LOW } else { 20.0 }.to_radians())
            .unwrap();
        let reference: Reference = robust::paper_reference(t);
        let out = c.step(&Measurement::still_water(t, x.eta, x.nu), &reference, h);
        assert!(out.command.delta_s.abs() <= c.gains().design.fin_limit);
        if lost && out.command.delta_s.abs() >= LOW.to_radians() * (1.0 - 1e-9) {
            r.saturated_s += h;
        }
        let drift = c
            .w_hat()
            .iter()
            .zip(&w0)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        r.max_w_drift = r.max_w_drift.max(drift);
        r.max_w = r.max_w.max(c.w_hat_norm());
        for (m, v) in r
            .max_c
            .iter_mut()
            .zip([c.c_hat_z(), c.c_hat_b(), c.c_hat_q()])
        {
            *m = m.max(v);
        }
        let e = x.eta[2] - reference.z_d[0];
        if (60.0..100.0).contains(&t) {
            r.max_err_recovery = r.max_err_recovery.max(e.abs());
        }
        if t >= 100.0 {
            sum += e * e;
            n += 1;
        }
        x.actuators = p.actuators().step(&x.actuators, &out.command, h);
        x = Integrator::Rk4.step(|t, s| p.derivative(t, s, &env), t, &x, h);
        if !x.is_finite() || x.eta[4].abs() > 1.4 {
            r.diverged = true;
            break;
        }
    }
    r.rms_recovered = if n > 0 {
        (sum / n as f64).sqrt()
    } else {
        f64::INFINITY
    };
    (r, gains)
}

#[test]
fn saturation_compensation_prevents_windup_and_its_absence_shows_it() {
    let (on, g) = windup_run(true);
    let (off, _) = windup_run(false);
    println!("compensated:   {on:?}");
    println!("uncompensated: {off:?}");
    // The fin really was stuck at its limit for ≥ 10 s.
    assert!(on.saturated_s >= 10.0, "{on:?}");
    assert!(off.saturated_s >= 10.0, "{off:?}");
    // Bounds hold, and with compensation the estimates barely move, tracking recovers.
    assert!(!on.diverged);
    assert!(on.max_w <= g.adaptation.w_max + 1e-9);
    assert!(
        on.max_c[0] <= g.adaptation.c_z_max
            && on.max_c[1] <= g.adaptation.c_b_max
            && on.max_c[2] <= g.adaptation.c_q_max
    );
    assert!(on.rms_recovered <= 0.02, "{on:?}");
    // Without compensation the adaptation winds up: far larger weight drift.
    assert!(
        off.diverged || off.max_w_drift >= 5.0 * on.max_w_drift,
        "no windup visible: on {on:?}, off {off:?}"
    );
}

/// Level hold at 10 m for 1000 s with a 3 N buoyancy error (a constant, unexcited regressor
/// and a persistent residual), σ-modification off; returns (max ‖Ŵ‖, projected steps).
fn hold(w_max: f64) -> (f64, usize) {
    let gains = {
        let mut g = NnBacksteppingRobustGains::default();
        g.adaptation.a_w = 0.0;
        g.adaptation.w_max = w_max;
        // The trim moment would take the buoyancy's pitch moment and leave the weights
        // nothing to drift on.
        g.adaptation.trim_bias = false;
        g
    };
    let mut c = NnBacksteppingRobust::new(gains, NnBacksteppingRobustOptions::default()).unwrap();
    let s = Scenario {
        name: "hold",
        step_depth: Some(10.0),
        z0: Some(10.0),
        u0: 1.5,
        buoyancy_error: 3.0,
        t_end: 1000.0,
        ..Scenario::PAPER
    };
    let mut max_w: f64 = 0.0;
    let mut projected = 0usize;
    let o = robust::run_with(&s, &mut c, |_, c, _| {
        let n = c.w_hat_norm();
        assert!(n <= w_max + 1e-9, "‖Ŵ‖ = {n} > {w_max}");
        max_w = max_w.max(n);
        projected += (c.last_output().diagnostics.projected > 0.5) as usize;
    });
    assert!(o.diverged_at.is_none() && !o.non_finite_command, "{o:?}");
    (max_w, projected)
}

#[test]
fn projection_bounds_the_weights_at_every_step_without_excitation() {
    // Negative control: with a ball too large to matter the weights drift beyond 8.335.
    let (free, free_projected) = hold(1e6);
    // With W_max = 8.335 the projection must act, and holds ‖Ŵ‖ ≤ 8.335 at every step.
    let (bounded, projected) = hold(8.335);
    println!(
        "no effective bound: max ‖Ŵ‖ = {free:.4} ({free_projected} projected steps); \
         W_max = 8.335: max ‖Ŵ‖ = {bounded:.6} ({projected} projected steps)"
    );
    assert!(
        free > 8.335,
        "the run does not drift, so it cannot test the projection"
    );
    assert!(projected > 0 && bounded <= 8.335 + 1e-9);
}
