//! Scenarios: how a run is set up, parsed from TOML and validated before anything runs.

pub mod controllers;
pub mod file;
mod initial;
mod overrides;
mod reference_spec;
mod sections;
mod settings;
mod texts;
mod time_table;
mod trim;
mod vehicle_section;

use initial::{initial, initial_fins_within_limits};
pub use overrides::Override;
pub use reference_spec::ReferenceSpec;
use reference_spec::reference;
use sections::{environment, validate_faults};
use settings::settings;
pub use settings::{Envelope, MAX_H, MAX_RECORDED_BYTES, MAX_STEPS, RunSettings, Stepping};
pub use texts::{STANDALONE_SCENARIO, STANDALONE_VEHICLE};
pub use time_table::{MAX_TABLE_STEPS, SharedTimeTable, TimeTable};
pub use vehicle_section::GivenVehicle;
use vehicle_section::vehicle;

pub use controllers::{ControllerContext, build_controller, build_controller_for};

// The section modules (settings, vehicle_section, initial, reference_spec, sections) take
// these imports through `use super::*`.
use crate::controller::AnyController;
use crate::error::Result;
use crate::plant::AnyPlant;
use crate::reference::DepthTrajectory;
use crate::toml_input::{TomlSource, parse_toml};
use crate::vehicle::{FinFile, Vehicle, VehicleFile};
use auvdive_core::controllers::Reference;
use auvdive_core::environment::{Environment, PitchDisturbance};
use auvdive_core::integrators::Integrator;
use auvdive_core::math::deg2rad;
use auvdive_core::nalgebra::{Vector3, Vector6};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::{DivingModel, SixDof};
use file::{ControllerSection, FinOverride, IntegratorKind, PlantKind, ScenarioFile};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The built-in scenarios, embedded in the binary: (name, file text). The first is the default
/// of `auvdive run`.
pub const BUILTIN_SCENARIOS: &[(&str, &str)] = &[
    ("paper", include_str!("../../../../scenarios/paper.toml")),
    (
        "paper-6dof-level",
        include_str!("../../../../scenarios/paper-6dof-level.toml"),
    ),
    (
        "paper-6dof-on-reference",
        include_str!("../../../../scenarios/paper-6dof-on-reference.toml"),
    ),
    (
        "depth-pid-step",
        include_str!("../../../../scenarios/depth-pid-step.toml"),
    ),
    (
        "open-loop-stern-step",
        include_str!("../../../../scenarios/open-loop-stern-step.toml"),
    ),
    (
        "pvs-remus100-step",
        include_str!("../../../../scenarios/pvs-remus100-step.toml"),
    ),
    (
        "pvs-remus100-depth",
        include_str!("../../../../scenarios/pvs-remus100-depth.toml"),
    ),
    (
        "pvs-remus100-demo",
        include_str!("../../../../scenarios/pvs-remus100-demo.toml"),
    ),
];

/// Longest scenario or sweep name \[characters\]: it names the default output directory.
pub const MAX_NAME_CHARS: usize = 100;

/// The name rule of scenarios and sweeps (it becomes a directory name): 1 to
/// [`MAX_NAME_CHARS`] ASCII letters, digits, '-', '_' or '.', not starting with '.'.
pub fn check_name(src: &TomlSource, name: &str) -> Result<()> {
    if name.is_empty()
        || name.len() > MAX_NAME_CHARS
        || name.starts_with('.')
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
    {
        let shown: String = name.chars().take(40).collect();
        let more = if name.chars().count() > 40 { "…" } else { "" };
        return Err(src.invalid(
            "name",
            format!("{shown:?}{more}"),
            &format!(
                "must be 1 to {MAX_NAME_CHARS} letters, digits, '-', '_' or '.', and not start \
                 with '.'"
            ),
        ));
    }
    Ok(())
}

