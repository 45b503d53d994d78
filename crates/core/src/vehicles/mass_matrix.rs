//! The check and inverse of a vehicle's mass matrix M = M_RB + M_A, shared by every rigid-body
//! model: a bad vehicle file is refused here, with a hint for its kind of parameters.

use super::ParamError;
use nalgebra::Matrix6;

/// How M⁻¹ is computed once M is known symmetric positive definite. Each model keeps the one it
/// was validated with, so its trajectories stay bit-for-bit those of the reference tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inverse {
    /// From the Cholesky factor.
    Cholesky,
    /// By LU decomposition (nalgebra's `try_inverse`, as numpy's `inv` the peer uses).
    Lu,
}

/// What to check when M is refused.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hints {
    /// Requirement text when M is not symmetric (to 1e-9 relative).
    pub symmetric: &'static str,
    /// Requirement text when M is not positive definite.
    pub definite: &'static str,
}

const NAME: &str = "mass matrix (M_RB + M_A)";

/// M⁻¹ after checking M symmetric (to 1e-9 relative, NaN refused) and positive definite
/// (Cholesky).
pub(crate) fn validated_inverse(
    m: &Matrix6<f64>,
    how: Inverse,
    hints: Hints,
) -> Result<Matrix6<f64>, ParamError> {
    let asym = (m - m.transpose()).abs().max();
    if asym.is_nan() || asym > 1e-9 * m.abs().max() {
        return Err(ParamError {
            name: NAME,
            value: asym,
            requirement: hints.symmetric,
        });
    }
    let Some(ch) = m.cholesky() else {
        return Err(ParamError {
            name: NAME,
            value: m.determinant(),
            requirement: hints.definite,
        });
    };
    match how {
        Inverse::Cholesky => Ok(ch.inverse()),
        Inverse::Lu => m.try_inverse().ok_or(ParamError {
            name: NAME,
            value: m.determinant(),
            requirement: "invertible",
        }),
    }
}
