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
    /// A depth reading bitwise unchanged for this long \[s\] is suspect; default 0.3 s.
    pub frozen_depth_time: f64,
    /// … and is declared frozen when the other sensors say the depth should have moved by
    /// more than this \[m\] meanwhile (so a steady, quantized sensor is not a false alarm);
    /// default 0.01 m.
    pub frozen_depth_margin: f64,
    /// An attitude, rate or velocity reading (all three components) bitwise unchanged for
    /// this long \[s\] is suspect; default 0.5 s.
    pub frozen_time: f64,
    /// A frozen attitude is declared when the rates integrate to a change of any Euler angle
    /// by more than this \[rad\]; default 0.01 rad.
    pub frozen_attitude_margin: f64,
    /// Frozen rates are declared when the attitude moved differently from what they
    /// integrate to, by more than this \[rad\] in any Euler angle; default 0.01 rad.
    pub frozen_rates_margin: f64,
    /// A frozen velocity is declared when the depth moved differently from what it and the
    /// attitude integrate to, by more than this \[m\] (above the depth sensor's noise);
    /// default 0.05 m.
    pub frozen_velocity_margin: f64,
}

impl Default for GuardSettings {
    fn default() -> Self {
        Self {
            dt_ratio: 10.0,
            frozen_depth_time: 0.3,
            frozen_depth_margin: 0.01,
            frozen_time: 0.5,
            frozen_attitude_margin: 0.01,
            frozen_rates_margin: 0.01,
            frozen_velocity_margin: 0.05,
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
        ParamError::positive("frozen_time", self.frozen_time)?;
        ParamError::positive("frozen_attitude_margin", self.frozen_attitude_margin)?;
        ParamError::positive("frozen_rates_margin", self.frozen_rates_margin)?;
        ParamError::positive("frozen_velocity_margin", self.frozen_velocity_margin)?;
        Ok(())
    }
}

/// A measurement channel the guard can find frozen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaleChannel {
    /// z.
    Depth,
    /// φ, θ, ψ.
    Attitude,
    /// p, q, r.
    Rates,
    /// u, v, w.
    Velocity,
}

impl StaleChannel {
    /// The channel's name as in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth => "depth",
            Self::Attitude => "attitude",
            Self::Rates => "rates",
            Self::Velocity => "velocity",
        }
    }
}

/// How long a three-component reading has been bitwise unchanged, and what the other sensors
/// predicted meanwhile (`predicted`) against what they measured (`start`, the reference values
/// at the freeze).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frozen {
    last: [u64; 3],
    for_s: f64,
    predicted: [f64; 3],
    start: [f64; 3],
    /// Declared frozen: stays so until the reading changes (a residual near its margin must
    /// not flap between hold and recovery with the other sensors' noise).
    stale: bool,
}

impl Frozen {
    const NEW: Self = Self {
        last: [u64::MAX; 3],
        for_s: 0.0,
        predicted: [0.0; 3],
        start: [0.0; 3],
        stale: false,
    };

    /// True while `v` repeats the previous reading bitwise; a new reading restarts the count
    /// with `start` as the other sensors' values at the freeze.
    fn unchanged(&mut self, v: [f64; 3], start: [f64; 3]) -> bool {
        let bits = v.map(f64::to_bits);
        if bits == self.last {
            return true;
        }
        *self = Self {
            last: bits,
            start,
            ..Self::NEW
        };
        false
    }
}

/// (φ̇, θ̇, ψ̇) of attitude `a` at body rates `w`; the cos θ of ψ̇ is kept off zero (the
/// envelope ends a run long before |θ| = 90°).
fn euler_rates(a: [f64; 3], w: [f64; 3]) -> [f64; 3] {
    let (sphi, cphi) = crate::math::sincos(a[0]);
    let (sth, cth) = libm::sincos(a[1]);
    let cth = if libm::fabs(cth) < 1e-6 { 1e-6 } else { cth };
    let qr = w[1] * sphi + w[2] * cphi;
    [w[0] + qr * sth / cth, w[1] * cphi - w[2] * sphi, qr / cth]
}

/// ż of attitude `a` = (φ, θ, ψ) at body velocity `v` = (u, v, w):
/// −u·sinθ + v·cosθ·sinφ + w·cosθ·cosφ.
pub fn depth_rate(a: [f64; 3], v: [f64; 3]) -> f64 {
    let (sphi, cphi) = crate::math::sincos(a[0]);
    let (sth, cth) = libm::sincos(a[1]);
    -v[0] * sth + v[1] * cth * sphi + v[2] * cth * cphi
}

/// An angle difference wrapped to [−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    libm::remainder(a - b, 2.0 * core::f64::consts::PI)
}

fn max_abs(v: [f64; 3]) -> f64 {
    v.iter().fold(0.0, |m, x| libm::fmax(m, libm::fabs(*x)))
}

