//! One function per equation of the paper. The stabilizing functions and the ĉ_z, ĉ_z2 laws
//! are generic over [`Scalar`] so tests can differentiate the very code the controller runs;
//! the final-step laws are plain `f64`.
//!
//! Notation: φ = φ_Δz, s₁ = x₁φ/σ_z, a = ∂α₁/∂z, ψ = a·φ = (∂α₁/∂z)φ_Δz, s₂ = x₂ψ/σ_z2.
//!
//! Each robust term's smooth sign tanh(e/σ) ([`switching`]) is computed once by the caller
//! and passed to every law that uses it (α₁, its partials and ĉ̇_z share tanh s₁; α₂ and
//! ĉ̇_z2 share tanh s₂; τ_q, ĉ̇_b and ĉ̇_q share theirs): `tanh` was a fifth of a step.

use super::gains::{Bounding, DerivativeMode, NnBacksteppingGains};
use crate::scalar::Scalar;

/// The `f64` constants of α₁, α₂ and the ĉ_z, ĉ_z2 laws (a view of [`NnBacksteppingGains`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilizerParams {
    /// u₀ [m/s].
    pub u0: f64,
    /// k₁ [1/s].
    pub k1: f64,
    /// k₂ [1/s].
    pub k2: f64,
    /// σ_z.
    pub sigma_z: f64,
    /// σ_z2.
    pub sigma_z2: f64,
    /// γ_z.
    pub gamma_z: f64,
    /// a_z.
    pub a_z: f64,
    /// γ_z2.
    pub gamma_z2: f64,
    /// a_z2.
    pub a_z2: f64,
    /// c_z0.
    pub c_z0: f64,
}

impl From<&NnBacksteppingGains> for StabilizerParams {
    fn from(g: &NnBacksteppingGains) -> Self {
        Self {
            u0: g.u0,
            k1: g.k1,
            k2: g.k2,
            sigma_z: g.sigma_z,
            sigma_z2: g.sigma_z2,
            gamma_z: g.gamma_z,
            a_z: g.a_z,
            gamma_z2: g.gamma_z2,
            a_z2: g.a_z2,
            c_z0: g.c_z0,
        }
    }
}

/// The variables α₁ and α₂ depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilizerInputs<T> {
    /// Depth z \[m\].
    pub z: T,
    /// Pitch θ \[rad\].
    pub theta: T,
    /// Pitch rate q [rad/s] (α₂ depends on it in `Complete` mode only).
    pub q: T,
    /// z_d \[m\].
    pub z_d: T,
    /// ż_d [m/s].
    pub z_d1: T,
    /// z̈_d [m/s²] (`Complete` mode only).
    pub z_d2: T,
    /// ĉ_z.
    pub c_hat_z: T,
    /// ĉ_z2.
    pub c_hat_z2: T,
    /// Measured surge u [m/s] (in φ_Δz), treated as a parameter.
    pub u: T,
}

/// Every intermediate of steps 1 and 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stabilizers<T> {
    /// sinθ, computed once per step with cosθ: φ_Δz, its partials and Φ share them.
    pub sin_theta: T,
    /// cosθ.
    pub cos_theta: T,
    /// φ_Δz.
    pub phi_dz: T,
    /// ∂φ_Δz/∂θ.
    pub dphi_dz_dtheta: T,
    /// x₁ \[m\].
    pub x1: T,
    /// α₁ \[rad\].
    pub alpha1: T,
    /// a = ∂α₁/∂z [rad/m] (∂α₁/∂z_d = −a).
    pub dalpha1_dz: T,
    /// ∂α₁/∂θ.
    pub dalpha1_dtheta: T,
    /// ∂α₁/∂ĉ_z.
    pub dalpha1_dc_hat_z: T,
    /// ĉ̇_z, eq. (17).
    pub c_hat_z_dot: T,
    /// The known part of α̇₁ used in α₂ [rad/s].
    pub alpha1_dot_known: T,
    /// x₂ \[rad\].
    pub x2: T,
    /// ψ = (∂α₁/∂z)φ_Δz.
    pub psi: T,
    /// α₂ [rad/s].
    pub alpha2: T,
    /// ĉ̇_z2, eq. (25).
    pub c_hat_z2_dot: T,
    /// tanh s₁ = tanh(x₁φ_Δz/σ_z).
    pub tanh_s1: T,
    /// tanh s₂ = tanh(x₂ψ/σ_z2).
    pub tanh_s2: T,
}

