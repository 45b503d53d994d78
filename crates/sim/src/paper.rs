//! The paper's analysis quantities (Li, Lee & Jun 2004), computed from a run of the
//! `nn-backstepping` controller: the true F of eq. (4)/(6) for Figure 3, the weight histories
//! of Figure 6, and the guarantee of eqs. (31)–(39) — V₃ along the run against its bound
//! μ = ρ/λ, and |x₁| against √(ζ/k₁) — with the unknown constants estimated after the run.

use crate::controller::AnyController;
use crate::observer::{Observer, Row};
use crate::scenario::Scenario;
use auvdive_core::controllers::nn_backstepping::lyapunov::{self, UnknownConstants};
use auvdive_core::vehicles::{Plant, RigidBodyModel};

/// Per-control-step samples of the quantities the paper plots.
#[derive(Debug, Clone, Default)]
pub struct PaperSamples {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// True F = b⁻¹(f_q − b₃) [N·m], eq. (4) (eq. 4).
    pub f_true: Vec<f64>,
    /// ŴᵀΦ [N·m].
    pub w_phi: Vec<f64>,
    /// Errors x₁ \[m\], x₂ \[rad\], x₃ [rad/s].
    pub x: [Vec<f64>; 3],
    /// Estimates ĉ_z, ĉ_z2, ĉ_b, ĉ_q.
    pub c_hat: [Vec<f64>; 4],
    /// Δq at the sample [rad/s²].
    pub delta_q: Vec<f64>,
    /// φ_q.
    pub phi_q: Vec<f64>,
    /// Φ rows (row-major, `n` per sample).
    pub phi: Vec<f64>,
    /// Ŵ rows (row-major, `n` per sample).
    pub w_hat: Vec<f64>,
    /// Basis size n.
    pub n: usize,
}

/// Collects [`PaperSamples`] every `every`-th control step of an `nn-backstepping` run.
#[derive(Debug)]
pub struct PaperObserver<'a> {
    scenario: &'a Scenario,
    every: u64,
    /// The samples.
    pub samples: PaperSamples,
}

impl<'a> PaperObserver<'a> {
    /// Sample every `every`-th plant step that is a control step.
    pub fn new(scenario: &'a Scenario, every: u64) -> Self {
        Self {
            scenario,
            every: every.max(1),
            samples: PaperSamples::default(),
        }
    }
}

/// Index of a diagnostic column of the paper's controller.
fn diag(row: &Row<'_>, name: &str) -> f64 {
    row.controller
        .diagnostic_names()
        .iter()
        .position(|n| *n == name)
        .map_or(f64::NAN, |i| row.diagnostics[i])
}

impl Observer for PaperObserver<'_> {
    fn observe(&mut self, row: &Row<'_>) {
        let st = &self.scenario.settings;
        if !row.step.is_multiple_of(st.control_every * self.every) {
            return;
        }
        let AnyController::NnBackstepping(c) = row.controller else {
            return;
        };
        let plant = &self.scenario.plant;
        let env = &self.scenario.environment;
        let vehicle = plant.vehicle();
        let m44 = vehicle.mass_matrix()[(4, 4)];
        let x = row.state;
        let q_dot = plant.derivative(row.t, x, env).nu_dot[4];
        let delta_q = env.pitch_disturbance.delta_q(row.t, x.nu[4]);
        let u = x.nu[0];
        let b3 = diag(row, "b3");
        // F = b⁻¹(f_q − b₃) with f_q = q̇ − b·M_uuδs·u²·δs − Δq and b = 1/M₄₄.
        let f_true = m44 * (q_dot - delta_q)
            - vehicle.m_uu_delta_s() * u * u * x.actuators.delta_s
            - m44 * b3;
        let s = &mut self.samples;
        s.n = c.basis_size();
        s.t.push(row.t);
        s.f_true.push(f_true);
        s.w_phi.push(diag(row, "w_phi"));
        for (k, name) in ["x1", "x2", "x3"].iter().enumerate() {
            s.x[k].push(diag(row, name));
        }
        s.c_hat[0].push(c.c_hat_z());
        s.c_hat[1].push(c.c_hat_z2());
        s.c_hat[2].push(c.c_hat_b());
        s.c_hat[3].push(c.c_hat_q());
        s.delta_q.push(delta_q);
        s.phi_q.push(diag(row, "phi_q"));
        s.phi.extend_from_slice(c.phi());
        s.w_hat.extend_from_slice(c.w_hat());
    }
}