/// The guard's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputGuard {
    settings: GuardSettings,
    nominal_dt: f64,
    last_depth: f64,
    frozen_for: f64,
    expected_motion: f64,
    attitude: Frozen,
    rates: Frozen,
    velocity: Frozen,
    stale: Option<StaleChannel>,
}

impl InputGuard {
    /// A guard for a controller run every `nominal_dt` \[s\].
    pub fn new(settings: GuardSettings, nominal_dt: f64) -> Result<Self, ParamError> {
        settings.validate()?;
        ParamError::positive("nominal_dt", nominal_dt)?;
        Ok(Self {
            settings,
            nominal_dt,
            last_depth: f64::NAN,
            frozen_for: 0.0,
            expected_motion: 0.0,
            attitude: Frozen::NEW,
            rates: Frozen::NEW,
            velocity: Frozen::NEW,
            stale: None,
        })
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.last_depth = f64::NAN;
        self.frozen_for = 0.0;
        self.expected_motion = 0.0;
        self.attitude = Frozen::NEW;
        self.rates = Frozen::NEW;
        self.velocity = Frozen::NEW;
        self.stale = None;
    }

    /// The channel found frozen by the last [`Self::check`] that returned
    /// [`Health::HeldStaleInput`] (`None` after any other verdict).
    pub fn stale_channel(&self) -> Option<StaleChannel> {
        self.stale
    }

    /// `None` when the frame may be used; otherwise why it must not.
    pub fn check(&mut self, m: &Measurement, r: &Reference, dt: f64) -> Option<Health> {
        // A non-finite value or a bad dt outranks a frozen channel, and such a frame leaves
        // the frozen-channel counts as they were.
        if let Some(health) = self.pre_check(m, r, dt) {
            self.stale = None;
            return Some(health);
        }
        let depth = self.check_depth(m, dt);
        let others = self.check_others(m, dt);
        self.stale = depth.or(others);
        self.stale.map(|_| Health::HeldStaleInput)
    }

    fn pre_check(&self, m: &Measurement, r: &Reference, dt: f64) -> Option<Health> {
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
        None
    }

    fn check_others(&mut self, m: &Measurement, dt: f64) -> Option<StaleChannel> {
        let s = self.settings;
        let att = [m.eta[3], m.eta[4], m.eta[5]];
        let w = [m.nu[3], m.nu[4], m.nu[5]];
        let v = [m.nu[0], m.nu[1], m.nu[2]];
        let z = m.eta[2];
        let mut found = None;
        // Attitude frozen while the rates say it turns.
        if self.attitude.unchanged(att, [0.0; 3]) {
            let d = euler_rates(att, w);
            let f = &mut self.attitude;
            f.for_s += dt;
            for (p, di) in f.predicted.iter_mut().zip(d) {
                *p += di * dt;
            }
            f.stale |= f.for_s >= s.frozen_time && max_abs(f.predicted) > s.frozen_attitude_margin;
            if f.stale {
                found = found.or(Some(StaleChannel::Attitude));
            }
        }
        // Rates frozen while the attitude moves otherwise than they integrate to.
        if self.rates.unchanged(w, att) {
            let d = euler_rates(att, w);
            let f = &mut self.rates;
            f.for_s += dt;
            let mut residual = [0.0; 3];
            for i in 0..3 {
                f.predicted[i] += d[i] * dt;
                residual[i] = angle_diff(att[i], f.start[i]) - f.predicted[i];
            }
            f.stale |= f.for_s >= s.frozen_time && max_abs(residual) > s.frozen_rates_margin;
            if f.stale {
                found = found.or(Some(StaleChannel::Rates));
            }
        }
        // Velocity frozen while the depth moves otherwise than it integrates to.
        if self.velocity.unchanged(v, [z, 0.0, 0.0]) {
            let f = &mut self.velocity;
            f.for_s += dt;
            f.predicted[0] += depth_rate(att, v) * dt;
            let residual = (z - f.start[0]) - f.predicted[0];
            f.stale |= f.for_s >= s.frozen_time && libm::fabs(residual) > s.frozen_velocity_margin;
            if f.stale {
                found = found.or(Some(StaleChannel::Velocity));
            }
        }
        found
    }

