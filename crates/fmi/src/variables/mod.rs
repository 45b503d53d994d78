//! The variables of each FMU kind, as one table: `modelDescription.xml` is written from it and
//! the library maps value references through it, so the two cannot disagree.

use auvdive_core::controllers::Reference;
use auvdive_sim::scenario::Scenario;

mod table;
pub use table::variables;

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

/// The numeric keys of the scenario's `[controller]` table (its depth law with every default
/// filled in, and its heading law) with their values: the FMU's parameters. Arrays, strings
/// and booleans are not parameters (they stay as exported).
pub fn controller_parameters(scenario: &Scenario) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    if let Some(value) = controller_table(scenario) {
        flatten("controller", &value, &mut out);
    }
    out
}

/// The scenario's `[controller]` table as its FMU parameters name it (robust gains flat).
fn controller_table(scenario: &Scenario) -> Option<toml::Value> {
    let mut value = toml::Value::try_from(&scenario.file.controller).ok()?;
    merge_robust_gains_tables(&mut value);
    Some(value)
}

/// True when the parameter `key` (`controller.…`) is written as an integer in the file.
pub fn is_integer_parameter(scenario: &Scenario, key: &str) -> bool {
    let Some(value) = controller_table(scenario) else {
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

/// The robust controller's gains as one flat table: its FMU parameters keep the names of the
/// release before the gains' tables (`controller.gains.k1`); a value set goes into its table
/// (`KeyPath::resolve_flat_gains`).
fn merge_robust_gains_tables(controller: &mut toml::Value) {
    if !auvdive_sim::key_path::is_robust_table(controller) {
        return;
    }
    let Some(gains) = controller
        .get_mut("gains")
        .and_then(toml::Value::as_table_mut)
    else {
        return;
    };
    let tables = std::mem::take(gains);
    for (_, table) in tables {
        if let toml::Value::Table(fields) = table {
            gains.extend(fields);
        }
    }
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
