//! One FMU instance in safe Rust: its mode, its variables' values and the engine of its kind.
//! The fmi3 functions (`ffi.rs`) check pointers and translate to and from these calls; every
//! refusal here is an `Err` with the message the logger gets.

use crate::package::{SCENARIO_RESOURCE, VEHICLE_RESOURCE, load_resources, parse_token};
use crate::variables::{FmuKind, Slot, Type, Variable, reference_value, set_reference, variables};
use auvdive_core::controllers::{Measurement, Reference};
use auvdive_core::nalgebra::Vector3;
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;
use auvdive_sim::control_loop::ControlLoop;
use auvdive_sim::events::EventLog;
use auvdive_sim::executor::{Observer, Row, RunState, step_plant};
use auvdive_sim::scenario::{Override, Scenario};
use std::path::Path;

/// Refusals carry their message.
pub type Refusal = String;

/// The FMI state machine, as far as these FMUs need it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation: parameters and start values may be set.
    Instantiated,
    /// Between Enter- and ExitInitializationMode.
    Initialization,
    /// Stepping (co-simulation) or integrating (model exchange).
    Running,
    /// After fmi3Terminate.
    Terminated,
}

struct NoObserver;
impl Observer for NoObserver {
    fn observe(&mut self, _row: &Row<'_>) {}
}

self_cell::self_cell!(
    /// The whole scenario running: the scenario and the run that borrows it.
    struct ClosedLoop {
        owner: Scenario,
        #[covariant]
        dependent: RunState,
    }
    impl {Debug}
);

/// The controller kind's engine: the control loop and what it was last given.
#[derive(Debug, Clone)]
struct ControllerEngine {
    control: ControlLoop,
    events: EventLog,
}

#[derive(Debug)]
enum Engine {
    /// Before ExitInitializationMode.
    None,
    Controller(Box<ControllerEngine>),
    /// The vehicle kind's plant state.
    Vehicle(PlantState),
    ClosedLoop(Box<ClosedLoop>),
}

/// What a step reports back to the master.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepResult {
    /// The run has ended: the master should stop.
    pub terminate: bool,
    /// How it ended, for the logger.
    pub message: Option<String>,
}

/// The values a master sets: measurements, references, commands, current.
#[derive(Debug, Clone, Copy, Default)]
struct Inputs {
    m: Measurement,
    reference: Reference,
    command: Actuators,
    current: Vector3<f64>,
}

/// A snapshot for fmi3GetFMUState.
#[derive(Debug, Clone)]
pub struct Saved {
    time: f64,
    inputs: Inputs,
    engine: SavedEngine,
}

#[derive(Debug, Clone)]
enum SavedEngine {
    None,
    Controller(Box<ControllerEngine>),
    Vehicle(PlantState),
}

/// One instance.
#[derive(Debug)]
pub struct Instance {
    kind: FmuKind,
    /// True for a model-exchange instance (vehicle only).
    model_exchange: bool,
    scenario_text: String,
    vehicle_text: String,
    /// Parameters set so far, in order, as `--set` overrides.
    overrides: Vec<Override>,
    /// The scenario with the overrides (what the next initialisation runs).
    scenario: Scenario,
    vars: Vec<Variable>,
    mode: Mode,
    time: f64,
    inputs: Inputs,
    engine: Engine,
}

fn read(dir: &Path, name: &str) -> Result<String, Refusal> {
    let path = dir.join(name);
    std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
}

fn inputs_at_start(s: &Scenario) -> Inputs {
    let x = &s.initial;
    Inputs {
        m: Measurement {
            t: 0.0,
            eta: x.eta,
            nu: x.nu,
            u_r: x.nu[0],
        },
        reference: s.reference.sample(0.0),
        command: x.actuators,
        current: s.environment.current_ned,
    }
}

/// How many steps of `h` make `step`, or a refusal.
fn steps_in(step: f64, h: f64, what: &str) -> Result<u64, Refusal> {
    let n = (step / h).round();
    if !(step.is_finite() && n >= 1.0 && (n * h - step).abs() <= 1e-9 * step.max(h)) {
        return Err(format!(
            "fmi3DoStep: communicationStepSize = {step} s must be a whole multiple of the \
             {what} {h} s"
        ));
    }
    Ok(n as u64)
}

