//! The supervisor between the sensors, the input guard and the controller: the vehicle
//! computer's named fallbacks (`[fallbacks]`), engaged by the simulator, never by a
//! controller. Without a `[fallbacks]` table it only passes frames to the guard and the
//! controller, bit for bit as before.
//!
//! - `depth-dead-reckoning`: when the guard refuses the depth channel (non-finite or frozen),
//!   the controller is fed a depth estimated from the last depth reading that moved,
//!   integrated with ż = −u·sinθ + v·cosθ·sinφ + w·cosθ·cosφ from the measured attitude and
//!   velocity, until the sensor reads again (or `max_duration` has passed): the run continues
//!   instead of holding one fin angle for the rest of the mission. Outcome `degraded`.
//! - `surface`: abort to the surface — the controller is no longer called, the stern plane goes
//!   to a fixed rise angle, the rudder to 0 and the propeller to a fixed speed — when the
//!   controller has been held (any reason) for `after_held` seconds, or the stern plane has
//!   been more than `fin_error_deg` from its (limited) command for `fin_error_time` seconds (a
//!   jammed or stuck fin). Outcome `aborted`, with the reason.

use crate::error::Result;
use crate::events::EventLog;
use crate::toml_input::TomlSource;
use auvdive_core::controllers::guard::{InputGuard, StaleChannel};
use auvdive_core::controllers::{Health, Measurement, Reference};
use auvdive_core::state::{Actuators, PlantState};
use serde::{Deserialize, Serialize};

/// The `[fallbacks]` table; each fallback is off unless its table is present.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FallbacksSection {
    /// Feed the controller a dead-reckoned depth while the depth sensor is refused.
    pub depth_dead_reckoning: Option<DeadReckoningSpec>,
    /// Abort to the surface on a persistently held controller or a fin that does not follow.
    pub surface: Option<SurfaceSpec>,
}

impl FallbacksSection {
    /// Every fallback's numbers in range; errors name `fallbacks.KIND.KEY`.
    pub fn validate(&self, src: &TomlSource) -> Result<()> {
        if let Some(d) = self.depth_dead_reckoning {
            src.positive(
                "fallbacks.depth_dead_reckoning.max_duration",
                d.max_duration,
            )?;
        }
        if let Some(s) = self.surface {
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
}

/// `[fallbacks.depth_dead_reckoning]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DeadReckoningSpec {
    /// Longest dead reckoning without a depth reading \[s\] (the estimate drifts with the
    /// velocity sensor's errors); afterwards the guard's hold (or `surface`) takes over.
    /// Default 60 s.
    pub max_duration: f64,
}

impl Default for DeadReckoningSpec {
    fn default() -> Self {
        Self { max_duration: 60.0 }
    }
}

/// `[fallbacks.surface]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceSpec {
    /// Surface after the controller has been held this long without a break \[s\]; default 5.
    pub after_held: f64,
    /// A stern plane further than this from its command (limited to the fin's range) \[deg\] …
    /// default 3.
    pub fin_error_deg: f64,
    /// … for this long \[s\] is a fin that does not follow; default 2 (a healthy fin slews
    /// across its range in less).
    pub fin_error_time: f64,
    /// Stern plane while surfacing \[deg\]; default −10 (δs < 0 pitches REMUS nose up).
    pub stern_plane_deg: f64,
    /// Propeller while surfacing \[rpm\]; default: the reference's rpm.
    pub rpm: Option<f64>,
}

impl Default for SurfaceSpec {
    fn default() -> Self {
        Self {
            after_held: 5.0,
            fin_error_deg: 3.0,
            fin_error_time: 2.0,
            stern_plane_deg: -10.0,
            rpm: None,
        }
    }
}

/// Name of the dead-reckoning fallback in events and outcomes.
pub const DEAD_RECKONING: &str = "depth-dead-reckoning";
/// Name of the abort-to-surface fallback.
pub const SURFACE: &str = "surface";

/// Where the dead reckoning is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reckoning {
    /// The depth sensor is trusted.
    Off,
    /// Estimating since `since` [s]; `z` is the estimate, `frozen` the refused reading's bits
    /// when it was frozen (it must change before it is trusted again).
    On {
        since: f64,
        z: f64,
        frozen: Option<u64>,
    },
    /// Gave up after `max_duration`; waits for a reading that differs from `frozen`.
    Expired { frozen: Option<u64> },
}

