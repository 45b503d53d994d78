//! Small fixed-size math of marine craft (Fossen 2021, ch. 2–3): rotation matrices, the
//! kinematic transformation J(η), skew matrices, angle wrapping and NaN-aware saturation.
#![allow(non_snake_case)]

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

/// Standard gravity used by every built-in vehicle file [m/s²].
pub const GRAVITY: f64 = 9.81;

/// Skew-symmetric matrix S(a) with S(a)·b = a × b.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The sines and cosines of the Euler angles (φ, θ, ψ), computed once per evaluation: R_zyx,
/// T_zyx and g(η) all need them, and `sincos` is the costliest part of a derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// sin φ.
    pub sphi: f64,
    /// cos φ.
    pub cphi: f64,
    /// sin θ.
    pub sth: f64,
    /// cos θ.
    pub cth: f64,
    /// sin ψ.
    pub spsi: f64,
    /// cos ψ.
    pub cpsi: f64,
}

impl EulerTrig {
    /// The trigonometry of the attitude (φ, θ, ψ) \[rad\].
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sphi, cphi) = libm::sincos(phi);
        let (sth, cth) = libm::sincos(theta);
        let (spsi, cpsi) = libm::sincos(psi);
        Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        }
    }

    /// The trigonometry of a level, north-pointing attitude (0, θ, 0): the longitudinal plane,
    /// with the same bits as `new(0.0, theta, 0.0)` (sin 0 = 0, cos 0 = 1 exactly).
    pub fn pitch_only(theta: f64) -> Self {
        let (sth, cth) = libm::sincos(theta);
        Self {
            sphi: 0.0,
            cphi: 1.0,
            sth,
            cth,
            spsi: 0.0,
            cpsi: 1.0,
        }
    }

    /// The trigonometry of the attitude part η[3..6] of η.
    pub fn of(eta: &Vector6<f64>) -> Self {
        Self::new(eta[3], eta[4], eta[5])
    }

    /// R_zyx (Fossen 2021, eq. 2.18).
    pub fn rzyx(&self) -> Matrix3<f64> {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        } = *self;
        Matrix3::new(
            cpsi * cth,
            -spsi * cphi + cpsi * sth * sphi,
            spsi * sphi + cpsi * cphi * sth,
            spsi * cth,
            cpsi * cphi + sphi * sth * spsi,
            -cpsi * sphi + sth * spsi * cphi,
            -sth,
            cth * sphi,
            cth * cphi,
        )
    }

    /// T_zyx (Fossen 2021, eq. 2.41); singular at θ = ±90°.
    pub fn tzyx(&self) -> Matrix3<f64> {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            ..
        } = *self;
        Matrix3::new(
            1.0,
            sphi * sth / cth,
            cphi * sth / cth,
            0.0,
            cphi,
            -sphi,
            0.0,
            sphi / cth,
            cphi / cth,
        )
    }
}

/// Rotation body → NED, R_zyx(φ, θ, ψ) (Fossen 2021, eq. 2.18).
pub fn rzyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    EulerTrig::new(phi, theta, psi).rzyx()
}

/// Euler-angle rate transformation T_zyx(φ, θ) with Θ̇ = T·ω (Fossen 2021, eq. 2.41).
/// Singular at θ = ±90°: callers keep |θ| inside the envelope (see the executor).
pub fn tzyx(phi: f64, theta: f64) -> Matrix3<f64> {
    EulerTrig::new(phi, theta, 0.0).tzyx()
}

/// Kinematics η̇ = J(η)·ν with J = blockdiag(R_zyx, T_zyx) (Fossen 2021, eq. 2.53).
pub fn eta_dot(eta: &Vector6<f64>, nu: &Vector6<f64>) -> Vector6<f64> {
    eta_dot_with(&EulerTrig::of(eta), nu)
}

/// η̇ = J(η)·ν from the attitude's trigonometry, for callers that already have it.
pub fn eta_dot_with(trig: &EulerTrig, nu: &Vector6<f64>) -> Vector6<f64> {
    let v1 = trig.rzyx() * nu.fixed_rows::<3>(0);
    let v2 = trig.tzyx() * nu.fixed_rows::<3>(3);
    Vector6::new(v1.x, v1.y, v1.z, v2.x, v2.y, v2.z)
}

