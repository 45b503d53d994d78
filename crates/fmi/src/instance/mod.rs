//! One FMU instance in safe Rust: its mode, its variables' values and the engine of its kind.
//! The fmi3 functions (`ffi.rs`) check pointers and translate to and from these calls; every
//! refusal here is an `Err` with the message the logger gets.

mod model_exchange;
mod step;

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
        if scenario.hash() != hash {
            return Err(format!(
                "instantiationToken {token:?} does not match the scenario in {} (hash {})",
                resources.display(),
                scenario.hash()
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
        // The file's integer keys take whole values as integers (any other value is written
        // as it is, and refused by the key's check); the rest are floats.
        let integer = crate::variables::is_integer_parameter(&self.scenario, key);
        let text = if integer && value.fract() == 0.0 {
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
}
