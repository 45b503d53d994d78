//! Guidance: the desired heading from the vehicle's horizontal position, for a path of
//! straight legs between waypoints (lookahead-based line-of-sight steering, as in Fossen's
//! *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed. 2021, chapter on
//! guidance systems).
//!
//! For the leg from waypoint p_k = (x_k, y_k) to p_{k+1} (north, east \[m\]), with the
//! path-tangential angle π_k = atan2(y_{k+1} − y_k, x_{k+1} − x_k) and the vehicle at (x, y):
//!
//! - along-track distance s = (x − x_k)·cos π_k + (y − y_k)·sin π_k,
//! - cross-track error   e = −(x − x_k)·sin π_k + (y − y_k)·cos π_k  (positive to starboard),
//! - desired heading     ψ_d = π_k − atan(ε/Δ), ε = e + κ·e_i, with the lookahead distance
//!   Δ > 0 and the integral gain κ ≥ 0 (integral LOS; κ = 0 is plain LOS),
//! - the integral        ė_i = Δ·e/(Δ² + ε²), reset at each new leg,
//! - its rate            ψ̇_d = −Δ·ε̇/(Δ² + ε²), ε̇ = ė + κ·ė_i, ė = −ẋ·sin π_k + ẏ·cos π_k
//!   (NED velocity over ground).
//!
//! Plain LOS (κ = 0) holds a steady cross-track error e = −Δ·tan β in a cross current that
//! needs a crab angle β; the integral takes it up, and its Δ/(Δ² + ε²) factor lets it wind
//! only while the vehicle is near the line.
//!
//! A leg is done when the vehicle comes within the acceptance radius R of its end, or has
//! passed it along the track (s ≥ leg length), so a missed waypoint does not make the vehicle
//! circle back. After the last waypoint the vehicle keeps flying the last leg's line.
//! Nothing here allocates: the path is a slice the caller owns.

use crate::math::ssa;
use crate::vehicles::ParamError;

/// Gains of the line-of-sight guidance.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct LosGains {
    /// Lookahead distance Δ \[m\]: larger is smoother and slower to converge onto the line
    /// (about 2–5 vehicle lengths is usual). Default 10 m.
    pub lookahead: f64,
    /// Acceptance radius R \[m\] around each waypoint. Default 5 m.
    pub acceptance_radius: f64,
    /// Integral gain κ [-] of the cross-track integral (0: plain LOS). Default 0.2.
    pub integral_gain: f64,
}

impl Default for LosGains {
    fn default() -> Self {
        Self {
            lookahead: 10.0,
            acceptance_radius: 5.0,
            integral_gain: 0.2,
        }
    }
}

impl LosGains {
    /// Check both distances finite and positive, the integral gain finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::positive("lookahead", self.lookahead)?;
        ParamError::positive("acceptance_radius", self.acceptance_radius)?;
        ParamError::non_negative("integral_gain", self.integral_gain)?;
        Ok(())
    }
}

/// What the guidance asks for at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LosCommand {
    /// ψ_d, wrapped to [−π, π) \[rad\].
    pub psi_d: f64,
    /// ψ̇_d [rad/s].
    pub r_d: f64,
    /// Cross-track error e \[m\] (positive to starboard of the leg).
    pub cross_track: f64,
    /// The leg flown: from `path[leg]` to `path[leg + 1]`.
    pub leg: usize,
}

/// Which leg of a path the vehicle flies and the cross-track integral: the state of the
/// guidance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaypointTracker {
    leg: usize,
    /// e_i [m].
    e_int: f64,
}

impl WaypointTracker {
    /// Start on the first leg (`path[0]` → `path[1]`).
    pub fn new() -> Self {
        Self::default()
    }

    /// The leg flown.
    pub fn leg(&self) -> usize {
        self.leg
    }

    /// Advance past the legs that are done at `position` \[m\], steer along the current one
    /// with the NED `velocity` [m/s], and integrate the cross-track error over `dt` \[s\]
    /// (forward Euler; `dt` ≤ 0 or not finite leaves it). `None` for a path of fewer than two points.
    pub fn step(
        &mut self,
        path: &[[f64; 2]],
        gains: &LosGains,
        position: [f64; 2],
        velocity: [f64; 2],
        dt: f64,
    ) -> Option<LosCommand> {
        if path.len() < 2 {
            return None;
        }
        let leg = |k: usize| Leg::new(path[k], path[k + 1], position);
        let mut current = leg(self.leg.min(path.len() - 2));
        while self.leg + 2 < path.len() && current.done(gains.acceptance_radius) {
            self.leg += 1;
            self.e_int = 0.0;
            current = leg(self.leg);
        }
        let (sin_pi, cos_pi) = libm::sincos(current.angle);
        let e = current.cross_track;
        let e_dot = -velocity[0] * sin_pi + velocity[1] * cos_pi;
        let (delta, kappa) = (gains.lookahead, gains.integral_gain);
        let eps = e + kappa * self.e_int;
        let denom = delta * delta + eps * eps;
        let e_int_dot = delta * e / denom;
        let command = LosCommand {
            psi_d: ssa(current.angle - libm::atan(eps / delta)),
            r_d: -delta * (e_dot + kappa * e_int_dot) / denom,
            cross_track: e,
            leg: self.leg,
        };
        if dt.is_finite() && dt > 0.0 {
            self.e_int += dt * e_int_dot;
        }
        Some(command)
    }
}

