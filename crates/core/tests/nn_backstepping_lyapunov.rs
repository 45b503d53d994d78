//! Lyapunov sanity on the reduced plant (`DivingModel`: surge held, heave held, paper
//! kinematics), with NO disturbance and a basis that represents the true F exactly.
//!
//! Construction (every "unknown" constant of the proof is then known exactly):
//! - Basis [v, G, q|q|, b₃]. On this plant b⁻¹ = J = I_yy − M_q̇ and J·f_q is Prestero's pitch
//!   moment at δs = 0, which here is a combination of q, sinθ, cosθ, q|q| and a constant
//!   (cosφ = 1): fitted by least squares on a grid and checked exact (residual ≤ 1e-9). So
//!   F = J f_q − J b₃ = WᵀΦ with W = [fit, −J], ε = 0.
//! - With u = u₀, Δz = u₀θ − u sinθ = φ_Δz exactly: c_z = 1 (Assumption 2).
//! - b is constant: d(b⁻¹)/dt = 0, c_b = 0 (Assumption 1).
//! - The remaining x₃ uncertainty is −J(∂α₂/∂z)Δz = −J·φ_q: c_q = J (Assumption 3).
//!
//! Complete derivative mode, so α̇₁, α̇₂ have no known-but-dropped terms (only (∂α₂/∂q)q̇,
//! which is O(ĉ_z θ²), stays out).
//!
//! Then V₃ of eq. (31) is computable and the proof gives (eq. 33, first line, before the
//! completion of squares)
//!
//!   V̇₃ ≤ −k₁x₁² − k₂x₂² − k₃x₃² + κ[c_z(σ_z + σ_z2) + ½c_bσ_b + c_qσ_q]
//!        + a_z c̃_z(ĉ_z − c_z0) + a_z2 c̃_z2(ĉ_z2 − c_z0) + a_W W̃ᵀ(Ŵ − W₀)
//!        + a_b c̃_b(ĉ_b − c_b0) + a_q c̃_q(ĉ_q − c_q0).
//!
//! With σ = 0.1 (eq. 43: 5) the residual is small, so V₃ must fall whenever the errors are
//! outside it. Checked on every control step of a 30 s run that starts 0.5 m off the
//! reference, after removing the two known discretization effects (forward Euler on the
//! estimates, zero-order hold on τ_q; see `run`). The same check with a constant unmodelled
//! pitch moment, which no bound covers, must fail: the test can fail. (Smaller σ makes the
//! robust terms switch within a control period: at σ = 0.01 the sampled law no longer obeys
//! the continuous-time inequality, at σ = 0.001 the loop diverges: Remark 3 in discrete time.)
mod common;

use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisBlock, DerivativeMode, NnBackstepping, NnBacksteppingGains, NnBacksteppingOptions,
};
use auvdive_core::controllers::{Controller, Health, Measurement, Reference};
use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::nalgebra::{DMatrix, DVector};
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{
    DivingModel, DivingOptions, HeaveMode, Kinematics, Plant, Prestero, RigidBodyModel, SurgeMode,
};

const KAPPA: f64 = 0.278_464_542_761_074;
const U0: f64 = 1.5;

fn reference(t: f64) -> Reference {
    let (s3, c3) = (0.3 * t).sin_cos();
    let (s1, c1) = (0.1 * t).sin_cos();
    Reference {
        z_d: [
            5.0 + s3 + 2.0 * c1,
            0.3 * c3 - 0.2 * s1,
            -0.09 * s3 - 0.02 * c1,
            -0.027 * c3 + 0.002 * s1,
        ],
        ..Reference::default()
    }
}

fn plant() -> DivingModel<Prestero> {
    let vehicle = Prestero::new(common::remus100_params(), common::actuators(1e9)).unwrap();
    DivingModel::new(
        vehicle,
        DivingOptions {
            surge: SurgeMode::Held,
            heave: HeaveMode::Held,
            kinematics: Kinematics::Paper,
        },
    )
}

/// J = I_yy − M_q̇ and the weights of [q, sinθ, cosθ, q|q|, 1] in J·f_q(θ, q) at u = u₀,
/// w = 0, δs = 0, with the fit's worst residual.
fn fit_pitch_moment(p: &DivingModel<Prestero>) -> (f64, [f64; 5], f64) {
    let j = p.vehicle.mass_matrix()[(4, 4)];
    let env = Environment::default();
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for a in 0..21 {
        for b in 0..21 {
            let theta = -0.8 + 0.08 * a as f64;
            let q = -0.6 + 0.06 * b as f64;
            let mut x = PlantState::default();
            x.eta[4] = theta;
            x.nu[0] = U0;
            x.nu[4] = q;
            let f = j * p.derivative(0.0, &x, &env).nu_dot[4];
            rows.push([q, theta.sin(), theta.cos(), q * q.abs(), 1.0]);
            rhs.push(f);
        }
    }
    let a = DMatrix::from_fn(rows.len(), 5, |i, k| rows[i][k]);
    let y = DVector::from_vec(rhs);
    let svd = a.clone().svd(true, true);
    let c = svd.solve(&y, 1e-12).unwrap();
    let resid = (&a * &c - &y).abs().max();
    (j, [c[0], c[1], c[2], c[3], c[4]], resid)
}