/// What the supervisor is told of one control period besides the measurement.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Time of the period \[s\].
    pub t: f64,
    /// Controller period \[s\].
    pub dt: f64,
    /// The plant (its fin positions, for the surfacing watch).
    pub x: &'a PlantState,
    /// The reference of the period.
    pub r: &'a Reference,
}

/// The supervisor's state for one run.
#[derive(Debug, Clone)]
pub struct Supervisor {
    spec: FallbacksSection,
    stern_limit: f64,
    /// Last depth reading that differed from the one before, and ∫ż dt since it.
    anchor: Option<(u64, f64)>,
    since_anchor: f64,
    reckoning: Reckoning,
    held_for: f64,
    fin_error_for: f64,
    surfacing: Option<Actuators>,
}

fn depth_rate(m: &Measurement) -> f64 {
    auvdive_core::controllers::guard::depth_rate(
        [m.eta[3], m.eta[4], m.eta[5]],
        [m.nu[0], m.nu[1], m.nu[2]],
    )
}

/// Everything but the depth is finite (dead reckoning needs attitude and velocity).
fn others_finite(m: &Measurement) -> bool {
    m.t.is_finite()
        && (0..6).all(|i| i == 2 || m.eta[i].is_finite())
        && m.nu.iter().all(|v| v.is_finite())
}

impl Supervisor {
    /// A supervisor for `spec`; `stern_limit` \[rad\] is the stern plane's range (∞ if none).
    pub fn new(spec: FallbacksSection, stern_limit: f64) -> Self {
        Self {
            spec,
            stern_limit,
            anchor: None,
            since_anchor: 0.0,
            reckoning: Reckoning::Off,
            held_for: 0.0,
            fin_error_for: 0.0,
            surfacing: None,
        }
    }

    /// One control period `f`: the guard checks `m` (after any substitution), `step` runs
    /// the controller on an accepted frame, told whether its inputs pass
    /// [`check_inputs`](auvdive_core::controllers::check_inputs) already; returns the command
    /// and the health to record. `last` is the command and health held so far.
    pub fn control(
        &mut self,
        f: &Frame<'_>,
        mut m: Measurement,
        guard: Option<&mut InputGuard>,
        events: &mut EventLog,
        last: (Actuators, Health),
        step: impl FnOnce(&Measurement, bool) -> (Actuators, Health),
    ) -> (Actuators, Health) {
        if let Some(c) = self.surfacing {
            return (c, last.1);
        }
        let Some(guard) = guard else {
            return step(&m, false);
        };
        if let Some(spec) = self.spec.depth_dead_reckoning {
            self.reckon(f, &mut m, guard, events, spec);
        }
        let verdict = guard.check(&m, f.r, f.dt);
        events.note_stale(guard.stale_channel());
        let out = match verdict {
            Some(h) => (last.0, h),
            // The guard found m and r finite; every controller's dt band is the rest of
            // check_inputs.
            None => step(&m, auvdive_core::controllers::dt_in_band(f.dt)),
        };
        if let Some(spec) = self.spec.surface {
            return self.watch(f, events, spec, out);
        }
        out
    }