/// One leg seen from the vehicle.
struct Leg {
    /// π_k [rad].
    angle: f64,
    /// Leg length [m].
    length: f64,
    /// s [m].
    along_track: f64,
    /// e [m].
    cross_track: f64,
    /// Distance from the vehicle to the leg's end [m].
    to_end: f64,
}

impl Leg {
    fn new(from: [f64; 2], to: [f64; 2], position: [f64; 2]) -> Self {
        let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
        let angle = libm::atan2(dy, dx);
        let (sin_pi, cos_pi) = libm::sincos(angle);
        let (px, py) = (position[0] - from[0], position[1] - from[1]);
        Self {
            angle,
            length: libm::hypot(dx, dy),
            along_track: px * cos_pi + py * sin_pi,
            cross_track: -px * sin_pi + py * cos_pi,
            to_end: libm::hypot(to[0] - position[0], to[1] - position[1]),
        }
    }

    fn done(&self, acceptance_radius: f64) -> bool {
        self.to_end <= acceptance_radius || self.along_track >= self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    const EAST: [[f64; 2]; 3] = [[0.0, 0.0], [0.0, 100.0], [100.0, 100.0]];

    #[test]
    fn on_the_line_the_heading_is_the_leg_and_off_it_turns_back_towards_it() {
        let g = LosGains {
            integral_gain: 0.0,
            ..LosGains::default()
        };
        let mut t = WaypointTracker::new();
        let on = t.step(&EAST, &g, [0.0, 20.0], [0.0, 1.5], 0.0).unwrap();
        assert!((on.psi_d - FRAC_PI_2).abs() < 1e-12 && on.r_d.abs() < 1e-12);
        // 10 m north of an eastward leg is to port: e < 0, so ψ_d turns right (south of east).
        let port = t.step(&EAST, &g, [10.0, 20.0], [0.0, 1.5], 0.0).unwrap();
        assert!(port.cross_track < 0.0);
        assert!((port.psi_d - (FRAC_PI_2 + core::f64::consts::FRAC_PI_4)).abs() < 1e-12);
        // Moving further north (ė < 0) makes ψ_d rise: ψ̇_d = −Δ·ė/(Δ² + e²) > 0.
        let drifting = t.step(&EAST, &g, [10.0, 20.0], [1.0, 1.5], 0.0).unwrap();
        assert!((drifting.r_d - 10.0 / 200.0).abs() < 1e-12);
    }

    #[test]
    fn a_leg_ends_inside_the_acceptance_radius_or_past_its_end_and_the_last_is_kept() {
        let g = LosGains::default();
        let mut t = WaypointTracker::new();
        assert_eq!(
            t.step(&EAST, &g, [0.0, 94.0], [0.0, 1.0], 0.0).unwrap().leg,
            0
        );
        // Within 5 m of (0, 100): the northward leg starts.
        let turn = t.step(&EAST, &g, [0.0, 96.0], [0.0, 1.0], 0.0).unwrap();
        assert_eq!(turn.leg, 1);
        assert!(turn.psi_d.abs() < 0.4, "heads north-ish: {}", turn.psi_d);
        // Far past the end of the last leg: still on it, flying its line.
        let beyond = t.step(&EAST, &g, [300.0, 100.0], [1.0, 0.0], 0.0).unwrap();
        assert_eq!((beyond.leg, t.leg()), (1, 1));
        assert!(beyond.psi_d.abs() < 1e-12);
        // Passing a waypoint wide (15 m off) still ends its leg, by the along-track test.
        let mut wide = WaypointTracker::new();
        assert_eq!(
            wide.step(&EAST, &g, [-15.0, 101.0], [0.0, 1.0], 0.0)
                .unwrap()
                .leg,
            1
        );
    }

    #[test]
    fn a_path_needs_two_points_and_the_gains_are_checked() {
        let mut t = WaypointTracker::new();
        let g = LosGains::default();
        assert!(t.step(&EAST[..1], &g, [0.0; 2], [0.0; 2], 0.1).is_none());
        let bad = LosGains {
            lookahead: 0.0,
            ..g
        };
        assert_eq!(bad.validate().unwrap_err().name, "lookahead");
        let bad = LosGains {
            acceptance_radius: f64::NAN,
            ..g
        };
        assert_eq!(bad.validate().unwrap_err().name, "acceptance_radius");
        let bad = LosGains {
            integral_gain: -0.1,
            ..g
        };
        assert_eq!(bad.validate().unwrap_err().name, "integral_gain");
    }

    #[test]
    fn the_integral_builds_a_crab_angle_while_off_the_line_and_restarts_each_leg() {
        let g = LosGains::default();
        let mut t = WaypointTracker::new();
        // Held 2 m to starboard (south) of the eastward leg for 100 s: e_i grows, ψ_d turns
        // further to port (north) than plain LOS would.
        let plain = t
            .step(&EAST, &g, [-2.0, 20.0], [0.0, 1.5], 0.0)
            .unwrap()
            .psi_d;
        let mut last = plain;
        for _ in 0..1000 {
            last = t
                .step(&EAST, &g, [-2.0, 20.0], [0.0, 1.5], 0.1)
                .unwrap()
                .psi_d;
        }
        assert!(
            plain < core::f64::consts::FRAC_PI_2 && last < plain - 0.05,
            "{last} vs {plain}"
        );
        // A new leg starts without the old integral.
        let next = t.step(&EAST, &g, [0.0, 100.0], [0.0, 1.5], 0.1).unwrap();
        assert_eq!((next.leg, next.psi_d), (1, 0.0));
    }
}
