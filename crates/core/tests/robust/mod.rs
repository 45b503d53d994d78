//! Closed-loop harness for the robust-controller tests: REMUS 100 (Prestero) on the full
//! 6-DOF plant, ideal actuators, RK4 with h = Ts = 0.01 s.
#![allow(dead_code)]

use crate::common;
use auvdive_core::controllers::{Controller, Health, Measurement, Reference};
use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::nalgebra::Vector3;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{Plant, Prestero, SixDof};

/// The paper's trajectory z_d = 5 + sin(0.3t) + 2cos(0.1t) and its derivatives.
pub fn paper_reference(t: f64) -> Reference {
    let (s3, c3) = (0.3 * t).sin_cos();
    let (s1, c1) = (0.1 * t).sin_cos();
    Reference {
        z_d: [
            5.0 + s3 + 2.0 * c1,
            0.3 * c3 - 0.2 * s1,
            -0.09 * s3 - 0.02 * c1,
            -0.027 * c3 + 0.002 * s1,
        ],
        ..Reference::default()
    }
}

/// A run's set-up.
#[derive(Debug, Clone, Copy)]
pub struct Scenario {
    /// Short name.
    pub name: &'static str,
    /// Constant depth demand (`None`: the paper trajectory).
    pub step_depth: Option<f64>,
    /// Start depth (`None`: z_d(0)).
    pub z0: Option<f64>,
    /// Initial surge speed [m/s].
    pub u0: f64,
    /// Stern-plane limit [deg].
    pub fin_limit_deg: f64,
    /// Current in NED [m/s].
    pub current_ned: [f64; 3],
    /// Buoyancy − weight [N].
    pub buoyancy_error: f64,
    /// Duration [s].
    pub t_end: f64,
}

impl Scenario {
    /// The paper trajectory, level start at z(0) = z_d(0) = 7 m, u = 1.5, 20°, 200 s.
    pub const PAPER: Self = Self {
        name: "paper-traj 20deg",
        step_depth: None,
        z0: None,
        u0: 1.5,
        fin_limit_deg: 20.0,
        current_ned: [0.0; 3],
        buoyancy_error: 0.0,
        t_end: 200.0,
    };

    /// At rest at depth 0, constant z_d = `depth`.
    pub const fn step(name: &'static str, depth: f64) -> Self {
        Self {
            name,
            step_depth: Some(depth),
            z0: Some(0.0),
            u0: 0.0,
            ..Self::PAPER
        }
    }

    /// The paper trajectory from rest at the surface (z = 0, u = 0).
    pub const PAPER_FROM_REST: Self = Self {
        name: "paper-traj from rest",
        z0: Some(0.0),
        u0: 0.0,
        ..Self::PAPER
    };

    /// Every reported scenario.
    pub fn all() -> [Self; 9] {
        [
            Self::PAPER,
            Self::PAPER_FROM_REST,
            Self::step("step 5 m (rest)", 5.0),
            Self::step("step 20 m (rest)", 20.0),
            Self::step("step 50 m (rest)", 50.0),
            Self {
                name: "paper-traj 15deg",
                fin_limit_deg: 15.0,
                ..Self::PAPER
            },
            Self {
                name: "paper-traj current 0.3",
                current_ned: [-0.3, 0.0, 0.0],
                ..Self::PAPER
            },
            Self {
                name: "paper-traj B=W+10",
                buoyancy_error: 10.0,
                ..Self::PAPER
            },
            Self {
                name: "paper-traj B=W-10",
                buoyancy_error: -10.0,
                ..Self::PAPER
            },
        ]
    }

    /// The reference at `t`.
    pub fn reference(&self, t: f64) -> Reference {
        match self.step_depth {
            Some(d) => Reference {
                z_d: [d, 0.0, 0.0, 0.0],
                ..Reference::default()
            },
            None => paper_reference(t),
        }
    }
}

