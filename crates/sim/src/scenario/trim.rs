//! Trim of a scenario: its request resolved against the scenario's vehicle, initial speed and
//! buoyancy error, and the note the executor logs when the scenario has no steady flight.

use super::Scenario;
use crate::analysis::trim::{NoTrim, Trim, TrimRequest, TrimSpec, solve};
use crate::plant::AnyPlant;
use crate::reference::DepthTrajectory;

/// Lower speeds a constant-thrust vehicle short of thrust is tried at, evenly spaced.
pub const SLOWER_SPEEDS: usize = 8;
/// The slowest speed a trim is looked for at \[m/s\] (below it the fins hardly act).
pub const MIN_TRIM_SPEED: f64 = 0.3;

impl Scenario {
    /// The trim spec of `request` for this scenario's vehicle (which already carries the
    /// scenario's buoyancy error).
    pub fn trim_spec(&self, request: &TrimRequest) -> TrimSpec {
        let own = self.file.vehicle.buoyancy_error_n;
        TrimSpec {
            speed: request.speed.unwrap_or(self.initial.nu[0]),
            dive_rate: request.dive_rate.unwrap_or(0.0),
            buoyancy_delta: request.buoyancy_error.map_or(0.0, |b| b - own),
        }
    }

    /// The trim of this scenario's vehicle (6-DOF, whatever plant the scenario runs).
    pub fn trim(&self, request: &TrimRequest) -> Result<Trim, NoTrim> {
        solve(self.plant.vehicle(), &self.trim_spec(request))
    }

    /// The dive rate a depth step asks for \[m/s\]: its depth change over the time from the step
    /// to the start of the metrics' window (`metrics.transient`), by when the depth should be
    /// reached; 0 for other references, and for a step at or after that start.
    fn step_rate(&self) -> f64 {
        match self.reference.depth {
            DepthTrajectory::Step { z0, z1, t_step } if self.settings.transient > t_step => {
                (z1 - z0).abs() / (self.settings.transient - t_step)
            }
            _ => 0.0,
        }
    }

    /// Why a 6-DOF scenario has no steady flight at its initial speed (its speed demand, with a
    /// speed law) with its buoyancy error —
    /// level, or at the reference's fastest climb or dive (sampled every second; for a depth
    /// step, the rate that reaches the new depth by the start of the metrics' window) — or `None`
    /// (also on the diving plant and below 0.3 m/s). A constant-thrust vehicle short of thrust
    /// there is also tried at 8 lower speeds, down to 1.1 × the dive rate (at
    /// least 0.3 m/s): where it balances its thrust within the fin limit it settles
    /// at that speed, which is steady flight. The executor logs it as an event at t = 0, so
    /// a run that cannot hold its depth says why instead of drifting silently.
    pub fn no_trim_note(&self) -> Option<String> {
        // A speed law flies at its demand, with the rpm trim solves for.
        let u = self.speed.map_or(self.initial.nu[0], |s| s.u_d());
        if !matches!(self.plant, AnyPlant::SixDof(_)) || u < MIN_TRIM_SPEED {
            return None;
        }
        let t_final = self.settings.t_final;
        let samples = (t_final.ceil() as usize).clamp(1, 100_000);
        let fastest = (0..=samples)
            .map(|k| {
                self.reference
                    .sample(t_final * k as f64 / samples as f64)
                    .z_d[1]
                    .abs()
            })
            .fold(0.0, f64::max)
            .max(self.step_rate())
            .min(0.9 * u);
        let rates: &[f64] = if fastest > 0.0 {
            &[0.0, fastest, -fastest]
        } else {
            &[0.0]
        };
        let b = self.file.vehicle.buoyancy_error_n;
        rates.iter().find_map(|&w| {
            let at = |speed: f64| {
                self.trim(&TrimRequest {
                    speed: Some(speed),
                    dive_rate: Some(w),
                    ..TrimRequest::default()
                })
            };
            match at(u) {
                Err(e @ (NoTrim::FinLimit { .. } | NoTrim::PropellerLimit { .. })) => {
                    Some(format!(
                        "{} at u = {u:.3} m/s, dive rate {w:.3} m/s and a buoyancy error of {b} N: \
                     the depth cannot be held there in steady flight",
                        e.describe(),
                    ))
                }
                // A constant-thrust vehicle that needs more thrust than it has slows down
                // until drag and thrust balance: steady flight exists if it does so at a lower
                // speed within the fin limit, else the dive costs ever more speed (the pitch
                // a dive rate needs steepens as u drops) and the fins lose their authority.
                Ok(t) if t.constant_thrust && t.thrust_deficit > 0.0 => {
                    let slowest = (1.1 * w.abs()).max(MIN_TRIM_SPEED);
                    let settles = (1..=SLOWER_SPEEDS).any(|k| {
                        let speed = u - (u - slowest) * k as f64 / SLOWER_SPEEDS as f64;
                        at(speed).is_ok_and(|t| t.thrust_deficit <= 0.0)
                    });
                    (!settles).then(|| {
                        format!(
                            "no trim at u = {slowest:.3} to {u:.3} m/s, dive rate {w:.3} m/s and a \
                             buoyancy error of {b} N with the vehicle's thrust: at {u:.3} m/s it \
                             needs {:.2} N, the propeller gives {:.2} N, and slower it needs more \
                             (or more fin than it has): the vehicle slows down and cannot follow",
                            t.thrust,
                            t.thrust - t.thrust_deficit
                        )
                    })
                }
                _ => None,
            }
        })
    }
}