impl Instance {
    /// Instantiate from the FMU's `resources` directory and its instantiation token.
    pub fn new(resources: &Path, token: &str, model_exchange: bool) -> Result<Self, Refusal> {
        let Some((kind, hash)) = parse_token(token) else {
            return Err(format!(
                "instantiationToken {token:?} is not an auvdive token (auvdive:KIND:HASH)"
            ));
        };
        if model_exchange && kind != FmuKind::Vehicle {
            return Err(format!(
                "a {} FMU is co-simulation only; model exchange is the vehicle's",
                kind.name()
            ));
        }
        let scenario_text = read(resources, SCENARIO_RESOURCE)?;
        let vehicle_text = read(resources, VEHICLE_RESOURCE)?;
        let scenario = load_resources(&scenario_text, &vehicle_text).map_err(|e| e.to_string())?;
        if scenario.hash != hash {
            return Err(format!(
                "instantiationToken {token:?} does not match the scenario in {} (hash {})",
                resources.display(),
                scenario.hash
            ));
        }
        Ok(Self {
            kind,
            model_exchange,
            vars: variables(kind, &scenario),
            inputs: inputs_at_start(&scenario),
            scenario,
            scenario_text,
            vehicle_text,
            overrides: Vec::new(),
            mode: Mode::Instantiated,
            time: 0.0,
            engine: Engine::None,
        })
    }

    fn variable(&self, vr: u32) -> Result<&Variable, Refusal> {
        self.vars
            .get(vr as usize)
            .ok_or_else(|| format!("no variable has valueReference {vr}"))
    }

    /// Refuse `vr` unless it is a variable of type `ty`.
    pub fn check_type(&self, vr: u32, ty: Type) -> Result<(), Refusal> {
        let v = self.variable(vr)?;
        if v.ty != ty {
            return Err(format!(
                "{} (valueReference {vr}) is a {:?} variable",
                v.name, v.ty
            ));
        }
        Ok(())
    }

    /// fmi3EnterInitializationMode.
    pub fn enter_initialization(&mut self, start: f64) -> Result<(), Refusal> {
        if self.mode != Mode::Instantiated {
            return Err(format!(
                "fmi3EnterInitializationMode in mode {:?}",
                self.mode
            ));
        }
        if start != 0.0 {
            return Err(format!(
                "startTime = {start} s: auvdive scenarios start at 0 s"
            ));
        }
        self.mode = Mode::Initialization;
        Ok(())
    }

    /// fmi3ExitInitializationMode: build the engine from the scenario with its parameters.
    pub fn exit_initialization(&mut self) -> Result<(), Refusal> {
        if self.mode != Mode::Initialization {
            return Err(format!(
                "fmi3ExitInitializationMode in mode {:?}",
                self.mode
            ));
        }
        let s = &self.scenario;
        self.engine = match self.kind {
            FmuKind::Controller => Engine::Controller(Box::new(ControllerEngine {
                control: ControlLoop::new(s, s.controller.clone()),
                events: EventLog::new(&[]),
            })),
            FmuKind::Vehicle => Engine::Vehicle(s.initial),
            FmuKind::ClosedLoop => Engine::ClosedLoop(Box::new(ClosedLoop::new(s.clone(), |s| {
                let mut run = RunState::new(s, s.controller.clone());
                run.visit(&mut NoObserver);
                run
            }))),
        };
        self.mode = Mode::Running;
        Ok(())
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) {
        self.mode = Mode::Terminated;
    }

    /// fmi3Reset: back to the instantiated state, parameters at their exported values.
    pub fn reset(&mut self) -> Result<(), Refusal> {
        let scenario =
            load_resources(&self.scenario_text, &self.vehicle_text).map_err(|e| e.to_string())?;
        self.inputs = inputs_at_start(&scenario);
        self.vars = variables(self.kind, &scenario);
        self.scenario = scenario;
        self.overrides.clear();
        self.mode = Mode::Instantiated;
        self.time = 0.0;
        self.engine = Engine::None;
        Ok(())
    }

