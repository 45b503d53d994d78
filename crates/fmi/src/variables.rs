//! The variables of each FMU kind, as one table: `modelDescription.xml` is written from it and
//! the library maps value references through it, so the two cannot disagree.

use auvdive_core::controllers::Reference;
use auvdive_sim::scenario::Scenario;

/// What an FMU holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmuKind {
    /// The scenario's control loop (co-simulation): measurements and references in, fin and
    /// propeller commands out; one communication step is one controller period.
    Controller,
    /// The scenario's plant (model exchange, and co-simulation with the project's integrator):
    /// commands in, η and ν out.
    Vehicle,
    /// The whole scenario as one co-simulation FMU.
    ClosedLoop,
}

impl FmuKind {
    /// The name at the interface (`--what`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Controller => "controller",
            Self::Vehicle => "vehicle",
            Self::ClosedLoop => "closed-loop",
        }
    }

    /// The kind named `name` (`controller`, `vehicle`, `closed-loop`).
    pub fn parse(name: &str) -> Option<Self> {
        [Self::Controller, Self::Vehicle, Self::ClosedLoop]
            .into_iter()
            .find(|k| k.name() == name)
    }
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable (time).
    Independent,
    /// Set before initialisation.
    Parameter,
    /// Set by the master.
    Input,
    /// Read by the master.
    Output,
    /// A model-exchange state derivative.
    Local,
}

/// The FMI type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// `Float64`.
    Float64,
    /// `Int32` (the health code).
    Int32,
}

/// What a variable is bound to.
#[derive(Debug, Clone, PartialEq)]
pub enum Slot {
    /// Time \[s\].
    Time,
    /// η\[i\]: x, y, z \[m\], φ, θ, ψ \[rad\].
    Eta(usize),
    /// ν\[i\]: u, v, w \[m/s\], p, q, r \[rad/s\].
    Nu(usize),
    /// Surge speed through water u_r \[m/s\].
    SurgeThroughWater,
    /// The depth reference and its derivatives z_d, ż_d, z̈_d, z⃛_d.
    DepthReference(usize),
    /// Desired heading ψ_d \[rad\].
    HeadingReference,
    /// Desired yaw rate and its derivative.
    YawRateReference(usize),
    /// Desired propeller speed \[rpm\].
    PropellerReference,
    /// Commanded stern plane \[rad\].
    SternCommand,
    /// Commanded rudder \[rad\].
    RudderCommand,
    /// Commanded propeller speed \[rpm\].
    PropellerCommand,
    /// Stern-plane position \[rad\].
    Stern,
    /// Rudder position \[rad\].
    Rudder,
    /// Propeller speed \[rpm\].
    Propeller,
    /// Thrust \[N\].
    Thrust,
    /// Ocean current in NED \[m/s\].
    Current(usize),
    /// The controller's health code (0 ok; see `health` in timeseries.csv).
    Health,
    /// A controller diagnostic, by index.
    Diagnostic(usize),
    /// The derivative of continuous state `i` (η then ν), model exchange only.
    StateDerivative(usize),
    /// A numeric key of the scenario's `[controller]` table, by key path
    /// (`controller.gains.k1`), in the file's units.
    Parameter(String),
}

/// One variable of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name (the recorder's column name where there is one).
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
    /// Type.
    pub ty: Type,
    /// Continuous (true) or discrete; parameters are fixed.
    pub continuous: bool,
    /// Start value (inputs, parameters, exact outputs); `None` for calculated values.
    pub start: Option<f64>,
    /// SI unit, when it has one.
    pub unit: Option<&'static str>,
    /// One line on what it is.
    pub description: String,
    /// What it is bound to.
    pub slot: Slot,
}

const ETA: [(&str, &str, &str); 6] = [
    ("x", "m", "north position"),
    ("y", "m", "east position"),
    ("z", "m", "depth (positive down)"),
    ("phi", "rad", "roll angle"),
    ("theta", "rad", "pitch angle"),
    ("psi", "rad", "heading"),
];
const NU: [(&str, &str, &str); 6] = [
    ("u", "m/s", "surge speed over ground"),
    ("v", "m/s", "sway speed over ground"),
    ("w", "m/s", "heave speed over ground"),
    ("p", "rad/s", "roll rate"),
    ("q", "rad/s", "pitch rate"),
    ("r", "rad/s", "yaw rate"),
];
const DEPTH_REFERENCE: [(&str, &str); 4] = [
    ("z_d", "m"),
    ("z_d_dot", "m/s"),
    ("z_d_ddot", "m/s2"),
    ("z_d_dddot", "m/s3"),
];

/// Every unit the tables use (for `UnitDefinitions`).
pub const UNITS: &[&str] = &[
    "s", "m", "rad", "m/s", "rad/s", "rad/s2", "m/s2", "m/s3", "rpm", "N",
];