/// The smooth sign tanh(e/σ) of a robust term: `e` is x₁φ_Δz (eq. 11, 17), x₂ψ (20, 25),
/// x₃²φ_b (28, 30) or x₃φ_q (28, 30), σ its σ_z, σ_z2, σ_b or σ_q.
pub fn switching<T: Scalar>(e: T, sigma: f64) -> T {
    (e / T::cst(sigma)).tanh()
}

/// x₁ = z − α₀ = z − z_d (sec. 2).
pub fn x1<T: Scalar>(z: T, z_d: T) -> T {
    z - z_d
}

/// x₂ = θ − α₁ (sec. 2).
pub fn x2<T: Scalar>(theta: T, alpha1: T) -> T {
    theta - alpha1
}

/// x₃ = q − α₂ (sec. 2).
pub fn x3(q: f64, alpha2: f64) -> f64 {
    q - alpha2
}

/// φ_Δz (sec. 4.2): φ_Δz = u₀θ − u·sinθ; [`Bounding::Abs`]: |u₀θ − u·sinθ| [m/s].
/// `sin_theta` is sinθ (computed once per step, with the cosine).
pub fn phi_dz<T: Scalar>(theta: T, sin_theta: T, u: T, u0: f64, bounding: Bounding) -> T {
    let raw = T::cst(u0) * theta - u * sin_theta;
    match bounding {
        Bounding::Paper => raw,
        Bounding::Abs => raw.abs(),
    }
}

/// ∂φ_Δz/∂θ = u₀ − u·cosθ; [`Bounding::Abs`]: sign(u₀θ − u·sinθ)·(u₀ − u·cosθ).
/// `(sin_theta, cos_theta)` are sinθ and cosθ.
pub fn dphi_dz_dtheta<T: Scalar>(
    theta: T,
    (sin_theta, cos_theta): (T, T),
    u: T,
    u0: f64,
    bounding: Bounding,
) -> T {
    let d = T::cst(u0) - u * cos_theta;
    match bounding {
        Bounding::Paper => d,
        Bounding::Abs => {
            if (T::cst(u0) * theta - u * sin_theta).re() < 0.0 {
                -d
            } else {
                d
            }
        }
    }
}

/// Stabilizing function α₁, eq. (11):
/// α₁ = −u₀⁻¹[(ż_d − k₁x₁) − ĉ_z·φ_Δz·tanh(x₁φ_Δz/σ_z)], with `tanh_s1` = tanh(x₁φ_Δz/σ_z).
pub fn alpha1<T: Scalar>(
    x1: T,
    z_d1: T,
    c_hat_z: T,
    phi: T,
    tanh_s1: T,
    p: &StabilizerParams,
) -> T {
    -(z_d1 - T::cst(p.k1) * x1 - c_hat_z * phi * tanh_s1) / T::cst(p.u0)
}

/// ∂α₁/∂z = u₀⁻¹[k₁ + ĉ_z(φ²/σ_z)·sech²(x₁φ/σ_z)] (and ∂α₁/∂z_d = −∂α₁/∂z).
pub fn dalpha1_dz<T: Scalar>(c_hat_z: T, phi: T, tanh_s1: T, p: &StabilizerParams) -> T {
    let sech2 = T::cst(1.0) - tanh_s1 * tanh_s1;
    (T::cst(p.k1) + c_hat_z * phi * phi / T::cst(p.sigma_z) * sech2) / T::cst(p.u0)
}

