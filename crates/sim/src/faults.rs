//! Fault injection, scheduled in the scenario (`[[faults]]`): sensor faults change what the
//! controller measures, actuator and environment faults change the plant. Controllers never
//! see a fault, only its effect. After the run each fault scenario gets exactly one
//! [`FaultOutcome`]: tolerated, degraded (a named fallback engaged, with the time) or aborted.

use crate::executor::Outcome;
use auvdive_core::actuators::ActuatorSet;
use auvdive_core::controllers::Health;
use auvdive_core::controllers::guard::StaleChannel;
use auvdive_core::environment::Environment;
use auvdive_core::nalgebra::Vector3;
use auvdive_core::state::PlantState;
use serde::{Deserialize, Serialize};

/// A sensor channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Channel {
    /// z \[m\].
    Depth,
    /// φ, θ, ψ \[rad\].
    Attitude,
    /// p, q, r [rad/s].
    Rates,
    /// u, v, w [m/s].
    Velocity,
    /// x, y \[m\].
    Position,
    /// Water-track log: surge speed through water u_r [m/s].
    WaterTrack,
}

impl Channel {
    /// Every channel, in the order of [`crate::sensors`]' state.
    pub const ALL: [Self; 6] = [
        Self::Depth,
        Self::Attitude,
        Self::Rates,
        Self::Velocity,
        Self::Position,
        Self::WaterTrack,
    ];

    /// Index in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth => "depth",
            Self::Attitude => "attitude",
            Self::Rates => "rates",
            Self::Velocity => "velocity",
            Self::Position => "position",
            Self::WaterTrack => "water-track",
        }
    }
}

/// A fin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fin {
    /// The stern plane δs.
    SternPlane,
    /// The rudder δr.
    Rudder,
}

/// Which limit a jammed fin sticks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// +limit.
    Positive,
    /// −limit.
    Negative,
}

/// What goes wrong.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FaultKind {
    /// The channel delivers no data (NaN).
    SensorOff {
        /// Channel.
        sensor: Channel,
    },
    /// The channel repeats the value it had when the fault began.
    SensorStuck {
        /// Channel.
        sensor: Channel,
    },
    /// The channel reads `offset` too high (a spike when the duration is one sample).
    SensorGlitch {
        /// Channel.
        sensor: Channel,
        /// Offset in the channel's SI unit (m, rad, rad/s, m/s).
        offset: f64,
    },
    /// One NaN frame at `t_start`.
    SensorNan {
        /// Channel.
        sensor: Channel,
    },
    /// The channel arrives `delay_s` late.
    SensorDelayed {
        /// Channel.
        sensor: Channel,
        /// Extra delay \[s\].
        delay_s: f64,
    },
    /// The fin is stuck at `angle_deg`.
    FinStuck {
        /// Fin.
        fin: Fin,
        /// Angle \[deg\].
        angle_deg: f64,
    },
    /// The fin is jammed at its limit.
    FinJammed {
        /// Fin.
        fin: Fin,
        /// Which limit.
        side: Side,
    },
    /// The fin moves at most `rate_deg_s`.
    FinSlow {
        /// Fin.
        fin: Fin,
        /// Rate limit [deg/s].
        rate_deg_s: f64,
    },
    /// The fin's force is `effectiveness` × nominal.
    FinWeak {
        /// Fin.
        fin: Fin,
        /// Effectiveness in [0, 1].
        effectiveness: f64,
    },
    /// The propeller stops making thrust.
    PropellerLoss {},
    /// The current changes by `delta_ned` [m/s].
    CurrentStep {
        /// Change of the NED current [m/s].
        #[serde(deserialize_with = "crate::exact::array")]
        delta_ned: [f64; 3],
    },
    /// Buoyancy changes by `delta_n` \[N\] (positive = more buoyant).
    BuoyancyStep {
        /// Change of B \[N\].
        delta_n: f64,
    },
}

impl FaultKind {
    /// The kind's name as written in files.
    pub fn name(&self) -> &'static str {
        match self {
            Self::SensorOff { .. } => "sensor-off",
            Self::SensorStuck { .. } => "sensor-stuck",
            Self::SensorGlitch { .. } => "sensor-glitch",
            Self::SensorNan { .. } => "sensor-nan",
            Self::SensorDelayed { .. } => "sensor-delayed",
            Self::FinStuck { .. } => "fin-stuck",
            Self::FinJammed { .. } => "fin-jammed",
            Self::FinSlow { .. } => "fin-slow",
            Self::FinWeak { .. } => "fin-weak",
            Self::PropellerLoss {} => "propeller-loss",
            Self::CurrentStep { .. } => "current-step",
            Self::BuoyancyStep { .. } => "buoyancy-step",
        }
    }
}

