//! Run metrics, accumulated step by step (an [`Observer`]), so they need no stored series.

mod step_info;

pub use step_info::{
    DepthStep, RISE_TIME_LIMITS, SETTLING_THRESHOLD, StepInfo, StepInfoAccumulator,
};

use crate::faults::{Fault, current_at};
use crate::heading::HeadingReference;
use crate::observer::{Observer, Row};
use crate::reference::DepthTrajectory;
use crate::scenario::Scenario;
use crate::sensors::true_u_r;
use auvdive_core::actuators::ActuatorParams;
use auvdive_core::environment::Environment;
use auvdive_core::math::ssa;
use serde::Serialize;

/// |z − z_d| band of the settling time \[m\].
pub const SETTLING_BAND: f64 = 0.1;

/// The metrics of one run. Depth-error metrics start at `transient`; the others cover the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// Start of the depth-error window \[s\].
    pub transient: f64,
    /// RMS of z − z_d over t ≥ transient \[m\]; `None` when the run ended before it.
    pub rms_depth_error: Option<f64>,
    /// max |z − z_d| over t ≥ transient \[m\]; `None` when the run ended before it.
    pub max_depth_error: Option<f64>,
    /// max |θ| \[rad\].
    pub max_abs_theta: f64,
    /// Fraction of plant steps with the stern plane at its limit.
    pub saturation_fraction: f64,
    /// RMS stern-plane angle \[rad\] (control effort).
    pub control_effort: f64,
    /// Total variation Σ|Δδs| of the stern-plane angle \[rad\].
    pub delta_s_total_variation: f64,
    /// max |δs| \[rad\].
    pub max_abs_delta_s: f64,
    /// max |δs command| \[rad\] (a command beyond the fin limit shows here).
    pub max_abs_delta_s_cmd: f64,
    /// The time after which |z − z_d| stays within `settling_band` \[s\]; `None` if it never
    /// settles (or the run ended outside the band).
    pub settling_time: Option<f64>,
    /// RMS of the heading error ssa(ψ − ψ_d) over t ≥ transient \[rad\]; `None` when the run
    /// ended before it.
    pub rms_heading_error: Option<f64>,
    /// max |ssa(ψ − ψ_d)| over t ≥ transient \[rad\]; `None` when the run ended before it.
    pub max_heading_error: Option<f64>,
    /// IAE = ∫|z − z_d| dt over t ≥ transient, by the trapezoidal rule over the plant steps
    /// \[m·s\]; `None` when the run ended before it.
    pub iae_depth: Option<f64>,
    /// ISE = ∫(z − z_d)² dt over t ≥ transient \[m²·s\].
    pub ise_depth: Option<f64>,
    /// ITAE = ∫(t − transient)·|z − z_d| dt over t ≥ transient \[m·s²\].
    pub itae_depth: Option<f64>,
    /// IAE of the heading error ssa(ψ − ψ_d) \[rad·s\].
    pub iae_heading: Option<f64>,
    /// ISE of the heading error \[rad²·s\].
    pub ise_heading: Option<f64>,
    /// ITAE of the heading error \[rad·s²\].
    pub itae_heading: Option<f64>,
    /// python-control's `step_info` of the depth after a `step` depth reference (keys and
    /// definitions in [`StepInfo`]); `None` for other references or a run that ended before
    /// the step.
    pub step_info: Option<StepInfo>,
    /// The same characteristics of the heading after a `step` heading reference, on
    /// y = ssa(ψ − ψ0) (radians from ψ0, so a step through ±180° is measured across it; a step
    /// must be under 180°); `None` otherwise.
    pub heading_step_info: Option<StepInfo>,
    /// RMS of the speed error u_d − u_r (the speed through water) over t ≥ transient \[m/s\]
    /// when a speed law holds `[reference] speed_mps`; left out of `summary.json` otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_speed_error: Option<f64>,
    /// max |u_d − u_r| over t ≥ transient \[m/s\], likewise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_speed_error: Option<f64>,
}

