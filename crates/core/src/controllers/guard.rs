//! The input guard every controller runs behind: a vehicle computer must do something defined
//! when a sensor freezes, a value is NaN or the loop timing slips. The guard checks each frame
//! before the controller sees it; on a bad frame the controller is not called at all — its
//! adaptation is frozen and the last safe command is held — and the first valid frame after
//! it is served normally (one bad frame never poisons later outputs).

use super::{Health, Measurement, Reference};
use crate::vehicles::ParamError;

/// How strict the guard is.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct GuardSettings {
    /// dt outside [nominal/ratio, nominal·ratio] is refused (`HeldBadDt`) [-]; default 10.
    pub dt_ratio: f64,
    /// A depth reading bitwise unchanged for this long [s] is suspect; default 0.3 s.
    pub frozen_depth_time: f64,
    /// … and is declared frozen when the other sensors say the depth should have moved by
    /// more than this [m] meanwhile (so a steady, quantized sensor is not a false alarm);
    /// default 0.01 m.
    pub frozen_depth_margin: f64,
}

impl Default for GuardSettings {
    fn default() -> Self {
        Self {
            dt_ratio: 10.0,
            frozen_depth_time: 0.3,
            frozen_depth_margin: 0.01,
        }
    }
}

impl GuardSettings {
    /// Check every value finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.dt_ratio.is_finite() && self.dt_ratio > 1.0) {
            return Err(ParamError {
                name: "dt_ratio",
                value: self.dt_ratio,
                requirement: "finite and > 1",
            });
        }
        ParamError::positive("frozen_depth_time", self.frozen_depth_time)?;
        ParamError::positive("frozen_depth_margin", self.frozen_depth_margin)?;
        Ok(())
    }
}

/// The guard's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputGuard {
    settings: GuardSettings,
    nominal_dt: f64,
    last_depth: f64,
    frozen_for: f64,
    expected_motion: f64,
}

impl InputGuard {
    /// A guard for a controller run every `nominal_dt` [s].
    pub fn new(settings: GuardSettings, nominal_dt: f64) -> Result<Self, ParamError> {
        settings.validate()?;
        ParamError::positive("nominal_dt", nominal_dt)?;
        Ok(Self {
            settings,
            nominal_dt,
            last_depth: f64::NAN,
            frozen_for: 0.0,
            expected_motion: 0.0,
        })
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.last_depth = f64::NAN;
        self.frozen_for = 0.0;
        self.expected_motion = 0.0;
    }

    /// `None` when the frame may be used; otherwise why it must not.
    pub fn check(&mut self, m: &Measurement, r: &Reference, dt: f64) -> Option<Health> {
        let s = &self.settings;
        if !(dt.is_finite() && dt > 0.0)
            || dt > self.nominal_dt * s.dt_ratio
            || dt < self.nominal_dt / s.dt_ratio
        {
            return Some(Health::HeldBadDt);
        }
        if !(m.is_finite() && r.is_finite()) {
            return Some(Health::HeldBadInput);
        }
        let z = m.eta[2];
        if z.to_bits() == self.last_depth.to_bits() {
            // ż from the other sensors: −u·sinθ + v·cosθ·sinφ + w·cosθ·cosφ.
            let (sphi, cphi) = libm::sincos(m.eta[3]);
            let (sth, cth) = libm::sincos(m.eta[4]);
            let z_dot = -m.nu[0] * sth + m.nu[1] * cth * sphi + m.nu[2] * cth * cphi;
            self.frozen_for += dt;
            self.expected_motion += libm::fabs(z_dot) * dt;
            if self.frozen_for >= s.frozen_depth_time
                && self.expected_motion > s.frozen_depth_margin
            {
                return Some(Health::HeldStaleInput);
            }
        } else {
            self.last_depth = z;
            self.frozen_for = 0.0;
            self.expected_motion = 0.0;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64, z: f64, theta: f64) -> Measurement {
        let mut m = Measurement {
            t,
            ..Measurement::default()
        };
        m.eta[2] = z;
        m.eta[4] = theta;
        m.nu[0] = 1.5;
        m
    }

    #[test]
    fn frozen_depth_is_caught_only_when_the_vehicle_should_move() {
        let r = Reference::default();
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        // Level flight: a constant reading is plausible (a quantized sensor), never an alarm.
        for k in 0..1000 {
            assert_eq!(g.check(&frame(k as f64 * 0.01, 5.0, 0.0), &r, 0.01), None);
        }
        // Pitched 10° at 1.5 m/s the depth must change by 2.6 cm/s: frozen within 0.3–0.5 s.
        let mut caught = None;
        for k in 0..100 {
            if g.check(&frame(k as f64 * 0.01, 5.0, 0.17), &r, 0.01)
                .is_some()
            {
                caught = Some(k);
                break;
            }
        }
        let k = caught.expect("frozen depth not detected");
        assert!(k as f64 * 0.01 <= 0.5, "detected after {k} steps");
        // A fresh reading clears it.
        assert_eq!(g.check(&frame(1.0, 5.01, 0.17), &r, 0.01), None);
    }

    #[test]
    fn bad_dt_and_nan_are_refused() {
        let r = Reference::default();
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        assert_eq!(
            g.check(&frame(0.0, 1.0, 0.0), &r, 0.0),
            Some(Health::HeldBadDt)
        );
        assert_eq!(
            g.check(&frame(0.0, 1.0, 0.0), &r, 0.5),
            Some(Health::HeldBadDt)
        );
        assert_eq!(
            g.check(&frame(0.0, f64::NAN, 0.0), &r, 0.01),
            Some(Health::HeldBadInput)
        );
        assert_eq!(g.check(&frame(0.0, 1.0, 0.0), &r, 0.01), None);
    }
}
