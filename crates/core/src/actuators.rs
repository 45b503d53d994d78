//! Actuators as plant state: amplitude limit, optional rate limit, optional first-order lag.
//!
//! The actuator position is a discrete-time state updated once per plant step h, before the
//! ODE step, and held constant during it. Why: a rate limit and a saturation are not smooth, and
//! folding them into the ODE would destroy RK4's order inside a step; the exact zero-order-hold
//! solution of the lag keeps the lag exact for any h.

use crate::math::sat;
use crate::state::Actuators;

/// What one actuator is (validated by the caller that builds it from a file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorParams {
    /// Amplitude limit: the position stays in [−limit, limit] [rad, or rpm for the propeller].
    pub limit: f64,
    /// Optional rate limit [rad/s, or rpm/s]; `None` = unlimited.
    pub rate_limit: Option<f64>,
    /// Optional first-order lag time constant \[s\]; `None` = the position follows the command.
    pub time_constant: Option<f64>,
}

impl ActuatorParams {
    /// An ideal actuator limited only in amplitude.
    pub const fn ideal(limit: f64) -> Self {
        Self {
            limit,
            rate_limit: None,
            time_constant: None,
        }
    }

    /// The position after one plant step `h` \[s\] toward `command`. A non-finite command holds
    /// the position (a plant never turns NaN into motion).
    pub fn step(&self, position: f64, command: f64, h: f64) -> f64 {
        if !command.is_finite() {
            return position;
        }
        let target = sat(command, self.limit);
        let mut next = match self.time_constant {
            Some(tc) => target + (position - target) * libm::exp(-h / tc),
            None => target,
        };
        if let Some(rate) = self.rate_limit {
            next = position + sat(next - position, rate * h);
        }
        sat(next, self.limit)
    }

    /// True when `position` is at the amplitude limit (within 1e-9 of it).
    pub fn is_saturated(&self, position: f64) -> bool {
        position.abs() >= self.limit * (1.0 - 1e-9)
    }
}

/// The stern plane, the rudder and the propeller of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSet {
    /// Stern plane δs.
    pub stern_plane: ActuatorParams,
    /// Rudder δr.
    pub rudder: ActuatorParams,
    /// Propeller speed n \[rpm\].
    pub propeller: ActuatorParams,
}

impl ActuatorSet {
    /// Advance all three actuators by one plant step `h` \[s\].
    pub fn step(&self, position: &Actuators, command: &Actuators, h: f64) -> Actuators {
        Actuators {
            delta_s: self.stern_plane.step(position.delta_s, command.delta_s, h),
            delta_r: self.rudder.step(position.delta_r, command.delta_r, h),
            n: self.propeller.step(position.n, command.n, h),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_rate_and_lag_compose() {
        let a = ActuatorParams {
            limit: 0.3,
            rate_limit: Some(1.0),
            time_constant: None,
        };
        assert!((a.step(0.0, 1.0, 0.1) - 0.1).abs() < 1e-15);
        assert!((a.step(0.25, 1.0, 0.1) - 0.3).abs() < 1e-15);
        let lag = ActuatorParams {
            limit: 1.0,
            rate_limit: None,
            time_constant: Some(0.1),
        };
        let p = lag.step(0.0, 0.5, 0.1);
        assert!((p - 0.5 * (1.0 - (-1.0f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn nan_command_holds() {
        let a = ActuatorParams::ideal(0.3);
        assert_eq!(a.step(0.2, f64::NAN, 0.01), 0.2);
        assert_eq!(a.step(0.2, f64::INFINITY, 0.01), 0.2);
    }
}