/// One scheduled fault. (Unknown keys are refused by [`FaultKind`], which receives every key
/// but `t_start` and `duration`; serde cannot deny them on a struct with a flattened field.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fault {
    /// Start \[s\].
    pub t_start: f64,
    /// Duration \[s\]; permanent when absent.
    pub duration: Option<f64>,
    /// What goes wrong.
    #[serde(flatten)]
    pub kind: FaultKind,
}

impl Fault {
    /// Active at time `t`.
    pub fn active(&self, t: f64) -> bool {
        t >= self.t_start && self.duration.is_none_or(|d| t < self.t_start + d)
    }

    /// One phrase.
    pub fn describe(&self) -> String {
        let what = match self.kind {
            FaultKind::SensorOff { sensor }
            | FaultKind::SensorStuck { sensor }
            | FaultKind::SensorGlitch { sensor, .. }
            | FaultKind::SensorNan { sensor }
            | FaultKind::SensorDelayed { sensor, .. } => format!("{} sensor", sensor.name()),
            FaultKind::FinStuck { fin, .. }
            | FaultKind::FinJammed { fin, .. }
            | FaultKind::FinSlow { fin, .. }
            | FaultKind::FinWeak { fin, .. } => format!("{fin:?}").to_lowercase(),
            _ => String::new(),
        };
        format!("{} {what}", self.kind.name()).trim().to_owned()
    }
}

/// The plant-side effect of the faults active at `t`: actuator positions after the actuator
/// update (stuck, jammed, slow), the effective positions the forces see (weak), and the
/// environment (propeller loss, current and buoyancy steps).
pub fn apply_actuator_faults(
    faults: &[Fault],
    t: f64,
    h: f64,
    before: &PlantState,
    after: &mut PlantState,
    set: &ActuatorSet,
) {
    for f in faults.iter().filter(|f| f.active(t)) {
        let (fin, limit) = match f.kind {
            FaultKind::FinStuck { fin, .. }
            | FaultKind::FinJammed { fin, .. }
            | FaultKind::FinSlow { fin, .. } => match fin {
                Fin::SternPlane => (fin, set.stern_plane.limit),
                Fin::Rudder => (fin, set.rudder.limit),
            },
            _ => continue,
        };
        let (old, new) = match fin {
            Fin::SternPlane => (before.actuators.delta_s, &mut after.actuators.delta_s),
            Fin::Rudder => (before.actuators.delta_r, &mut after.actuators.delta_r),
        };
        *new = match f.kind {
            FaultKind::FinStuck { angle_deg, .. } => angle_deg.to_radians(),
            FaultKind::FinJammed { side, .. } => {
                let l = if limit.is_finite() { limit } else { 0.0 };
                if side == Side::Positive { l } else { -l }
            }
            FaultKind::FinSlow { rate_deg_s, .. } => {
                old + auvdive_core::math::sat(*new - old, rate_deg_s.to_radians() * h)
            }
            _ => *new,
        };
    }
}

/// The actuator positions the forces see at `t` (a weak fin acts like a smaller angle).
pub fn effective_actuators(faults: &[Fault], t: f64, x: &PlantState) -> PlantState {
    let mut e = *x;
    for f in faults.iter().filter(|f| f.active(t)) {
        if let FaultKind::FinWeak { fin, effectiveness } = f.kind {
            match fin {
                Fin::SternPlane => e.actuators.delta_s *= effectiveness,
                Fin::Rudder => e.actuators.delta_r *= effectiveness,
            }
        }
    }
    e
}

/// The environment at `t` with the active propeller, current and buoyancy faults.
/// `thrust_without_propeller` is the thrust \[N\] the propulsion model gives at n = 0 (a
/// constant-thrust model keeps its thrust at any n, so the loss removes it).
pub fn effective_environment(
    faults: &[Fault],
    t: f64,
    env: &Environment,
    thrust_without_propeller: f64,
) -> Environment {
    let mut e = *env;
    e.current_ned = current_at(faults, t, env);
    for f in faults.iter().filter(|f| f.active(t)) {
        match f.kind {
            FaultKind::PropellerLoss {} => e.tau_disturbance[0] -= thrust_without_propeller,
            FaultKind::BuoyancyStep { delta_n } => e.buoyancy_delta += delta_n,
            _ => {}
        }
    }
    e
}

