//! The number type the stabilizing functions are written over.
//!
//! α₁ (eq. 11) and α₂ (eq. 20) are written once, generically over [`Scalar`], and run on
//! `f64` in the controller. Host tests implement [`Scalar`] for a newtype around a
//! forward-mode dual number and differentiate *the same code* to check the analytic partial
//! derivatives of [`super::partials`]. Core itself implements the trait for `f64` only and
//! does not depend on any dual-number crate.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real number with the few operations eqs. (11), (17), (20), (25) need.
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
    /// Absolute value (derivative sign(x), 0 at 0 is never used: callers branch on `re`).
    fn abs(self) -> Self {
        if self.re() < 0.0 { -self } else { self }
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
}