struct Check {
    /// Steps where the one-step rate of V₃ exceeded the bound by more than the allowance.
    violations: usize,
    /// Largest excess (rate − bound) seen [1/s].
    worst_excess: f64,
    /// Steps with the bound negative and V₃ falling (outside the residual set).
    outside: usize,
    v3_start: f64,
    v3_end: f64,
}

/// The estimates at the start of a step.
struct Est {
    w_hat: Vec<f64>,
    c_hat_z: f64,
    c_hat_z2: f64,
    c_hat_b: f64,
    c_hat_q: f64,
}

impl Est {
    fn of(c: &NnBackstepping) -> Self {
        Self {
            w_hat: c.w_hat().to_vec(),
            c_hat_z: c.c_hat_z(),
            c_hat_z2: c.c_hat_z2(),
            c_hat_b: c.c_hat_b(),
            c_hat_q: c.c_hat_q(),
        }
    }
}

/// 30 s at Ts = h = 0.005 s from z(0) = z_d(0) + 0.5 m, θ(0) = 0.07 rad, q(0) = −0.1 rad/s;
/// at each control step compare the one-step rate of V₃ with the bound. `pitch_moment` adds
/// an unmodelled constant pitch moment [N·m].
fn run(mode: DerivativeMode, pitch_moment: f64) -> Check {
    let p = plant();
    let (j, c, resid) = fit_pitch_moment(&p);
    assert!(
        resid < 1e-9,
        "F is not exactly representable: residual {resid:e}"
    );
    // Basis [v (6), G (4), q|q|, b₃] = 12 entries; W in that order.
    let basis = Basis::from_blocks(&[
        BasisBlock::V,
        BasisBlock::G,
        BasisBlock::QAbsQ,
        BasisBlock::B3,
    ])
    .unwrap();
    //            u    v    w    p    q     r    sinφ sinθ  cosφ  cosθ  q|q|  b₃
    let w_true = [
        0.0, 0.0, 0.0, 0.0, c[0], 0.0, 0.0, c[1], c[4], c[2], c[3], -j,
    ];
    let (c_z, c_b, c_q) = (1.0, 0.0, j);
    let sigma = 0.1;
    let g = NnBacksteppingGains {
        sigma_z: sigma,
        sigma_z2: sigma,
        sigma_b: sigma,
        sigma_q: sigma,
        m_uu_delta_s: p.vehicle.m_uu_delta_s(),
        ..NnBacksteppingGains::default()
    };
    let options = NnBacksteppingOptions {
        mode,
        basis,
        ..NnBacksteppingOptions::default()
    };
    let mut ctrl = NnBackstepping::new(g, options).unwrap();
    let mut env = Environment::default();
    env.tau_disturbance[4] = pitch_moment;
    let mut x = PlantState::default();
    x.eta[2] = reference(0.0).z_d[0] + 0.5;
    x.eta[4] = 0.07;
    x.nu[0] = U0;
    x.nu[4] = -0.1;
    let h = 0.005;
    let n = 6_000;
    // V₃ of eq. (31), written out.
    let v3 = |e: [f64; 3], est: &Est| {
        let cz = c_z - est.c_hat_z;
        let cz2 = c_z - est.c_hat_z2;
        let cb = c_b - est.c_hat_b;
        let cq = c_q - est.c_hat_q;
        let w2: f64 = w_true
            .iter()
            .zip(&est.w_hat)
            .map(|(w, wh)| (w - wh) * (w - wh))
            .sum();
        0.5 * (e[0] * e[0] + e[1] * e[1] + j * e[2] * e[2])
            + 0.5
                * (cz * cz / g.gamma_z
                    + cz2 * cz2 / g.gamma_z2
                    + w2 / g.gamma_w
                    + cb * cb / g.gamma_b
                    + cq * cq / g.gamma_q)
    };
    // The bound of eq. (33), first line (W₀ = 0).
    let bound = |e: [f64; 3], est: &Est| {
        let cz = c_z - est.c_hat_z;
        let cz2 = c_z - est.c_hat_z2;
        let cb = c_b - est.c_hat_b;
        let cq = c_q - est.c_hat_q;
        let w_cross: f64 = w_true
            .iter()
            .zip(&est.w_hat)
            .map(|(w, wh)| (w - wh) * wh)
            .sum();
        -g.k1 * e[0] * e[0] - g.k2 * e[1] * e[1] - g.k3 * e[2] * e[2]
            + KAPPA * (c_z * (g.sigma_z + g.sigma_z2) + 0.5 * c_b * g.sigma_b + c_q * g.sigma_q)
            + g.a_z * cz * (est.c_hat_z - g.c_z0)
            + g.a_z2 * cz2 * (est.c_hat_z2 - g.c_z0)
            + g.a_w * w_cross
            + g.a_b * cb * (est.c_hat_b - g.c_b0)
            + g.a_q * cq * (est.c_hat_q - g.c_q0)
    };
    struct Prev {
        v3: f64,
        bound: f64,
        allowance: f64,
        x3: f64,
        tau_q: f64,
        est: Est,
    }
    let mut prev: Option<Prev> = None;
    let mut out = Check {
        violations: 0,
        worst_excess: f64::NEG_INFINITY,
        outside: 0,
        v3_start: 0.0,
        v3_end: 0.0,
    };
    for k in 0..n {
        let t = k as f64 * h;
        let est = Est::of(&ctrl);
        let o = ctrl.step(&Measurement::still_water(t, x.eta, x.nu), &reference(t), h);
        assert_eq!(o.health, Health::Ok, "step {k}");
        let d = o.diagnostics;
        let e = [d.x1, d.x2, d.x3];
        let v = v3(e, &est);
        if let Some(pr) = prev.take() {
            // Forward Euler on the estimates adds exactly ½‖Δθ̂‖²/(γ·h) to the one-step rate of
            // ½θ̃²/γ (θ̃ = θ − θ̂): a discretization term, not part of V̇₃.
            let sq = |a: f64, b: f64| (a - b) * (a - b);
            let dw: f64 = est
                .w_hat
                .iter()
                .zip(&pr.est.w_hat)
                .map(|(a, b)| sq(*a, *b))
                .sum();
            let euler = 0.5 / h
                * (dw / g.gamma_w
                    + sq(est.c_hat_z, pr.est.c_hat_z) / g.gamma_z
                    + sq(est.c_hat_z2, pr.est.c_hat_z2) / g.gamma_z2
                    + sq(est.c_hat_b, pr.est.c_hat_b) / g.gamma_b
                    + sq(est.c_hat_q, pr.est.c_hat_q) / g.gamma_q);
            let rate = (v - pr.v3) / h - euler;
            // Zero-order hold: τ_q is the law's value at t_k only; over the step the law's
            // value drifts by up to |Δτ_q|, which moves V̇₃ = … + x₃(τ_q − τ_law) by up to
            // |x₃·Δτ_q|.
            let allowance = pr.allowance + (pr.x3 * (d.tau_q - pr.tau_q)).abs();
            let excess = rate - pr.bound;
            out.worst_excess = out.worst_excess.max(excess);
            if excess > allowance {
                out.violations += 1;
            }
            if pr.bound < 0.0 && rate < 0.0 {
                out.outside += 1;
            }
        } else {
            out.v3_start = v;
        }
        // Plus 2 % of the terms that cancel exactly in the proof, and a floor.
        let scale = g.k1 * e[0] * e[0] + g.k2 * e[1] * e[1] + g.k3 * e[2] * e[2];
        prev = Some(Prev {
            v3: v,
            bound: bound(e, &est),
            allowance: 1e-4 + 0.02 * scale,
            x3: d.x3,
            tau_q: d.tau_q,
            est,
        });
        out.v3_end = v;
        x.actuators = p.actuators().step(&x.actuators, &o.command, h);
        x = Integrator::Rk4.step(|t, s| p.derivative(t, s, &env), t, &x, h);
    }
    out
}

