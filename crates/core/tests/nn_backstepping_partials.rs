//! The analytic partial derivatives of α₁ (eq. 11) and α₂ (eq. 20), which build b₃ (eq. 5)
//! and φ_q, agree with forward-mode dual numbers (num-dual) applied to the very generic code
//! the controller runs (`stabilizers::<T>`), on 10,000 random states per derivative mode and
//! bounding form: ≤ 1e-10 relative to the gradient's largest entry, per entry.

use auvdive_core::controllers::nn_backstepping::{
    B3Rates, Bounding, DerivativeMode, NV, NnBacksteppingGains, Scalar, StabilizerInputs,
    StabilizerParams, Var, b3, stabilizer_partials, stabilizers,
};
use core::ops::{Add, Div, Mul, Neg, Sub};
use num_dual::{Dual64, DualNum};

/// A dual number the core's `Scalar` trait can run on.
#[derive(Debug, Clone, Copy)]
struct D(Dual64);

impl Add for D {
    type Output = D;
    fn add(self, o: D) -> D {
        D(self.0 + o.0)
    }
}
impl Sub for D {
    type Output = D;
    fn sub(self, o: D) -> D {
        D(self.0 - o.0)
    }
}
impl Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        D(self.0 * o.0)
    }
}
impl Div for D {
    type Output = D;
    fn div(self, o: D) -> D {
        D(self.0 / o.0)
    }
}
impl Neg for D {
    type Output = D;
    fn neg(self) -> D {
        D(-self.0)
    }
}
impl Scalar for D {
    fn cst(x: f64) -> D {
        D(Dual64::from_re(x))
    }
    fn re(self) -> f64 {
        self.0.re
    }
    fn tanh(self) -> D {
        // num-dual's tanh goes through sinh/cosh and gives NaN for |x| ≳ 710; the chain
        // rule tanh(x + εẋ) = tanh x + ε(1 − tanh²x)ẋ is the same derivative without that.
        let t = self.0.re.tanh();
        D(Dual64::new(t, (1.0 - t * t) * self.0.eps))
    }
    fn sin(self) -> D {
        D(DualNum::sin(&self.0))
    }
    fn cos(self) -> D {
        D(DualNum::cos(&self.0))
    }
}

/// xorshift64*: a seeded, dependency-free stream.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
    /// log-uniform in [lo, hi].
    fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.next_f64()).exp()
    }
}

fn get(x: &StabilizerInputs<f64>, v: Var) -> f64 {
    match v {
        Var::Z => x.z,
        Var::Theta => x.theta,
        Var::Q => x.q,
        Var::Zd => x.z_d,
        Var::ZdDot => x.z_d1,
        Var::ZdDdot => x.z_d2,
        Var::CHatZ => x.c_hat_z,
        Var::CHatZ2 => x.c_hat_z2,
    }
}

/// The inputs as duals seeded in direction `v`.
fn seeded(x: &StabilizerInputs<f64>, v: Var) -> StabilizerInputs<D> {
    let d = |w: Var| D(Dual64::new(get(x, w), if w == v { 1.0 } else { 0.0 }));
    StabilizerInputs {
        z: d(Var::Z),
        theta: d(Var::Theta),
        q: d(Var::Q),
        z_d: d(Var::Zd),
        z_d1: d(Var::ZdDot),
        z_d2: d(Var::ZdDdot),
        c_hat_z: d(Var::CHatZ),
        c_hat_z2: d(Var::CHatZ2),
        u: D(Dual64::from_re(x.u)),
    }
}

fn random_case(rng: &mut Rng) -> (StabilizerInputs<f64>, StabilizerParams) {
    let g = NnBacksteppingGains::default();
    let mut p = StabilizerParams::from(&g);
    // Gains spread wide, σ small enough that the tanh terms are far from linear.
    p.u0 = rng.range(0.5, 3.0);
    p.k1 = rng.log_range(0.05, 5.0);
    p.k2 = rng.log_range(0.05, 5.0);
    p.sigma_z = rng.log_range(1e-3, 10.0);
    p.sigma_z2 = rng.log_range(1e-3, 10.0);
    p.gamma_z = rng.log_range(0.1, 10.0);
    p.a_z = rng.range(0.0, 1.0);
    p.gamma_z2 = rng.log_range(0.1, 10.0);
    p.a_z2 = rng.range(0.0, 1.0);
    p.c_z0 = rng.range(0.0, 2.0);
    let z = rng.range(0.0, 30.0);
    let x = StabilizerInputs {
        z,
        theta: rng.range(-1.0, 1.0),
        q: rng.range(-0.6, 0.6),
        z_d: z + rng.range(-3.0, 3.0),
        z_d1: rng.range(-1.0, 1.0),
        z_d2: rng.range(-0.5, 0.5),
        c_hat_z: rng.range(0.0, 20.0),
        c_hat_z2: rng.range(0.0, 20.0),
        u: rng.range(0.3, 2.5),
    };
    (x, p)
}

