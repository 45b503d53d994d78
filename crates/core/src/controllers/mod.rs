//! Controllers. Each implements [`Controller`]: `step` is total (never panics, never returns a
//! non-finite command: a non-finite input or dt ≤ 0 holds the last safe command and says so in
//! [`Health`]) and allocation-free. A controller sees measurements and a reference, never the
//! plant.

#[macro_use]
pub mod registry;

mod backstepping;
mod depth_pid;
pub mod guard;
pub mod heading;
mod lqr;
pub mod nn_backstepping;
pub mod nn_backstepping_robust;
mod open_loop;
mod pvs_autopilot;
mod sliding_mode;
pub mod speed;

pub use backstepping::{
    Backstepping, BacksteppingDiagnostics, BacksteppingGains, NominalPitchModel,
};
pub use depth_pid::{DepthPid, DepthPidDiagnostics, DepthPidGains};
pub use lqr::{AntiWindup, LQR_MAX_SPEEDS, Lqr, LqrDiagnostics, LqrGains, LqrPoint};
pub use nn_backstepping::{
    NnBackstepping, NnBacksteppingDiagnostics, NnBacksteppingGains, NnBacksteppingOptions,
};
pub use nn_backstepping_robust::{
    NnBacksteppingRobust, NnBacksteppingRobustDiagnostics, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, RobustAdaptationGains, RobustCommandFilterGains,
    RobustDesignGains, RobustHeaveGains, RobustLimitGains, RobustPrefilterGains,
};
pub use open_loop::{OPEN_LOOP_MAX_SEGMENTS, OpenLoop, OpenLoopSegment};
pub use pvs_autopilot::{
    PvsAutopilot, PvsAutopilotDiagnostics, PvsAutopilotGains, PvsAutopilotOptions, ReferenceFilter,
};
pub use sliding_mode::{SlidingMode, SlidingModeDiagnostics, SlidingModeGains};

use crate::state::Actuators;
use nalgebra::Vector6;

// The registry: each kind once — variant(type, diagnostics) = C ABI code, name, summary, and
// whether it steers (commands the rudder itself). Generates `ControllerKind` and
// `AnyController` (registry.rs).
controllers! {
    /// A schedule of fin and propeller commands.
    OpenLoop(OpenLoop, NoDiagnostics) = 4, "open-loop",
        "a schedule of fin and propeller commands", steers = true;
    /// Cascaded depth PID.
    DepthPid(DepthPid, DepthPidDiagnostics) = 2, "depth-pid",
        "cascaded depth PID: PI depth -> pitch command, PD pitch -> stern plane", steers = true;
    /// The paper's NN adaptive backstepping controller.
    NnBackstepping(NnBackstepping, NnBacksteppingDiagnostics) = 1, "nn-backstepping",
        "the paper's NN adaptive backstepping (Li, Lee & Jun 2004)", steers = false;
    /// The saturation-aware form of the paper's controller.
    NnBacksteppingRobust(NnBacksteppingRobust, NnBacksteppingRobustDiagnostics) = 5,
        "nn-backstepping-robust",
        "the paper's design made saturation-aware (docs/robust-controller.md)", steers = false;
    /// The sliding-mode baseline.
    SlidingMode(SlidingMode, SlidingModeDiagnostics) = 6, "sliding-mode",
        "sliding-mode depth controller (baseline)", steers = false;
    /// The plain backstepping baseline.
    Backstepping(Backstepping, BacksteppingDiagnostics) = 7, "backstepping",
        "plain backstepping on the nominal model (baseline)", steers = false;
    /// PythonVehicleSimulator's depth and heading autopilot.
    PvsAutopilot(PvsAutopilot, PvsAutopilotDiagnostics) = 3, "pvs-autopilot",
        "PythonVehicleSimulator's depth + heading autopilot (Fossen)", steers = true;
    /// The scheduled LQR baseline.
    Lqr(Lqr, LqrDiagnostics) = 8, "lqr",
        "LQR with depth integral, designed at trim, scheduled on u_r (baseline)", steers = false;
}

/// What the controller is told each control period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Time of the measurement \[s\].
    pub t: f64,
    /// Measured η [m, rad].
    pub eta: Vector6<f64>,
    /// Measured ν [m/s, rad/s] (over ground).
    pub nu: Vector6<f64>,
    /// Measured surge speed through water u_r = u − u_c [m/s] (a water-track log): what fin
    /// lift, the dive rate and the pitch limit depend on. Equal to `nu[0]` in still water.
    pub u_r: f64,
}

impl Measurement {
    /// A measurement in still water: u_r = ν\[0\].
    pub fn still_water(t: f64, eta: Vector6<f64>, nu: Vector6<f64>) -> Self {
        Self {
            t,
            eta,
            nu,
            u_r: nu[0],
        }
    }

    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        crate::math::all_finite_values(
            self.eta
                .iter()
                .chain(self.nu.iter())
                .chain([self.t, self.u_r].iter()),
        )
    }
}