/// The NED current at `t` [m/s]: the environment's plus any active current-step fault.
pub fn current_at(faults: &[Fault], t: f64, env: &Environment) -> Vector3<f64> {
    let mut c = env.current_ned;
    for f in faults.iter().filter(|f| f.active(t)) {
        if let FaultKind::CurrentStep { delta_ned } = f.kind {
            c += Vector3::from(delta_ned);
        }
    }
    c
}

/// Whether any active fault stops the propeller at `t`.
pub fn propeller_lost(faults: &[Fault], t: f64) -> bool {
    faults
        .iter()
        .any(|f| f.active(t) && matches!(f.kind, FaultKind::PropellerLoss {}))
}

/// The fallback named when the water-track channel is lost.
pub const WATER_TRACK_FALLBACK: &str = "u_r from the current estimate (water-track lost)";

/// Something that happened during a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// Time \[s\].
    pub t: f64,
    /// What happened.
    pub what: String,
}

/// How a run with faults ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum FaultOutcome {
    /// The run completed, the controller never fell back and the depth error stayed within
    /// the tolerated bound after the transient.
    Tolerated,
    /// The run completed but a fallback engaged, or the tracking bound was exceeded.
    Degraded {
        /// The fallback (or `none` when only the bound was exceeded).
        fallback: String,
        /// When it first engaged \[s\].
        t: f64,
    },
    /// The run ended early.
    Aborted {
        /// Why.
        reason: String,
    },
}

/// Records fault starts and ends, the controller's health transitions and the supervisor's
/// fallbacks.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLog {
    faults: Vec<Fault>,
    active: Vec<bool>,
    health: Health,
    stale: Option<StaleChannel>,
    water_track_lost: bool,
    /// Events in time order.
    pub events: Vec<Event>,
    /// First time a fallback engaged, and which.
    pub first_fallback: Option<(f64, String)>,
    /// When the supervisor aborted the mission, and why.
    pub aborted: Option<(f64, String)>,
    /// When a fin was first commanded past [`MAX_FEASIBLE_FIN`], and the event saying so.
    pub infeasible: Option<(f64, String)>,
}

/// Largest fin command a run can mean physically \[rad\]: past ±90° a fin turns back on itself
/// (its lift model no longer applies). Only an unlimited fin (the paper's setting) gets there.
pub const MAX_FEASIBLE_FIN: f64 = std::f64::consts::FRAC_PI_2;

impl EventLog {
    /// A log for a scenario's faults.
    pub fn new(faults: &[Fault]) -> Self {
        Self {
            faults: faults.to_vec(),
            active: vec![false; faults.len()],
            health: Health::Ok,
            stale: None,
            water_track_lost: false,
            events: Vec::new(),
            first_fallback: None,
            aborted: None,
            infeasible: None,
        }
    }

    /// Note the fin commands of a control update at `t`, as clamped to the fins' limits; the
    /// first beyond [`MAX_FEASIBLE_FIN`] marks the run infeasible. The run goes on and its data are kept:
    /// they are the law's behaviour, only not a vehicle's.
    pub fn note_fin_command(&mut self, t: f64, delta_s: f64, delta_r: f64) {
        if self.infeasible.is_some() {
            return;
        }
        let Some((fin, v)) = [("stern-plane", delta_s), ("rudder", delta_r)]
            .into_iter()
            .find(|(_, v)| v.abs() > MAX_FEASIBLE_FIN)
        else {
            return;
        };
        self.fault_edges(t);
        let what = format!(
            "infeasible: {fin} command of {:.1} deg is beyond +-90 deg (not physical from here on)",
            v.to_degrees()
        );
        self.infeasible = Some((t, what.clone()));
        self.events.push(Event { t, what });
    }

    /// Whether every fin command stayed within [`MAX_FEASIBLE_FIN`].
    pub fn feasible(&self) -> bool {
        self.infeasible.is_none()
    }

