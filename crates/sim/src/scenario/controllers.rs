//! The `[controller]` section of a scenario, by kind: its schema and how it builds a validated
//! controller of core's registry. A new controller kind adds its variant and its build arm
//! here (and its line in core's registry).

use super::Scenario;
use crate::controller::AnyController;
use crate::error::Result;
use crate::toml_input::TomlSource;
use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisBlock, BasisPreset, Bounding, DerivativeMode,
};
use auvdive_core::controllers::{
    Backstepping, BacksteppingGains, DepthPid, DepthPidGains, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions, NnBacksteppingRobust, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, OpenLoop, OpenLoopSegment, PvsAutopilot, PvsAutopilotGains,
    PvsAutopilotOptions, ReferenceFilter, SlidingMode, SlidingModeGains,
};
use auvdive_core::math::deg2rad;
use auvdive_core::state::Actuators;
use auvdive_core::vehicles::RigidBodyModel;
use serde::{Deserialize, Serialize};

/// One open-loop segment: from `t` on, command these.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentFile {
    /// Start time \[s\].
    pub t: f64,
    /// Stern plane \[deg\].
    #[serde(default)]
    pub delta_s_deg: f64,
    /// Rudder \[deg\].
    #[serde(default)]
    pub delta_r_deg: f64,
    /// Propeller \[rpm\].
    #[serde(default)]
    pub rpm: f64,
}

/// The controller, by kind.
// Parsed once per scenario: the robust gains' size is not worth a Box in every match.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ControllerSection {
    /// A schedule of commands.
    OpenLoop {
        /// Segments sorted by `t`.
        schedule: Vec<SegmentFile>,
    },
    /// Cascaded depth PID (pitch-command cascade).
    DepthPid {
        /// Gains (defaults hold REMUS at 1.5 m/s).
        #[serde(default)]
        gains: DepthPidGains,
    },
    /// The paper's neural-network adaptive backstepping (Li, Lee & Jun 2004, eqs. 11–42).
    NnBackstepping {
        /// Design parameters (defaults: eq. 43, REMUS M_uuδs, u₀ = 1.5 m/s).
        #[serde(default)]
        gains: NnBacksteppingGains,
        /// `paper` (the printed terms, default) or `complete`.
        #[serde(default)]
        mode: DerivativeMode,
        /// `paper` (signed bounding functions, default) or `abs`.
        #[serde(default)]
        bounding: Bounding,
        /// A preset name (`paper-69`, `unique-34`, `diving`) or a list of block names.
        #[serde(default)]
        basis: BasisSpec,
    },
    /// Fossen's PythonVehicleSimulator depth (successive loop closure) and heading (integral
    /// sliding mode) autopilot, with the peer's gains as defaults.
    PvsAutopilot {
        /// Gains.
        #[serde(default)]
        gains: PvsAutopilotGains,
        /// `peer` (the peer's low-passed depth reference, default) or `none` (z_d directly,
        /// with the dive-rate feed-forward).
        #[serde(default)]
        reference_filter: ReferenceFilter,
    },
    /// The paper's design made saturation-aware (docs/robust-controller.md).
    NnBacksteppingRobust {
        /// Gains (defaults for REMUS 100 with 20° fins).
        #[serde(default)]
        gains: NnBacksteppingRobustGains,
        /// The basis; default the 18-entry longitudinal basis without v̇.
        #[serde(default)]
        basis: Option<BasisSpec>,
    },
    /// A sliding-mode depth controller (baseline).
    SlidingMode {
        /// Gains.
        #[serde(default)]
        gains: SlidingModeGains,
    },
    /// Plain (non-adaptive) backstepping on the nominal model (baseline).
    Backstepping {
        /// Gains.
        #[serde(default)]
        gains: BacksteppingGains,
    },
    /// LQR with integral action on the depth error, designed from the scenario's vehicle at
    /// trim and scheduled on the speed through water (baseline; docs/trim-linearize.md).
    Lqr {
        /// Design weights and limits.
        #[serde(default)]
        gains: crate::analysis::lqr::LqrDesign,
    },
}

/// The basis Φ of the network: a preset name or a list of named blocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BasisSpec {
    /// A preset: `paper-69` (eq. 41 literally), `unique-34`, `diving`.
    Preset(String),
    /// Block names, e.g. `["v", "v_dot", "v_unique", "b3"]`.
    Blocks(Vec<String>),
}

impl Default for BasisSpec {
    fn default() -> Self {
        Self::Preset("paper-69".into())
    }
}