/// The desired trajectory at one instant, with the derivatives a backstepping design needs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// [z_d, ż_d, z̈_d, z⃛_d] [m, m/s, m/s², m/s³].
    pub z_d: [f64; 4],
    /// Desired heading ψ_d \[rad\].
    pub psi_d: f64,
    /// Desired yaw rate ψ̇_d and its derivative ψ̈_d [rad/s, rad/s²] (0 for a constant heading).
    pub r_d: [f64; 2],
    /// Desired propeller speed \[rpm\].
    pub n_d: f64,
}

impl Reference {
    /// True when every field is finite.
    pub fn is_finite(&self) -> bool {
        crate::math::all_finite_values(
            self.z_d
                .iter()
                .chain(self.r_d.iter())
                .chain([self.psi_d, self.n_d].iter()),
        )
    }
}

/// Whether the controller trusted its inputs this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Health {
    /// Inputs valid; the command is fresh.
    #[default]
    Ok,
    /// A non-finite measurement or reference: the last safe command is held.
    HeldBadInput,
    /// dt outside [[`MIN_DT`], [`MAX_DT`]] (or non-finite): the last safe command is held.
    HeldBadDt,
    /// The law's own result was non-finite (overflow on extreme but finite inputs): the last
    /// safe command is held and the controller's state is left as it was.
    HeldBadOutput,
    /// A measurement has not changed for an implausible time (a frozen sensor): the last safe
    /// command is held.
    HeldStaleInput,
}

impl Health {
    /// Numeric code for recording: 0 ok, 1 bad input, 2 bad dt, 3 bad output, 4 stale input.
    pub fn code(self) -> f64 {
        match self {
            Self::Ok => 0.0,
            Self::HeldBadInput => 1.0,
            Self::HeldBadDt => 2.0,
            Self::HeldBadOutput => 3.0,
            Self::HeldStaleInput => 4.0,
        }
    }
}

/// Per-step telemetry with fixed names, so the simulator can record it without allocation.
/// The simulator records [`Health`] in its own `health` column: do not repeat it here.
pub trait Diagnostics: Copy + Default {
    /// Column names (ASCII, snake case); at most [`MAX_DIAGNOSTICS`].
    const NAMES: &'static [&'static str];
    /// Write `NAMES.len()` values into `out`.
    fn write_values(&self, out: &mut [f64]);

    /// Every value finite: a step whose diagnostics overflowed must not be committed.
    /// (Types that hold their values as an array override this to skip the copy.)
    fn all_finite(&self) -> bool {
        let mut values = [0.0; MAX_DIAGNOSTICS];
        let n = Self::NAMES.len();
        self.write_values(&mut values[..n]);
        crate::math::all_finite_values(&values[..n])
    }
}

/// The most diagnostic values any controller reports (a stack buffer of this size holds
/// them all, see [`Diagnostics::all_finite`]).
pub const MAX_DIAGNOSTICS: usize = 32;

/// One control period's output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput<D> {
    /// Actuator command (stern plane and rudder in rad, propeller in rpm).
    pub command: Actuators,
    /// Typed diagnostics.
    pub diagnostics: D,
    /// Input health this step.
    pub health: Health,
}

impl<D: Copy> ControlOutput<D> {
    /// This output again with `health`: what a controller returns when it holds its last
    /// output instead of computing one.
    pub fn held(self, health: Health) -> Self {
        Self { health, ..self }
    }

    /// A fresh output of a depth controller: stern plane `delta_s` \[rad\], the rudder left at
    /// 0 for the heading channel beside it, propeller `n` \[rpm\] passed through.
    pub fn depth(delta_s: f64, n: f64, diagnostics: D) -> Self {
        Self {
            command: Actuators {
                delta_s,
                delta_r: 0.0,
                n,
            },
            diagnostics,
            health: Health::Ok,
        }
    }
}