/// What a run measured.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// RMS of z − z_d over t ≥ 60 s [m] (∞ if diverged before).
    pub rms_after_60: f64,
    /// max |z − z_d| over t ≥ 60 s [m].
    pub max_after_60: f64,
    /// Largest commanded |δs| [rad].
    pub max_cmd_delta_s: f64,
    /// Largest commanded |δs| in the first second [rad].
    pub max_cmd_delta_s_first_s: f64,
    /// Largest |θ| [rad].
    pub max_theta: f64,
    /// Shallowest depth reached [m] (the scenario files call z < −2 m "surfaced").
    pub min_z: f64,
    /// Lowest surge speed after the first 20 s [m/s] (a buoyancy stall sits near 0.3).
    pub min_u_after_20: f64,
    /// Time of divergence (non-finite state, |θ| > 80°, or |z − z_d| > 100 m), if any.
    pub diverged_at: Option<f64>,
    /// Steps with a non-Ok health.
    pub unhealthy_steps: usize,
    /// Any non-finite command.
    pub non_finite_command: bool,
}

impl Outcome {
    /// "ok" or "diverged at t = … s".
    pub fn describe(&self) -> String {
        match self.diverged_at {
            Some(t) => format!("diverged at t = {t:.2} s"),
            None if self.unhealthy_steps > 0 => format!("{} held steps", self.unhealthy_steps),
            None => "completed".to_string(),
        }
    }
}

/// REMUS 100 with `fin_limit_deg` fins and a buoyancy error.
pub fn vehicle(s: &Scenario) -> Prestero {
    let mut p = common::remus100_params();
    p.buoyancy = p.weight + s.buoyancy_error;
    Prestero::new(p, common::actuators(s.fin_limit_deg)).unwrap()
}

/// Run `ctrl` on scenario `s`; `each` sees (t, output δs, state after the step).
pub fn run<C: Controller>(s: &Scenario, ctrl: &mut C) -> Outcome {
    run_with(s, ctrl, |_, _, _| {})
}

/// [`run`] with a per-step hook (t, controller, plant state before the step).
pub fn run_with<C: Controller>(
    s: &Scenario,
    ctrl: &mut C,
    mut each: impl FnMut(f64, &mut C, &PlantState),
) -> Outcome {
    let plant = SixDof::new(vehicle(s));
    let env = Environment {
        current_ned: Vector3::from(s.current_ned),
        ..Environment::default()
    };
    let h = 0.01;
    let n = (s.t_end / h).round() as usize;
    let mut x = PlantState::default();
    x.eta[2] = s.z0.unwrap_or_else(|| s.reference(0.0).z_d[0]);
    x.nu[0] = s.u0;
    let mut o = Outcome {
        rms_after_60: f64::INFINITY,
        max_after_60: 0.0,
        max_cmd_delta_s: 0.0,
        max_cmd_delta_s_first_s: 0.0,
        max_theta: 0.0,
        min_z: x.eta[2],
        min_u_after_20: f64::INFINITY,
        diverged_at: None,
        unhealthy_steps: 0,
        non_finite_command: false,
    };
    let (mut sum, mut count) = (0.0, 0usize);
    for k in 0..n {
        let t = k as f64 * h;
        each(t, ctrl, &x);
        let r = s.reference(t);
        let e = x.eta[2] - r.z_d[0];
        if !x.is_finite() || x.eta[4].abs() > 80f64.to_radians() || e.abs() > 100.0 {
            o.diverged_at = Some(t);
            break;
        }
        if t >= 60.0 {
            sum += e * e;
            count += 1;
            o.max_after_60 = o.max_after_60.max(e.abs());
        }
        o.max_theta = o.max_theta.max(x.eta[4].abs());
        o.min_z = o.min_z.min(x.eta[2]);
        if t >= 20.0 {
            o.min_u_after_20 = o.min_u_after_20.min(x.nu[0]);
        }
        let out = ctrl.step(&Measurement::still_water(t, x.eta, x.nu), &r, h);
        if out.health != Health::Ok {
            o.unhealthy_steps += 1;
        }
        o.non_finite_command |= !out.command.is_finite();
        let ds = out.command.delta_s.abs();
        o.max_cmd_delta_s = o.max_cmd_delta_s.max(ds);
        if t < 1.0 {
            o.max_cmd_delta_s_first_s = o.max_cmd_delta_s_first_s.max(ds);
        }
        x.actuators = plant.actuators().step(&x.actuators, &out.command, h);
        x = Integrator::Rk4.step(|t, st| plant.derivative(t, st, &env), t, &x, h);
    }
    if o.diverged_at.is_none() && count > 0 {
        o.rms_after_60 = (sum / count as f64).sqrt();
    }
    o
}
