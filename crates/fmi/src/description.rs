//! `modelDescription.xml` from the variable table.

use crate::variables::{Causality, FmuKind, Type, UNITS, Variable, is_state, state_index};
use auvdive_sim::scenario::Scenario;
use std::fmt::Write;

/// The model identifier: the shared library's name inside the FMU
/// (`binaries/<platform>/auvdive.so`), the same for every kind.
pub const MODEL_IDENTIFIER: &str = "auvdive";

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' | '\r' | '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A number as XML writes it: the shortest text that reads back as the same f64.
fn number(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else if v > 0.0 {
        "INF".into()
    } else if v < 0.0 {
        "-INF".into()
    } else {
        "NaN".into()
    }
}

fn variable(out: &mut String, v: &Variable, all: &[Variable]) {
    let element = match v.ty {
        Type::Float64 => "Float64",
        Type::Int32 => "Int32",
    };
    let causality = match v.causality {
        Causality::Independent => "independent",
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    };
    let variability = match (v.causality, v.continuous) {
        (Causality::Parameter, _) => "fixed",
        (_, true) => "continuous",
        (_, false) => "discrete",
    };
    let _ = write!(
        out,
        "    <{element} name=\"{}\" valueReference=\"{}\" causality=\"{causality}\" \
         variability=\"{variability}\" description=\"{}\"",
        escape(&v.name),
        v.vr,
        escape(&v.description)
    );
    match (v.causality, v.start) {
        (Causality::Independent | Causality::Input, _) => {}
        (Causality::Parameter, _) | (_, Some(_)) => out.push_str(" initial=\"exact\""),
        (_, None) => out.push_str(" initial=\"calculated\""),
    }
    if let Some(unit) = v.unit {
        let _ = write!(out, " unit=\"{}\"", escape(unit));
    }
    if let Some(i) = derivative_of(v) {
        let state = all.iter().find(|s| state_index(&s.slot) == Some(i));
        if let Some(s) = state {
            let _ = write!(out, " derivative=\"{}\"", s.vr);
        }
    }
    if let Some(start) = v.start {
        let _ = write!(out, " start=\"{}\"", number(start));
    }
    out.push_str("/>\n");
}

fn derivative_of(v: &Variable) -> Option<usize> {
    match v.slot {
        crate::variables::Slot::StateDerivative(i) => Some(i),
        _ => None,
    }
}

/// `<UnitDefinitions>` (every unit of the tables) and `<LogCategories>`.
fn units_and_log_categories(out: &mut String) {
    out.push_str("  <UnitDefinitions>\n");
    for unit in UNITS {
        let _ = writeln!(out, "    <Unit name=\"{}\"/>", escape(unit));
    }
    out.push_str("  </UnitDefinitions>\n");
    out.push_str("  <LogCategories>\n");
    out.push_str(
        "    <Category name=\"logStatusError\" description=\"refused calls and bad values\"/>\n",
    );
    out.push_str("    <Category name=\"logEvents\" description=\"how a run ended\"/>\n");
    out.push_str("  </LogCategories>\n");
}

/// `<ModelStructure>`: the outputs, the state derivatives and the initial unknowns.
fn model_structure(out: &mut String, variables: &[Variable]) {
    out.push_str("  <ModelStructure>\n");
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let _ = writeln!(out, "    <Output valueReference=\"{}\"/>", v.vr);
    }
    for v in variables.iter().filter(|v| derivative_of(v).is_some()) {
        let _ = writeln!(
            out,
            "    <ContinuousStateDerivative valueReference=\"{}\"/>",
            v.vr
        );
    }
    for v in variables.iter().filter(|v| {
        (v.causality == Causality::Output && v.start.is_none()) || derivative_of(v).is_some()
    }) {
        let _ = writeln!(out, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
    }
    out.push_str("  </ModelStructure>\n");
}

/// The `modelDescription.xml` of a `kind` FMU of `scenario` with `variables`;
/// `token` is the instantiation token the library checks.
pub fn model_description(
    kind: FmuKind,
    scenario: &Scenario,
    variables: &[Variable],
    token: &str,
) -> String {
    let s = &scenario.settings;
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" \
         description=\"{}\" generationTool=\"auvdive {}\" variableNamingConvention=\"flat\">",
        escape(&format!("{} ({})", scenario.name(), kind.name())),
        escape(token),
        escape(&format!(
            "auvdive {} FMU of scenario {}: {}",
            kind.name(),
            scenario.name(),
            scenario.file.description
        )),
        env!("CARGO_PKG_VERSION"),
    );
    // What each kind offers: model exchange, saved states, and its internal step.
    let (model_exchange, saves_state, internal_step) = match kind {
        FmuKind::Controller => (false, true, s.ts),
        FmuKind::Vehicle => (true, true, s.h),
        FmuKind::ClosedLoop => (false, false, s.h),
    };
    let id =
        format!("modelIdentifier=\"{MODEL_IDENTIFIER}\" canGetAndSetFMUState=\"{saves_state}\"");
    if model_exchange {
        let _ = writeln!(out, "  <ModelExchange {id}/>");
    }
    let _ = writeln!(
        out,
        "  <CoSimulation {id} fixedInternalStepSize=\"{}\" \
         canHandleVariableCommunicationStepSize=\"true\"/>",
        number(internal_step)
    );
    units_and_log_categories(&mut out);
    let step = match kind {
        FmuKind::Controller => s.ts,
        FmuKind::Vehicle | FmuKind::ClosedLoop => s.h * s.record_every as f64,
    };
    let _ = writeln!(
        out,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        number(s.t_final),
        number(step)
    );
    out.push_str("  <ModelVariables>\n");
    for v in variables {
        variable(&mut out, v, variables);
    }
    out.push_str("  </ModelVariables>\n");
    model_structure(&mut out, variables);
    out.push_str("</fmiModelDescription>\n");
    debug_assert!(variables.iter().filter(|v| is_state(&v.slot)).count() <= 12);
    out
}