/// ∂α₁/∂θ = (ĉ_z/u₀)[tanh(s₁) + s₁·sech²(s₁)]·∂φ_Δz/∂θ, s₁ = x₁φ/σ_z (through φ_Δz only; the
/// paper writes α₁(z_d, z) and drops it).
pub fn dalpha1_dtheta<T: Scalar>(
    x1: T,
    c_hat_z: T,
    phi: T,
    dphi_dtheta: T,
    tanh_s1: T,
    p: &StabilizerParams,
) -> T {
    let s1 = x1 * phi / T::cst(p.sigma_z);
    let t = tanh_s1;
    c_hat_z / T::cst(p.u0) * (t + s1 * (T::cst(1.0) - t * t)) * dphi_dtheta
}

/// ∂α₁/∂ĉ_z = u₀⁻¹·φ_Δz·tanh(x₁φ_Δz/σ_z).
pub fn dalpha1_dc_hat_z<T: Scalar>(phi: T, tanh_s1: T, p: &StabilizerParams) -> T {
    phi * tanh_s1 / T::cst(p.u0)
}

/// Adaptation law of ĉ_z, eq. (17): ĉ̇_z = γ_z[x₁φ_Δz·tanh(x₁φ_Δz/σ_z) − a_z(ĉ_z − c_z0)].
pub fn c_hat_z_dot<T: Scalar>(x1: T, phi: T, c_hat_z: T, tanh_s1: T, p: &StabilizerParams) -> T {
    let e = x1 * phi;
    T::cst(p.gamma_z) * (e * tanh_s1 - T::cst(p.a_z) * (c_hat_z - T::cst(p.c_z0)))
}

/// The known part of α̇₁ that α₂ (eq. 20) cancels.
/// Paper (eq. 19): (∂α₁/∂z_d)ż_d − (∂α₁/∂z)u₀θ = −a(ż_d + u₀θ).
/// Complete: + (∂α₁/∂ż_d)z̈_d + (∂α₁/∂ĉ_z)ĉ̇_z + (∂α₁/∂θ)q, with ∂α₁/∂ż_d = −1/u₀.
#[allow(clippy::too_many_arguments)]
pub fn alpha1_dot_known<T: Scalar>(
    mode: DerivativeMode,
    a: T,
    theta: T,
    q: T,
    z_d1: T,
    z_d2: T,
    dalpha1_dc_hat_z: T,
    c_hat_z_dot: T,
    dalpha1_dtheta: T,
    u0: f64,
) -> T {
    let printed = -(a * (z_d1 + T::cst(u0) * theta));
    match mode {
        DerivativeMode::Paper => printed,
        DerivativeMode::Complete => {
            printed - z_d2 / T::cst(u0) + dalpha1_dc_hat_z * c_hat_z_dot + dalpha1_dtheta * q
        }
    }
}

/// Stabilizing function α₂, eq. (20):
/// α₂ = [(∂α₁/∂z_d)ż_d − (∂α₁/∂z)u₀θ] − k₂x₂ + u₀x₁ − ĉ_z2·ψ·tanh(x₂ψ/σ_z2), ψ = (∂α₁/∂z)φ_Δz,
/// with the bracket replaced by [`alpha1_dot_known`] (which is the bracket in `Paper` mode)
/// and `tanh_s2` = tanh(x₂ψ/σ_z2).
pub fn alpha2<T: Scalar>(
    alpha1_dot_known: T,
    x1: T,
    x2: T,
    c_hat_z2: T,
    psi: T,
    tanh_s2: T,
    p: &StabilizerParams,
) -> T {
    alpha1_dot_known - T::cst(p.k2) * x2 + T::cst(p.u0) * x1 - c_hat_z2 * psi * tanh_s2
}

/// Adaptation law of ĉ_z2, eq. (25):
/// ĉ̇_z2 = γ_z2[x₂ψ·tanh(x₂ψ/σ_z2) − a_z2(ĉ_z2 − c_z0)], ψ = (∂α₁/∂z)φ_Δz.
pub fn c_hat_z2_dot<T: Scalar>(x2: T, psi: T, c_hat_z2: T, tanh_s2: T, p: &StabilizerParams) -> T {
    let e = x2 * psi;
    T::cst(p.gamma_z2) * (e * tanh_s2 - T::cst(p.a_z2) * (c_hat_z2 - T::cst(p.c_z0)))
}

