//! Analytic partial derivatives of α₁ and α₂ and the term b₃ they build.
//!
//! Hand-derived chain rule: each intermediate of [`super::equations::stabilizers`] gets its
//! gradient with respect to the [`NV`] variables of [`Var`], from the closed-form local
//! derivatives (tanh′ = sech² = 1 − tanh², (sech²)′ = −2·tanh·sech², …). The formulas are
//! written next to each line. Host tests check every entry against forward-mode dual numbers
//! applied to the generic `stabilizers` (crates/core/tests/nn_backstepping_partials.rs).
//! Like `stabilizers`, they are written over [`Scalar`]: the controller runs them on `f64`, and
//! the `auvdive-lanes` prototype on several runs at once, with the same operations.
//!
//! u is a parameter here: with u̇ unknown to the controller (and zero with held surge), no
//! ∂/∂u term enters b₃ (see docs/nn-backstepping.md).

use super::equations::{StabilizerInputs, StabilizerParams, Stabilizers};
use super::gains::{Bounding, DerivativeMode};
use crate::scalar::Scalar;

/// Number of variables α₂ is differentiated with respect to.
pub const NV: usize = 8;

/// Index of a variable in a gradient.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(usize)]
pub enum Var {
    /// z \[m\].
    Z = 0,
    /// θ \[rad\].
    Theta = 1,
    /// q [rad/s].
    Q = 2,
    /// z_d \[m\].
    Zd = 3,
    /// ż_d [m/s].
    ZdDot = 4,
    /// z̈_d [m/s²].
    ZdDdot = 5,
    /// ĉ_z.
    CHatZ = 6,
    /// ĉ_z2.
    CHatZ2 = 7,
}

impl Var {
    /// Every variable, in index order.
    pub const ALL: [Self; NV] = [
        Self::Z,
        Self::Theta,
        Self::Q,
        Self::Zd,
        Self::ZdDot,
        Self::ZdDdot,
        Self::CHatZ,
        Self::CHatZ2,
    ];

    /// ASCII name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Z => "z",
            Self::Theta => "theta",
            Self::Q => "q",
            Self::Zd => "z_d",
            Self::ZdDot => "z_d_dot",
            Self::ZdDdot => "z_d_ddot",
            Self::CHatZ => "c_hat_z",
            Self::CHatZ2 => "c_hat_z2",
        }
    }
}

/// A gradient over [`Var`].
pub type Grad<T = f64> = [T; NV];

fn unit<T: Scalar>(v: Var) -> Grad<T> {
    let mut g = [T::cst(0.0); NV];
    g[v as usize] = T::cst(1.0);
    g
}

/// a·x + b·y.
fn lin<T: Scalar>(a: T, x: &Grad<T>, b: T, y: &Grad<T>) -> Grad<T> {
    core::array::from_fn(|i| a * x[i] + b * y[i])
}

/// a·x + b·y + c·z.
fn lin3<T: Scalar>(a: T, x: &Grad<T>, b: T, y: &Grad<T>, c: T, z: &Grad<T>) -> Grad<T> {
    core::array::from_fn(|i| a * x[i] + b * y[i] + c * z[i])
}

fn scale<T: Scalar>(a: T, x: &Grad<T>) -> Grad<T> {
    x.map(|v| a * v)
}

/// The analytic gradients of α₁ and α₂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilizerPartials<T = f64> {
    /// ∂α₁/∂(z, θ, q, z_d, ż_d, z̈_d, ĉ_z, ĉ_z2).
    pub alpha1: Grad<T>,
    /// ∂α₂/∂(z, θ, q, z_d, ż_d, z̈_d, ĉ_z, ĉ_z2).
    pub alpha2: Grad<T>,
}

