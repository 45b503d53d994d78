//! Your own depth controller on a built-in scenario's vehicle: implement core's `Controller`
//! and step the scenario's plant with `executor::step_plant`. The same loop runs any of the
//! project's controllers; `auvdive compare` measures those, this shows where yours plugs in.
//!
//!     cargo run --release -p auvdive-sim --example custom_controller
//!
//! The controller is a cascaded P–PD law: the depth error commands a pitch, the pitch error
//! and rate command the stern plane.

use auvdive_core::controllers::{ControlOutput, Controller, Measurement, NoDiagnostics, Reference};
use auvdive_core::math::sat;
use auvdive_sim::executor::step_plant;
use auvdive_sim::scenario::Scenario;

/// θ_c = sat(k_z·(z − z_d), θ_max); δs = k_θ·(θ − θ_c) + k_q·q (δs > 0 pitches nose down).
struct PitchPd {
    /// Depth error to pitch command [rad/m].
    k_z: f64,
    /// Largest pitch command \[rad\].
    theta_max: f64,
    /// Pitch error to stern plane [rad/rad].
    k_theta: f64,
    /// Pitch rate to stern plane [rad·s/rad].
    k_q: f64,
    /// The last command, which a refused frame holds.
    last: ControlOutput<NoDiagnostics>,
}

impl Controller for PitchPd {
    type Diagnostics = NoDiagnostics;

    // The trait's `step` checks every frame first (`check_inputs`) and holds `last_output`
    // on a bad one; the law sees good frames only.
    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        _dt: f64,
    ) -> ControlOutput<NoDiagnostics> {
        let theta_c = sat(self.k_z * (m.eta[2] - r.z_d[0]), self.theta_max);
        let delta_s = self.k_theta * (m.eta[4] - theta_c) + self.k_q * m.nu[4];
        self.last = ControlOutput::depth(delta_s, r.n_d, NoDiagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<NoDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.last = ControlOutput::default();
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The built-in 10 → 20 m step on the 6-DOF REMUS 100 (any scenario file works:
    // `Scenario::load(path)`).
    let s = Scenario::builtin("depth-pid-step").expect("a built-in scenario")?;
    let mut ctrl = PitchPd {
        k_z: 0.1,
        theta_max: 0.4,
        k_theta: 1.5,
        k_q: 1.0,
        last: ControlOutput::default(),
    };
    let (h, t_final) = (s.settings.h, s.settings.t_final);
    let mut x = s.initial;
    let (mut sum_e2, mut n) = (0.0, 0u32);
    for k in 0..(t_final / h).round() as u64 {
        let t = k as f64 * h;
        let r = s.reference.sample(t);
        // Every plant step is a control step here (the scenario's Ts may be longer).
        let out = ctrl.step(&Measurement::still_water(t, x.eta, x.nu), &r, h);
        x = step_plant(&s, &x, &out.command, t);
        if t >= s.settings.transient {
            sum_e2 += (x.eta[2] - r.z_d[0]).powi(2);
            n += 1;
        }
    }
    let rms = (sum_e2 / f64::from(n.max(1))).sqrt();
    println!(
        "{}: RMS depth error after {} s {rms:.4} m, final depth {:.3} m",
        s.name(),
        s.settings.transient,
        x.eta[2]
    );
    assert!(rms.is_finite(), "the run diverged");
    Ok(())
}