    /// fmi3GetFloat64 / fmi3GetInt32 of one variable.
    pub fn get(&self, vr: u32) -> Result<f64, Refusal> {
        let v = self.variable(vr)?;
        let i = &self.inputs;
        if let Some(r) = reference_value(&i.reference, &v.slot) {
            return Ok(match &self.engine {
                Engine::ClosedLoop(c) => {
                    reference_value(c.borrow_dependent().reference(), &v.slot).unwrap_or(r)
                }
                _ => r,
            });
        }
        let value = match (&v.slot, &self.engine) {
            (Slot::Time, _) => self.time,
            (Slot::Parameter(key), _) => self.parameter(key),
            (Slot::Eta(k), Engine::Vehicle(x)) => x.eta[*k],
            (Slot::Nu(k), Engine::Vehicle(x)) => x.nu[*k],
            (Slot::Eta(k), Engine::ClosedLoop(c)) => c.borrow_dependent().state().eta[*k],
            (Slot::Nu(k), Engine::ClosedLoop(c)) => c.borrow_dependent().state().nu[*k],
            (Slot::Eta(k), _) if self.kind == FmuKind::Controller => i.m.eta[*k],
            (Slot::Nu(k), _) if self.kind == FmuKind::Controller => i.m.nu[*k],
            (Slot::Eta(k), _) => self.scenario.initial.eta[*k],
            (Slot::Nu(k), _) => self.scenario.initial.nu[*k],
            (Slot::SurgeThroughWater, _) => i.m.u_r,
            (Slot::Current(k), _) => i.current[*k],
            (Slot::SternCommand | Slot::RudderCommand | Slot::PropellerCommand, _) => {
                let c = self.command();
                match v.slot {
                    Slot::SternCommand => c.delta_s,
                    Slot::RudderCommand => c.delta_r,
                    _ => c.n,
                }
            }
            (Slot::Stern | Slot::Rudder | Slot::Propeller | Slot::Thrust, _) => {
                let x = self.plant_state();
                match v.slot {
                    Slot::Stern => x.actuators.delta_s,
                    Slot::Rudder => x.actuators.delta_r,
                    Slot::Propeller => x.actuators.n,
                    _ => self.scenario.plant.thrust(&x),
                }
            }
            (Slot::Health, _) => self.control().map_or(0.0, |c| c.health().code()),
            (Slot::Diagnostic(k), _) => self
                .control()
                .and_then(|c| c.diagnostics().get(*k).copied())
                .unwrap_or(0.0),
            (Slot::StateDerivative(k), Engine::Vehicle(_)) => {
                let d = self.derivative(&self.plant_state());
                if *k < 6 {
                    d.eta_dot[*k]
                } else {
                    d.nu_dot[*k - 6]
                }
            }
            (Slot::StateDerivative(_), _) => 0.0,
            _ => return Err(format!("{} cannot be read", v.name)),
        };
        Ok(value)
    }

    fn control(&self) -> Option<&ControlLoop> {
        match &self.engine {
            Engine::Controller(e) => Some(&e.control),
            Engine::ClosedLoop(c) => Some(c.borrow_dependent().control()),
            _ => None,
        }
    }

    fn command(&self) -> Actuators {
        match (self.kind, self.control()) {
            (FmuKind::Vehicle, _) => self.inputs.command,
            (_, Some(c)) => *c.command(),
            (_, None) => Actuators::default(),
        }
    }

    /// The plant as it stands (the start state before initialisation); in model exchange
    /// with the fins where [`Self::fins_at_inputs`] puts them.
    fn plant_state(&self) -> PlantState {
        let mut x = match &self.engine {
            Engine::Vehicle(x) => *x,
            Engine::ClosedLoop(c) => *c.borrow_dependent().state(),
            _ => self.scenario.initial,
        };
        if self.model_exchange {
            x.actuators = self.fins_at_inputs();
        }
        x
    }

    /// Model exchange has no actuator dynamics: the fins sit at their commands, limited.
    fn fins_at_inputs(&self) -> Actuators {
        let fins = self.scenario.plant.actuators();
        let c = &self.inputs.command;
        Actuators {
            delta_s: c
                .delta_s
                .clamp(-fins.stern_plane.limit, fins.stern_plane.limit),
            delta_r: c.delta_r.clamp(-fins.rudder.limit, fins.rudder.limit),
            n: c.n,
        }
    }

    fn parameter(&self, key: &str) -> f64 {
        crate::variables::controller_parameters(&self.scenario)
            .into_iter()
            .find(|(k, _)| k == key)
            .map_or(f64::NAN, |(_, v)| v)
    }

    /// The model-exchange derivative at `x` (fins as in [`Self::plant_state`]).
    fn derivative(&self, x: &PlantState) -> auvdive_core::state::StateDerivative {
        let mut env = self.scenario.environment;
        env.current_ned = self.inputs.current;
        self.scenario.plant.derivative(self.time, x, &env)
    }

