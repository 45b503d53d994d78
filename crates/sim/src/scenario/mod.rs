//! Scenarios: how a run is set up, parsed from TOML and validated before anything runs.

pub mod controllers;
pub mod file;
mod overrides;
mod texts;
mod trim;

pub use overrides::Override;

pub use controllers::{ControllerContext, build_controller, build_controller_for};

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
use auvdive_core::vehicles::{
    DivingModel, DivingOptions, HeaveMode, Kinematics, SixDof, SurgeMode,
};
use file::{
    ControllerSection, FinOverride, IntegratorKind, KinematicsKind, Mode, PitchDisturbanceFile,
    PlantKind, ScenarioFile,
};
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

/// Largest recorded time series a run may hold in memory \[bytes\] (about 2 GB: 5 million rows
/// of the paper run's 50 columns).
pub const MAX_RECORDED_BYTES: u64 = 2_000_000_000;

/// Largest number of plant steps one run may take (10⁹ ≈ 116 days at h = 0.01 s).
pub const MAX_STEPS: u64 = 1_000_000_000;
/// Coarsest plant step accepted \[s\]: REMUS's fastest mode (roll, ≈ 5 rad/s) needs h ≪ 0.2 s.
pub const MAX_H: f64 = 0.1;

/// Limits that end a run, in SI units and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// |θ| limit \[rad\].
    pub max_pitch: f64,
    /// Shallowest z \[m\].
    pub min_z: f64,
    /// Deepest z \[m\].
    pub max_z: f64,
    /// |z − z_d| limit \[m\].
    pub max_depth_error: f64,
    /// Linear speed limit [m/s].
    pub max_speed: f64,
    /// Angular rate limit [rad/s].
    pub max_rate: f64,
}

/// How the plant advances one step h.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// Actuators by their exact zero-order-hold update, then the ODE by an integrator.
    Integrate(Integrator),
    /// Fossen's PythonVehicleSimulator's own forward-Euler order (see
    /// [`crate::plant::AnyPlant::peer_step`]).
    PeerEuler,
}

/// How a run is done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Duration \[s\].
    pub t_final: f64,
    /// Plant step h \[s\].
    pub h: f64,
    /// Controller period Ts \[s\].
    pub ts: f64,
    /// Ts/h.
    pub control_every: u64,
    /// Number of plant steps.
    pub steps: u64,
    /// How the plant is stepped.
    pub stepping: Stepping,
    /// Record every k-th plant step.
    pub record_every: u64,
    /// Limits.
    pub envelope: Envelope,
    /// Start of the "after transient" metrics \[s\].
    pub transient: f64,
}

/// The desired trajectory and set-points.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSpec {
    /// z_d(t).
    pub depth: DepthTrajectory,
    /// ψ_d(t).
    pub heading: crate::heading::HeadingReference,
    /// Propeller command \[rpm\].
    pub n_d: f64,
}

impl ReferenceSpec {
    /// The reference at time `t`.
    pub fn sample(&self, t: f64) -> Reference {
        let (psi_d, r_d) = self.heading.sample(t);
        Reference {
            z_d: self.depth.sample(t),
            psi_d,
            r_d,
            n_d: self.n_d,
        }
    }
}

/// A validated scenario, ready to run any number of times.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as parsed.
    pub file: ScenarioFile,
    /// Where it came from.
    pub source: String,
    /// SHA-256 of the scenario text and the vehicle text (hex).
    pub hash: String,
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
}

impl Scenario {
    /// The diagnostic columns of a run of this scenario with `controller` (its own or another,
    /// for comparisons): the controller's, then the heading channel's when one steers beside it.
    pub fn diagnostic_names(&self, controller: &AnyController) -> Vec<&'static str> {
        let mut names = controller.diagnostic_names().to_vec();
        if self.heading.for_controller(controller).is_some() {
            names.extend(auvdive_core::controllers::heading::HeadingDiagnostics::NAMES);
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
        Self::from_file(src, dir, file)
    }

    /// Validate a parsed scenario file (also used by sweeps after they set values).
    pub fn from_file(src: &TomlSource, dir: &Path, file: ScenarioFile) -> Result<Self> {
        Self::from_file_with_vehicle(src, dir, file, None)
    }