/// Max over cases of max_i |analytic_i − dual_i| / max(max_i |dual_i|, 1e-300), for α₁ and α₂.
fn max_relative_error(mode: DerivativeMode, bounding: Bounding, seed: u64) -> (f64, f64) {
    let mut rng = Rng(seed);
    let (mut worst1, mut worst2) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        let (x, p) = random_case(&mut rng);
        let s = stabilizers(&x, &p, mode, bounding);
        let analytic = stabilizer_partials(&x, &s, &p, mode, bounding);
        let mut dual1 = [0.0; NV];
        let mut dual2 = [0.0; NV];
        for v in Var::ALL {
            let sd = stabilizers(&seeded(&x, v), &p, mode, bounding);
            // Same formula; num-dual uses std's tanh/sin/cos, core uses libm (≤ a few ulp).
            let diff = (sd.alpha2.0.re - s.alpha2).abs();
            assert!(
                diff <= 1e-13 * (1.0 + s.alpha2.abs()),
                "paths differ by {diff:e}"
            );
            dual1[v as usize] = sd.alpha1.0.eps;
            dual2[v as usize] = sd.alpha2.0.eps;
        }
        let rel = |a: &[f64; NV], d: &[f64; NV]| {
            let scale = d.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
            a.iter()
                .zip(d)
                .map(|(a, d)| (a - d).abs() / scale)
                .fold(0.0f64, f64::max)
        };
        let e1 = rel(&analytic.alpha1, &dual1);
        let e2 = rel(&analytic.alpha2, &dual2);
        assert!(
            e1 <= 1e-10 && e2 <= 1e-10,
            "{mode:?}/{bounding:?}: α₁ error {e1:e}, α₂ error {e2:e} at {x:?}, {p:?}\n\
             analytic {:?}\n dual    {dual2:?}",
            analytic.alpha2
        );
        // The printed α₂ does not depend on q or z̈_d.
        if mode == DerivativeMode::Paper {
            assert_eq!(dual2[Var::Q as usize], 0.0);
            assert_eq!(dual2[Var::ZdDdot as usize], 0.0);
        }
        worst1 = worst1.max(e1);
        worst2 = worst2.max(e2);
    }
    (worst1, worst2)
}

#[test]
fn analytic_partials_match_dual_numbers() {
    for (k, mode) in DerivativeMode::ALL.into_iter().enumerate() {
        for (j, bounding) in [Bounding::Paper, Bounding::Abs].into_iter().enumerate() {
            let seed = 0x9e37_79b9_7f4a_7c15 ^ ((k as u64) << 8 | j as u64);
            let (e1, e2) = max_relative_error(mode, bounding, seed);
            println!(
                "{}/{bounding:?}: 10000 states, max relative error dα₁ {e1:.2e}, dα₂ {e2:.2e}",
                mode.name()
            );
        }
    }
}

/// b₃ is the rate of α₂ along the design model with the unknown Δz removed: with the
/// z-rate −u₀θ, finite differences of α₂ along that motion give b₃ (a check that b₃ wires the
/// right partial to the right rate). In Complete mode α₂ depends on q, whose rate is unknown
/// to the controller, so q is frozen along the motion (b₃ leaves (∂α₂/∂q)q̇ out by design).
#[test]
fn b3_is_the_known_rate_of_alpha2() {
    let mut rng = Rng(42);
    let mut worst = 0.0f64;
    for mode in DerivativeMode::ALL {
        for _ in 0..2_000 {
            let (x, p) = random_case(&mut rng);
            let z_d3 = rng.range(-0.2, 0.2);
            let s = stabilizers(&x, &p, mode, Bounding::Paper);
            let parts = stabilizer_partials(&x, &s, &p, mode, Bounding::Paper);
            let rates = B3Rates {
                theta: x.theta,
                q: x.q,
                z_d1: x.z_d1,
                z_d2: x.z_d2,
                z_d3,
                c_hat_z_dot: s.c_hat_z_dot,
                c_hat_z2_dot: s.c_hat_z2_dot,
            };
            let b = b3(&parts.alpha2, &rates, p.u0, mode);
            // Move every variable along its known rate for ±h (central difference).
            let complete = mode == DerivativeMode::Complete;
            let along = |h: f64| {
                let mut y = x;
                y.z += h * (-p.u0 * x.theta);
                y.theta += h * x.q;
                y.z_d += h * x.z_d1;
                y.z_d1 += h * if complete { x.z_d2 } else { 0.0 };
                y.z_d2 += h * if complete { z_d3 } else { 0.0 };
                y.c_hat_z += h * if complete { s.c_hat_z_dot } else { 0.0 };
                y.c_hat_z2 += h * if complete { s.c_hat_z2_dot } else { 0.0 };
                stabilizers(&y, &p, mode, Bounding::Paper).alpha2
            };
            let h = 1e-6;
            let fd = (along(h) - along(-h)) / (2.0 * h);
            let scale = 1.0 + b.abs() + parts.alpha2.iter().map(|v| v.abs()).sum::<f64>();
            let err = (fd - b).abs() / scale;
            worst = worst.max(err);
            assert!(err < 1e-5, "{mode:?}: b3 {b}, finite difference {fd}");
        }
    }
    println!("b3 vs central difference of α₂: max scaled error {worst:.2e}");
}
