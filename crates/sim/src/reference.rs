//! Desired depth trajectories with analytic derivatives up to third order (a backstepping
//! design differentiates the reference three times).

use serde::{Deserialize, Serialize};

/// One sinusoidal term a·sin(ω·t + φ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitude a \[m\].
    pub amplitude: f64,
    /// Angular frequency ω [rad/s].
    pub omega: f64,
    /// Phase φ \[rad\]; π/2 makes a cosine.
    #[serde(default)]
    pub phase: f64,
}

/// A depth trajectory z_d(t) \[m\], z positive down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DepthTrajectory {
    /// z_d = z.
    Constant {
        /// Depth \[m\].
        z: f64,
    },
    /// z_d = z0 before t_step, z1 from then on (derivatives zero).
    Step {
        /// Depth before the step \[m\].
        z0: f64,
        /// Depth after the step \[m\].
        z1: f64,
        /// Step time \[s\].
        t_step: f64,
    },
    /// z_d = z0 until t_start, then changes at `rate` until it reaches `z_end`.
    Ramp {
        /// Start depth \[m\].
        z0: f64,
        /// Final depth \[m\].
        z_end: f64,
        /// Rate |ż_d| [m/s] (> 0).
        rate: f64,
        /// Start time \[s\].
        #[serde(default)]
        t_start: f64,
    },
    /// z_d = offset + Σ a·sin(ω·t + φ).
    Sines {
        /// Offset \[m\].
        offset: f64,
        /// Terms.
        terms: Vec<Sine>,
    },
    /// The paper's trajectory, z_d = 5 + sin(0.3t) + 2cos(0.1t) (sec. 4.2).
    Paper {},
}

impl DepthTrajectory {
    /// [z_d, ż_d, z̈_d, z⃛_d] at time `t` \[s\].
    pub fn sample(&self, t: f64) -> [f64; 4] {
        match self {
            Self::Constant { z } => [*z, 0.0, 0.0, 0.0],
            Self::Step { z0, z1, t_step } => [if t < *t_step { *z0 } else { *z1 }, 0.0, 0.0, 0.0],
            Self::Ramp {
                z0,
                z_end,
                rate,
                t_start,
            } => {
                let dir = (z_end - z0).signum();
                let dur = (z_end - z0).abs() / rate;
                if t <= *t_start {
                    [*z0, 0.0, 0.0, 0.0]
                } else if t >= t_start + dur {
                    [*z_end, 0.0, 0.0, 0.0]
                } else {
                    [z0 + dir * rate * (t - t_start), dir * rate, 0.0, 0.0]
                }
            }
            Self::Sines { offset, terms } => sines(*offset, terms, t),
            Self::Paper {} => sines(5.0, &PAPER_TERMS, t),
        }
    }

    /// Shallowest and deepest z_d the trajectory reaches \[m\] (for validation).
    pub fn extreme_depths(&self) -> (f64, f64) {
        match self {
            Self::Constant { z } => (*z, *z),
            Self::Step { z0, z1, .. } | Self::Ramp { z0, z_end: z1, .. } => {
                (z0.min(*z1), z0.max(*z1))
            }
            Self::Sines { offset, terms } => {
                let a: f64 = terms.iter().map(|s| s.amplitude.abs()).sum();
                (offset - a, offset + a)
            }
            Self::Paper {} => (2.0, 8.0),
        }
    }
}

/// The paper's z_d terms: sin(0.3t) + 2cos(0.1t).
const PAPER_TERMS: [Sine; 2] = [
    Sine {
        amplitude: 1.0,
        omega: 0.3,
        phase: 0.0,
    },
    Sine {
        amplitude: 2.0,
        omega: 0.1,
        phase: std::f64::consts::FRAC_PI_2,
    },
];

/// `Err((term, derivative))` when a bound Σ|a|·ωᵏ (k = 0..3) of z_d or one of its sampled
/// derivatives overflows: the first term at which it does and which derivative.
pub fn check_sines_finite(offset: f64, terms: &[Sine]) -> Result<(), (usize, &'static str)> {
    const ORDER: [&str; 4] = [
        "value",
        "first derivative",
        "second derivative",
        "third derivative",
    ];
    let mut bound = [offset.abs(), 0.0, 0.0, 0.0];
    for (i, s) in terms.iter().enumerate() {
        let mut a = s.amplitude.abs();
        for (k, b) in bound.iter_mut().enumerate() {
            *b += a;
            if !b.is_finite() {
                return Err((i, ORDER[k]));
            }
            a *= s.omega;
        }
    }
    Ok(())
}

fn sines(offset: f64, terms: &[Sine], t: f64) -> [f64; 4] {
    let mut out = [offset, 0.0, 0.0, 0.0];
    for s in terms {
        // The libm crate, not the platform's C math library: the reference then has the same
        // bits on every machine, like the plant and the controllers.
        let (sn, cs) = libm::sincos(s.omega * t + s.phase);
        let w = s.omega;
        out[0] += s.amplitude * sn;
        out[1] += s.amplitude * w * cs;
        out[2] -= s.amplitude * w * w * sn;
        out[3] -= s.amplitude * w * w * w * cs;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_trajectory_and_derivatives() {
        let t = 3.7f64;
        let s = DepthTrajectory::Paper {}.sample(t);
        let z = 5.0 + (0.3 * t).sin() + 2.0 * (0.1 * t).cos();
        assert!((s[0] - z).abs() < 1e-14);
        // Central differences of each derivative.
        let e = 1e-5;
        for k in 0..3 {
            let fd = (DepthTrajectory::Paper {}.sample(t + e)[k]
                - DepthTrajectory::Paper {}.sample(t - e)[k])
                / (2.0 * e);
            assert!(
                (fd - s[k + 1]).abs() < 1e-8,
                "derivative {k}: {fd} vs {}",
                s[k + 1]
            );
        }
        assert_eq!(DepthTrajectory::Paper {}.sample(0.0)[0], 7.0);
    }

    #[test]
    fn ramp_reaches_its_end() {
        let r = DepthTrajectory::Ramp {
            z0: 0.0,
            z_end: 10.0,
            rate: 0.5,
            t_start: 2.0,
        };
        assert_eq!(r.sample(1.0)[0], 0.0);
        assert!((r.sample(4.0)[0] - 1.0).abs() < 1e-12);
        assert_eq!(r.sample(4.0)[1], 0.5);
        assert_eq!(r.sample(100.0)[0], 10.0);
    }
}