/// The integral criteria IAE, ISE and ITAE of one error signal, by the trapezoidal rule.
#[derive(Debug, Clone, Copy, Default)]
struct Integrals {
    /// (t − t0, |e|) of the previous sample in the window.
    last: Option<(f64, f64)>,
    iae: f64,
    ise: f64,
    itae: f64,
}

impl Integrals {
    /// Add the sample `e` at `tt` = t − t0.
    fn add(&mut self, tt: f64, e: f64) {
        let a = e.abs();
        if let Some((t_prev, a_prev)) = self.last {
            let dt = tt - t_prev;
            self.iae += 0.5 * dt * (a + a_prev);
            self.ise += 0.5 * dt * (a * a + a_prev * a_prev);
            self.itae += 0.5 * dt * (tt * a + t_prev * a_prev);
        }
        self.last = Some((tt, a));
    }
}

/// Accumulates [`Metrics`].
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    transient: f64,
    settling_band: f64,
    last_outside: Option<f64>,
    first_t: Option<f64>,
    ended_outside: bool,
    max_ds_cmd: f64,
    stern_plane: ActuatorParams,
    n_err: u64,
    sum_e2: f64,
    max_e: f64,
    n: u64,
    max_theta: f64,
    saturated: u64,
    sum_ds2: f64,
    tv: f64,
    last_ds: Option<f64>,
    max_ds: f64,
    sum_psi_e2: f64,
    max_psi_e: f64,
    depth_integrals: Integrals,
    heading_integrals: Integrals,
    step: Option<StepInfoAccumulator>,
    /// ψ0 \[rad\] of a heading step and its accumulator.
    heading_step: Option<(f64, StepInfoAccumulator)>,
    /// u_d \[m/s\] of a run with a speed law, and what sets the true speed through water: the
    /// environment's current and the scheduled faults (a current step).
    speed: Option<(f64, Environment, Vec<Fault>)>,
    sum_u_e2: f64,
    max_u_e: f64,
}

impl MetricsAccumulator {
    /// The metrics of a run of `scenario`: its transient, its stern plane, and the step
    /// characteristics when its depth reference is a `step`.
    pub fn for_scenario(scenario: &Scenario) -> Self {
        use auvdive_core::vehicles::Plant;
        let mut m = Self::new(
            scenario.settings.transient,
            scenario.plant.actuators().stern_plane,
        );
        if let DepthTrajectory::Step { z0, z1, t_step } = scenario.reference.depth {
            m.step = Some(StepInfoAccumulator::new(DepthStep { z0, z1, t_step }));
        }
        if let HeadingReference::Step(psi0, psi1, t_step) = scenario.reference.heading {
            // Measured from ψ0 as y = ssa(ψ − ψ0), the step as ssa(ψ1 − ψ0): the short way.
            let turn = DepthStep {
                z0: 0.0,
                z1: ssa(psi1 - psi0),
                t_step,
            };
            m.heading_step = Some((psi0, StepInfoAccumulator::new(turn)));
        }
        m.speed = scenario
            .speed
            .map(|s| (s.u_d(), scenario.environment, scenario.faults.clone()));
        m
    }