/// Build and validate the controller of a `[controller]` section on its own, exactly as a
/// scenario does (for hosts that embed a controller without a scenario: the C ABI). `lqr` is
/// designed from a vehicle: use [`build_controller_for`].
pub fn build_controller(src: &TomlSource, section: &ControllerSection) -> Result<AnyController> {
    controller(src, section)
}

/// What building a controller may need of its scenario.
#[derive(Debug, Clone, Copy)]
pub struct ControllerContext<'a> {
    /// The vehicle: the peer's autopilot takes its rudder and stern-plane signs, `lqr` is
    /// designed on it.
    pub vehicle: &'a crate::vehicle::VehicleModel,
    /// Buoyancy added to the vehicle for an `lqr` design \[N\].
    pub buoyancy_delta: f64,
    /// Controller period \[s\].
    pub ts: f64,
}

impl Scenario {
    /// The context the scenario's controllers are built in (`compare` builds others in it).
    pub fn controller_context(&self) -> ControllerContext<'_> {
        ControllerContext {
            vehicle: self.plant.vehicle(),
            buoyancy_delta: -self.file.vehicle.buoyancy_error_n,
            ts: self.settings.ts,
        }
    }
}

/// [`build_controller`] in `context`: laws written for one rudder or stern-plane convention
/// (the peer's autopilot) get the vehicle's signs (N_uuδr, M_uuδs); `lqr` is designed from
/// the vehicle and the controller period.
pub fn build_controller_for(
    src: &TomlSource,
    section: &ControllerSection,
    context: &ControllerContext,
) -> Result<AnyController> {
    let vehicle = context.vehicle;
    let mut section = section.clone();
    match &mut section {
        ControllerSection::Lqr { gains } => return lqr_controller(src, gains, context),
        ControllerSection::PvsAutopilot { gains, .. } => {
            gains.rudder_sign = if vehicle.n_uu_delta_r() < 0.0 {
                -1.0
            } else {
                1.0
            };
            gains.stern_plane_sign = if vehicle.m_uu_delta_s() > 0.0 {
                -1.0
            } else {
                1.0
            };
        }
        _ => {}
    }
    controller(src, &section)
}

fn lqr_controller(
    src: &TomlSource,
    gains: &crate::analysis::lqr::LqrDesign,
    d: &ControllerContext,
) -> Result<AnyController> {
    let g = crate::analysis::lqr::design(d.vehicle, d.buoyancy_delta, d.ts, gains)
        .map_err(|e| src.invalid(&format!("controller.gains.{}", e.key), e.value, &e.message))?;
    auvdive_core::controllers::Lqr::new(g)
        .map(AnyController::Lqr)
        .map_err(|e| src.param_error("controller.gains", &e))
}

fn controller(src: &TomlSource, c: &ControllerSection) -> Result<AnyController> {
    match c {
        ControllerSection::OpenLoop { schedule } => open_loop(src, schedule),
        ControllerSection::DepthPid { gains } => DepthPid::new(*gains)
            .map(AnyController::DepthPid)
            .map_err(|e| src.param_error("controller.gains", &e)),
        ControllerSection::NnBackstepping {
            gains,
            mode,
            bounding,
            basis,
        } => {
            let basis = nn_basis(src, basis)?;
            let options = NnBacksteppingOptions {
                mode: *mode,
                bounding: *bounding,
                basis,
            };
            NnBackstepping::new(*gains, options)
                .map(AnyController::NnBackstepping)
                .map_err(|e| src.param_error("controller.gains", &e))
        }
        ControllerSection::PvsAutopilot {
            gains,
            reference_filter,
        } => PvsAutopilot::with_options(
            *gains,
            PvsAutopilotOptions {
                reference_filter: *reference_filter,
            },
        )
        .map(AnyController::PvsAutopilot)
        .map_err(|e| src.param_error("controller.gains", &e)),
        ControllerSection::NnBacksteppingRobust { gains, basis } => {
            let options = match basis {
                Some(b) => NnBacksteppingRobustOptions {
                    basis: nn_basis(src, b)?,
                },
                None => NnBacksteppingRobustOptions::default(),
            };
            NnBacksteppingRobust::new(*gains, options)
                .map(AnyController::NnBacksteppingRobust)
                .map_err(|e| src.param_error(&robust_gains_table(src, e.name), &e))
        }
        ControllerSection::SlidingMode { gains } => SlidingMode::new(*gains)
            .map(AnyController::SlidingMode)
            .map_err(|e| src.param_error("controller.gains", &e)),
        ControllerSection::Backstepping { gains } => Backstepping::new(*gains)
            .map(AnyController::Backstepping)
            .map_err(|e| src.param_error("controller.gains", &e)),
        ControllerSection::Lqr { .. } => Err(src.invalid(
            "controller.kind",
            "\"lqr\"",
            "is designed from a vehicle: it needs a scenario",
        )),
    }
}