    /// fmi3SetFloat64 of one variable: an input, or a parameter (validated like the file:
    /// a refused value leaves the parameter as it was).
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), Refusal> {
        let v = self.variable(vr)?;
        if !value.is_finite() {
            return Err(format!("{} = {value}: must be finite", v.name));
        }
        if v.ty != Type::Float64 && value.fract() != 0.0 {
            return Err(format!("{} = {value}: must be a whole number", v.name));
        }
        if let Slot::Parameter(key) = &v.slot {
            let key = key.clone();
            return self.set_parameter(&key, value);
        }
        if self.mode == Mode::Terminated {
            return Err(format!("{} set after fmi3Terminate", v.name));
        }
        // Borrowed apart: the table is read while the inputs change (no copy per call).
        let Self {
            vars,
            inputs: i,
            kind,
            ..
        } = self;
        let v = &vars[vr as usize];
        if set_reference(&mut i.reference, &v.slot, value) {
            return Ok(());
        }
        match v.slot {
            Slot::Eta(k) if *kind == FmuKind::Controller => i.m.eta[k] = value,
            Slot::Nu(k) if *kind == FmuKind::Controller => i.m.nu[k] = value,
            Slot::SurgeThroughWater => i.m.u_r = value,
            Slot::Current(k) => i.current[k] = value,
            Slot::SternCommand if *kind == FmuKind::Vehicle => i.command.delta_s = value,
            Slot::RudderCommand if *kind == FmuKind::Vehicle => i.command.delta_r = value,
            Slot::PropellerCommand if *kind == FmuKind::Vehicle => i.command.n = value,
            _ => return Err(format!("{} is not an input or a parameter", v.name)),
        }
        Ok(())
    }

    fn set_parameter(&mut self, key: &str, value: f64) -> Result<(), Refusal> {
        if self.mode != Mode::Instantiated && self.mode != Mode::Initialization {
            return Err(format!(
                "{key} is a fixed parameter: set it before fmi3ExitInitializationMode"
            ));
        }
        // The file's integer keys take integers; the rest are floats.
        let text = if self.parameter(key).fract() == 0.0 && is_integer_key(&self.scenario, key) {
            format!("{key}={}", value as i64)
        } else {
            format!("{key}={value:?}")
        };
        let o = Override::parse(&text).map_err(|e| e.to_string())?;
        let mut overrides = self.overrides.clone();
        overrides.push(o);
        let src = auvdive_sim::toml_input::TomlSource::new(
            format!("resources/{SCENARIO_RESOURCE}"),
            self.scenario_text.as_str(),
        );
        let vehicle = auvdive_sim::toml_input::TomlSource::new(
            format!("resources/{VEHICLE_RESOURCE}"),
            self.vehicle_text.as_str(),
        );
        let scenario =
            Scenario::from_source_with_vehicle(&src, Path::new("."), &overrides, Some(&vehicle))
                .map_err(|e| format!("parameter {key} = {value} refused: {e}"))?;
        self.overrides = overrides;
        self.scenario = scenario;
        Ok(())
    }

    /// fmi3DoStep from `t` over `step`.
    pub fn do_step(&mut self, t: f64, step: f64) -> Result<StepResult, Refusal> {
        if self.mode != Mode::Running || self.model_exchange {
            return Err(format!("fmi3DoStep in mode {:?}", self.mode));
        }
        if (t - self.time).abs() > 1e-9 * t.abs().max(1.0) {
            return Err(format!(
                "fmi3DoStep at currentCommunicationPoint = {t} s, but the FMU is at {} s",
                self.time
            ));
        }
        let st = &self.scenario.settings;
        let (ts, h) = (st.ts, st.h);
        let mut result = StepResult::default();
        match &mut self.engine {
            Engine::Controller(e) => {
                let n = steps_in(step, ts, "controller period")?;
                for j in 0..n {
                    let tj = t + j as f64 * ts;
                    let mut m = self.inputs.m;
                    m.t = tj;
                    // The fins as commanded: the supervisor's fin watch, were it on, would
                    // see these (a controller FMU carries no fallbacks).
                    let x = PlantState {
                        eta: m.eta,
                        nu: m.nu,
                        actuators: *e.control.command(),
                    };
                    let reference = self.inputs.reference;
                    if let Some(bad) = e.control.update(tj, m, &x, &reference, ts, &mut e.events) {
                        result.terminate = true;
                        result.message = Some(format!(
                            "at t = {tj} s the controller's {bad} is not finite: the run is over"
                        ));
                        break;
                    }
                }
            }
            Engine::Vehicle(x) => {
                let n = steps_in(step, h, "plant step h")?;
                let mut s = self.scenario.clone();
                s.environment.current_ned = self.inputs.current;
                for j in 0..n {
                    *x = step_plant(&s, x, &self.inputs.command, t + j as f64 * h);
                }
                if let Some(bad) = (0..6).find(|&k| !x.eta[k].is_finite() || !x.nu[k].is_finite()) {
                    result.terminate = true;
                    result.message = Some(format!("the vehicle's state {bad} is not finite"));
                }
            }
            Engine::ClosedLoop(c) => {
                let n = steps_in(step, h, "plant step h")?;
                c.with_dependent_mut(|_, run| {
                    for _ in 0..n {
                        if run.outcome().is_some() {
                            break;
                        }
                        run.advance();
                        run.visit(&mut NoObserver);
                    }
                    if let Some(o) = run.outcome() {
                        result.terminate = true;
                        result.message = Some(format!("the run ended: {}", o.describe()));
                    }
                });
            }
            Engine::None => return Err("fmi3DoStep before initialisation".into()),
        }
        self.time = t + step;
        Ok(result)
    }

    /// The number of continuous states (model exchange).
    pub fn continuous_states(&self) -> usize {
        if self.model_exchange { 12 } else { 0 }
    }

    /// fmi3SetTime.
    pub fn set_time(&mut self, t: f64) -> Result<(), Refusal> {
        if !t.is_finite() {
            return Err(format!("fmi3SetTime({t}): must be finite"));
        }
        self.time = t;
        Ok(())
    }

    /// fmi3GetContinuousStates: [η, ν].
    pub fn get_states(&self, out: &mut [f64]) -> Result<(), Refusal> {
        let x = self.plant_state();
        self.check_states(out.len())?;
        for (k, o) in out.iter_mut().enumerate() {
            *o = if k < 6 { x.eta[k] } else { x.nu[k - 6] };
        }
        Ok(())
    }

    /// fmi3SetContinuousStates.
    pub fn set_states(&mut self, values: &[f64]) -> Result<(), Refusal> {
        self.check_states(values.len())?;
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("fmi3SetContinuousStates: {v} is not finite"));
        }
        let Engine::Vehicle(x) = &mut self.engine else {
            return Err("fmi3SetContinuousStates before initialisation".into());
        };
        for (k, v) in values.iter().enumerate() {
            if k < 6 {
                x.eta[k] = *v;
            } else {
                x.nu[k - 6] = *v;
            }
        }
        Ok(())
    }

    /// fmi3GetContinuousStateDerivatives.
    pub fn get_derivatives(&self, out: &mut [f64]) -> Result<(), Refusal> {
        self.check_states(out.len())?;
        let d = self.derivative(&self.plant_state());
        for (k, o) in out.iter_mut().enumerate() {
            *o = if k < 6 { d.eta_dot[k] } else { d.nu_dot[k - 6] };
        }
        if let Some(k) = out.iter().position(|v| !v.is_finite()) {
            return Err(format!("the derivative of state {k} is not finite"));
        }
        Ok(())
    }

    fn check_states(&self, n: usize) -> Result<(), Refusal> {
        if !self.model_exchange || n != 12 {
            return Err(format!(
                "{n} continuous states asked; this instance has {}",
                self.continuous_states()
            ));
        }
        Ok(())
    }

    /// fmi3GetFMUState.
    pub fn save(&self) -> Result<Saved, Refusal> {
        let engine = match &self.engine {
            Engine::None => SavedEngine::None,
            Engine::Controller(e) => SavedEngine::Controller(e.clone()),
            Engine::Vehicle(x) => SavedEngine::Vehicle(*x),
            Engine::ClosedLoop(_) => {
                return Err("the closed-loop FMU cannot save its state".into());
            }
        };
        Ok(Saved {
            time: self.time,
            inputs: self.inputs,
            engine,
        })
    }

    /// fmi3SetFMUState.
    pub fn restore(&mut self, saved: &Saved) -> Result<(), Refusal> {
        self.engine = match &saved.engine {
            SavedEngine::None => Engine::None,
            SavedEngine::Controller(e) => Engine::Controller(e.clone()),
            SavedEngine::Vehicle(x) => Engine::Vehicle(*x),
        };
        self.mode = match self.engine {
            Engine::None => Mode::Instantiated,
            _ => Mode::Running,
        };
        self.time = saved.time;
        self.inputs = saved.inputs;
        Ok(())
    }
}

/// True when the scenario file writes `key` as an integer.
fn is_integer_key(s: &Scenario, key: &str) -> bool {
    let Ok(value) = toml::Value::try_from(&s.file.controller) else {
        return false;
    };
    let mut v = &value;
    for part in key.split('.').skip(1) {
        match v.get(part) {
            Some(next) => v = next,
            None => return false,
        }
    }
    v.is_integer()
}