    fn check_depth(&mut self, m: &Measurement, dt: f64) -> Option<StaleChannel> {
        let s = &self.settings;
        let z = m.eta[2];
        if z.to_bits() == self.last_depth.to_bits() {
            // ż from the other sensors.
            let z_dot = depth_rate([m.eta[3], m.eta[4], m.eta[5]], [m.nu[0], m.nu[1], m.nu[2]]);
            self.frozen_for += dt;
            self.expected_motion += libm::fabs(z_dot) * dt;
            if self.frozen_for >= s.frozen_depth_time
                && self.expected_motion > s.frozen_depth_margin
            {
                return Some(StaleChannel::Depth);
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
        // A live speed sensor never repeats itself bitwise (a constant one would be frozen).
        m.nu[0] = 1.5 + 1e-9 * t;
        m.nu[4] = 1e-9 * t;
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

    /// A vehicle pitching up at `q` [rad/s] and climbing at 0.1 m/s; frame `k` at 0.01 s.
    fn moving(k: u32, q: f64) -> Measurement {
        let t = f64::from(k) * 0.01;
        let mut m = frame(t, 5.0 - 0.1 * t, q * t);
        m.nu[2] = -0.1;
        m.nu[4] = q + 1e-9 * t;
        m
    }

    /// The first step (after 10 steps of normal frames) at which `freeze` makes the guard
    /// report `channel`, within 300 steps.
    fn detect(freeze: impl Fn(&mut Measurement, &Measurement), channel: StaleChannel) -> u32 {
        let r = Reference::default();
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        let frozen_at = moving(10, 0.05);
        for k in 0..310 {
            let mut m = moving(k, 0.05);
            if k >= 10 {
                freeze(&mut m, &frozen_at);
            }
            match g.check(&m, &r, 0.01) {
                None => assert!(g.stale_channel().is_none()),
                Some(h) => {
                    assert_eq!(h, Health::HeldStaleInput, "step {k}");
                    assert_eq!(g.stale_channel(), Some(channel), "step {k}");
                    return k - 10;
                }
            }
        }
        panic!("{channel:?} frozen for 3 s not detected");
    }

    #[test]
    fn frozen_attitude_rates_and_velocity_are_caught_when_the_others_move() {
        let att = detect(
            |m, f| {
                m.eta
                    .fixed_rows_mut::<3>(3)
                    .copy_from(&f.eta.fixed_rows::<3>(3))
            },
            StaleChannel::Attitude,
        );
        // q = 0.05 rad/s passes the 0.01 rad margin after 0.2 s: the 0.5 s hold decides.
        assert_eq!(att, 50, "attitude detected after {att} steps");
        let rates = detect(
            |m, _| {
                // The rate gyro reads zero while the attitude turns at 0.05 rad/s.
                m.nu[4] = 0.0;
            },
            StaleChannel::Rates,
        );
        assert_eq!(rates, 50, "rates detected after {rates} steps");
        let vel = detect(
            |m, _| {
                // The velocity reads level flight while the depth gauge says 0.1 m/s of climb
                // (as in frame(): w = 0, θ small): 0.05 m in 0.5 s.
                m.nu[2] = 0.0;
                m.nu[0] = 0.0;
            },
            StaleChannel::Velocity,
        );
        assert!(
            (50..=60).contains(&vel),
            "velocity detected after {vel} steps"
        );
    }

    #[test]
    fn a_frozen_channel_stays_refused_until_it_reads_again() {
        let r = Reference::default();
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        let mut m = moving(0, 0.05);
        m.nu[4] = 0.0;
        let mut k = 1;
        while g.check(&m, &r, 0.01).is_none() {
            m.t = f64::from(k) * 0.01;
            m.eta[4] = 0.05 * m.t;
            m.eta[2] = 5.0 - 0.1 * m.t;
            m.nu[0] = 1.5 + 1e-9 * m.t;
            k += 1;
            assert!(k < 100, "frozen rates not detected");
        }
        assert_eq!(g.stale_channel(), Some(StaleChannel::Rates));
        // The attitude goes back to where the frozen rates (zero) keep it: the residual falls
        // under the margin, but the rates still repeat themselves.
        let start = moving(0, 0.05).eta;
        for _ in 0..50 {
            m.t += 0.01;
            m.eta[4] = start[4];
            m.eta[2] = 5.0 - 0.1 * m.t;
            m.nu[0] = 1.5 + 1e-9 * m.t;
            assert_eq!(g.check(&m, &r, 0.01), Some(Health::HeldStaleInput));
            assert_eq!(g.stale_channel(), Some(StaleChannel::Rates));
        }
        m.nu[4] = 1e-3;
        assert_eq!(g.check(&m, &r, 0.01), None);
    }

    #[test]
    fn steady_frozen_readings_that_agree_with_the_others_are_no_alarm() {
        // Level, steady flight: every reading constant, every prediction zero.
        let r = Reference::default();
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        let mut level = frame(0.0, 5.0, 0.0);
        level.nu[0] = 1.5;
        level.nu[4] = 0.0;
        for k in 0..10_000 {
            level.t = f64::from(k) * 0.01;
            assert_eq!(g.check(&level, &r, 0.01), None);
        }
        // A constant turn: rates constant, attitude moving exactly as they integrate.
        let mut g = InputGuard::new(GuardSettings::default(), 0.01).unwrap();
        for k in 0..1_000 {
            let mut m = frame(f64::from(k) * 0.01, 5.0, 0.0);
            m.nu[5] = 0.1;
            m.eta[5] = 0.1 * f64::from(k) * 0.01;
            assert_eq!(g.check(&m, &r, 0.01), None, "step {k}");
        }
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