/// ∂²φ_Δz/∂θ² = u·sinθ (Abs: sign(φ_raw)·u·sinθ), with `sin_theta` = sinθ.
fn d2phi_dtheta2<T: Scalar>(theta: T, sin_theta: T, u: T, u0: f64, bounding: Bounding) -> T {
    let d = u * sin_theta;
    match bounding {
        Bounding::Abs if (T::cst(u0) * theta - u * sin_theta).re() < 0.0 => -d,
        _ => d,
    }
}

/// ∇α₂ (step 2) from ∇α₁, the known part of α̇₁ (`g_known`), ∇a and ∇φ of step 1.
fn alpha2_gradient<T: Scalar>(
    x: &StabilizerInputs<T>,
    s: &Stabilizers<T>,
    p: &StabilizerParams,
    g_known: &Grad<T>,
    g_alpha1: &Grad<T>,
    g_a: &Grad<T>,
    g_phi: &Grad<T>,
) -> Grad<T> {
    let c = T::cst;
    let (u0, sz2) = (p.u0, p.sigma_z2);
    let (phi, a, c2) = (s.phi_dz, s.dalpha1_dz, x.c_hat_z2);
    let e_th = unit(Var::Theta);
    let g_x1 = lin(c(1.0), &unit(Var::Z), c(-1.0), &unit(Var::Zd));
    // x₂ = θ − α₁:  ∇x₂ = e_θ − ∇α₁.
    let g_x2 = lin(c(1.0), &e_th, c(-1.0), g_alpha1);
    // ψ = aφ:  ∇ψ = φ∇a + a∇φ.
    let psi = s.psi;
    let g_psi = lin(phi, g_a, a, g_phi);
    // s₂ = x₂ψ/σ_z2, T₂ = tanh s₂:  ∇T₂ = (1 − T₂²)(ψ∇x₂ + x₂∇ψ)/σ_z2.
    let e2 = s.x2;
    let t2 = s.tanh_s2;
    let g_t2 = scale((c(1.0) - t2 * t2) / c(sz2), &lin(psi, &g_x2, e2, &g_psi));
    // α₂ = A − k₂x₂ + u₀x₁ − ĉ_z2ψT₂:
    // ∇α₂ = ∇A − k₂∇x₂ + u₀∇x₁ − (ψT₂e_ĉz2 + ĉ_z2T₂∇ψ + ĉ_z2ψ∇T₂).
    let g_c2 = unit(Var::CHatZ2);
    core::array::from_fn(|i| {
        g_known[i] - c(p.k2) * g_x2[i] + c(u0) * g_x1[i]
            - (psi * t2 * g_c2[i] + c2 * t2 * g_psi[i] + c2 * psi * g_t2[i])
    })
}

/// Step 1's values and gradients the complete α̇₁ terms need.
struct Step1Gradients<T> {
    s1: T,
    t1: T,
    sech1: T,
    /// ∇φ.
    g_phi: Grad<T>,
    /// ∇φ′.
    g_dphi: Grad<T>,
    /// ∇s₁.
    g_s1: Grad<T>,
    /// ∇T₁.
    g_t1: Grad<T>,
}

