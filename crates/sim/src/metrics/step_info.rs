//! Step-response characteristics of the depth after a step in z_d, computed as python-control's
//! `step_info` computes them (same names, same definitions), but streamed sample by sample.
//!
//! The signal is the response to the step: y = z − z0 over the samples at t ≥ t_step, on the
//! time axis T = t − t_step, with the step Δ = z1 − z0 as the final value. Equal to
//! `control.step_info(y, T, final_output=Δ)` with the default 2 % settling threshold and 10–90 %
//! rise-time limits:
//! - RiseTime: T at the first y with sgn(Δ)·(y − 0.9Δ) ≥ 0, minus T at the first with
//!   sgn(Δ)·(y − 0.1Δ) ≥ 0;
//! - SettlingTime: T of the sample after the last one with |y/Δ − 1| ≥ 0.02 (the first sample's
//!   T if none; none if the last sample is outside);
//! - SettlingMin, SettlingMax: min and max of y from the 90 % sample on, and Δ;
//! - Overshoot: 100·(max sgn(Δ)·y − |Δ|)/|Δ| if positive, else 0 [%];
//! - Undershoot: −100·y*/Δ where y* minimises sgn(Δ)·y, if sgn(Δ)·y* < 0, else 0 [%];
//! - Peak, PeakTime: max |y| and its T (the first, on ties);
//! - SteadyStateValue: Δ.

use serde::Serialize;

/// The 2 % band of the settling time, as a fraction of the step.
pub const SETTLING_THRESHOLD: f64 = 0.02;
/// The rise-time limits, as fractions of the step.
pub const RISE_TIME_LIMITS: (f64, f64) = (0.1, 0.9);

/// A depth step of the reference: z_d = z0 before `t_step`, z1 from then on (a heading step
/// uses it with z0 = 0 and z1 the signed turn \[rad\]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthStep {
    /// Depth before the step \[m\].
    pub z0: f64,
    /// Depth after the step \[m\].
    pub z1: f64,
    /// Step time \[s\].
    pub t_step: f64,
}

/// python-control's `step_info` of the depth response (module doc), in its own key names.
/// Times are seconds after the step; values are metres from z0 (z positive down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "PascalCase")]
pub struct StepInfo {
    /// From 10 % to 90 % of the step \[s\]; `None` if the response never reached 90 %.
    pub rise_time: Option<f64>,
    /// After the step, until |y/Δ − 1| stays below 2 % \[s\]; `None` if the run ended outside.
    pub settling_time: Option<f64>,
    /// Smallest y from the 90 % crossing on, or Δ if smaller \[m\]; `None` without a crossing.
    pub settling_min: Option<f64>,
    /// Largest y from the 90 % crossing on, or Δ if larger \[m\]; `None` without a crossing.
    pub settling_max: Option<f64>,
    /// Overshoot past the step [%].
    pub overshoot: f64,
    /// Undershoot: motion opposite to the step [%].
    pub undershoot: f64,
    /// Largest |y| \[m\].
    pub peak: f64,
    /// When it first occurred, after the step \[s\].
    pub peak_time: f64,
    /// The step Δ = z1 − z0 \[m\].
    pub steady_state_value: f64,
}

/// Accumulates [`StepInfo`] over the samples of a run.
#[derive(Debug, Clone)]
pub struct StepInfoAccumulator {
    step: DepthStep,
    lower_t: Option<f64>,
    upper_t: Option<f64>,
    settled_t: Option<f64>,
    seen: bool,
    settling_min: f64,
    settling_max: f64,
    max_signed: f64,
    min_signed: f64,
    y_at_min_signed: f64,
    peak: f64,
    peak_t: f64,
}

impl StepInfoAccumulator {
    /// An accumulator for `step`.
    pub fn new(step: DepthStep) -> Self {
        Self {
            step,
            lower_t: None,
            upper_t: None,
            settled_t: None,
            seen: false,
            settling_min: f64::INFINITY,
            settling_max: f64::NEG_INFINITY,
            max_signed: f64::NEG_INFINITY,
            min_signed: f64::INFINITY,
            y_at_min_signed: 0.0,
            peak: f64::NEG_INFINITY,
            peak_t: 0.0,
        }
    }

    /// Take the depth `z` \[m\] at time `t` \[s\]; samples before the step are ignored.
    pub fn observe(&mut self, t: f64, z: f64) {
        if t < self.step.t_step {
            return;
        }
        let (tt, y, inf) = (t - self.step.t_step, z - self.step.z0, self.delta());
        let sgn = inf.signum();
        if self.lower_t.is_none() && sgn * (y - RISE_TIME_LIMITS.0 * inf) >= 0.0 {
            self.lower_t = Some(tt);
        }
        if self.upper_t.is_none() && sgn * (y - RISE_TIME_LIMITS.1 * inf) >= 0.0 {
            self.upper_t = Some(tt);
        }
        if self.upper_t.is_some() {
            self.settling_min = self.settling_min.min(y);
            self.settling_max = self.settling_max.max(y);
        }
        if (y / inf - 1.0).abs() >= SETTLING_THRESHOLD {
            self.settled_t = None;
        } else if self.settled_t.is_none() {
            self.settled_t = Some(tt);
        }
        // Strict comparisons keep the first sample on ties, as numpy's argmax and argmin do.
        self.max_signed = self.max_signed.max(sgn * y);
        if sgn * y < self.min_signed {
            self.min_signed = sgn * y;
            self.y_at_min_signed = y;
        }
        if y.abs() > self.peak {
            self.peak = y.abs();
            self.peak_t = tt;
        }
        self.seen = true;
    }

