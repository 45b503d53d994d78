//! The scenario file schema (TOML). Every table denies unknown keys; every optional key has a
//! documented default. Angles are in degrees where the key says `_deg`, radians elsewhere.

use crate::reference::DepthTrajectory;
use serde::{Deserialize, Serialize};

pub use super::controllers::{BasisSpec, ControllerSection, SegmentFile};

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Scenario name; the default output directory is `out/<name>/`.
    pub name: String,
    /// One paragraph on what the scenario shows.
    #[serde(default)]
    pub description: String,
    /// Master seed for anything random (sensor noise, dispersions). Default 0.
    #[serde(default)]
    pub seed: u64,
    /// The vehicle and the plant model.
    pub vehicle: VehicleSection,
    /// Initial state (zeros by default).
    #[serde(default)]
    pub initial: InitialSection,
    /// The controller (and its heading channel).
    pub controller: ControllerFile,
    /// The desired trajectory.
    pub reference: ReferenceSection,
    /// Current and disturbances (none by default).
    #[serde(default)]
    pub environment: EnvironmentSection,
    /// Timing.
    pub timing: TimingSection,
    /// Output decimation.
    #[serde(default)]
    pub output: OutputSection,
    /// Limits that end a run.
    #[serde(default)]
    pub envelope: EnvelopeSection,
    /// Metric settings.
    #[serde(default)]
    pub metrics: MetricsSection,
    /// Sensor models per channel (identity when absent).
    #[serde(default)]
    pub sensors: crate::sensors::SensorsSection,
    /// Scheduled faults.
    #[serde(default)]
    pub faults: Vec<crate::faults::Fault>,
    /// The input guard in front of the controller (frozen sensors, bad dt).
    #[serde(default)]
    pub guard: auvdive_core::controllers::guard::GuardSettings,
    /// The supervisor's named fallbacks (none by default).
    #[serde(default)]
    pub fallbacks: crate::supervisor::FallbacksSection,
}

/// Which plant equations to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// All six equations of motion.
    #[default]
    SixDof,
    /// The reduced diving model (paper eq. 2/40).
    Diving,
}

/// A scenario's overrides of one fin of the vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinOverride {
    /// Amplitude limit \[deg\].
    pub limit_deg: Option<f64>,
    /// `true` removes the amplitude limit (the paper states none).
    #[serde(default)]
    pub unlimited: bool,
    /// Rate limit [deg/s].
    pub rate_limit_deg_s: Option<f64>,
    /// First-order lag \[s\].
    pub time_constant_s: Option<f64>,
}

/// The vehicle and its plant model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// A built-in vehicle name (`auvdive list`), or …
    pub builtin: Option<String>,
    /// … a vehicle file, relative to the scenario file.
    pub file: Option<String>,
    /// `six-dof` (default) or `diving`.
    #[serde(default)]
    pub plant: PlantKind,
    /// Options of the reduced diving model (with `plant = "diving"`): `surge` and `heave`
    /// `held` (the paper, default) or `dynamic`; `kinematics` `paper` (ż = −u·sinθ, default) or
    /// `full` (ż = −u·sinθ + w·cosθ).
    pub diving: Option<auvdive_core::vehicles::DivingOptions>,
    /// Buoyancy minus weight \[N\] added to the vehicle file's B (a ballast error). Default 0.
    #[serde(default)]
    pub buoyancy_error_n: f64,
    /// Stern-plane overrides.
    #[serde(default)]
    pub stern_plane: FinOverride,
    /// Rudder overrides.
    #[serde(default)]
    pub rudder: FinOverride,
}

/// The initial state; every key defaults to 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialSection {
    /// North \[m\].
    pub x: f64,
    /// East \[m\].
    pub y: f64,
    /// Depth, positive down \[m\].
    pub z: f64,
    /// Roll \[deg\].
    pub phi_deg: f64,
    /// Pitch, nose up positive \[deg\].
    pub theta_deg: f64,
    /// Heading \[deg\].
    pub psi_deg: f64,
    /// Surge [m/s].
    pub u: f64,
    /// Sway [m/s].
    pub v: f64,
    /// Heave [m/s].
    pub w: f64,
    /// Roll rate [deg/s].
    pub p_deg_s: f64,
    /// Pitch rate [deg/s].
    pub q_deg_s: f64,
    /// Yaw rate [deg/s].
    pub r_deg_s: f64,
    /// Stern plane \[deg\].
    pub delta_s_deg: f64,
    /// Rudder \[deg\].
    pub delta_r_deg: f64,
    /// Propeller \[rpm\].
    pub n_rpm: f64,
}