    /// [`Self::from_file`] with the vehicle file's text given instead of read from the
    /// scenario's `vehicle.builtin`/`vehicle.file` (sweeps that perturb vehicle coefficients).
    pub fn from_file_with_vehicle(
        src: &TomlSource,
        dir: &Path,
        file: ScenarioFile,
        vehicle_src: Option<&TomlSource>,
    ) -> Result<Self> {
        check_name(src, &file.name)?;
        let settings = settings(src, &file)?;
        let (vehicle, vehicle_text) = vehicle(src, dir, &file, vehicle_src)?;
        let plant = match (file.vehicle.plant, file.vehicle.diving) {
            (PlantKind::SixDof, Some(_)) => {
                return Err(src.invalid(
                    "vehicle.diving",
                    "{..}",
                    "is only allowed with plant = \"diving\"",
                ));
            }
            (PlantKind::SixDof, None) => AnyPlant::SixDof(SixDof::new(vehicle.model.clone())),
            (PlantKind::Diving, d) => {
                let d = d.unwrap_or_default();
                AnyPlant::Diving(DivingModel::new(
                    vehicle.model.clone(),
                    DivingOptions {
                        surge: match d.surge {
                            Mode::Held => SurgeMode::Held,
                            Mode::Dynamic => SurgeMode::Dynamic,
                        },
                        heave: match d.heave {
                            Mode::Held => HeaveMode::Held,
                            Mode::Dynamic => HeaveMode::Dynamic,
                        },
                        kinematics: match d.kinematics {
                            KinematicsKind::Paper => Kinematics::Paper,
                            KinematicsKind::Full => Kinematics::Full,
                        },
                    },
                ))
            }
        };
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
        let initial = initial(src, &file, &settings.envelope)?;
        initial_fins_within_limits(src, &file, &initial, &vehicle)?;
        // `lqr` is designed on the vehicle as named, not as a sweep perturbed it (a design
        // knows the nominal model only), and without the scenario's ballast error.
        let nominal = match (&file.controller.law, vehicle_src) {
            (ControllerSection::Lqr { .. }, Some(_)) => {
                Some(self::vehicle(src, dir, &file, None)?.0.model)
            }
            _ => None,
        };
        let context = ControllerContext {
            vehicle: nominal.as_ref().unwrap_or(&vehicle.model),
            buoyancy_delta: -file.vehicle.buoyancy_error_n,
            ts: settings.ts,
        };
        let controller = build_controller_for(src, &file.controller.law, &context)?;
        let heading = crate::heading::HeadingChannel::new(
            src,
            file.controller.heading.as_ref(),
            &plant,
            initial.nu[0],
        )?;
        let reference = reference(src, &file, &initial)?;
        let environment = environment(src, &file)?;
        validate_sensors(src, &file.sensors)?;
        validate_faults(src, &file)?;
        file.guard
            .validate()
            .map_err(|e| src.param_error("guard", &e))?;
        src.positive(
            "metrics.tolerated_depth_error",
            file.metrics.tolerated_depth_error,
        )?;
        validate_fallbacks(src, &file.fallbacks)?;
        let mut hasher = Sha256::new();
        hasher.update(src.text.as_bytes());
        hasher.update([0u8]);
        hasher.update(vehicle_text.as_bytes());
        let hash = hasher
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        let scenario = Self {
            sensors: file.sensors,
            faults: file.faults.clone(),
            guard: file.guard,
            fallbacks: file.fallbacks,
            file,
            source: src.name.clone(),
            hash,
            vehicle,
            vehicle_text,
            plant,
            initial,
            controller,
            heading,
            reference,
            environment,
            settings,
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

fn settings(src: &TomlSource, f: &ScenarioFile) -> Result<RunSettings> {
    let t = &f.timing;
    let t_final = src.positive("timing.t_final", t.t_final)?;
    let h = src.positive("timing.h", t.h)?;
    if h > MAX_H {
        return Err(src.invalid(
            "timing.h",
            h,
            &format!("must be <= {MAX_H} s (coarser steps do not resolve the vehicle's dynamics)"),
        ));
    }
    if t_final < h {
        return Err(src.invalid("timing.t_final", t_final, &format!("must be >= h = {h}")));
    }
    let steps_f = (t_final / h).round();
    if (steps_f * h - t_final).abs() > 1e-9 * t_final {
        return Err(src.invalid(
            "timing.t_final",
            t_final,
            &format!("must be a whole number of plant steps h = {h}"),
        ));
    }
    if steps_f > MAX_STEPS as f64 {
        return Err(src.invalid(
            "timing.t_final",
            t_final,
            &format!("needs {steps_f} steps; at most {MAX_STEPS} are allowed"),
        ));
    }
    let ts = match t.ts {
        Some(ts) => src.positive("timing.ts", ts)?,
        None => h,
    };
    if ts > auvdive_core::controllers::MAX_DT {
        return Err(src.invalid(
            "timing.ts",
            ts,
            &format!(
                "must be <= {} s (the longest control period a controller accepts)",
                auvdive_core::controllers::MAX_DT
            ),
        ));
    }
    let ratio_f = (ts / h).round();
    if ratio_f < 1.0 || (ratio_f * h - ts).abs() > 1e-9 * ts {
        return Err(src.invalid(
            "timing.ts",
            ts,
            &format!("must be a whole multiple (>= 1) of h = {h}"),
        ));
    }
    if f.output.every == 0 {
        return Err(src.invalid("output.every", 0, "must be >= 1"));
    }
    let e = &f.envelope;
    let envelope = Envelope {
        max_pitch: deg2rad(src.in_range("envelope.max_pitch_deg", e.max_pitch_deg, 1.0, 89.0)?),
        min_z: src.finite("envelope.min_z", e.min_z)?,
        max_z: src.finite("envelope.max_z", e.max_z)?,
        max_depth_error: src.positive("envelope.max_depth_error", e.max_depth_error)?,
        max_speed: src.positive("envelope.max_speed", e.max_speed)?,
        max_rate: deg2rad(src.positive("envelope.max_rate_deg_s", e.max_rate_deg_s)?),
    };
    if envelope.max_z <= envelope.min_z {
        // Blame the bound the file wrote (a huge min_z against the default max_z is min_z's
        // fault, and only a written key has a line).
        use crate::toml_input::Shown;
        let (min, max) = (Shown(envelope.min_z), Shown(envelope.max_z));
        let (key, value, message) = if src.locate("envelope.max_z").is_some() {
            (
                "envelope.max_z",
                max,
                format!("must be > envelope.min_z = {min}"),
            )
        } else {
            (
                "envelope.min_z",
                min,
                format!("must be < envelope.max_z = {max} (its default)"),
            )
        };
        return Err(src.invalid(key, value, &message));
    }
    let transient = src.non_negative("metrics.transient", f.metrics.transient)?;
    if transient >= t_final {
        return Err(src.invalid(
            "metrics.transient",
            transient,
            &format!("must be < timing.t_final = {t_final}"),
        ));
    }
    Ok(RunSettings {
        t_final,
        h,
        ts,
        control_every: ratio_f as u64,
        steps: steps_f as u64,
        stepping: match t.integrator {
            IntegratorKind::Rk4 => Stepping::Integrate(Integrator::Rk4),
            IntegratorKind::Euler => Stepping::Integrate(Integrator::Euler),
            IntegratorKind::PeerEuler => Stepping::PeerEuler,
        },
        record_every: f.output.every,
        envelope,
        transient,
    })
}

fn apply_fin_override(
    src: &TomlSource,
    key: &str,
    fin: &mut FinFile,
    o: &FinOverride,
) -> Result<()> {
    if o.unlimited && o.limit_deg.is_some() {
        return Err(src.invalid(
            &format!("{key}.unlimited"),
            true,
            "cannot be combined with limit_deg",
        ));
    }
    if let Some(l) = o.limit_deg {
        fin.limit_deg = src.in_range(&format!("{key}.limit_deg"), l, 1e-3, 90.0)?;
    }
    if let Some(r) = o.rate_limit_deg_s {
        fin.rate_limit_deg_s = Some(src.positive(&format!("{key}.rate_limit_deg_s"), r)?);
    }
    if let Some(t) = o.time_constant_s {
        fin.time_constant_s = Some(src.positive(&format!("{key}.time_constant_s"), t)?);
    }
    Ok(())
}

/// The vehicle with the scenario's overrides, and the vehicle file's text (for the hash).
fn vehicle(
    src: &TomlSource,
    dir: &Path,
    f: &ScenarioFile,
    given: Option<&TomlSource>,
) -> Result<(Vehicle, String)> {
    let v = &f.vehicle;
    let vsrc = match (&v.builtin, &v.file) {
        _ if let Some(g) = given => g.clone(),
        (Some(name), None) => {
            let Some((n, text)) = crate::vehicle::BUILTIN_VEHICLES
                .iter()
                .find(|(n, _)| n == name)
            else {
                let known: Vec<_> = crate::vehicle::BUILTIN_VEHICLES
                    .iter()
                    .map(|v| v.0)
                    .collect();
                return Err(src.invalid(
                    "vehicle.builtin",
                    format!("{name:?}"),
                    &format!(
                        "is not a built-in vehicle; {}(known: {})",
                        crate::suggest::did_you_mean(name, known.iter().copied()),
                        known.join(", ")
                    ),
                ));
            };
            TomlSource::new(format!("<built-in vehicle {n}>"), *text)
        }
        (None, Some(path)) => {
            let p: PathBuf = dir.join(path);
            if !p.exists() {
                return Err(src.invalid(
                    "vehicle.file",
                    format!("{path:?}"),
                    &format!("no such file ({})", p.display()),
                ));
            }
            TomlSource::read(&p)?
        }
        _ => {
            return Err(src.invalid(
                "vehicle",
                "{..}",
                "needs exactly one of `builtin` or `file`",
            ));
        }
    };
    let mut vfile = VehicleFile::parse(&vsrc)?;
    // The vehicle file on its own first, so its errors name it rather than an override.
    Vehicle::from_file(&vsrc, vfile.clone())?;
    let buoyancy_error = src.finite("vehicle.buoyancy_error_n", v.buoyancy_error_n)?;
    match &mut vfile {
        VehicleFile::Prestero { hydrodynamics, .. } => {
            if buoyancy_error.abs() >= hydrodynamics.weight {
                return Err(src.invalid(
                    "vehicle.buoyancy_error_n",
                    buoyancy_error,
                    &format!(
                        "must be smaller in magnitude than the weight {} N",
                        hydrodynamics.weight
                    ),
                ));
            }
            hydrodynamics.buoyancy += buoyancy_error;
        }
        VehicleFile::Fossen { .. } => {
            if buoyancy_error != 0.0 {
                return Err(src.invalid(
                    "vehicle.buoyancy_error_n",
                    buoyancy_error,
                    "is not supported by the fossen model (it has W = B by construction)",
                ));
            }
        }
    }
    let actuators = vfile.actuators_mut();
    apply_fin_override(
        src,
        "vehicle.stern_plane",
        &mut actuators.stern_plane,
        &v.stern_plane,
    )?;
    apply_fin_override(src, "vehicle.rudder", &mut actuators.rudder, &v.rudder)?;
    // An unlimited fin is a scenario's choice (the paper states no limit); vehicle files
    // must give finite limits, so validate with the file's limits and then lift them.
    let mut vehicle = Vehicle::from_file(&vsrc, vfile)?;
    let mut set = *auvdive_core::vehicles::RigidBodyModel::actuators(&vehicle.model);
    if v.stern_plane.unlimited {
        set.stern_plane.limit = f64::INFINITY;
    }
    if v.rudder.unlimited {
        set.rudder.limit = f64::INFINITY;
    }
    vehicle.model.set_actuators(set);
    Ok((vehicle, vsrc.text))
}

fn initial(src: &TomlSource, f: &ScenarioFile, env: &Envelope) -> Result<PlantState> {
    let i = &f.initial;
    let k = |name: &str| format!("initial.{name}");
    let x = PlantState {
        eta: Vector6::new(
            src.finite(&k("x"), i.x)?,
            src.finite(&k("y"), i.y)?,
            src.finite(&k("z"), i.z)?,
            deg2rad(src.in_range(&k("phi_deg"), i.phi_deg, -180.0, 180.0)?),
            deg2rad(src.finite(&k("theta_deg"), i.theta_deg)?),
            deg2rad(src.finite(&k("psi_deg"), i.psi_deg)?),
        ),
        nu: Vector6::new(
            src.finite(&k("u"), i.u)?,
            src.finite(&k("v"), i.v)?,
            src.finite(&k("w"), i.w)?,
            deg2rad(src.finite(&k("p_deg_s"), i.p_deg_s)?),
            deg2rad(src.finite(&k("q_deg_s"), i.q_deg_s)?),
            deg2rad(src.finite(&k("r_deg_s"), i.r_deg_s)?),
        ),
        actuators: Actuators {
            delta_s: deg2rad(src.finite(&k("delta_s_deg"), i.delta_s_deg)?),
            delta_r: deg2rad(src.finite(&k("delta_r_deg"), i.delta_r_deg)?),
            n: src.in_range(&k("n_rpm"), i.n_rpm, -1e5, 1e5)?,
        },
    };
    if x.eta[4].abs() >= env.max_pitch {
        return Err(src.invalid(
            "initial.theta_deg",
            i.theta_deg,
            &format!(
                "must be inside the pitch envelope ±{} deg",
                f.envelope.max_pitch_deg
            ),
        ));
    }
    if x.eta[2] < env.min_z || x.eta[2] > env.max_z {
        return Err(src.invalid(
            "initial.z",
            i.z,
            &format!(
                "must be inside the depth envelope [{}, {}] m",
                env.min_z, env.max_z
            ),
        ));
    }
    for (j, name) in ["u", "v", "w"].iter().enumerate() {
        if x.nu[j].abs() > env.max_speed {
            return Err(src.invalid(&k(name), x.nu[j], "must be inside envelope.max_speed"));
        }
    }
    // The rates like the speeds: a start the envelope would end at t = 0 is refused up front.
    for (j, (name, deg)) in [
        ("p_deg_s", i.p_deg_s),
        ("q_deg_s", i.q_deg_s),
        ("r_deg_s", i.r_deg_s),
    ]
    .into_iter()
    .enumerate()
    {
        if x.nu[3 + j].abs() > env.max_rate {
            return Err(src.invalid(
                &k(name),
                deg,
                &format!(
                    "must be inside envelope.max_rate_deg_s = {}",
                    f.envelope.max_rate_deg_s
                ),
            ));
        }
    }
    Ok(x)
}

/// The initial fin angles inside the vehicle's limits (after the scenario's overrides).
fn initial_fins_within_limits(
    src: &TomlSource,
    f: &ScenarioFile,
    x: &PlantState,
    vehicle: &Vehicle,
) -> Result<()> {
    let set = auvdive_core::vehicles::RigidBodyModel::actuators(&vehicle.model);
    for (key, value_deg, v, limit) in [
        (
            "initial.delta_s_deg",
            f.initial.delta_s_deg,
            x.actuators.delta_s,
            set.stern_plane.limit,
        ),
        (
            "initial.delta_r_deg",
            f.initial.delta_r_deg,
            x.actuators.delta_r,
            set.rudder.limit,
        ),
    ] {
        // Unlimited fins (the paper's setting) still start inside ±90 deg.
        let limit = limit.min(std::f64::consts::FRAC_PI_2);
        if v.abs() > limit {
            return Err(src.invalid(
                key,
                value_deg,
                &format!("must be within the fin limit ±{} deg", limit.to_degrees()),
            ));
        }
    }
    Ok(())
}

/// `[reference]`; the initial heading is held when no heading is given, and a waypoint path
/// starts at the initial position.
fn reference(src: &TomlSource, f: &ScenarioFile, initial: &PlantState) -> Result<ReferenceSpec> {
    let r = &f.reference;
    match &r.depth {
        DepthTrajectory::Constant { z } => {
            src.finite("reference.depth.z", *z)?;
        }
        DepthTrajectory::Step { z0, z1, t_step } => {
            src.finite("reference.depth.z0", *z0)?;
            src.finite("reference.depth.z1", *z1)?;
            src.non_negative("reference.depth.t_step", *t_step)?;
        }
        DepthTrajectory::Ramp {
            z0,
            z_end,
            rate,
            t_start,
        } => {
            src.finite("reference.depth.z0", *z0)?;
            src.finite("reference.depth.z_end", *z_end)?;
            src.positive("reference.depth.rate", *rate)?;
            src.non_negative("reference.depth.t_start", *t_start)?;
        }
        DepthTrajectory::Sines { offset, terms } => {
            src.finite("reference.depth.offset", *offset)?;
            for (i, s) in terms.iter().enumerate() {
                src.finite(&format!("reference.depth.terms.{i}.amplitude"), s.amplitude)?;
                src.non_negative(&format!("reference.depth.terms.{i}.omega"), s.omega)?;
                src.finite(&format!("reference.depth.terms.{i}.phase"), s.phase)?;
            }
            crate::reference::check_sines_finite(*offset, terms).map_err(|(i, order)| {
                src.invalid(
                    &format!("reference.depth.terms.{i}.omega"),
                    terms[i].omega,
                    &format!(
                        "makes the {order} of z_d overflow (sum of |a| omega^k is not finite)"
                    ),
                )
            })?;
        }
        DepthTrajectory::Paper {} => {}
    }
    let (shallowest, _) = r.depth.extreme_depths();
    if shallowest < 0.0 {
        return Err(src.invalid(
            "reference.depth",
            shallowest,
            "reaches above the surface (z_d < 0; z is positive down)",
        ));
    }
    Ok(ReferenceSpec {
        depth: r.depth.clone(),
        heading: crate::heading::reference(
            src,
            r.psi_deg,
            r.heading.as_ref(),
            [initial.eta[0], initial.eta[1]],
            initial.eta[5],
        )?,
        n_d: src.in_range("reference.rpm", r.rpm, -1e5, 1e5)?,
    })
}

fn validate_sensors(src: &TomlSource, s: &crate::sensors::SensorsSection) -> Result<()> {
    for c in crate::channel::Channel::ALL {
        let Some(spec) = s.get(c) else { continue };
        let k = |n: &str| format!("sensors.{}.{n}", c.name());
        src.non_negative(&k("noise_std"), spec.noise_std)?;
        src.finite(&k("bias"), spec.bias)?;
        src.finite(&k("drift_per_s"), spec.drift_per_s)?;
        src.non_negative(&k("quantization"), spec.quantization)?;
        src.in_range(&k("delay_s"), spec.delay_s, 0.0, 10.0)?;
        if !(spec.dropout.is_finite() && (0.0..1.0).contains(&spec.dropout)) {
            return Err(src.invalid(&k("dropout"), spec.dropout, "must be in [0, 1)"));
        }
        src.non_negative(&k("rate_hz"), spec.rate_hz)?;
    }
    Ok(())
}

fn validate_fallbacks(src: &TomlSource, f: &crate::supervisor::FallbacksSection) -> Result<()> {
    if let Some(d) = f.depth_dead_reckoning {
        src.positive(
            "fallbacks.depth_dead_reckoning.max_duration",
            d.max_duration,
        )?;
    }
    if let Some(s) = f.surface {
        let k = |n: &str| format!("fallbacks.surface.{n}");
        src.positive(&k("after_held"), s.after_held)?;
        src.in_range(&k("fin_error_deg"), s.fin_error_deg, 0.1, 90.0)?;
        src.positive(&k("fin_error_time"), s.fin_error_time)?;
        src.in_range(&k("stern_plane_deg"), s.stern_plane_deg, -90.0, 90.0)?;
        if let Some(rpm) = s.rpm {
            src.in_range(&k("rpm"), rpm, -1e5, 1e5)?;
        }
    }
    Ok(())
}

fn validate_faults(src: &TomlSource, f: &ScenarioFile) -> Result<()> {
    use crate::faults::FaultKind as K;
    if !f.faults.is_empty() && f.timing.integrator == IntegratorKind::PeerEuler {
        return Err(src.invalid(
            "faults",
            f.faults.len(),
            "cannot be combined with integrator = \"peer-euler\"",
        ));
    }
    for (i, fault) in f.faults.iter().enumerate() {
        let k = |n: &str| format!("faults.{i}.{n}");
        src.non_negative(&k("t_start"), fault.t_start)?;
        if let Some(d) = fault.duration {
            src.positive(&k("duration"), d)?;
        }
        match fault.kind {
            K::SensorGlitch { offset, .. } => {
                src.finite(&k("offset"), offset)?;
            }
            K::SensorDelayed { delay_s, .. } => {
                src.in_range(&k("delay_s"), delay_s, 0.0, 10.0)?;
            }
            K::FinStuck { angle_deg, .. } => {
                src.in_range(&k("angle_deg"), angle_deg, -90.0, 90.0)?;
            }
            K::FinSlow { rate_deg_s, .. } => {
                src.positive(&k("rate_deg_s"), rate_deg_s)?;
            }
            K::FinWeak { effectiveness, .. } => {
                src.in_range(&k("effectiveness"), effectiveness, 0.0, 1.0)?;
            }
            K::CurrentStep { delta_ned } => {
                for (j, v) in delta_ned.iter().enumerate() {
                    src.in_range(&k(&format!("delta_ned.{j}")), *v, -5.0, 5.0)?;
                }
            }
            K::BuoyancyStep { delta_n } => {
                src.in_range(&k("delta_n"), delta_n, -1000.0, 1000.0)?;
            }
            K::SensorOff { .. }
            | K::SensorStuck { .. }
            | K::SensorNan { .. }
            | K::FinJammed { .. }
            | K::PropellerLoss {} => {}
        }
    }
    // Steps stack: each within its limit, many together could still exceed it. Refuse what
    // they can add up to if all were active at once (with the scenario's own current and
    // buoyancy error), so the limits mean what they say.
    let mut current = f.environment.current_ned.map(f64::abs);
    let mut buoyancy = f.vehicle.buoyancy_error_n.abs();
    for fault in &f.faults {
        match fault.kind {
            K::CurrentStep { delta_ned } => {
                for (c, d) in current.iter_mut().zip(delta_ned) {
                    *c += d.abs();
                }
            }
            K::BuoyancyStep { delta_n } => buoyancy += delta_n.abs(),
            _ => {}
        }
    }
    let speed = Vector3::from(current).norm();
    if speed > 5.0 {
        return Err(src.invalid(
            "faults",
            crate::toml_input::Shown(speed),
            "current-step faults can add up (with environment.current_ned) to a current above \
             5 m/s",
        ));
    }
    if buoyancy > 1000.0 {
        return Err(src.invalid(
            "faults",
            crate::toml_input::Shown(buoyancy),
            "buoyancy-step faults can add up (with vehicle.buoyancy_error_n) to more than \
             1000 N",
        ));
    }
    Ok(())
}

fn environment(src: &TomlSource, f: &ScenarioFile) -> Result<Environment> {
    let e = &f.environment;
    let vec3 = |key: &str, v: [f64; 3]| -> Result<Vector3<f64>> {
        for (i, x) in v.iter().enumerate() {
            src.finite(&format!("environment.{key}.{i}"), *x)?;
        }
        Ok(Vector3::from(v))
    };
    let current = vec3("current_ned", e.current_ned)?;
    if current.norm() > 5.0 {
        return Err(src.invalid(
            "environment.current_ned",
            current.norm(),
            "has a speed above 5 m/s",
        ));
    }
    let force = vec3("force_body", e.force_body)?;
    let moment = vec3("moment_body", e.moment_body)?;
    let pitch_disturbance = match e.pitch_disturbance {
        None => PitchDisturbance::None,
        Some(PitchDisturbanceFile::QCos { gain, omega }) => PitchDisturbance::QCos {
            gain: src.finite("environment.pitch_disturbance.gain", gain)?,
            omega: src.non_negative("environment.pitch_disturbance.omega", omega)?,
        },
    };
    Ok(Environment {
        current_ned: current,
        tau_disturbance: Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z),
        pitch_disturbance,
        buoyancy_delta: 0.0,
    })
}