/// The guarantee of the paper's theorem, evaluated on a run.
#[derive(Debug, Clone)]
pub struct Guarantee {
    /// W by least squares of F on Φ over the run (minimum-norm where Φ is rank deficient).
    pub w_ls: Vec<f64>,
    /// RMS of the reconstruction error ε = F − WᵀΦ [N·m].
    pub eps_rms: f64,
    /// RMS of F − ŴᵀΦ [N·m] (the network's approximation error along the run).
    pub approx_rms: f64,
    /// c_z (1 in the paper's set-up: Δz = φ_Δz exactly when u = u₀).
    pub c_z: f64,
    /// c_b (0: b is constant).
    pub c_b: f64,
    /// c_q estimated as max |ε + b⁻¹Δq − b⁻¹φ_q| / |φ_q| over samples with |φ_q| above 1 %
    /// of its maximum (Assumption 3 cannot hold where φ_q → 0 but Δq does not).
    pub c_q: f64,
    /// b = 1/(I_yy − M_q̇) [1/(kg·m²)].
    pub b: f64,
    /// λ, eq. (34) [1/s].
    pub lambda: f64,
    /// ρ, eq. (35).
    pub rho: f64,
    /// μ = ρ/λ, eq. (36).
    pub mu: f64,
    /// ζ, eq. (39).
    pub zeta: f64,
    /// √(ζ/k₁), the x₁ bound of eq. (38) \[m\].
    pub x1_bound: f64,
    /// V₃ (eq. 31) at each sample.
    pub v3: Vec<f64>,
}

/// Evaluate the guarantee for samples of a run of `scenario`.
pub fn guarantee(scenario: &Scenario, s: &PaperSamples) -> Option<Guarantee> {
    let AnyController::NnBackstepping(c) = &scenario.controller else {
        return None;
    };
    let g = c.gains();
    let rows = s.t.len();
    let n = s.n;
    if rows == 0 || n == 0 {
        return None;
    }
    let phi = nalgebra::DMatrix::from_row_slice(rows, n, &s.phi);
    let f = nalgebra::DVector::from_column_slice(&s.f_true);
    let svd = phi.clone().svd(true, true);
    let w = svd.solve(&f, 1e-9 * svd.singular_values.max()).ok()?;
    let eps = &f - &phi * &w;
    let rms = |v: &nalgebra::DVector<f64>| (v.norm_squared() / v.len() as f64).sqrt();
    let approx: nalgebra::DVector<f64> =
        nalgebra::DVector::from_iterator(rows, s.f_true.iter().zip(&s.w_phi).map(|(a, b)| a - b));
    let m44 = scenario.plant.vehicle().mass_matrix()[(4, 4)];
    let b = 1.0 / m44;
    let phi_q_max = s.phi_q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let c_q = (0..rows)
        .filter(|&i| s.phi_q[i].abs() > 0.01 * phi_q_max)
        .map(|i| (eps[i] + m44 * s.delta_q[i] - m44 * s.phi_q[i]).abs() / s.phi_q[i].abs())
        .fold(0.0f64, f64::max);
    let w_vec: Vec<f64> = w.iter().copied().collect();
    let consts = UnknownConstants {
        w: &w_vec,
        w0: c.w0(),
        c_z: 1.0,
        c_b: 0.0,
        c_q,
        b,
    };
    let v3 = (0..rows)
        .map(|i| {
            let sq = |x: f64| x * x;
            let w_err: f64 = (0..n).map(|j| sq(w_vec[j] - s.w_hat[i * n + j])).sum();
            0.5 * (sq(s.x[0][i]) + sq(1.0 - s.c_hat[0][i]) / g.gamma_z)
                + 0.5 * (sq(s.x[1][i]) + sq(1.0 - s.c_hat[1][i]) / g.gamma_z2)
                + 0.5
                    * (m44 * sq(s.x[2][i])
                        + w_err / g.gamma_w
                        + sq(0.0 - s.c_hat[2][i]) / g.gamma_b
                        + sq(c_q - s.c_hat[3][i]) / g.gamma_q)
        })
        .collect();
    Some(Guarantee {
        eps_rms: rms(&eps),
        approx_rms: rms(&approx),
        c_z: 1.0,
        c_b: 0.0,
        c_q,
        b,
        lambda: lyapunov::lambda(g, b),
        rho: lyapunov::rho(g, &consts),
        mu: lyapunov::mu(g, &consts),
        zeta: lyapunov::zeta(g, &consts),
        x1_bound: lyapunov::x1_bound(g, &consts),
        v3,
        w_ls: w_vec,
    })
}