    fn delta(&self) -> f64 {
        self.step.z1 - self.step.z0
    }

    /// The characteristics so far; `None` before the step or for a zero step.
    pub fn step_info(&self) -> Option<StepInfo> {
        let inf = self.delta();
        if !self.seen || inf == 0.0 || !inf.is_finite() {
            return None;
        }
        let sgn = inf.signum();
        let dy_os = self.max_signed.abs() - inf.abs();
        let crossed = self.upper_t.is_some();
        Some(StepInfo {
            rise_time: self
                .upper_t
                .zip(self.lower_t)
                .map(|(upper, lower)| upper - lower),
            settling_time: self.settled_t,
            settling_min: crossed.then(|| self.settling_min.min(inf)),
            settling_max: crossed.then(|| self.settling_max.max(inf)),
            overshoot: if dy_os > 0.0 {
                (100.0 * dy_os / inf).abs()
            } else {
                0.0
            },
            undershoot: if sgn * self.y_at_min_signed < 0.0 {
                -100.0 * self.y_at_min_signed / inf
            } else {
                0.0
            },
            peak: self.peak,
            peak_time: self.peak_t,
            steady_state_value: inf,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(step: DepthStep, samples: &[(f64, f64)]) -> StepInfo {
        let mut acc = StepInfoAccumulator::new(step);
        for &(t, z) in samples {
            acc.observe(t, z);
        }
        acc.step_info().unwrap()
    }

    /// A first-order response 10 → 30 m from t = 5 s (τ = 2 s): rise time τ·ln 9 and the
    /// 2 % settling time τ·ln 50, to the sample.
    #[test]
    fn a_first_order_step_has_its_textbook_rise_and_settling_times() {
        let step = DepthStep {
            z0: 10.0,
            z1: 30.0,
            t_step: 5.0,
        };
        let h = 1e-3;
        let samples: Vec<(f64, f64)> = (0..40_000)
            .map(|k| {
                let t = k as f64 * h;
                let z = if t < 5.0 {
                    10.0
                } else {
                    10.0 + 20.0 * (1.0 - (-(t - 5.0) / 2.0).exp())
                };
                (t, z)
            })
            .collect();
        let i = info(step, &samples);
        assert!(
            (i.rise_time.unwrap() - 2.0 * 9f64.ln()).abs() < 2.0 * h,
            "{i:?}"
        );
        assert!(
            (i.settling_time.unwrap() - 2.0 * 50f64.ln()).abs() < 2.0 * h,
            "{i:?}"
        );
        assert_eq!((i.overshoot, i.undershoot), (0.0, 0.0));
        assert_eq!(i.steady_state_value, 20.0);
        assert!(i.peak < 20.0 && i.peak > 19.99, "{i:?}");
    }

    /// An upward step (z decreasing) with an overshoot and an initial dip the other way.
    #[test]
    fn overshoot_and_undershoot_follow_the_sign_of_the_step() {
        let step = DepthStep {
            z0: 20.0,
            z1: 10.0,
            t_step: 0.0,
        };
        // y: 0, +1 (the wrong way), −5, −12 (20 % past −10), −10, −10
        let zs = [20.0, 21.0, 15.0, 8.0, 10.0, 10.0];
        let samples: Vec<(f64, f64)> = zs.iter().enumerate().map(|(k, z)| (k as f64, *z)).collect();
        let i = info(step, &samples);
        assert!((i.overshoot - 20.0).abs() < 1e-12, "{i:?}");
        assert!((i.undershoot - 10.0).abs() < 1e-12, "{i:?}");
        assert_eq!((i.peak, i.peak_time), (12.0, 3.0));
        assert_eq!(i.rise_time, Some(1.0)); // 10 % first at t = 2, 90 % first at t = 3
        assert_eq!(i.settling_time, Some(4.0));
        assert_eq!((i.settling_min, i.settling_max), (Some(-12.0), Some(-10.0)));
    }

    /// A run that ends outside the band has no settling time; one that never reaches 90 % has
    /// no rise time.
    #[test]
    fn unsettled_and_unrisen_responses_say_so() {
        let step = DepthStep {
            z0: 0.0,
            z1: 10.0,
            t_step: 0.0,
        };
        let i = info(step, &[(0.0, 0.0), (1.0, 5.0), (2.0, 8.0)]);
        assert_eq!(
            (i.rise_time, i.settling_time, i.settling_min),
            (None, None, None)
        );
        assert!(StepInfoAccumulator::new(step).step_info().is_none());
    }
}
