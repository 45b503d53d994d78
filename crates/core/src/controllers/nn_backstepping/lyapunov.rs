//! The figures of the Theorem's proof (eqs. 33–39) as pure functions of the gains and of the
//! unknown constants (W, c_z, c_b, c_q, b), which a user estimates after a run (W by least
//! squares of F on Φ). With Γ = γ_W·I, λ_min(Γ⁻¹) = λ_max(Γ⁻¹) = 1/γ_W.

use super::gains::NnBacksteppingGains;

/// Lemma 1's constant κ with 0 ≤ |x| − x·tanh(x/σ) ≤ κσ: the root of κ = e^{−(κ+1)}
/// (= max_y y(1 − tanh y) ≈ 0.2785). The paper prints e^{−(κ−1)}, whose root is 1
/// (docs/nn-backstepping.md, "Typos and open choices", item 3).
pub const KAPPA: f64 = 0.278_464_542_761_074;

/// The unknown constants of Assumptions 1–3 and eq. (6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnknownConstants<'a> {
    /// Optimal weights W (eq. 7); entries beyond `w0.len()` are ignored.
    pub w: &'a [f64],
    /// The prior W₀ of the weight law (eq. 30).
    pub w0: &'a [f64],
    /// c_z (Assumption 2); ĉ_z2 estimates it too.
    pub c_z: f64,
    /// c_b (Assumption 1).
    pub c_b: f64,
    /// c_q (Assumption 3).
    pub c_q: f64,
    /// b ≥ b₀ > 0, the control gain of eq. (2) [1/(kg·m²)].
    pub b: f64,
}

fn w_dist_sq(c: &UnknownConstants) -> f64 {
    c.w.iter()
        .zip(c.w0)
        .map(|(w, w0)| (w - w0) * (w - w0))
        .sum()
}

/// The σ-modification prior mismatch
/// a_W‖W − W₀‖² + a_z(c_z − c_z0)² + a_z2(c_z − c_z0)² + a_b(c_b − c_b0)² + a_q(c_q − c_q0)².
fn prior_mismatch(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    let sq = |x: f64| x * x;
    g.a_w * w_dist_sq(c)
        + g.a_z * sq(c.c_z - g.c_z0)
        + g.a_z2 * sq(c.c_z - g.c_z0)
        + g.a_b * sq(c.c_b - g.c_b0)
        + g.a_q * sq(c.c_q - g.c_q0)
}

/// The Lemma-1 residual κc_z(σ_z + σ_z2) + ½κc_bσ_b + κc_qσ_q.
fn robust_residual(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    KAPPA * c.c_z * (g.sigma_z + g.sigma_z2)
        + 0.5 * KAPPA * c.c_b * g.sigma_b
        + KAPPA * c.c_q * g.sigma_q
}

/// λ, eq. (34) [1/s]:
/// λ = min{2k₁, 2k₂, 2b·k₃, a_W/λ_min(Γ⁻¹), a_zγ_z, a_z2γ_z2, a_bγ_b, a_qγ_q}.
pub fn lambda(g: &NnBacksteppingGains, b: f64) -> f64 {
    [
        2.0 * g.k2,
        2.0 * b * g.k3,
        g.a_w * g.gamma_w,
        g.a_z * g.gamma_z,
        g.a_z2 * g.gamma_z2,
        g.a_b * g.gamma_b,
        g.a_q * g.gamma_q,
    ]
    .into_iter()
    .fold(2.0 * g.k1, f64::min)
}

/// ρ, eq. (35): ρ = κc_z(σ_z + σ_z2) + ½κc_bσ_b + κc_qσ_q + ½[a_W‖W − W₀‖² + a_z(c_z − c_z0)²
/// + a_z2(c_z − c_z0)² + a_b(c_b − c_b0)² + a_q(c_q − c_q0)²].
pub fn rho(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    robust_residual(g, c) + 0.5 * prior_mismatch(g, c)
}

/// μ = ρ/λ, eq. (36): the ultimate bound of V₃.
pub fn mu(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    rho(g, c) / lambda(g, c.b)
}

/// The bound of eq. (36): V₃(t) ≤ μ + [V₃(0) − μ]·e^{−λt}.
pub fn v3_bound(g: &NnBacksteppingGains, c: &UnknownConstants, v3_0: f64, t: f64) -> f64 {
    let m = mu(g, c);
    m + (v3_0 - m) * libm::exp(-lambda(g, c.b) * t)
}

/// ζ, eq. (39): ζ = κc_z(σ_z + σ_z2) + ½κc_bσ_b + κc_qσ_q + ¼[a_W‖W − W₀‖² + …].
pub fn zeta(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    robust_residual(g, c) + 0.25 * prior_mismatch(g, c)
}

/// The depth-error bound of eq. (38): V̇₃ ≤ 0 whenever |x₁| ≥ √(ζ/k₁) \[m\].
pub fn x1_bound(g: &NnBacksteppingGains, c: &UnknownConstants) -> f64 {
    libm::sqrt(zeta(g, c) / g.k1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kappa_is_the_lemma_constant() {
        assert!((KAPPA - libm::exp(-(KAPPA + 1.0))).abs() < 1e-15);
        // max over y of y(1 − tanh y), by a fine scan.
        let mut best: f64 = 0.0;
        for i in 0..200_000 {
            let y = i as f64 * 2.5e-5;
            best = best.max(y * (1.0 - libm::tanh(y)));
        }
        assert!((best - KAPPA).abs() < 1e-9, "{best}");
    }

    /// Hand numbers for eq. (43) with W − W₀ = (3, 4), c_z = 1, c_b = 0.5, c_q = 2,
    /// b = 1/8.33.
    #[test]
    fn proof_figures_by_hand() {
        let g = NnBacksteppingGains::default();
        let w = [3.0, 4.0];
        let w0 = [0.0, 0.0];
        let c = UnknownConstants {
            w: &w,
            w0: &w0,
            c_z: 1.0,
            c_b: 0.5,
            c_q: 2.0,
            b: 1.0 / 8.33,
        };
        // λ = min{0.6, 1.0, 2·0.5/8.33 = 0.12005, 0.005·20 = 0.1, 0.3, 0.3, 0.3, 0.3} = 0.1.
        assert!((lambda(&g, c.b) - 0.1).abs() < 1e-15);
        // robust: κ(1·10 + 0.5·0.5·5 + 2·5) = κ·21.25; prior: 0.005·25 + 0.3(1 + 1 + 0.25 + 4).
        let robust = KAPPA * 21.25;
        let prior = 0.125 + 0.3 * 6.25;
        assert!((rho(&g, &c) - (robust + prior / 2.0)).abs() < 1e-12);
        assert!((zeta(&g, &c) - (robust + prior / 4.0)).abs() < 1e-12);
        assert!((mu(&g, &c) - (robust + prior / 2.0) / 0.1).abs() < 1e-10);
        assert!((x1_bound(&g, &c) - ((robust + prior / 4.0) / 0.3).sqrt()).abs() < 1e-12);
        assert!((v3_bound(&g, &c, 7.0, 0.0) - 7.0).abs() < 1e-12);
        assert!((v3_bound(&g, &c, 7.0, 1e4) - mu(&g, &c)).abs() < 1e-9);
    }
}