/// A validated scenario, ready to run any number of times.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as parsed.
    pub file: ScenarioFile,
    /// Where it came from.
    pub source: String,
    /// The scenario text as read (what [`Self::hash`] covers with the vehicle text); a
    /// sweep's run encodes it only if asked.
    source_text: TomlSource,
    /// SHA-256 of the scenario text and the vehicle text (hex), computed when first asked for
    /// (a sweep builds thousands of scenarios and needs none of their hashes).
    hash: std::sync::OnceLock<String>,
    /// The vehicle after the scenario's overrides.
    pub vehicle: Vehicle,
    /// The vehicle file's text as read, before the scenario's overrides (what
    /// [`Self::to_texts`] carries, so the overrides apply once when it is read back).
    pub vehicle_text: String,
    /// The plant.
    pub plant: AnyPlant,
    /// Initial state.
    pub initial: PlantState,
    /// Controller template (cloned fresh for each run).
    pub controller: AnyController,
    /// The heading channel (its law is copied fresh for each run).
    pub heading: crate::heading::HeadingChannel,
    /// The speed law that holds `[reference] speed_mps` (copied fresh for each run).
    pub speed: Option<auvdive_core::controllers::speed::SpeedController>,
    /// Reference.
    pub reference: ReferenceSpec,
    /// Environment.
    pub environment: Environment,
    /// Settings.
    pub settings: RunSettings,
    /// Sensor models.
    pub sensors: crate::sensors::SensorsSection,
    /// Scheduled faults.
    pub faults: Vec<crate::faults::Fault>,
    /// The input guard's settings.
    pub guard: auvdive_core::controllers::guard::GuardSettings,
    /// The supervisor's fallbacks.
    pub fallbacks: crate::supervisor::FallbacksSection,
    /// What the file should say differently (deprecated keys, with the file's line), for the
    /// user: `auvdive` prints each once as a `note:`. Only a scenario read from a user's text
    /// (`from_source`, `from_arg`) has them.
    pub notes: Vec<String>,
    /// The reference and environment tabulated over time, shared with the other runs of a
    /// sweep ([`SharedTimeTable::lend`]); a run reads it only if it still fits.
    pub time_table: Option<std::sync::Arc<TimeTable>>,
}

impl Scenario {
    /// SHA-256 of the scenario text and the vehicle text (hex): what `summary.json` calls
    /// `scenario_hash`.
    pub fn hash(&self) -> &str {
        self.hash
            .get_or_init(|| source_hash(self.source_text.text(), &self.vehicle_text))
    }

    /// Keep `hash` as this scenario's hash: a scenario rebuilt from its texts (a pickle, an
    /// FMU's resources) keeps the hash of the files it was first read from.
    pub fn keep_hash(&mut self, hash: String) {
        self.hash = std::sync::OnceLock::from(hash);
    }

