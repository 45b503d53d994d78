//! The executor: owns time. Each plant step h it records, lets the controller act every
//! Ts = k·h (zero-order hold between), moves the actuators and integrates the plant; after
//! each step it checks the envelope. A run that leaves its envelope is a result (an
//! [`Outcome`]), not an error, and no non-finite value ever reaches an observer.

use crate::control_loop::ControlLoop;
use crate::controller::AnyController;
use crate::events::{EventLog, MAX_FEASIBLE_FIN};
use crate::faults;
pub use crate::observer::{Observer, Row};
pub use crate::outcome::{Outcome, Violation};
use crate::scenario::{Scenario, Stepping, TimeTable};
use crate::sensors::Sensors;
use auvdive_core::controllers::{Health, Reference};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// How it ended.
    pub outcome: Outcome,
    /// Plant steps taken.
    pub steps: u64,
    /// Time of the last observed row \[s\].
    pub t_end: f64,
    /// Fault starts and ends and the controller's fallbacks, with their times.
    pub events: EventLog,
}

/// Column names of the state part of a row, for error reporting.
const ETA_NAMES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
const NU_NAMES: [&str; 6] = ["u", "v", "w", "p", "q", "r"];

/// The first non-finite state variable of `x`.
fn first_non_finite_state(x: &PlantState) -> Option<&'static str> {
    if x.is_finite() {
        return None;
    }
    for i in 0..6 {
        if !x.eta[i].is_finite() {
            return Some(ETA_NAMES[i]);
        }
        if !x.nu[i].is_finite() {
            return Some(NU_NAMES[i]);
        }
    }
    if !x.actuators.delta_s.is_finite() {
        return Some("delta_s");
    }
    if !x.actuators.delta_r.is_finite() {
        return Some("delta_r");
    }
    if !x.actuators.n.is_finite() {
        return Some("n");
    }
    None
}

fn check_envelope(s: &Scenario, t: f64, x: &PlantState, z_d: f64) -> Option<Outcome> {
    let e = &s.settings.envelope;
    let z = x.eta[2];
    let violated = |what| Some(Outcome::EnvelopeViolated { t, what });
    if x.eta[4].abs() > e.max_pitch {
        return violated(Violation::PitchLimit { theta: x.eta[4] });
    }
    if z < e.min_z {
        return violated(Violation::Surfaced { z });
    }
    if z > e.max_z {
        return violated(Violation::DepthLimit { z });
    }
    let diverged = |variable, value| Some(Outcome::Diverged { t, variable, value });
    if (z - z_d).abs() > e.max_depth_error {
        return diverged("depth_error", z - z_d);
    }
    for i in 0..3 {
        if x.nu[i].abs() > e.max_speed {
            return diverged(NU_NAMES[i], x.nu[i]);
        }
        if x.nu[i + 3].abs() > e.max_rate {
            return diverged(NU_NAMES[i + 3], x.nu[i + 3]);
        }
    }
    None
}

/// Advance the plant of `scenario` one step h from `x` at time `t` under `command` held.
pub fn step_plant(scenario: &Scenario, x: &PlantState, command: &Actuators, t: f64) -> PlantState {
    step_plant_tabulated(scenario, None, 0, x, command, t)
}

/// [`step_plant`] for step `k` of a run whose environment is tabulated in `table` (one that
/// fits `scenario`; `k` is read only with a table).
pub fn step_plant_tabulated(
    scenario: &Scenario,
    table: Option<&TimeTable>,
    k: u64,
    x: &PlantState,
    command: &Actuators,
    t: f64,
) -> PlantState {
    let (plant, env, h) = (&scenario.plant, &scenario.environment, scenario.settings.h);
    let faults = &scenario.faults;
    match scenario.settings.stepping {
        Stepping::Integrate(integrator) if faults.is_empty() => {
            let mut x0 = *x;
            x0.actuators = plant.actuators().step(&x.actuators, command, h);
            let at = |tt| scenario.environment_at(table, k, tt);
            plant.integrate_at(integrator, at, t, &x0, env, h)
        }
        Stepping::Integrate(integrator) => {
            // Faults act on the plant only (the controller sees their effect): on the
            // actuator positions, on the positions the forces see, and on the environment.
            let mut x0 = *x;
            x0.actuators = plant.actuators().step(&x.actuators, command, h);
            faults::apply_actuator_faults(faults, t, h, x, &mut x0, plant.actuators());
            if faults::propeller_lost(faults, t) {
                x0.actuators.n = 0.0;
            }
            let mut stopped = x0;
            stopped.actuators.n = 0.0;
            let env = faults::effective_environment(faults, t, env, plant.thrust(&stopped));
            integrator.step(
                |tt, s| plant.derivative(tt, &faults::effective_actuators(faults, t, s), &env),
                t,
                &x0,
                h,
            )
        }
        // Validated at load: peer stepping only exists for the fossen six-dof plant.
        Stepping::PeerEuler => plant.peer_step(x, command, env, h).unwrap_or(*x),
    }
}

