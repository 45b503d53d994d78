//! The controller side of a run, as a vehicle computer would hold it: the depth law, the
//! heading and speed laws beside it, the input guard and the supervisor's fallbacks, updated once per
//! control period with a measurement. The executor drives it from the simulated sensors; the
//! controller FMU (crate `auvdive-fmi`) drives it from an FMI master's inputs.

use crate::controller::AnyController;
use crate::events::EventLog;
use crate::scenario::Scenario;
use crate::supervisor::{Frame, Supervisor};
use auvdive_core::controllers::guard::InputGuard;
use auvdive_core::controllers::heading::HeadingController;
use auvdive_core::controllers::speed::SpeedController;
use auvdive_core::controllers::{Health, Measurement, Reference};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;

/// The controllers of one run and what they last commanded.
#[derive(Debug, Clone)]
pub struct ControlLoop {
    controller: AnyController,
    heading: Option<HeadingController>,
    speed: Option<SpeedController>,
    guard: Option<InputGuard>,
    supervisor: Supervisor,
    names: Vec<&'static str>,
    /// Depth diagnostics first (`n_depth` of them), then the heading law's (`n_heading`), then
    /// the speed law's.
    diagnostics: Vec<f64>,
    n_depth: usize,
    n_heading: usize,
    command: Actuators,
    health: Health,
}

impl ControlLoop {
    /// The control loop of `scenario` around `controller` (its own, or another one for
    /// comparisons), before its first update: zero command, health ok.
    pub fn new(scenario: &Scenario, controller: AnyController) -> Self {
        let names = scenario.diagnostic_names(&controller);
        let n_depth = controller.diagnostic_names().len();
        let stern_limit = scenario.plant.actuators().stern_plane.limit;
        let heading = scenario.heading.for_controller(&controller);
        Self {
            n_heading: heading.map_or(0, |_| {
                auvdive_core::controllers::heading::HeadingDiagnostics::NAMES.len()
            }),
            heading,
            speed: scenario.speed,
            // Validated at load, so construction cannot fail; a failure would mean no guard.
            guard: InputGuard::new(scenario.guard, scenario.settings.ts).ok(),
            supervisor: Supervisor::new(scenario.fallbacks, stern_limit),
            diagnostics: vec![0.0; names.len()],
            names,
            n_depth,
            controller,
            command: Actuators::default(),
            health: Health::Ok,
        }
    }

    /// One control period at `t` with measurement `m`, reference `reference` and period `ts`
    /// \[s\]; `x` is the plant as the supervisor's fin watch sees it. On a refused frame the
    /// controller is not called: its adaptation is frozen and the command held (unless a
    /// fallback takes over). Returns the first non-finite diagnostic, if any.
    pub fn update(
        &mut self,
        t: f64,
        m: Measurement,
        x: &PlantState,
        reference: &Reference,
        ts: f64,
        events: &mut EventLog,
    ) -> Option<&'static str> {
        let (controller, heading, speed) =
            (&mut self.controller, &mut self.heading, &mut self.speed);
        let (depth, others) = self.diagnostics.split_at_mut(self.n_depth);
        let (heading_diag, speed_diag) = others.split_at_mut(self.n_heading);
        let frame = Frame {
            t,
            dt: ts,
            x,
            r: reference,
        };
        (self.command, self.health) = self.supervisor.control(
            &frame,
            m,
            self.guard.as_mut(),
            events,
            (self.command, self.health),
            |m, checked| {
                let (mut command, health) = if checked {
                    controller.step_checked(m, reference, ts, depth)
                } else {
                    controller.step(m, reference, ts, depth)
                };
                if let Some(s) = speed.as_mut() {
                    command.n = speed_step(s, m.u_r, ts, speed_diag);
                }
                let Some(h) = heading.as_mut() else {
                    return (command, health);
                };
                let out = h.step(m, reference, ts);
                command.delta_r = out.delta_r;
                heading_diag.copy_from_slice(&out.diagnostics.values());
                let health = if health == Health::Ok {
                    out.health
                } else {
                    health
                };
                (command, health)
            },
        );
        if auvdive_core::math::all_finite_values(&self.diagnostics) {
            return None;
        }
        self.diagnostics
            .iter()
            .zip(&self.names)
            .find(|(v, _)| !v.is_finite())
            .map(|(_, n)| *n)
    }

    /// The command held since the last update.
    pub fn command(&self) -> &Actuators {
        &self.command
    }

    /// The health of the last update.
    pub fn health(&self) -> Health {
        self.health
    }

    /// The diagnostics of the last update, named by [`Self::names`].
    pub fn diagnostics(&self) -> &[f64] {
        &self.diagnostics
    }

    /// The diagnostic names: the depth controller's, then the heading law's, then the speed law's.
    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// The depth controller (for analyses of its internals).
    pub fn controller(&self) -> &AnyController {
        &self.controller
    }
}

/// The speed law's update and its diagnostics, out of line: inlined, it grew the supervisor's
/// closure enough to cost every run about 40 instructions a step, a speed law or none.
#[inline(never)]
fn speed_step(s: &mut SpeedController, u_r: f64, ts: f64, diagnostics: &mut [f64]) -> f64 {
    let n = s.step(u_r, ts);
    diagnostics.copy_from_slice(&s.diagnostics().values());
    n
}
