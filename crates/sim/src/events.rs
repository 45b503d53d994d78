//! The events of a run (fault starts and ends, health transitions, fallbacks, an infeasible
//! fin command) and, after it, the one [`FaultOutcome`] of a scenario with faults.

use crate::faults::Fault;
use crate::outcome::Outcome;
use auvdive_core::controllers::Health;
use auvdive_core::controllers::guard::StaleChannel;
use serde::Serialize;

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
    /// The vehicle has no steady flight for the run's reference at its initial speed
    /// ([`crate::scenario::Scenario::no_trim_note`]; the event at t = 0 says why).
    pub no_trim: bool,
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
            no_trim: false,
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

    /// The vehicle has no steady flight for the run (why): an event at t = 0, and the run's
    /// `no_trim` cell.
    pub fn note_no_trim(&mut self, why: String) {
        self.no_trim = true;
        self.note(0.0, why);
    }

    /// Something the run should say at `t` that is neither a fault nor a fallback.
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
    #[inline]
    fn fault_edges(&mut self, t: f64) {
        if !self.faults.is_empty() {
            self.log_fault_edges(t);
        }
    }

    fn log_fault_edges(&mut self, t: f64) {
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

    /// Note the state of the run at time `t` with the controller's `health`. Called at every
    /// step: inlined, so a run without faults whose health holds pays two comparisons.
    #[inline]
    pub fn record(&mut self, t: f64, health: Health) {
        self.fault_edges(t);
        if health != self.health {
            self.health_changed(t, health);
        }
    }

    #[cold]
    fn health_changed(&mut self, t: f64, health: Health) {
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