/// Coriolis–centripetal matrix of a 6×6 inertia matrix M at velocity ν, in the
/// linear-velocity-dependent parametrization (Fossen 2021, eq. 3.46). C(ν) is skew-symmetric,
/// so νᵀC(ν)ν = 0: it does no work.
pub fn m2c(M: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let M = symmetric_part(M);
    let v1 = nu.fixed_rows::<3>(0).into_owned();
    let v2 = nu.fixed_rows::<3>(3).into_owned();
    let M11 = M.fixed_view::<3, 3>(0, 0);
    let M12 = M.fixed_view::<3, 3>(0, 3);
    let M21 = M.fixed_view::<3, 3>(3, 0);
    let M22 = M.fixed_view::<3, 3>(3, 3);
    let a1 = M11 * v1 + M12 * v2;
    let a2 = M21 * v1 + M22 * v2;
    let s1 = skew(&a1);
    let s2 = skew(&a2);
    let mut C = SMatrix::<f64, 6, 6>::zeros();
    C.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s1));
    C.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-s1));
    C.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-s2));
    C
}

/// C(ν)·ν of [`m2c`] without forming C: with a₁ = M₁₁v₁ + M₁₂v₂ and a₂ = M₂₁v₁ + M₂₂v₂ of the
/// symmetric part of M, C(ν)ν = [−a₁ × v₂; −a₁ × v₁ − a₂ × v₂]. It is linear in M, so the
/// rigid-body and added-mass terms share one call with M_RB + M_A. `m_sym` must already be
/// symmetric (callers symmetrize once at construction).
pub fn coriolis_force(m_sym: &Matrix6<f64>, nu: &Vector6<f64>) -> Vector6<f64> {
    let a = m_sym * nu;
    let a1 = Vector3::new(a[0], a[1], a[2]);
    let a2 = Vector3::new(a[3], a[4], a[5]);
    let v1 = Vector3::new(nu[0], nu[1], nu[2]);
    let v2 = Vector3::new(nu[3], nu[4], nu[5]);
    let top = -a1.cross(&v2);
    let bottom = -a1.cross(&v1) - a2.cross(&v2);
    Vector6::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
}

/// ½(M + Mᵀ): the part of an inertia matrix the Coriolis parametrization uses.
pub fn symmetric_part(m: &Matrix6<f64>) -> Matrix6<f64> {
    0.5 * (m + m.transpose())
}

/// Dot product of two slices of equal length, summed in index order: a basis that drops
/// entries whose weights stay zero then gives bit-identical sums (unrolled partial sums would
/// group the terms differently for each length).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |acc, (x, y)| acc + x * y)
}

/// Smallest signed angle: maps an angle \[rad\] to [−π, π).
pub fn ssa(angle: f64) -> f64 {
    // Already wrapped, the usual case: `fmod` is the slowest call of an autopilot step.
    if (-core::f64::consts::PI..core::f64::consts::PI).contains(&angle) {
        return angle;
    }
    let two_pi = 2.0 * core::f64::consts::PI;
    let a = libm::fmod(angle + core::f64::consts::PI, two_pi);
    let a = if a < 0.0 { a + two_pi } else { a };
    a - core::f64::consts::PI
}

/// Saturation to ±limit that never lets NaN through: a non-finite `x` gives 0 and `None`
/// would be silent, so callers that need to know check `x.is_finite()` first. (`f64::clamp`
/// returns NaN for NaN input.)
pub fn sat(x: f64, limit: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else if x > limit {
        limit
    } else if x < -limit {
        -limit
    } else {
        x
    }
}

/// Sign with sign(0) = 0.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Degrees → radians (user interface only; everything inside is radians).
pub fn deg2rad(deg: f64) -> f64 {
    deg * (core::f64::consts::PI / 180.0)
}

/// Radians → degrees (user interface only).
pub fn rad2deg(rad: f64) -> f64 {
    rad * (180.0 / core::f64::consts::PI)
}

/// `libm::sincos(x)` bit for bit, without the call at x = ±0, where libm returns (x, 1): the
/// roll angle of every diving step.
#[inline]
pub fn sincos(x: f64) -> (f64, f64) {
    if x == 0.0 { (x, 1.0) } else { libm::sincos(x) }
}

/// True when every entry is finite.
pub fn all_finite<const N: usize>(v: &nalgebra::SVector<f64, N>) -> bool {
    all_finite_values(v.iter())
}