/// ∇E of the α̇₁ terms the printed law leaves out (`complete` mode).
fn complete_terms<T: Scalar>(
    x: &StabilizerInputs<T>,
    s: &Stabilizers<T>,
    p: &StabilizerParams,
    g: &Step1Gradients<T>,
) -> Grad<T> {
    let c = T::cst;
    let (u0, sz) = (p.u0, p.sigma_z);
    let (phi, dphi) = (s.phi_dz, s.dphi_dz_dtheta);
    let c1 = x.c_hat_z;
    let (s1, t1, sech1) = (g.s1, g.t1, g.sech1);
    let (g_phi, g_dphi, g_s1, g_t1) = (g.g_phi, g.g_dphi, g.g_s1, g.g_t1);
    let g_c1 = unit(Var::CHatZ);
    // E = −z̈_d/u₀ + m·ĉ̇_z + h·q, with
    //   m = ∂α₁/∂ĉ_z = φT₁/u₀:                ∇m = (T₁∇φ + φ∇T₁)/u₀,
    //   ĉ̇_z = γ_z[σ_z s₁T₁ − a_z(ĉ_z − c_z0)]: ∇ĉ̇_z = γ_zσ_z(T₁∇s₁ + s₁∇T₁) − γ_z a_z e_ĉz,
    //   h = ∂α₁/∂θ = ĉ_z G φ′/u₀, G = T₁ + s₁S₁: ∇G = 2S₁(1 − s₁T₁)∇s₁,
    //                                           ∇h = (Gφ′e_ĉz + ĉ_zφ′∇G + ĉ_zG∇φ′)/u₀.
    let m = s.dalpha1_dc_hat_z;
    let g_m = lin(t1 / c(u0), &g_phi, phi / c(u0), &g_t1);
    let cz_dot = s.c_hat_z_dot;
    let g_cz_dot = lin3(
        c(p.gamma_z * sz) * t1,
        &g_s1,
        c(p.gamma_z * sz) * s1,
        &g_t1,
        c(-p.gamma_z * p.a_z),
        &g_c1,
    );
    let gg = t1 + s1 * sech1;
    let g_gg = scale(c(2.0) * sech1 * (c(1.0) - s1 * t1), &g_s1);
    let h = s.dalpha1_dtheta;
    let g_h = lin3(
        gg * dphi / c(u0),
        &g_c1,
        c1 * dphi / c(u0),
        &g_gg,
        c1 * gg / c(u0),
        &g_dphi,
    );
    let g_zd2: Grad<T> = unit(Var::ZdDdot);
    let g_q = unit(Var::Q);
    core::array::from_fn(|i| {
        -g_zd2[i] / c(u0) + cz_dot * g_m[i] + m * g_cz_dot[i] + x.q * g_h[i] + h * g_q[i]
    })
}

/// Gradients of α₁ (eq. 11) and α₂ (eq. 20) at `x`, given the values `s` computed there by
/// [`super::equations::stabilizers`] with the same `p`, `mode`, `bounding`.
pub fn stabilizer_partials<T: Scalar>(
    x: &StabilizerInputs<T>,
    s: &Stabilizers<T>,
    p: &StabilizerParams,
    mode: DerivativeMode,
    bounding: Bounding,
) -> StabilizerPartials<T> {
    let c = T::cst;
    let (u0, sz) = (p.u0, p.sigma_z);
    let (phi, dphi) = (s.phi_dz, s.dphi_dz_dtheta);
    let c1 = x.c_hat_z;
    let e1 = s.x1;
    let e_th = unit(Var::Theta);
    // x₁ = z − z_d.
    let g_x1 = lin(c(1.0), &unit(Var::Z), c(-1.0), &unit(Var::Zd));
    // φ(θ): ∇φ = φ′·e_θ;  ∇φ′ = φ″·e_θ.
    let g_phi = scale(dphi, &e_th);
    let g_dphi = scale(
        d2phi_dtheta2(x.theta, s.sin_theta, x.u, u0, bounding),
        &e_th,
    );
    // s₁ = x₁φ/σ_z:  ∇s₁ = (φ∇x₁ + x₁∇φ)/σ_z.
    let s1 = e1 * phi / c(sz);
    let g_s1 = lin(phi / c(sz), &g_x1, e1 / c(sz), &g_phi);
    // T₁ = tanh s₁, S₁ = sech² s₁:  ∇T₁ = S₁∇s₁,  ∇S₁ = −2T₁S₁∇s₁.
    let t1 = s.tanh_s1;
    let sech1 = c(1.0) - t1 * t1;
    let g_t1 = scale(sech1, &g_s1);
    let g_sech1 = scale(c(-2.0) * t1 * sech1, &g_s1);
    // α₁ = −u₀⁻¹[ż_d − k₁x₁ − ĉ_zφT₁]:
    // ∇α₁ = −u₀⁻¹[e_żd − k₁∇x₁ − (φT₁e_ĉz + ĉ_zT₁∇φ + ĉ_zφ∇T₁)].
    let g_zd1: Grad<T> = unit(Var::ZdDot);
    let g_c1 = unit(Var::CHatZ);
    let g_alpha1: Grad<T> = core::array::from_fn(|i| {
        -(g_zd1[i]
            - c(p.k1) * g_x1[i]
            - (phi * t1 * g_c1[i] + c1 * t1 * g_phi[i] + c1 * phi * g_t1[i]))
            / c(u0)
    });
    // a = u₀⁻¹[k₁ + ĉ_zφ²S₁/σ_z]:
    // ∇a = (u₀σ_z)⁻¹[φ²S₁e_ĉz + 2ĉ_zφS₁∇φ + ĉ_zφ²∇S₁].
    let a = s.dalpha1_dz;
    let g_a = scale(
        c(1.0 / (u0 * sz)),
        &lin3(
            phi * phi * sech1,
            &g_c1,
            c(2.0) * c1 * phi * sech1,
            &g_phi,
            c1 * phi * phi,
            &g_sech1,
        ),
    );
    // Printed part of α̇₁: A = −a(ż_d + u₀θ):  ∇A = −(ż_d + u₀θ)∇a − a(e_żd + u₀e_θ).
    let mut g_known = lin3(
        -(x.z_d1 + c(u0) * x.theta),
        &g_a,
        -a,
        &g_zd1,
        -a * c(u0),
        &e_th,
    );
    if mode == DerivativeMode::Complete {
        let step1 = Step1Gradients {
            s1,
            t1,
            sech1,
            g_phi,
            g_dphi,
            g_s1,
            g_t1,
        };
        let e = complete_terms(x, s, p, &step1);
        for (g, e) in g_known.iter_mut().zip(e) {
            *g = *g + e;
        }
    }
    let g_alpha2 = alpha2_gradient(x, s, p, &g_known, &g_alpha1, &g_a, &g_phi);
    StabilizerPartials {
        alpha1: g_alpha1,
        alpha2: g_alpha2,
    }
}