    /// The diagnostic columns of a run of this scenario with `controller` (its own or another,
    /// for comparisons): the controller's, then the heading channel's when one steers beside it,
    /// then the speed law's when one holds a speed.
    pub fn diagnostic_names(&self, controller: &AnyController) -> Vec<&'static str> {
        let mut names = controller.diagnostic_names().to_vec();
        if self.heading.for_controller(controller).is_some() {
            names.extend(auvdive_core::controllers::heading::HeadingDiagnostics::NAMES);
        }
        if self.speed.is_some() {
            names.extend(auvdive_core::controllers::speed::SpeedDiagnostics::NAMES);
        }
        names
    }

    /// Load and validate a scenario file; a vehicle `file` is relative to its directory.
    pub fn load(path: &Path) -> Result<Self> {
        let src = TomlSource::read(path)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_source(&src, &dir)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Option<Result<Self>> {
        Self::builtin_source(name).map(|src| Self::from_source(&src, Path::new(".")))
    }

    /// The text of a built-in scenario by name.
    pub fn builtin_source(name: &str) -> Option<TomlSource> {
        BUILTIN_SCENARIOS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| TomlSource::new(format!("<built-in scenario {n}>"), *text))
    }

    /// Parse and validate scenario text; `dir` resolves relative vehicle files.
    pub fn from_source(src: &TomlSource, dir: &Path) -> Result<Self> {
        let file: ScenarioFile = parse_toml(src)?;
        Self::from_file(src, dir, file).map(|s| s.with_notes(src))
    }

    /// This scenario with the notes on `src`, the text a user wrote (a sweep's generated runs
    /// need none, and a text rewritten by `--set` would give lines nobody can look up).
    fn with_notes(mut self, src: &TomlSource) -> Self {
        self.notes = notes(src, &self.file);
        self
    }

    /// Validate a parsed scenario file (also used by sweeps after they set values).
    pub fn from_file(src: &TomlSource, dir: &Path, file: ScenarioFile) -> Result<Self> {
        Self::from_file_with_vehicle(src, dir, file, None)
    }

    /// [`Self::from_file`] with the vehicle given instead of read from the scenario's
    /// `vehicle.builtin`/`vehicle.file`: a text (sweeps that perturb vehicle coefficients, an
    /// FMU's resources), or a text already parsed (a sweep's runs over one vehicle read it
    /// once).
    pub fn from_file_with_vehicle(
        src: &TomlSource,
        dir: &Path,
        file: ScenarioFile,
        vehicle_src: Option<GivenVehicle<'_>>,
    ) -> Result<Self> {
        check_name(src, &file.name)?;
        let settings = settings(src, &file)?;
        let (vehicle, vehicle_text) = vehicle(src, dir, &file, vehicle_src)?;
        let plant = plant(src, &file, &vehicle)?;
        check_peer_euler(src, &file, &settings, &vehicle, &plant)?;
        let initial = initial(src, &file, &settings.envelope)?;
        initial_fins_within_limits(src, &file, &initial, &vehicle)?;
        let nominal = nominal_vehicle(src, dir, &file, vehicle_src)?;
        let controller = controller_of(src, &file, nominal.as_ref(), &vehicle, &settings)?;
        let heading = crate::heading::HeadingChannel::new(
            src,
            file.controller.heading.as_ref(),
            &plant,
            initial.nu[0],
        )?;
        let speed = crate::speed::channel(
            src,
            crate::speed::SpeedRequest {
                section: file.controller.speed.as_ref(),
                speed_mps: file.reference.speed_mps,
                rpm: file.reference.rpm,
            },
            &plant,
            nominal.as_ref().unwrap_or(&vehicle.model),
            file.vehicle.buoyancy_error_n,
            settings.ts,
        )?;
        let reference = reference(src, &file, &initial)?;
        let environment = environment(src, &file)?;
        validate_sections(src, &file)?;
        let scenario = Self {
            sensors: file.sensors,
            faults: file.faults.clone(),
            guard: file.guard,
            fallbacks: file.fallbacks,
            file,
            source: src.name.clone(),
            source_text: src.clone(),
            hash: std::sync::OnceLock::new(),
            vehicle,
            vehicle_text,
            plant,
            initial,
            controller,
            heading,
            speed,
            reference,
            environment,
            settings,
            notes: Vec::new(),
            time_table: None,
        };
        scenario.check_recorded_size(src)?;
        Ok(scenario)
    }

    /// The recorded series is held in memory until it is written: refuse a run whose rows
    /// would not fit in [`MAX_RECORDED_BYTES`] up front, with the estimate, instead of an
    /// allocation failure hours in.
    fn check_recorded_size(&self, src: &TomlSource) -> Result<()> {
        let st = &self.settings;
        let rows = st.steps / st.record_every + 1;
        let columns =
            crate::recorder::STATE_COLUMNS.len() + self.diagnostic_names(&self.controller).len();
        let bytes = rows as f64 * columns as f64 * 8.0;
        if bytes > MAX_RECORDED_BYTES as f64 {
            return Err(src.invalid(
                "output.every",
                st.record_every,
                &format!(
                    "records {rows} rows of {columns} values, about {:.1} GB in memory (at most \
                     {} GB): raise output.every or shorten timing.t_final",
                    bytes / 1e9,
                    MAX_RECORDED_BYTES / 1_000_000_000
                ),
            ));
        }
        Ok(())
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }
}

/// The plant the `[vehicle]` section asks for, on the resolved vehicle.
fn plant(src: &TomlSource, file: &ScenarioFile, vehicle: &Vehicle) -> Result<AnyPlant> {
    Ok(match (file.vehicle.plant, file.vehicle.diving) {
        (PlantKind::SixDof, Some(_)) => {
            return Err(src.invalid(
                "vehicle.diving",
                "{..}",
                "is only allowed with plant = \"diving\"",
            ));
        }
        (PlantKind::SixDof, None) => AnyPlant::SixDof(SixDof::new(vehicle.model.clone())),
        (PlantKind::Diving, d) => AnyPlant::Diving(DivingModel::new(
            vehicle.model.clone(),
            d.unwrap_or_default(),
        )),
    })
}

