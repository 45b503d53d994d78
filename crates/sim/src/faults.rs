//! Fault injection, scheduled in the scenario (`[[faults]]`): sensor faults change what the
//! controller measures, actuator and environment faults change the plant. Controllers never
//! see a fault, only its effect. After the run each fault scenario gets exactly one
//! [`crate::events::FaultOutcome`]: tolerated, degraded (a named fallback engaged, with the time) or aborted.

use crate::channel::Channel;
use crate::error::Result;
use crate::toml_input::TomlSource;
use auvdive_core::actuators::ActuatorSet;
use auvdive_core::environment::Environment;
use auvdive_core::nalgebra::Vector3;
use auvdive_core::state::PlantState;
use serde::{Deserialize, Serialize};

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
    /// Fault `i` of `[[faults]]` in range on its own; errors name `faults.I.KEY`.
    pub fn validate(&self, src: &TomlSource, i: usize) -> Result<()> {
        use FaultKind as K;
        let k = |n: &str| format!("faults.{i}.{n}");
        src.non_negative(&k("t_start"), self.t_start)?;
        if let Some(d) = self.duration {
            src.positive(&k("duration"), d)?;
        }
        match self.kind {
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
        Ok(())
    }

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