/// One run in progress: the plant, the control loop and everything that changes from step to
/// step. [`run_with`] drives it to the end; a co-simulation master (the closed-loop FMU) drives
/// it one communication step at a time. The run is at step k once [`Self::visit`] has seen it.
#[derive(Debug, Clone)]
pub struct RunState<'s> {
    scenario: &'s Scenario,
    control: ControlLoop,
    /// The scenario's time table, if it fits it.
    time_table: Option<&'s TimeTable>,
    guidance: Option<crate::heading::Guidance<'s>>,
    /// Stern-plane and rudder limits \[rad\] of a fin that can be commanded infeasibly.
    fin_limits: Option<(f64, f64)>,
    sensors: Sensors,
    events: EventLog,
    x: PlantState,
    reference: Reference,
    k: u64,
    t_end: f64,
    /// How the run ended, once it has.
    outcome: Option<Outcome>,
    controlled: bool,
    recorded: Vec<f64>,
}

impl<'s> RunState<'s> {
    /// `scenario` at t = 0 with `controller` (a fresh copy of the scenario's, or another one
    /// for comparisons), before step 0 is visited.
    pub fn new(scenario: &'s Scenario, controller: AnyController) -> Self {
        let plant = &scenario.plant;
        // Only a fin whose limit lies past ±90° can be commanded infeasibly: check those runs.
        let fins = plant.actuators();
        let fin_limits = (fins.stern_plane.limit > MAX_FEASIBLE_FIN
            || fins.rudder.limit > MAX_FEASIBLE_FIN)
            .then_some((fins.stern_plane.limit, fins.rudder.limit));
        let control = ControlLoop::new(scenario, controller);
        let mut events = EventLog::new(&scenario.faults);
        if let Some(note) = scenario.no_trim_note() {
            events.note_no_trim(note);
        }
        let recorded =
            Vec::with_capacity(crate::recorder::STATE_COLUMNS.len() + control.names().len());
        Self {
            scenario,
            time_table: scenario.fitting_time_table(),
            guidance: scenario.reference.heading.guidance(),
            fin_limits,
            sensors: Sensors::new(&scenario.sensors, &scenario.faults, scenario.file.seed),
            events,
            x: scenario.initial,
            reference: Reference::default(),
            k: 0,
            t_end: 0.0,
            outcome: None,
            controlled: false,
            recorded,
            control,
        }
    }

    /// Visit the current step: check the state, let the controller act when its period is due,
    /// and show the row to `observer`. Returns false (and does not observe a row that holds a
    /// non-finite value) once the run has ended.
    pub fn visit(&mut self, observer: &mut impl Observer) -> bool {
        if self.outcome.is_some() {
            return false;
        }
        let (scenario, st) = (self.scenario, &self.scenario.settings);
        let k = self.k;
        let t = k as f64 * st.h;
        let mut reference = scenario.reference_at(self.time_table, k);
        if let Some(g) = &self.guidance {
            g.apply(&mut reference);
        }
        let non_finite = |variable| Outcome::EnvelopeViolated {
            t,
            what: Violation::NonFinite { variable },
        };
        // The diagnostics only change at a controller update and are checked right after it.
        if let Some(variable) = first_non_finite_state(&self.x) {
            self.outcome = Some(non_finite(variable));
            return false;
        }
        let stop = check_envelope(scenario, t, &self.x, reference.z_d[0]);
        if stop.is_none()
            && k.is_multiple_of(st.control_every)
            && let Some(variable) = self.control_update(t, &mut reference)
        {
            self.outcome = Some(non_finite(variable));
            return false;
        }
        let health = self.control.health();
        self.controlled |= health == Health::Ok;
        let mut row = Row {
            step: k,
            t,
            state: &self.x,
            command: self.control.command(),
            reference: &reference,
            health,
            diagnostics: self.control.diagnostics(),
            controller: self.control.controller(),
            plant: &scenario.plant,
            values: &[],
        };
        // Every recorded value (thrust, z_d, ... and any column added later) and the unrecorded
        // reference derivatives, before anything is observed. The state and the diagnostics
        // are known finite here, so when no observer wants the row, the command, the thrust and
        // the reference finite mean the whole row is; only otherwise is it formed.
        self.recorded.clear();
        if observer.wants_values() || !crate::finite::row_finite_given_state(&row) {
            crate::recorder::TimeSeries::values(&row, &mut self.recorded);
            if let Some(variable) =
                crate::finite::first_non_finite_column(&self.recorded, self.control.names())
                    .or_else(|| crate::finite::first_non_finite_reference(&reference))
            {
                self.outcome = Some(non_finite(variable));
                return false;
            }
        }
        self.events.record(t, health);
        row.values = &self.recorded;
        observer.observe(&row);
        self.t_end = t;
        self.reference = reference;
        if let Some(o) = stop {
            self.outcome = Some(o);
            return false;
        }
        if k == st.steps {
            self.outcome = Some(Outcome::Completed);
            return false;
        }
        true
    }