/// The `[controller]` table: the depth controller by kind, and the heading law beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerFile {
    /// The controller (`kind` and its keys).
    #[serde(flatten)]
    pub law: ControllerSection,
    /// The rudder law on the 6-DOF plant (`crate::heading`); default: hold the heading with
    /// `pid`, unless the controller steers by itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<crate::heading::HeadingSection>,
    /// The propeller law that holds `[reference] speed_mps` (`crate::speed`); default `pi`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<crate::speed::SpeedSection>,
}

/// The desired trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    /// Desired depth z_d(t).
    pub depth: DepthTrajectory,
    /// Desired constant heading \[deg\]. Default: the initial heading (or see `heading`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psi_deg: Option<f64>,
    /// Desired heading ψ_d(t) (`constant`, `step`, `ramp`); not together with `psi_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<crate::heading::HeadingTrajectory>,
    /// Propeller speed command \[rpm\]. Default 0 (constant-thrust vehicles ignore it).
    #[serde(default)]
    pub rpm: f64,
    /// Speed through water to hold \[m/s\]: the `[controller] speed` law then sets the rpm
    /// (6-DOF plant, rpm propeller); not together with `rpm`. Default: none (the rpm holds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
}

/// Current and disturbances.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentSection {
    /// Constant current in NED [m/s].
    #[serde(deserialize_with = "crate::exact::array")]
    pub current_ned: [f64; 3],
    /// Additive body-axis force \[N\].
    #[serde(deserialize_with = "crate::exact::array")]
    pub force_body: [f64; 3],
    /// Additive body-axis moment [N·m].
    #[serde(deserialize_with = "crate::exact::array")]
    pub moment_body: [f64; 3],
    /// Additive Δq; none when the table is left out (and then not written either).
    #[serde(skip_serializing_if = "no_pitch_disturbance")]
    pub pitch_disturbance: auvdive_core::environment::PitchDisturbance,
}

fn no_pitch_disturbance(p: &auvdive_core::environment::PitchDisturbance) -> bool {
    *p == auvdive_core::environment::PitchDisturbance::None
}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Classic RK4 (default).
    #[default]
    Rk4,
    /// Forward Euler.
    Euler,
    /// Fossen's PythonVehicleSimulator order of operations (forward Euler for ν and the
    /// actuator lags, then η with the updated ν); only with the `fossen` vehicle, six-dof.
    PeerEuler,
}

/// Timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingSection {
    /// Simulated duration \[s\].
    pub t_final: f64,
    /// Plant step h \[s\].
    pub h: f64,
    /// Controller period Ts \[s\]; Ts/h must be an integer. Default h.
    pub ts: Option<f64>,
    /// `rk4` (default) or `euler`.
    #[serde(default)]
    pub integrator: IntegratorKind,
}

/// Output decimation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSection {
    /// Record every k-th plant step (default 10).
    pub every: u64,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self { every: 10 }
    }
}

/// Limits that end a run with an outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvelopeSection {
    /// |θ| above this ends the run \[deg\] (Euler angles are singular at 90°). Default 80.
    pub max_pitch_deg: f64,
    /// z below this is "surfaced" \[m\] (z is positive down). Default −1.
    pub min_z: f64,
    /// z above this is the depth limit \[m\]. Default 500.
    pub max_z: f64,
    /// |z − z_d| above this is divergence \[m\]. Default 50.
    pub max_depth_error: f64,
    /// |u|, |v| or |w| above this is divergence [m/s]. Default 10.
    pub max_speed: f64,
    /// |p|, |q| or |r| above this is divergence [deg/s]. Default 600.
    pub max_rate_deg_s: f64,
}

impl Default for EnvelopeSection {
    fn default() -> Self {
        Self {
            max_pitch_deg: 80.0,
            min_z: -1.0,
            max_z: 500.0,
            max_depth_error: 50.0,
            max_speed: 10.0,
            max_rate_deg_s: 600.0,
        }
    }
}

/// Metric settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsSection {
    /// Metrics "after the transient" start here \[s\]. Default 0.
    pub transient: f64,
    /// With faults: the max depth error after the transient \[m\] up to which a run counts as
    /// "tolerated". Default 1.
    pub tolerated_depth_error: f64,
}

impl Default for MetricsSection {
    fn default() -> Self {
        Self {
            transient: 0.0,
            tolerated_depth_error: 1.0,
        }
    }
}