#[test]
fn v3_decreases_outside_the_residual_set() {
    let r = run(DerivativeMode::Complete, 0.0);
    println!(
        "complete, nominal: V3 {:.3} -> {:.3}, {} violations, worst excess {:.3e} /s, {} of \
         6000 steps with bound < 0 and V3 falling",
        r.v3_start, r.v3_end, r.violations, r.worst_excess, r.outside
    );
    assert_eq!(r.violations, 0, "V3 rose faster than the proof allows");
    assert!(r.v3_end < r.v3_start);
    assert!(
        r.outside > 1000,
        "the run never left the residual set: a vacuous check"
    );

    // The same check must catch what the proof does not cover.
    let bad = run(DerivativeMode::Complete, 2.0);
    println!(
        "complete, unmodelled 2 N·m pitch moment: {} violations, worst excess {:.3e} /s",
        bad.violations, bad.worst_excess
    );
    assert!(
        bad.violations > 100,
        "the check cannot see an unmodelled moment"
    );
    let paper = run(DerivativeMode::Paper, 0.0);
    println!(
        "paper mode (drops known terms), nominal: {} violations, worst excess {:.3e} /s",
        paper.violations, paper.worst_excess
    );
    // The printed law drops known terms (−z̈_d/u₀ in α̇₁ among them), so the proof's
    // inequality does not hold for it exactly: the check sees that too.
    assert!(
        paper.violations > 0,
        "the check cannot tell the two modes apart"
    );
}
