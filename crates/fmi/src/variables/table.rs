//! The per-kind tables: which variables each FMU kind has, with their start values.

use super::*;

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
        let eta = ETA.iter().zip(x.eta.iter()).enumerate();
        let eta = eta.map(|(i, (row, v))| (row, *v, Slot::Eta(i)));
        let nu = NU.iter().zip(x.nu.iter()).enumerate();
        let nu = nu.map(|(i, (row, v))| (row, *v, Slot::Nu(i)));
        for ((name, unit, what), v, slot) in eta.chain(nu) {
            let start = (causality != Causality::Output).then_some(v);
            let description = format!("{what}{suffix}");
            self.push(*name, causality, true, start, Some(unit), description, slot);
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

fn derivative_unit(unit: Option<&str>) -> Option<&'static str> {
    match unit? {
        "m" => Some("m/s"),
        "rad" => Some("rad/s"),
        "m/s" => Some("m/s2"),
        "rad/s" => Some("rad/s2"),
        _ => None,
    }
}
