//! The number type the stabilizing functions and the diving plant's forces are written over.
//!
//! α₁ (eq. 11) and α₂ (eq. 20) are written once, generically over [`Scalar`], and run on
//! `f64` in the controller (and on several runs at once in the `auvdive-lanes` prototype, as
//! is Prestero's longitudinal force). Host tests implement [`Scalar`] for a newtype around a
//! forward-mode dual number and differentiate *the same code* to check the analytic partial
//! derivatives of [`crate::controllers::nn_backstepping::stabilizer_partials`]. Core itself
//! implements the trait for `f64` only and does not depend on any dual-number crate.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real number with the few operations the stabilizers (eqs. 11–25), their partials and the
/// diving plant's longitudinal force need.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant (its derivative is zero).
    fn cst(x: f64) -> Self;
    /// The real value (used for sign decisions only).
    fn re(self) -> f64;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// (sine, cosine), the same values as [`Self::sin`] and [`Self::cos`].
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Absolute value (derivative sign(x), 0 at 0 is never used: callers branch on `re`).
    fn abs(self) -> Self {
        if self.re() < 0.0 { -self } else { self }
    }
    /// libm's `fabs` (|−0| = +0), what the plant's drag terms use. The default, [`Self::abs`],
    /// keeps −0: enough for a type that only differentiates, not for one that must keep the
    /// plant's bits (which overrides it).
    fn fabs(self) -> Self {
        self.abs()
    }
}

impl Scalar for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn re(self) -> f64 {
        self
    }
    fn tanh(self) -> Self {
        libm::tanh(self)
    }
    fn sin(self) -> Self {
        libm::sin(self)
    }
    fn cos(self) -> Self {
        libm::cos(self)
    }
    /// One argument reduction for both: libm's `sincos` runs the same reduction and kernels
    /// as its `sin` and `cos`, so the bits are theirs (tested below).
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    fn fabs(self) -> Self {
        libm::fabs(self)
    }
}

#[cfg(test)]
mod tests {
    use super::Scalar;

    /// `sin_cos` gives `sin` and `cos` bit for bit (NaN for NaN): at the special values, around the
    /// thresholds where libm changes method (|x| < 2⁻²⁶ or 2⁻²⁷√2, |x| ≤ π/4, argument
    /// reduction, |x| ≥ 2²⁰·π/2), at multiples of π/4, and at a million other arguments of
    /// every magnitude.
    #[test]
    fn sin_cos_is_sin_and_cos_bit_for_bit() {
        // A NaN (of ±∞ or NaN) is compared as NaN: its sign bit depends on whether the
        // compiler folded x − x, and no NaN reaches the law (`check_inputs`).
        let bits = |v: f64| {
            if v.is_nan() {
                f64::NAN.to_bits()
            } else {
                v.to_bits()
            }
        };
        let check = |x: f64| {
            let (s, c) = Scalar::sin_cos(x);
            assert_eq!(bits(s), bits(libm::sin(x)), "sin {x:e}");
            assert_eq!(bits(c), bits(libm::cos(x)), "cos {x:e}");
        };
        let both = |x: f64| {
            check(x);
            check(-x);
        };
        for x in [
            0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
        ] {
            both(x);
        }
        // High words where libm switches: 2⁻²⁷√2, 2⁻²⁶, π/4, 3π/4 …, 2²⁰·π/2.
        let high_words: [u64; 7] = [
            0x3e46a09e, 0x3e500000, 0x3fe921fb, 0x4002d97c, 0x400f6a7a, 0x413921fb, 0x7fefffff,
        ];
        for hw in high_words {
            for d in 0..7 {
                let base = (hw + d - 3) << 32;
                for low in [0, 0x8000_0000, 0xffff_ffff] {
                    both(f64::from_bits(base | low));
                }
            }
        }
        for k in -64..=64 {
            both(f64::from(k) * core::f64::consts::FRAC_PI_4);
        }
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for i in 0..1_000_000 {
            let u = crate::math::xorshift(&mut state);
            // Half the cases in the range a run sees, the rest any bit pattern.
            both(match i % 4 {
                0 => (u - 0.5) * 2.0 * core::f64::consts::PI,
                1 => (u - 0.5) * 4.0e3,
                _ => f64::from_bits(state),
            });
        }
    }
}