/// Steps 1 and 2 at once: everything from φ_Δz to α₂ and the ĉ_z, ĉ_z2 rates.
pub fn stabilizers<T: Scalar>(
    x: &StabilizerInputs<T>,
    p: &StabilizerParams,
    mode: DerivativeMode,
    bounding: Bounding,
) -> Stabilizers<T> {
    let (s_th, c_th) = x.theta.sin_cos();
    let phi = phi_dz(x.theta, s_th, x.u, p.u0, bounding);
    let dphi = dphi_dz_dtheta(x.theta, (s_th, c_th), x.u, p.u0, bounding);
    let e1 = x1(x.z, x.z_d);
    let t1 = switching(e1 * phi, p.sigma_z);
    let a1 = alpha1(e1, x.z_d1, x.c_hat_z, phi, t1, p);
    let a = dalpha1_dz(x.c_hat_z, phi, t1, p);
    let h = dalpha1_dtheta(e1, x.c_hat_z, phi, dphi, t1, p);
    let m = dalpha1_dc_hat_z(phi, t1, p);
    let cz_dot = c_hat_z_dot(e1, phi, x.c_hat_z, t1, p);
    let known = alpha1_dot_known(mode, a, x.theta, x.q, x.z_d1, x.z_d2, m, cz_dot, h, p.u0);
    let e2 = x2(x.theta, a1);
    let psi = a * phi;
    let t2 = switching(e2 * psi, p.sigma_z2);
    let a2 = alpha2(known, e1, e2, x.c_hat_z2, psi, t2, p);
    let cz2_dot = c_hat_z2_dot(e2, psi, x.c_hat_z2, t2, p);
    Stabilizers {
        sin_theta: s_th,
        cos_theta: c_th,
        phi_dz: phi,
        dphi_dz_dtheta: dphi,
        x1: e1,
        alpha1: a1,
        dalpha1_dz: a,
        dalpha1_dtheta: h,
        dalpha1_dc_hat_z: m,
        c_hat_z_dot: cz_dot,
        alpha1_dot_known: known,
        x2: e2,
        psi,
        alpha2: a2,
        c_hat_z2_dot: cz2_dot,
        tanh_s1: t1,
        tanh_s2: t2,
    }
}

/// φ_q (sec. 4.2) = (∂α₂/∂z)·φ_Δz; [`Bounding::Abs`]: its absolute value.
pub fn phi_q(dalpha2_dz: f64, phi_dz: f64, bounding: Bounding) -> f64 {
    let v = dalpha2_dz * phi_dz;
    match bounding {
        Bounding::Paper => v,
        Bounding::Abs => v.abs(),
    }
}

/// The two smooth signs of step 3: tanh(x₃²φ_b/σ_b) and tanh(x₃φ_q/σ_q) (eqs. 28, 30).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step3Switching {
    /// tanh(x₃²φ_b/σ_b).
    pub b: f64,
    /// tanh(x₃φ_q/σ_q).
    pub q: f64,
}

impl Step3Switching {
    /// Both at (x₃, φ_b, φ_q).
    pub fn new(x3: f64, phi_b: f64, phi_q: f64, g: &NnBacksteppingGains) -> Self {
        Self {
            b: switching(x3 * x3 * phi_b, g.sigma_b),
            q: switching(x3 * phi_q, g.sigma_q),
        }
    }
}

/// Control law τ_q, eq. (28) [N·m]:
/// τ_q = −k₃x₃ − x₂ − ŴᵀΦ − ½ĉ_b·x₃φ_b·tanh(x₃²φ_b/σ_b) − ĉ_q·φ_q·tanh(x₃φ_q/σ_q).
#[allow(clippy::too_many_arguments)]
pub fn tau_q(
    x2: f64,
    x3: f64,
    w_phi: f64,
    c_hat_b: f64,
    c_hat_q: f64,
    phi_b: f64,
    phi_q: f64,
    sw: &Step3Switching,
    g: &NnBacksteppingGains,
) -> f64 {
    -g.k3 * x3 - x2 - w_phi - 0.5 * c_hat_b * x3 * phi_b * sw.b - c_hat_q * phi_q * sw.q
}

