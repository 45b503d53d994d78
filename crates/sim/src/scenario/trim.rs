//! Trim of a scenario: its request resolved against the scenario's vehicle, initial speed and
//! buoyancy error, and the note the executor logs when the scenario has no steady flight.

use super::Scenario;
use crate::analysis::trim::{NoTrim, Trim, TrimRequest, TrimSpec, solve};
use crate::plant::AnyPlant;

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

    /// Why a 6-DOF scenario has no steady flight at its initial speed with its buoyancy error —
    /// level, or at the reference's fastest climb or dive (sampled every second) — or `None`
    /// (also on the diving plant and below 0.3 m/s). The executor logs it as an event at t = 0, so
    /// a run that cannot hold its depth says why instead of drifting silently.
    pub fn no_trim_note(&self) -> Option<String> {
        let u = self.initial.nu[0];
        if !matches!(self.plant, AnyPlant::SixDof(_)) || u < 0.3 {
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
            .min(0.9 * u);
        let rates: &[f64] = if fastest > 0.0 {
            &[0.0, fastest, -fastest]
        } else {
            &[0.0]
        };
        rates.iter().find_map(|&w| {
            let request = TrimRequest {
                dive_rate: Some(w),
                ..TrimRequest::default()
            };
            let b = self.file.vehicle.buoyancy_error_n;
            match self.trim(&request) {
                Err(e @ (NoTrim::FinLimit { .. } | NoTrim::PropellerLimit { .. })) => Some(format!(
                    "{} at u = {u:.3} m/s, dive rate {w:.3} m/s and a buoyancy error of {b} N: \
                     the depth cannot be held there in steady flight",
                    e.describe(),
                )),
                // A constant-thrust vehicle cannot keep its speed where it needs half as much
                // thrust again as it has: it slows down, and the fins lose their authority with u².
                Ok(t) if t.constant_thrust && t.thrust_deficit > 0.5 * (t.thrust - t.thrust_deficit) => {
                    Some(format!(
                        "no trim at u = {u:.3} m/s, dive rate {w:.3} m/s and a buoyancy error of \
                         {b} N with the vehicle's thrust: it needs {:.2} N, the propeller gives {:.2} N \
                         (the vehicle slows down there)",
                        t.thrust,
                        t.thrust - t.thrust_deficit
                    ))
                }
                _ => None,
            }
        })
    }
}
