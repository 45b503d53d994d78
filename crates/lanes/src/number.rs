//! [`Lanes`]: L numbers that take every operation together.
//!
//! Each lane gets exactly the IEEE operation its scalar run would (no fused multiply-add, no
//! reordering), so a law written over [`Scalar`] gives every lane the bits the `f64` run
//! gives. Add, subtract, multiply, divide and negate are one vector instruction for all
//! lanes; `tanh`, `sin` and `cos` are libm's scalar functions, called lane by lane.

use auvdive_core::controllers::nn_backstepping::Scalar;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// L values, one per run, operated on together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// Lane `l` is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(core::array::from_fn(f))
    }

    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Self([x; L])
    }

    /// `f` of each lane.
    #[inline(always)]
    pub fn map(self, f: impl FnMut(f64) -> f64) -> Self {
        Self(self.0.map(f))
    }

    /// `f` of each pair of lanes.
    #[inline(always)]
    pub fn zip(self, o: Self, mut f: impl FnMut(f64, f64) -> f64) -> Self {
        Self::from_fn(|l| f(self.0[l], o.0[l]))
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl<const L: usize> Scalar for Lanes<L> {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Self::splat(x)
    }
    /// Lane 0: a sign decision taken on one lane would be wrong for the others, so the laws
    /// that branch on a value ([`auvdive_core::controllers::nn_backstepping::Bounding::Abs`])
    /// are not run on lanes ([`crate::paper::Unsupported`]).
    fn re(self) -> f64 {
        self.0[0]
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        self.map(libm::tanh)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.map(libm::sin)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.map(libm::cos)
    }
    /// f64's `sin_cos` lane by lane (libm's `sincos`, the bits of `sin` and `cos`).
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let both: [(f64, f64); L] = core::array::from_fn(|l| Scalar::sin_cos(self.0[l]));
        (Self::from_fn(|l| both[l].0), Self::from_fn(|l| both[l].1))
    }
    /// Lane by lane, as `f64`'s.
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(Scalar::abs)
    }
    /// libm's `fabs` lane by lane (|−0| = +0), as `f64`'s.
    #[inline(always)]
    fn fabs(self) -> Self {
        self.map(libm::fabs)
    }
}