    /// Dead reckoning: keep the anchor, engage on a refused depth, substitute the estimate,
    /// release on a fresh reading.
    fn reckon(
        &mut self,
        f: &Frame<'_>,
        m: &mut Measurement,
        guard: &InputGuard,
        events: &mut EventLog,
        spec: DeadReckoningSpec,
    ) {
        let (t, dt, r) = (f.t, f.dt, f.r);
        let z = m.eta[2];
        let zdot = if others_finite(m) {
            depth_rate(m)
        } else {
            f64::NAN
        };
        // The guard on a copy: would it refuse this frame because of the depth alone?
        let depth_refused = || {
            let mut g = *guard;
            match g.check(m, r, dt) {
                Some(Health::HeldStaleInput) => g.stale_channel() == Some(StaleChannel::Depth),
                Some(Health::HeldBadInput) => !z.is_finite() && others_finite(m),
                _ => false,
            }
        };
        match self.reckoning {
            Reckoning::Off => {
                if zdot.is_finite()
                    && let Some((_, z0)) = self.anchor
                    && depth_refused()
                {
                    let est = z0 + self.since_anchor + zdot * dt;
                    self.engage_reckoning(t, z, est, events);
                    m.eta[2] = est;
                }
            }
            Reckoning::On {
                since,
                z: est,
                frozen,
            } => {
                let fresh = z.is_finite() && frozen.is_none_or(|b| b != z.to_bits());
                if fresh {
                    self.reckoning = Reckoning::Off;
                    events.fallback_ended(
                        t,
                        DEAD_RECKONING,
                        &format!(
                            "depth sensor reads again; the estimate was {:.3} m off",
                            z - est
                        ),
                    );
                } else if t - since > spec.max_duration || !zdot.is_finite() {
                    self.reckoning = Reckoning::Expired { frozen };
                    let why = if zdot.is_finite() {
                        format!("no depth reading for {:.1} s", spec.max_duration)
                    } else {
                        "attitude or velocity non-finite".to_owned()
                    };
                    events.fallback_ended(t, DEAD_RECKONING, &why);
                } else {
                    let est = est + zdot * dt;
                    self.reckoning = Reckoning::On {
                        since,
                        z: est,
                        frozen,
                    };
                    m.eta[2] = est;
                }
            }
            Reckoning::Expired { frozen } => {
                if z.is_finite() && frozen.is_none_or(|b| b != z.to_bits()) {
                    self.reckoning = Reckoning::Off;
                }
            }
        }
        if z.is_finite() && self.reckoning == Reckoning::Off {
            self.move_anchor(z, zdot, dt);
        }
    }

    /// Start dead reckoning at `t` from the estimate `est` \[m\]; `z` is the refused reading
    /// (a frozen one is remembered, so that only a new value ends the reckoning).
    fn engage_reckoning(&mut self, t: f64, z: f64, est: f64, events: &mut EventLog) {
        let frozen = z.is_finite().then(|| z.to_bits());
        let why = if frozen.is_some() {
            "depth sensor frozen"
        } else {
            "depth sensor non-finite"
        };
        self.reckoning = Reckoning::On {
            since: t,
            z: est,
            frozen,
        };
        events.fallback_engaged(t, DEAD_RECKONING, why);
    }

    /// A trusted depth `z`: a new reading is the anchor, a repeated one is carried on by the
    /// depth rate (a sensor that updates slower than the controller repeats its value).
    fn move_anchor(&mut self, z: f64, zdot: f64, dt: f64) {
        if self.anchor.is_none_or(|(b, _)| b != z.to_bits()) {
            self.anchor = Some((z.to_bits(), z));
            self.since_anchor = 0.0;
        } else if zdot.is_finite() {
            self.since_anchor += zdot * dt;
        }
    }

    /// Abort to the surface when the controller stays held or the stern plane does not follow.
    fn watch(
        &mut self,
        f: &Frame<'_>,
        events: &mut EventLog,
        spec: SurfaceSpec,
        out: (Actuators, Health),
    ) -> (Actuators, Health) {
        let (t, dt, x, r) = (f.t, f.dt, f.x, f.r);
        self.held_for = if out.1 == Health::Ok {
            0.0
        } else {
            self.held_for + dt
        };
        let target = auvdive_core::math::sat(out.0.delta_s, self.stern_limit);
        let error = (target - x.actuators.delta_s).abs();
        self.fin_error_for = if error > spec.fin_error_deg.to_radians() {
            self.fin_error_for + dt
        } else {
            0.0
        };
        // Half a step of slack: a sum of dt misses a whole-step time by round-off.
        let why = if self.held_for >= spec.after_held - dt / 2.0 {
            format!("the controller was held for {:.2} s", self.held_for)
        } else if self.fin_error_for >= spec.fin_error_time - dt / 2.0 {
            format!(
                "the stern plane was {:.1} deg from its command for {:.2} s",
                error.to_degrees(),
                self.fin_error_for
            )
        } else {
            return out;
        };
        let c = Actuators {
            delta_s: auvdive_core::math::sat(spec.stern_plane_deg.to_radians(), self.stern_limit),
            delta_r: 0.0,
            n: spec.rpm.unwrap_or(r.n_d),
        };
        self.surfacing = Some(c);
        events.fallback_engaged(t, SURFACE, &why);
        events.abort(t, &format!("{SURFACE}: {why}"));
        (c, out.1)
    }
}