/// Stern-plane angle, eq. (42): δs = τ_q / (M_uuδs·u²) \[rad\], with u floored at `u_floor`.
pub fn delta_s(tau_q: f64, m_uu_delta_s: f64, u: f64, u_floor: f64) -> f64 {
    let u = if u > u_floor { u } else { u_floor };
    tau_q / (m_uu_delta_s * u * u)
}

/// δs of eq. (42) within the fin limit the design knows (`None`: unlimited), and whether it
/// was cut.
pub fn fin_limited(delta_s: f64, limit: Option<f64>) -> (f64, bool) {
    match limit {
        Some(limit) => (crate::math::sat(delta_s, limit), delta_s.abs() > limit),
        None => (delta_s, false),
    }
}

/// Adaptation law of ĉ_b, eq. (30):
/// ĉ̇_b = γ_b[½x₃²φ_b·tanh(x₃²φ_b/σ_b) − a_b(ĉ_b − c_b0)].
pub fn c_hat_b_dot(
    x3: f64,
    phi_b: f64,
    c_hat_b: f64,
    sw: &Step3Switching,
    g: &NnBacksteppingGains,
) -> f64 {
    let e = x3 * x3 * phi_b;
    g.gamma_b * (0.5 * e * sw.b - g.a_b * (c_hat_b - g.c_b0))
}

/// Adaptation law of ĉ_q, eq. (30):
/// ĉ̇_q = γ_q[x₃φ_q·tanh(x₃φ_q/σ_q) − a_q(ĉ_q − c_q0)].
pub fn c_hat_q_dot(
    x3: f64,
    phi_q: f64,
    c_hat_q: f64,
    sw: &Step3Switching,
    g: &NnBacksteppingGains,
) -> f64 {
    let e = x3 * phi_q;
    g.gamma_q * (e * sw.q - g.a_q * (c_hat_q - g.c_q0))
}

/// Weight update, eq. (30) with Γ = γ_W·I, one entry:
/// Ŵ̇ᵢ = γ_W[Φᵢx₃ − a_W(Ŵᵢ − W₀ᵢ)]. (The paper prints the left side as d/dt W̃; only Ŵ̇
/// makes the cross term x₃W̃ᵀΦ of V̇₃ cancel, docs/nn-backstepping.md, "Typos and open choices", item 1.)
pub fn w_hat_dot(phi_i: f64, x3: f64, w_hat_i: f64, w0_i: f64, g: &NnBacksteppingGains) -> f64 {
    g.gamma_w * (phi_i * x3 - g.a_w * (w_hat_i - w0_i))
}

/// The weight of a new v̇ sample in the estimate (the basis's v̇, which the paper leaves open,
/// docs/nn-backstepping.md, item 8): the first-order low-pass over `elapsed` \[s\] with time
/// constant `tc` \[s\], or 1 without the filter (`tc` = 0).
pub fn nu_dot_blend<T: Scalar>(elapsed: T, tc: f64) -> T {
    if tc > 0.0 {
        elapsed / (T::cst(tc) + elapsed)
    } else {
        T::cst(1.0)
    }
}

/// One entry of the v̇ estimate: the difference quotient (ν − ν₀)/`elapsed` of the last two
/// measurements, blended into the `last` estimate with weight `blend` ([`nu_dot_blend`]).
pub fn nu_dot_entry<T: Scalar>(nu: T, nu0: T, last: T, elapsed: T, blend: T) -> T {
    let raw = (nu - nu0) / elapsed;
    last + blend * (raw - last)
}

/// One explicit (forward Euler) step of an adaptive state at the controller period:
/// ĉ(t + dt) = ĉ(t) + dt·ĉ̇(t), with ĉ̇ evaluated on the same inputs as the command.
pub fn euler(value: f64, rate: f64, dt: f64) -> f64 {
    value + dt * rate
}