/// The peer's Euler stepping exists only where the peer has it.
fn check_peer_euler(
    src: &TomlSource,
    file: &ScenarioFile,
    settings: &RunSettings,
    vehicle: &Vehicle,
    plant: &AnyPlant,
) -> Result<()> {
    if settings.stepping == Stepping::PeerEuler {
        let fossen = matches!(vehicle.model, crate::vehicle::VehicleModel::Fossen(_));
        if !fossen || !matches!(plant, AnyPlant::SixDof(_)) || settings.control_every != 1 {
            return Err(src.invalid(
                "timing.integrator",
                "\"peer-euler\"",
                "needs the fossen vehicle, plant = \"six-dof\" and ts = h",
            ));
        }
        if file.environment.current_ned[2] != 0.0 {
            return Err(src.invalid(
                "environment.current_ned.2",
                file.environment.current_ned[2],
                "must be 0 with integrator = \"peer-euler\" (the peer has no vertical current)",
            ));
        }
    }
    Ok(())
}

/// The vehicle as the scenario names it, when a sweep gave the run a vehicle of its own (which
/// may carry perturbed coefficients) and a law designed from the model needs it: `lqr` and the
/// speed law are designed on the nominal model, as a real design knows it; `None` otherwise
/// (the run's vehicle is the nominal one).
fn nominal_vehicle(
    src: &TomlSource,
    dir: &Path,
    file: &ScenarioFile,
    vehicle_src: Option<GivenVehicle<'_>>,
) -> Result<Option<crate::vehicle::VehicleModel>> {
    let designed = matches!(file.controller.law, ControllerSection::Lqr { .. })
        || file.reference.speed_mps.is_some();
    Ok(match vehicle_src {
        Some(_) if designed => Some(self::vehicle(src, dir, file, None)?.0.model),
        _ => None,
    })
}

/// The `[controller]` section's controller, designed where it needs the vehicle.
fn controller_of(
    src: &TomlSource,
    file: &ScenarioFile,
    nominal: Option<&crate::vehicle::VehicleModel>,
    vehicle: &Vehicle,
    settings: &RunSettings,
) -> Result<AnyController> {
    // `lqr` is designed on the nominal vehicle, without the scenario's ballast error.
    let lqr = matches!(file.controller.law, ControllerSection::Lqr { .. });
    let context = ControllerContext {
        vehicle: nominal.filter(|_| lqr).unwrap_or(&vehicle.model),
        buoyancy_delta: -file.vehicle.buoyancy_error_n,
        ts: settings.ts,
    };
    build_controller_for(src, &file.controller.law, &context)
}

/// The sections checked as a whole (no values kept from them here).
fn validate_sections(src: &TomlSource, file: &ScenarioFile) -> Result<()> {
    file.sensors.validate(src)?;
    validate_faults(src, file)?;
    file.guard
        .validate()
        .map_err(|e| src.param_error("guard", &e))?;
    src.positive(
        "metrics.tolerated_depth_error",
        file.metrics.tolerated_depth_error,
    )?;
    file.fallbacks.validate(src)?;
    Ok(())
}

/// The file's deprecated keys, each with the key that replaces it.
fn notes(src: &TomlSource, file: &ScenarioFile) -> Vec<String> {
    if !matches!(
        file.controller.law,
        ControllerSection::NnBacksteppingRobust { .. }
    ) {
        return Vec::new();
    }
    controllers::flat_robust_gains(src)
        .into_iter()
        .map(|(flat, nested)| {
            format!(
                "{}: `{flat}` is deprecated: write it as `{nested}` (the robust gains are in \
                 tables now; the flat key is read until the next release)",
                src.location(&flat)
            )
        })
        .collect()
}

/// SHA-256 of the scenario's text and its vehicle's, as hex.
fn source_hash(scenario_text: &str, vehicle_text: &str) -> String {
    let mut hasher = Sha256::new();
    hasher.update(scenario_text.as_bytes());
    hasher.update([0u8]);
    hasher.update(vehicle_text.as_bytes());
    hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[cfg(test)]
mod tests;