/// The value of `slot` in a reference.
pub fn reference_value(r: &Reference, slot: &Slot) -> Option<f64> {
    match *slot {
        Slot::DepthReference(i) => r.z_d.get(i).copied(),
        Slot::HeadingReference => Some(r.psi_d),
        Slot::YawRateReference(i) => r.r_d.get(i).copied(),
        Slot::PropellerReference => Some(r.n_d),
        _ => None,
    }
}

/// Set `slot` of a reference; false when `slot` is not a reference.
pub fn set_reference(r: &mut Reference, slot: &Slot, v: f64) -> bool {
    let target = match *slot {
        Slot::DepthReference(i) => r.z_d.get_mut(i),
        Slot::HeadingReference => Some(&mut r.psi_d),
        Slot::YawRateReference(i) => r.r_d.get_mut(i),
        Slot::PropellerReference => Some(&mut r.n_d),
        _ => None,
    };
    target.map(|t| *t = v).is_some()
}

/// Builds a table in value-reference order.
struct Table(Vec<Variable>);

impl Table {
    // One argument per column of the table it fills.
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: impl Into<String>,
        causality: Causality,
        continuous: bool,
        start: Option<f64>,
        unit: Option<&'static str>,
        description: impl Into<String>,
        slot: Slot,
    ) {
        let vr = self.0.len() as u32;
        self.0.push(Variable {
            name: name.into(),
            vr,
            causality,
            ty: if slot == Slot::Health {
                Type::Int32
            } else {
                Type::Float64
            },
            continuous,
            start,
            unit,
            description: description.into(),
            slot,
        });
    }

    fn state(&mut self, causality: Causality, scenario: &Scenario, suffix: &str) {
        let x = &scenario.initial;
        for (i, (name, unit, what)) in ETA.iter().enumerate() {
            let start = (causality != Causality::Output).then_some(x.eta[i]);
            let description = format!("{what}{suffix}");
            self.push(
                *name,
                causality,
                true,
                start,
                Some(unit),
                description,
                Slot::Eta(i),
            );
        }
        for (i, (name, unit, what)) in NU.iter().enumerate() {
            let start = (causality != Causality::Output).then_some(x.nu[i]);
            let description = format!("{what}{suffix}");
            self.push(
                *name,
                causality,
                true,
                start,
                Some(unit),
                description,
                Slot::Nu(i),
            );
        }
    }

    fn reference(&mut self, causality: Causality, scenario: &Scenario) {
        let r = scenario.reference.sample(0.0);
        let input = causality == Causality::Input;
        let mut put = |name: &str, unit, what: &str, slot: Slot| {
            let start = input.then(|| reference_value(&r, &slot)).flatten();
            self.push(name, causality, input, start, Some(unit), what, slot);
        };
        for (i, (name, unit)) in DEPTH_REFERENCE.iter().enumerate() {
            let what = [
                "depth reference",
                "its first derivative",
                "its second derivative",
            ];
            let what = what.get(i).copied().unwrap_or("its third derivative");
            put(name, unit, what, Slot::DepthReference(i));
        }
        put("psi_d", "rad", "heading reference", Slot::HeadingReference);
        put(
            "r_d",
            "rad/s",
            "yaw-rate reference",
            Slot::YawRateReference(0),
        );
        put(
            "r_d_dot",
            "rad/s2",
            "its derivative",
            Slot::YawRateReference(1),
        );
        put(
            "n_d",
            "rpm",
            "propeller speed reference",
            Slot::PropellerReference,
        );
    }

    fn commands(&mut self, causality: Causality, scenario: &Scenario) {
        let input = causality == Causality::Input;
        let a = &scenario.initial.actuators;
        let rows = [
            (
                "delta_s_cmd",
                "rad",
                "stern-plane command",
                Slot::SternCommand,
                a.delta_s,
            ),
            (
                "delta_r_cmd",
                "rad",
                "rudder command",
                Slot::RudderCommand,
                a.delta_r,
            ),
            (
                "n_cmd",
                "rpm",
                "propeller speed command",
                Slot::PropellerCommand,
                a.n,
            ),
        ];
        for (name, unit, what, slot, start) in rows {
            self.push(
                name,
                causality,
                input,
                input.then_some(start),
                Some(unit),
                what,
                slot,
            );
        }
    }

    fn actuators(&mut self) {
        let rows = [
            ("delta_s", "rad", "stern-plane position", Slot::Stern),
            ("delta_r", "rad", "rudder position", Slot::Rudder),
            ("n", "rpm", "propeller speed", Slot::Propeller),
            ("thrust", "N", "propeller thrust", Slot::Thrust),
        ];
        for (name, unit, what, slot) in rows {
            self.push(name, Causality::Output, true, None, Some(unit), what, slot);
        }
    }

    fn health_and_diagnostics(&mut self, scenario: &Scenario) {
        self.push(
            "health",
            Causality::Output,
            false,
            None,
            None,
            "controller health: 0 ok, 1 held bad input, 2 held bad dt, 3 held bad output, \
             4 held stale input",
            Slot::Health,
        );
        for (i, name) in scenario
            .diagnostic_names(&scenario.controller)
            .iter()
            .enumerate()
        {
            // A diagnostic keeps its timeseries.csv name unless a variable already has it
            // (pvs-autopilot's filtered psi_d beside the reference psi_d).
            let taken = self.0.iter().any(|v| v.name == *name);
            let name = if taken {
                format!("{name}.diagnostic")
            } else {
                (*name).to_owned()
            };
            self.push(
                name,
                Causality::Output,
                false,
                None,
                None,
                "controller diagnostic (as in timeseries.csv)",
                Slot::Diagnostic(i),
            );
        }
    }

    fn parameters(&mut self, scenario: &Scenario) {
        for (key, value) in controller_parameters(scenario) {
            let description = format!("[controller] key {key}, in the scenario file's units");
            let name = key.clone();
            self.push(
                name,
                Causality::Parameter,
                false,
                Some(value),
                None,
                description,
                Slot::Parameter(key),
            );
        }
    }
}