/// A depth (and heading) controller: one `step` per control period, from what was measured and
/// what is wanted to an actuator command, with its health and diagnostics. The simulator, the
/// C ABI, Python and the FMUs all drive controllers through this trait. A minimal one (a
/// complete example on a vehicle: `crates/sim/examples/custom_controller.rs`):
///
/// ```
/// use auvdive_core::controllers::{
///     ControlOutput, Controller, Health, Measurement, NoDiagnostics, Reference,
/// };
///
/// /// δs = k·(z_d − z): dive when too shallow (δs > 0 pitches nose down).
/// struct Proportional {
///     k: f64,
///     last: ControlOutput<NoDiagnostics>,
/// }
///
/// impl Controller for Proportional {
///     type Diagnostics = NoDiagnostics;
///     fn step_checked(
///         &mut self,
///         m: &Measurement,
///         r: &Reference,
///         _dt: f64,
///     ) -> ControlOutput<NoDiagnostics> {
///         self.last = ControlOutput::depth(self.k * (r.z_d[0] - m.eta[2]), r.n_d, NoDiagnostics);
///         self.last
///     }
///     fn last_output(&self) -> &ControlOutput<NoDiagnostics> {
///         &self.last
///     }
///     fn reset(&mut self) {
///         self.last = ControlOutput::default();
///     }
/// }
///
/// let mut c = Proportional { k: 0.1, last: ControlOutput::default() };
/// let mut m = Measurement::default();
/// m.eta[2] = 8.0;
/// let r = Reference { z_d: [10.0, 0.0, 0.0, 0.0], n_d: 1500.0, ..Reference::default() };
/// let out = c.step(&m, &r, 0.01);
/// assert_eq!(out.health, Health::Ok);
/// assert!((out.command.delta_s - 0.2).abs() < 1e-12);
/// // A non-finite measurement is refused by the shared input check.
/// m.eta[2] = f64::NAN;
/// assert_eq!(c.step(&m, &r, 0.01).health, Health::HeldBadInput);
/// ```
pub trait Controller {
    /// Its diagnostics.
    type Diagnostics: Diagnostics;
    /// One control period of length `dt` \[s\]: a frame [`check_inputs`] refuses holds
    /// [`Self::last_output`] with the refusal as its health; any other is
    /// [`Self::step_checked`].
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        dt: f64,
    ) -> ControlOutput<Self::Diagnostics> {
        match check_inputs(measurement, reference, dt) {
            Some(health) => self.last_output().held(health),
            None => self.step_checked(measurement, reference, dt),
        }
    }
    /// The law itself, on inputs [`check_inputs`] accepts: [`Self::step`] after its check, and
    /// what the simulator calls once its guard has checked the frame.
    fn step_checked(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        dt: f64,
    ) -> ControlOutput<Self::Diagnostics>;
    /// The output of the last step the law computed (the default output before the first):
    /// what a refused frame holds.
    fn last_output(&self) -> &ControlOutput<Self::Diagnostics>;
    /// Back to the state right after construction.
    fn reset(&mut self);
}

/// Check a step's inputs; `Some(health)` when they must not be used.
pub fn check_inputs(measurement: &Measurement, reference: &Reference, dt: f64) -> Option<Health> {
    if !dt_in_band(dt) {
        Some(Health::HeldBadDt)
    } else if !(measurement.is_finite() && reference.is_finite()) {
        Some(Health::HeldBadInput)
    } else {
        None
    }
}

/// Shortest control period any controller accepts \[s\] (the simulator's guard narrows the
/// band further, to within a factor of its nominal period Ts).
pub const MIN_DT: f64 = 1e-6;
/// Longest control period any controller accepts \[s\]: a depth loop updated more rarely than
/// this is open loop, and a longer dt would let one step's integrator increment overflow.
pub const MAX_DT: f64 = 10.0;

/// True when `dt` is in the band [[`MIN_DT`], [`MAX_DT`]] every entry point accepts (the C
/// ABI and Python step the controllers without the simulator's guard).
pub fn dt_in_band(dt: f64) -> bool {
    (MIN_DT..=MAX_DT).contains(&dt)
}

/// Diagnostics of a controller that has none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoDiagnostics;

impl Diagnostics for NoDiagnostics {
    const NAMES: &'static [&'static str] = &[];
    fn write_values(&self, _out: &mut [f64]) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_controllers_diagnostics_fit_the_buffer() {
        for names in [
            NnBacksteppingDiagnostics::NAMES,
            NnBacksteppingRobustDiagnostics::NAMES,
            DepthPidDiagnostics::NAMES,
            PvsAutopilotDiagnostics::NAMES,
            BacksteppingDiagnostics::NAMES,
            SlidingModeDiagnostics::NAMES,
            LqrDiagnostics::NAMES,
            NoDiagnostics::NAMES,
        ] {
            assert!(names.len() <= MAX_DIAGNOSTICS, "{names:?}");
        }
    }

    #[test]
    fn all_finite_sees_each_non_finite_value() {
        assert!(SlidingModeDiagnostics::default().all_finite());
        assert!(NoDiagnostics.all_finite());
        let n = BacksteppingDiagnostics::NAMES.len();
        for i in 0..n {
            for bad in [f64::NAN, f64::INFINITY] {
                let mut d = BacksteppingDiagnostics::default();
                let mut v = [0.0; MAX_DIAGNOSTICS];
                v[i] = bad;
                // Field i of the diagnostics, set through the values it writes.
                match i {
                    0 => d.x1 = bad,
                    1 => d.x2 = bad,
                    2 => d.x3 = bad,
                    3 => d.alpha1 = bad,
                    4 => d.alpha2 = bad,
                    5 => d.tau_q = bad,
                    _ => d.delta_s_unsat = bad,
                }
                let mut written = [0.0; MAX_DIAGNOSTICS];
                d.write_values(&mut written[..n]);
                assert_eq!(written[i].to_bits(), v[i].to_bits(), "value {i}");
                assert!(!d.all_finite(), "value {i} = {bad}");
            }
        }
    }

    #[test]
    fn held_keeps_the_output_and_sets_the_health() {
        let out = ControlOutput {
            command: Actuators {
                delta_s: 0.1,
                delta_r: 0.0,
                n: 1500.0,
            },
            diagnostics: NoDiagnostics,
            health: Health::Ok,
        };
        let held = out.held(Health::HeldBadDt);
        assert_eq!(held.command, out.command);
        assert_eq!(held.health, Health::HeldBadDt);
    }
}