/// Where the robust gain `name` is written: directly under `controller.gains` when the file
/// has it there (the flat form), else in its table (`controller.gains.limits`).
fn robust_gains_table(src: &TomlSource, name: &str) -> String {
    match NnBacksteppingRobustGains::table_of(name) {
        Some(t) if src.locate(&format!("controller.gains.{name}")).is_none() => {
            format!("controller.gains.{t}")
        }
        _ => "controller.gains".into(),
    }
}

/// The gains of an `nn-backstepping-robust` controller written directly under
/// `controller.gains` (the form before the tables, deprecated): each as written, and the key
/// it is now (`controller.gains.k1` → `controller.gains.design.k1`).
pub fn flat_robust_gains(src: &TomlSource) -> Vec<(String, String)> {
    src.keys_of("controller.gains")
        .into_iter()
        .filter_map(|k| {
            NnBacksteppingRobustGains::table_of(&k).map(|t| {
                (
                    format!("controller.gains.{k}"),
                    format!("controller.gains.{t}.{k}"),
                )
            })
        })
        .collect()
}

/// The `open-loop` schedule: 1 to `OPEN_LOOP_MAX_SEGMENTS` segments with increasing start
/// times, fins within ±90° (the file's degrees, radians inside).
fn open_loop(src: &TomlSource, schedule: &[SegmentFile]) -> Result<AnyController> {
    if schedule.is_empty() || schedule.len() > auvdive_core::controllers::OPEN_LOOP_MAX_SEGMENTS {
        return Err(src.invalid(
            "controller.schedule",
            schedule.len(),
            &format!(
                "must hold 1 to {} segments",
                auvdive_core::controllers::OPEN_LOOP_MAX_SEGMENTS
            ),
        ));
    }
    let mut segs = Vec::with_capacity(schedule.len());
    for (i, s) in schedule.iter().enumerate() {
        let k = |n: &str| format!("controller.schedule.{i}.{n}");
        let t = src.non_negative(&k("t"), s.t)?;
        if let Some(prev) = segs.last().map(|p: &OpenLoopSegment| p.t_start)
            && t <= prev
        {
            return Err(src.invalid(
                &k("t"),
                t,
                &format!("must be > the previous segment's t = {prev}"),
            ));
        }
        segs.push(OpenLoopSegment {
            t_start: t,
            command: Actuators {
                delta_s: deg2rad(src.in_range(&k("delta_s_deg"), s.delta_s_deg, -90.0, 90.0)?),
                delta_r: deg2rad(src.in_range(&k("delta_r_deg"), s.delta_r_deg, -90.0, 90.0)?),
                n: src.in_range(&k("rpm"), s.rpm, -1e5, 1e5)?,
            },
        });
    }
    // Checked above, so construction cannot fail.
    let ol = OpenLoop::new(&segs)
        .ok_or_else(|| src.invalid("controller.schedule", segs.len(), "is not a valid schedule"))?;
    Ok(AnyController::OpenLoop(ol))
}

fn nn_basis(src: &TomlSource, spec: &BasisSpec) -> Result<Basis> {
    match spec {
        BasisSpec::Preset(name) => {
            BasisPreset::from_name(name)
                .map(Basis::preset)
                .ok_or_else(|| {
                    let known: Vec<_> = BasisPreset::ALL.iter().map(|p| p.name()).collect();
                    src.invalid(
                        "controller.basis",
                        format!("{name:?}"),
                        &format!("is not a basis preset (known: {})", known.join(", ")),
                    )
                })
        }
        BasisSpec::Blocks(names) => {
            let mut blocks = Vec::with_capacity(names.len());
            for (i, n) in names.iter().enumerate() {
                let b = BasisBlock::from_name(n).ok_or_else(|| {
                    let known: Vec<_> = BasisBlock::ALL.iter().map(|b| b.name()).collect();
                    src.invalid(
                        &format!("controller.basis.{i}"),
                        format!("{n:?}"),
                        &format!("is not a basis block (known: {})", known.join(", ")),
                    )
                })?;
                blocks.push(b);
            }
            Basis::from_blocks(&blocks).map_err(|e| src.param_error("controller.basis", &e))
        }
    }
}

#[cfg(test)]
mod tests;