/// The numeric keys of the scenario's `[controller]` table (its depth law with every default
/// filled in, and its heading law) with their values: the FMU's parameters. Arrays, strings
/// and booleans are not parameters (they stay as exported).
pub fn controller_parameters(scenario: &Scenario) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    if let Ok(value) = toml::Value::try_from(&scenario.file.controller) {
        flatten("controller", &value, &mut out);
    }
    out
}

fn flatten(prefix: &str, value: &toml::Value, out: &mut Vec<(String, f64)>) {
    match value {
        toml::Value::Float(f) => out.push((prefix.to_owned(), *f)),
        toml::Value::Integer(i) => out.push((prefix.to_owned(), *i as f64)),
        toml::Value::Table(t) => {
            for (k, v) in t {
                flatten(&format!("{prefix}.{k}"), v, out);
            }
        }
        _ => {}
    }
}

/// The variables of a `kind` FMU of `scenario`, in value-reference order (0 is time).
pub fn variables(kind: FmuKind, scenario: &Scenario) -> Vec<Variable> {
    let mut t = Table(Vec::new());
    let time = "simulation time";
    t.push(
        "time",
        Causality::Independent,
        true,
        None,
        Some("s"),
        time,
        Slot::Time,
    );
    match kind {
        FmuKind::Controller => {
            t.state(Causality::Input, scenario, " (measured)");
            let u_r = "surge speed through water (measured; u in still water)";
            let u0 = Some(scenario.initial.nu[0]);
            t.push(
                "u_r",
                Causality::Input,
                true,
                u0,
                Some("m/s"),
                u_r,
                Slot::SurgeThroughWater,
            );
            t.reference(Causality::Input, scenario);
            t.commands(Causality::Output, scenario);
            t.health_and_diagnostics(scenario);
            t.parameters(scenario);
        }
        FmuKind::Vehicle => {
            t.commands(Causality::Input, scenario);
            let c = scenario.environment.current_ned;
            for (i, axis) in ["north", "east", "down"].iter().enumerate() {
                let name = format!("current_{}", &axis[..1]);
                let what = format!("ocean current, {axis} component");
                t.push(
                    name,
                    Causality::Input,
                    true,
                    Some(c[i]),
                    Some("m/s"),
                    what,
                    Slot::Current(i),
                );
            }
            t.state(Causality::Output, scenario, "");
            t.actuators();
            let states = t.0.iter().filter(|v| is_state(&v.slot)).count();
            for i in 0..states {
                let of = t.0.iter().find(|v| state_index(&v.slot) == Some(i));
                let (name, unit) = of.map_or((String::new(), None), |v| {
                    (format!("der({})", v.name), derivative_unit(v.unit))
                });
                let what = "time derivative of the state (model exchange)";
                t.push(
                    name,
                    Causality::Local,
                    true,
                    None,
                    unit,
                    what,
                    Slot::StateDerivative(i),
                );
            }
        }
        FmuKind::ClosedLoop => {
            t.state(Causality::Output, scenario, "");
            t.commands(Causality::Output, scenario);
            t.actuators();
            t.reference(Causality::Output, scenario);
            t.health_and_diagnostics(scenario);
            t.parameters(scenario);
        }
    }
    t.0
}

/// True for a continuous state (η and ν).
pub fn is_state(slot: &Slot) -> bool {
    state_index(slot).is_some()
}

/// The index of a continuous state in [η, ν].
pub fn state_index(slot: &Slot) -> Option<usize> {
    match *slot {
        Slot::Eta(i) => Some(i),
        Slot::Nu(i) => Some(6 + i),
        _ => None,
    }
}

fn derivative_unit(unit: Option<&str>) -> Option<&'static str> {
    match unit? {
        "m" => Some("m/s"),
        "rad" => Some("rad/s"),
        "m/s" => Some("m/s2"),
        "rad/s" => Some("rad/s2"),
        _ => None,
    }
}