    /// A control period at `t`: sense, steer the guidance, update the controllers and note
    /// the fin command. Returns the diagnostic that came out non-finite, if one did.
    fn control_update(&mut self, t: f64, reference: &mut Reference) -> Option<&'static str> {
        let scenario = self.scenario;
        let x = &self.x;
        let current = faults::current_at(&scenario.faults, t, &scenario.environment);
        let m = self.sensors.measure(t, x, &current);
        self.events
            .note_water_track(t, self.sensors.water_track_lost());
        if let Some(g) = &mut self.guidance {
            g.update(&m);
            g.apply(reference);
        }
        let bad = self
            .control
            .update(t, m, x, reference, scenario.settings.ts, &mut self.events);
        if bad.is_some() {
            return bad;
        }
        // As the fins take it: a limited fin clamps the command, whatever the law asked.
        if let Some((s_lim, r_lim)) = self.fin_limits {
            let command = self.control.command();
            self.events.note_fin_command(
                t,
                command.delta_s.clamp(-s_lim, s_lim),
                command.delta_r.clamp(-r_lim, r_lim),
            );
        }
        None
    }

    /// Integrate the plant one step h under the held command (after a [`Self::visit`] that
    /// returned true).
    pub fn advance(&mut self) {
        let (k, t) = (self.k, self.k as f64 * self.scenario.settings.h);
        let command = self.control.command();
        self.x = step_plant_tabulated(self.scenario, self.time_table, k, &self.x, command, t);
        self.k += 1;
    }

    /// The step index k.
    pub fn step(&self) -> u64 {
        self.k
    }

    /// The plant state at step k.
    pub fn state(&self) -> &PlantState {
        &self.x
    }

    /// The reference of the last visited step.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The control loop (command, health, diagnostics of its last update).
    pub fn control(&self) -> &ControlLoop {
        &self.control
    }

    /// How the run ended, once it has.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// The report of the run so far (ended or not).
    pub fn finish(self) -> RunReport {
        let mut outcome = self.outcome.unwrap_or(Outcome::Completed);
        if outcome == Outcome::Completed && !self.controlled {
            outcome = Outcome::Held {
                health: crate::finite::health_name(self.control.health()),
            };
        }
        RunReport {
            outcome,
            steps: self.k,
            t_end: self.t_end,
            events: self.events,
        }
    }
}

/// Run `scenario` with `controller` (a fresh copy of the scenario's, or another one for
/// comparisons). `progress` is called with the step index every 10,000 steps.
pub fn run_with(
    scenario: &Scenario,
    controller: AnyController,
    observer: &mut impl Observer,
    progress: &mut dyn FnMut(u64),
) -> RunReport {
    let mut run = RunState::new(scenario, controller);
    while run.visit(observer) {
        if run.k.is_multiple_of(10_000) {
            progress(run.k);
        }
        run.advance();
    }
    run.finish()
}

/// Run `scenario` with its own controller.
pub fn run(
    scenario: &Scenario,
    observer: &mut impl Observer,
    progress: &mut dyn FnMut(u64),
) -> RunReport {
    run_with(scenario, scenario.controller.clone(), observer, progress)
}
