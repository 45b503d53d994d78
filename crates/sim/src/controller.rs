//! Dispatch over the controllers a scenario can name: the one `match` over controller kinds.

use auvdive_core::controllers::{
    Backstepping, BacksteppingDiagnostics, Controller, DepthPid, DepthPidDiagnostics, Diagnostics,
    Health, Lqr, LqrDiagnostics, Measurement, NnBackstepping, NnBacksteppingDiagnostics,
    NnBacksteppingRobust, NnBacksteppingRobustDiagnostics, NoDiagnostics, OpenLoop, PvsAutopilot,
    PvsAutopilotDiagnostics, Reference, SlidingMode, SlidingModeDiagnostics,
};
use auvdive_core::state::Actuators;

/// The controllers a scenario can name: (kind, one line).
pub const CONTROLLERS: &[(&str, &str)] = &[
    ("open-loop", "a schedule of fin and propeller commands"),
    (
        "depth-pid",
        "cascaded depth PID: PI depth -> pitch command, PD pitch -> stern plane",
    ),
    (
        "nn-backstepping",
        "the paper's NN adaptive backstepping (Li, Lee & Jun 2004)",
    ),
    (
        "nn-backstepping-robust",
        "the paper's design made saturation-aware (docs/robust-controller.md)",
    ),
    ("sliding-mode", "sliding-mode depth controller (baseline)"),
    (
        "backstepping",
        "plain backstepping on the nominal model (baseline)",
    ),
    (
        "pvs-autopilot",
        "PythonVehicleSimulator's depth + heading autopilot (Fossen)",
    ),
    (
        "lqr",
        "LQR with depth integral, designed at trim, scheduled on u_r (baseline)",
    ),
];

/// A controller built from a scenario. (The open-loop schedule is a fixed-capacity array so
/// the core needs no allocator; the variants stay unboxed where they are stepped hot.)
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyController {
    /// Open-loop schedule.
    OpenLoop(OpenLoop),
    /// Cascaded depth PID.
    DepthPid(DepthPid),
    /// The paper's controller.
    NnBackstepping(Box<NnBackstepping>),
    /// The saturation-aware form of the paper's controller.
    NnBacksteppingRobust(Box<NnBacksteppingRobust>),
    /// Sliding-mode baseline.
    SlidingMode(SlidingMode),
    /// Plain backstepping baseline.
    Backstepping(Backstepping),
    /// The peer's autopilot.
    PvsAutopilot(PvsAutopilot),
    /// The scheduled LQR baseline.
    Lqr(Box<Lqr>),
}

fn step_typed<C: Controller>(
    c: &mut C,
    m: &Measurement,
    r: &Reference,
    dt: f64,
    diagnostics: &mut [f64],
) -> (Actuators, Health) {
    let out = c.step(m, r, dt);
    out.diagnostics.write_values(diagnostics);
    (out.command, out.health)
}

impl AnyController {
    /// The controller's name as written in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::OpenLoop(_) => "open-loop",
            Self::DepthPid(_) => "depth-pid",
            Self::NnBackstepping(_) => "nn-backstepping",
            Self::NnBacksteppingRobust(_) => "nn-backstepping-robust",
            Self::SlidingMode(_) => "sliding-mode",
            Self::Backstepping(_) => "backstepping",
            Self::PvsAutopilot(_) => "pvs-autopilot",
            Self::Lqr(_) => "lqr",
        }
    }

    /// True when the controller commands the rudder itself (a heading loop of its own or a
    /// schedule); the others leave δr = 0 to the heading channel ([`crate::heading`]).
    pub fn steers(&self) -> bool {
        matches!(
            self,
            Self::OpenLoop(_) | Self::DepthPid(_) | Self::PvsAutopilot(_)
        )
    }

    /// Which form of the controller this is, where a kind has several (`compare`'s `form`
    /// column); empty for a kind with one form.
    pub fn form(&self) -> String {
        match self {
            Self::PvsAutopilot(c) => format!(
                "reference_filter = {}, rudder sign {:+} (vehicle)",
                c.options().reference_filter.name(),
                c.gains().rudder_sign
            ),
            _ => String::new(),
        }
    }

    /// Names of the diagnostic columns.
    pub fn diagnostic_names(&self) -> &'static [&'static str] {
        match self {
            Self::OpenLoop(_) => NoDiagnostics::NAMES,
            Self::DepthPid(_) => DepthPidDiagnostics::NAMES,
            Self::NnBackstepping(_) => NnBacksteppingDiagnostics::NAMES,
            Self::NnBacksteppingRobust(_) => NnBacksteppingRobustDiagnostics::NAMES,
            Self::SlidingMode(_) => SlidingModeDiagnostics::NAMES,
            Self::Backstepping(_) => BacksteppingDiagnostics::NAMES,
            Self::PvsAutopilot(_) => PvsAutopilotDiagnostics::NAMES,
            Self::Lqr(_) => LqrDiagnostics::NAMES,
        }
    }

    /// One control period; diagnostics go to `diagnostics` (len = `diagnostic_names().len()`).
    pub fn step(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
        diagnostics: &mut [f64],
    ) -> (Actuators, Health) {
        match self {
            Self::OpenLoop(c) => step_typed(c, m, r, dt, diagnostics),
            Self::DepthPid(c) => step_typed(c, m, r, dt, diagnostics),
            Self::NnBackstepping(c) => step_typed(c.as_mut(), m, r, dt, diagnostics),
            Self::NnBacksteppingRobust(c) => step_typed(c.as_mut(), m, r, dt, diagnostics),
            Self::SlidingMode(c) => step_typed(c, m, r, dt, diagnostics),
            Self::Backstepping(c) => step_typed(c, m, r, dt, diagnostics),
            Self::PvsAutopilot(c) => step_typed(c, m, r, dt, diagnostics),
            Self::Lqr(c) => step_typed(c.as_mut(), m, r, dt, diagnostics),
        }
    }
}