/// True when every value is finite: the sum of their [`nan_unless_finite`] is NaN exactly
/// when one is not, so the checks every step makes of its state and inputs take one branch,
/// not one per value.
#[inline]
pub fn all_finite_values<'a>(values: impl IntoIterator<Item = &'a f64>) -> bool {
    !values
        .into_iter()
        .fold(0.0, |s, &x| s + nan_unless_finite(x))
        .is_nan()
}

/// x·0: ±0 for a finite x, NaN for ±∞ or NaN. Summed over many values it is NaN exactly when
/// one of them is not finite.
#[inline(always)]
pub fn nan_unless_finite(x: f64) -> f64 {
    x * 0.0
}

/// A test's fixed pseudo-random stream (xorshift64): advances `state` and returns a uniform
/// value in [0, 1); the caller also reads `state` to pick special values.
#[cfg(test)]
pub(crate) fn xorshift(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sincos_is_libm_sincos_at_zero_and_beyond() {
        for x in [
            0.0,
            -0.0,
            5e-324,
            -1e-9,
            0.3,
            -3.0,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ] {
            let (s, c) = sincos(x);
            let (ls, lc) = libm::sincos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (ls.to_bits(), lc.to_bits()),
                "{x:e}"
            );
        }
    }

    #[test]
    fn all_finite_values_sees_each_non_finite_value_wherever_it_is() {
        let finite = [
            0.0,
            -0.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -1.5,
        ];
        assert!(all_finite_values(&finite));
        assert!(all_finite_values(&[]));
        for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in 0..finite.len() {
                let mut v = finite;
                v[i] = bad;
                assert!(!all_finite_values(&v), "{bad} at {i}");
            }
        }
        // Two infinities of opposite sign must not cancel into a finite sum.
        assert!(!all_finite_values(&[f64::INFINITY, f64::NEG_INFINITY]));
    }

    #[test]
    fn coriolis_force_equals_the_matrix_form() {
        // A symmetric M with every off-diagonal coupling present, and a general ν.
        let mut M = Matrix6::from_fn(|i, j| 0.1 * ((i * 7 + j * 3) % 11) as f64 - 0.4);
        M = symmetric_part(&M) + 10.0 * Matrix6::identity();
        let nu = Vector6::new(1.5, -0.2, 0.3, 0.05, -0.1, 0.2);
        let direct = coriolis_force(&M, &nu);
        let matrix = m2c(&M, &nu) * nu;
        assert!((direct - matrix).abs().max() < 1e-14 * matrix.abs().max());
        // Linear in M: the sum of two inertias' forces is the force of their sum.
        let M2 = 2.0 * Matrix6::identity();
        let sum = coriolis_force(&M, &nu) + coriolis_force(&M2, &nu);
        assert!((sum - coriolis_force(&(M + M2), &nu)).abs().max() < 1e-14);
        // No work: νᵀC(ν)ν = 0.
        assert!(nu.dot(&direct).abs() < 1e-13);
    }

    #[test]
    fn rotation_is_orthonormal_with_unit_determinant() {
        let R = rzyx(0.3, -0.4, 2.0);
        let e = R * R.transpose() - Matrix3::identity();
        assert!(e.abs().max() < 1e-14);
        assert!((R.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn m2c_does_no_work() {
        let mut M = Matrix6::<f64>::identity() * 30.0;
        M[(2, 4)] = 1.9;
        M[(4, 2)] = 1.9;
        M[(0, 4)] = 0.6;
        M[(4, 0)] = 0.6;
        let nu = Vector6::new(1.5, -0.1, 0.2, 0.05, -0.3, 0.2);
        let p = nu.dot(&(m2c(&M, &nu) * nu));
        assert!(p.abs() < 1e-12, "power {p}");
    }

    #[test]
    fn ssa_wraps_into_half_open_interval() {
        assert!((ssa(3.0 * core::f64::consts::PI) + core::f64::consts::PI).abs() < 1e-12);
        assert!((ssa(0.5) - 0.5).abs() < 1e-15);
        assert!((ssa(-7.0) - (-7.0 + 2.0 * core::f64::consts::PI)).abs() < 1e-12);
    }

    #[test]
    fn sat_never_passes_nan() {
        assert_eq!(sat(f64::NAN, 1.0), 0.0);
        assert_eq!(sat(5.0, 1.0), 1.0);
        assert_eq!(sat(-5.0, 1.0), -1.0);
        assert_eq!(sat(f64::NEG_INFINITY, 2.0), -2.0);
    }
}