    /// Metrics with the depth-error window from `transient` \[s\]; saturation against
    /// `stern_plane`'s limit.
    pub fn new(transient: f64, stern_plane: ActuatorParams) -> Self {
        Self {
            transient,
            settling_band: SETTLING_BAND,
            last_outside: None,
            first_t: None,
            ended_outside: false,
            max_ds_cmd: 0.0,
            stern_plane,
            n_err: 0,
            sum_e2: 0.0,
            max_e: 0.0,
            n: 0,
            max_theta: 0.0,
            saturated: 0,
            sum_ds2: 0.0,
            tv: 0.0,
            last_ds: None,
            max_ds: 0.0,
            sum_psi_e2: 0.0,
            max_psi_e: 0.0,
            depth_integrals: Integrals::default(),
            heading_integrals: Integrals::default(),
            step: None,
            heading_step: None,
            speed: None,
            sum_u_e2: 0.0,
            max_u_e: 0.0,
        }
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics {
        let div = |a: f64, n: u64| if n == 0 { 0.0 } else { a / n as f64 };
        Metrics {
            transient: self.transient,
            rms_depth_error: (self.n_err > 0).then(|| div(self.sum_e2, self.n_err).sqrt()),
            max_depth_error: (self.n_err > 0).then_some(self.max_e),
            max_abs_theta: self.max_theta,
            saturation_fraction: div(self.saturated as f64, self.n),
            control_effort: div(self.sum_ds2, self.n).sqrt(),
            delta_s_total_variation: self.tv,
            max_abs_delta_s: self.max_ds,
            max_abs_delta_s_cmd: self.max_ds_cmd,
            settling_time: if self.ended_outside || self.first_t.is_none() {
                None
            } else {
                Some(self.last_outside.unwrap_or(self.first_t.unwrap_or(0.0)))
            },
            rms_heading_error: (self.n_err > 0).then(|| div(self.sum_psi_e2, self.n_err).sqrt()),
            max_heading_error: (self.n_err > 0).then_some(self.max_psi_e),
            iae_depth: (self.n_err > 0).then_some(self.depth_integrals.iae),
            ise_depth: (self.n_err > 0).then_some(self.depth_integrals.ise),
            itae_depth: (self.n_err > 0).then_some(self.depth_integrals.itae),
            iae_heading: (self.n_err > 0).then_some(self.heading_integrals.iae),
            ise_heading: (self.n_err > 0).then_some(self.heading_integrals.ise),
            itae_heading: (self.n_err > 0).then_some(self.heading_integrals.itae),
            step_info: self.step.as_ref().and_then(StepInfoAccumulator::step_info),
            heading_step_info: self.heading_step.as_ref().and_then(|(_, s)| s.step_info()),
            rms_speed_error: self
                .speed
                .as_ref()
                .and((self.n_err > 0).then(|| div(self.sum_u_e2, self.n_err).sqrt())),
            max_speed_error: self
                .speed
                .as_ref()
                .and((self.n_err > 0).then_some(self.max_u_e)),
        }
    }
}

impl Observer for MetricsAccumulator {
    fn wants_values(&self) -> bool {
        false
    }

    fn observe(&mut self, row: &Row<'_>) {
        let e = row.state.eta[2] - row.reference.z_d[0];
        if row.t >= self.transient - 1e-12 {
            self.n_err += 1;
            self.sum_e2 += e * e;
            self.max_e = self.max_e.max(e.abs());
            let e_psi = ssa(row.state.eta[5] - row.reference.psi_d);
            self.sum_psi_e2 += e_psi * e_psi;
            self.max_psi_e = self.max_psi_e.max(e_psi.abs());
            self.depth_integrals.add(row.t - self.transient, e);
            self.heading_integrals.add(row.t - self.transient, e_psi);
            if let Some((u_d, env, faults)) = &self.speed {
                let e_u = u_d - true_u_r(row.state, &current_at(faults, row.t, env));
                self.sum_u_e2 += e_u * e_u;
                self.max_u_e = self.max_u_e.max(e_u.abs());
            }
        }
        if let Some(step) = &mut self.step {
            step.observe(row.t, row.state.eta[2]);
        }
        if let Some((psi0, step)) = &mut self.heading_step {
            step.observe(row.t, ssa(row.state.eta[5] - *psi0));
        }
        self.first_t.get_or_insert(row.t);
        let outside = e.abs() > self.settling_band;
        if outside {
            self.last_outside = Some(row.t);
        }
        self.ended_outside = outside;
        self.max_ds_cmd = self.max_ds_cmd.max(row.command.delta_s.abs());
        let ds = row.state.actuators.delta_s;
        self.n += 1;
        self.max_theta = self.max_theta.max(row.state.eta[4].abs());
        if self.stern_plane.is_saturated(ds) {
            self.saturated += 1;
        }
        self.sum_ds2 += ds * ds;
        self.max_ds = self.max_ds.max(ds.abs());
        if let Some(last) = self.last_ds {
            self.tv += (ds - last).abs();
        }
        self.last_ds = Some(ds);
    }
}