/// The rates b₃ multiplies, besides the gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct B3Rates<T = f64> {
    /// θ \[rad\] (ż's known part is −u₀θ).
    pub theta: T,
    /// q = θ̇ [rad/s].
    pub q: T,
    /// ż_d [m/s].
    pub z_d1: T,
    /// z̈_d [m/s²].
    pub z_d2: T,
    /// z⃛_d [m/s³].
    pub z_d3: T,
    /// ĉ̇_z (eq. 17).
    pub c_hat_z_dot: T,
    /// ĉ̇_z2 (eq. 25).
    pub c_hat_z2_dot: T,
}

/// b₃, the known part of α̇₂ (eq. 5), [rad/s²]:
/// Paper: b₃ = (∂α₂/∂z_d)ż_d − (∂α₂/∂z)u₀θ + (∂α₂/∂θ)q.
/// Complete: + (∂α₂/∂ż_d)z̈_d + (∂α₂/∂z̈_d)z⃛_d + (∂α₂/∂ĉ_z)ĉ̇_z + (∂α₂/∂ĉ_z2)ĉ̇_z2.
/// (In `Complete` mode α₂ depends on q too; (∂α₂/∂q)q̇ contains τ_q and is left out.)
pub fn b3<T: Scalar>(dalpha2: &Grad<T>, r: &B3Rates<T>, u0: f64, mode: DerivativeMode) -> T {
    let d = |v: Var| dalpha2[v as usize];
    let printed = d(Var::Zd) * r.z_d1 - d(Var::Z) * T::cst(u0) * r.theta + d(Var::Theta) * r.q;
    match mode {
        DerivativeMode::Paper => printed,
        DerivativeMode::Complete => {
            printed
                + d(Var::ZdDot) * r.z_d2
                + d(Var::ZdDdot) * r.z_d3
                + d(Var::CHatZ) * r.c_hat_z_dot
                + d(Var::CHatZ2) * r.c_hat_z2_dot
        }
    }
}