    /// Whether the water-track channel is lost at `t` ([`crate::sensors::Sensors::water_track_lost`]);
    /// logs each change, and the first loss as a fallback (u_r from the current estimate).
    pub fn note_water_track(&mut self, t: f64, lost: bool) {
        self.fault_edges(t);
        if lost == self.water_track_lost {
            return;
        }
        self.water_track_lost = lost;
        let what = if lost {
            if self.first_fallback.is_none() {
                self.first_fallback = Some((t, WATER_TRACK_FALLBACK.to_owned()));
            }
            "water-track lost: u_r from the current estimate"
        } else {
            "water-track recovered: u_r measured"
        };
        self.events.push(Event {
            t,
            what: what.to_owned(),
        });
    }

    /// Something the run should say at `t` that is neither a fault nor a fallback (e.g. that
    /// no trim exists).
    pub fn note(&mut self, t: f64, what: String) {
        self.events.push(Event { t, what });
    }

    /// The channel the guard found frozen at this control step (names the hold).
    pub fn note_stale(&mut self, c: Option<StaleChannel>) {
        self.stale = c;
    }

    /// A named fallback of the supervisor engaged at `t` because of `why`.
    pub fn fallback_engaged(&mut self, t: f64, name: &str, why: &str) {
        self.fault_edges(t);
        if self.first_fallback.is_none() {
            self.first_fallback = Some((t, name.to_owned()));
        }
        self.events.push(Event {
            t,
            what: format!("supervisor fallback engaged: {name} ({why})"),
        });
    }

    /// A named fallback of the supervisor ended at `t`.
    pub fn fallback_ended(&mut self, t: f64, name: &str, why: &str) {
        self.fault_edges(t);
        self.events.push(Event {
            t,
            what: format!("supervisor fallback ended: {name} ({why})"),
        });
    }

    /// The supervisor gave up the mission at `t`.
    pub fn abort(&mut self, t: f64, reason: &str) {
        if self.aborted.is_none() {
            self.aborted = Some((t, reason.to_owned()));
        }
    }

    /// The single outcome of the run.
    pub fn classify(
        &self,
        outcome: &Outcome,
        max_error_after_transient: Option<f64>,
        tolerated: f64,
    ) -> FaultOutcome {
        if let Some((t, why)) = &self.aborted {
            let mut reason = format!("{why} (at t = {t:.2} s)");
            if *outcome != Outcome::Completed {
                reason.push_str(&format!("; then {}", outcome.describe()));
            }
            return FaultOutcome::Aborted { reason };
        }
        if *outcome != Outcome::Completed {
            return FaultOutcome::Aborted {
                reason: outcome.describe(),
            };
        }
        if let Some((t, f)) = &self.first_fallback {
            return FaultOutcome::Degraded {
                fallback: f.clone(),
                t: *t,
            };
        }
        match max_error_after_transient {
            Some(e) if e > tolerated => FaultOutcome::Degraded {
                fallback: format!(
                    "none: the depth error reached {e:.3} m > {tolerated} m tolerated"
                ),
                t: self.events.first().map_or(0.0, |e| e.t),
            },
            _ => FaultOutcome::Tolerated,
        }
    }
}

fn fallback_name(h: Health, stale: Option<StaleChannel>) -> String {
    match h {
        Health::Ok => "none".into(),
        Health::HeldBadInput => "hold-last-command (non-finite measurement)".into(),
        Health::HeldBadDt => "hold-last-command (bad control period)".into(),
        Health::HeldBadOutput => "hold-last-command (non-finite control law result)".into(),
        Health::HeldStaleInput => format!(
            "hold-last-command (frozen {} sensor)",
            stale.map_or("depth", StaleChannel::name)
        ),
    }
}

impl EventLog {
    /// Fault starts and ends at `t`, logged before anything else at `t` (so a fallback a fault
    /// causes is listed after it).
    fn fault_edges(&mut self, t: f64) {
        for (i, f) in self.faults.iter().enumerate() {
            let now = f.active(t);
            if now != self.active[i] {
                self.active[i] = now;
                let edge = if now { "starts" } else { "ends" };
                self.events.push(Event {
                    t,
                    what: format!("fault {edge}: {}", f.describe()),
                });
            }
        }
    }

    /// Note the state of the run at time `t` with the controller's `health`.
    pub fn record(&mut self, t: f64, health: Health) {
        self.fault_edges(t);
        if health != self.health {
            let what = if health == Health::Ok {
                "controller recovered: fresh valid input".to_owned()
            } else {
                let name = fallback_name(health, self.stale);
                if self.first_fallback.is_none() {
                    self.first_fallback = Some((t, name.clone()));
                }
                format!("controller fallback engaged: {name}")
            };
            self.events.push(Event { t, what });
            self.health = health;
        }
    }
}
