//! The controller: measurement → errors → α₁, α₂, b₃ → Φ → τ_q → δs, then one forward-Euler
//! step of the adaptive states.

use super::basis::{BasisInputs, N_MAX};
use super::diagnostics::NnBacksteppingDiagnostics;
use super::equations::{self as eq, StabilizerInputs, StabilizerParams};
use super::gains::{NnBacksteppingGains, NnBacksteppingOptions};
use super::partials::{self, B3Rates, Var};
use super::plane::motion_in_plane;
use super::weights::{WeightPass, Weights, plane_pass, weight_pass};
use crate::controllers::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::vehicles::ParamError;

/// The scalar adaptive states, integrated by forward Euler at the controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Adaptive {
    c_hat_z: f64,
    c_hat_z2: f64,
    c_hat_b: f64,
    c_hat_q: f64,
}

impl Adaptive {
    fn all_finite(&self) -> bool {
        self.c_hat_z.is_finite()
            && self.c_hat_z2.is_finite()
            && self.c_hat_b.is_finite()
            && self.c_hat_q.is_finite()
    }
}

/// The memory of the v̇ estimate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct NuDotMemory {
    /// (t, ν) of the last committed step.
    prev: Option<(f64, [f64; 6])>,
    /// The (filtered) estimate used at that step.
    nu_dot: [f64; 6],
}

/// The neural-network adaptive backstepping depth controller of Li, Lee & Jun (2004).
/// Outputs δs (eq. 42), δr = 0 (depth only) and n = n_d.
#[derive(Debug, Clone, PartialEq)]
pub struct NnBackstepping {
    gains: NnBacksteppingGains,
    options: NnBacksteppingOptions,
    params: StabilizerParams,
    w0: [f64; N_MAX],
    state: Adaptive,
    weights: Weights,
    memory: NuDotMemory,
    last: ControlOutput<NnBacksteppingDiagnostics>,
}

impl NnBackstepping {
    /// Build with validated gains; W₀ = 0, Ŵ(0) = W₀, ĉ(0) = c₀.
    pub fn new(
        gains: NnBacksteppingGains,
        options: NnBacksteppingOptions,
    ) -> Result<Self, ParamError> {
        gains.validate()?;
        let mut c = Self {
            gains,
            options,
            params: StabilizerParams::from(&gains),
            w0: [0.0; N_MAX],
            state: Adaptive {
                c_hat_z: 0.0,
                c_hat_z2: 0.0,
                c_hat_b: 0.0,
                c_hat_q: 0.0,
            },
            weights: Weights::new(&[0.0; N_MAX], &options.basis),
            memory: NuDotMemory::default(),
            last: ControlOutput::default(),
        };
        c.reset();
        Ok(c)
    }

    /// Set the weight prior W₀ (eq. 30), which is also Ŵ(0); `w0.len()` must be the basis
    /// size and every entry finite.
    pub fn with_w0(mut self, w0: &[f64]) -> Result<Self, ParamError> {
        let n = self.basis_size();
        if w0.len() != n {
            return Err(ParamError {
                name: "w0",
                value: w0.len() as f64,
                requirement: "of the basis size",
            });
        }
        for &v in w0 {
            ParamError::finite("w0", v)?;
        }
        self.w0[..n].copy_from_slice(w0);
        self.reset();
        Ok(self)
    }

    /// The gains.
    pub fn gains(&self) -> &NnBacksteppingGains {
        &self.gains
    }

    /// The options.
    pub fn options(&self) -> &NnBacksteppingOptions {
        &self.options
    }

    /// N, the number of basis entries.
    pub fn basis_size(&self) -> usize {
        self.options.basis.size()
    }

    /// The weight estimate Ŵ (Figure 6), length N.
    pub fn w_hat(&self) -> &[f64] {
        &self.weights.w_hat()[..self.basis_size()]
    }

    /// The prior W₀, length N.
    pub fn w0(&self) -> &[f64] {
        &self.w0[..self.basis_size()]
    }

    /// Φ of the last committed step, length N.
    pub fn phi(&self) -> &[f64] {
        &self.weights.phi()[..self.basis_size()]
    }

    /// ĉ_z.
    pub fn c_hat_z(&self) -> f64 {
        self.state.c_hat_z
    }

    /// ĉ_z2.
    pub fn c_hat_z2(&self) -> f64 {
        self.state.c_hat_z2
    }

    /// ĉ_b.
    pub fn c_hat_b(&self) -> f64 {
        self.state.c_hat_b
    }

    /// ĉ_q.
    pub fn c_hat_q(&self) -> f64 {
        self.state.c_hat_q
    }

    /// The v̇ estimate of the last committed step [m/s², rad/s²].
    pub fn nu_dot_estimate(&self) -> [f64; 6] {
        self.memory.nu_dot
    }

    /// v̇ from the one-step-old difference quotient of ν over the timestamps (dt when the
    /// timestamps do not advance), through the optional first-order low-pass.
    fn nu_dot(&self, t: f64, nu: &[f64; 6], dt: f64) -> [f64; 6] {
        if !self.options.basis.uses_nu_dot() {
            return [0.0; 6];
        }
        let Some((t0, nu0)) = self.memory.prev else {
            return [0.0; 6];
        };
        let elapsed = if t - t0 > 0.0 { t - t0 } else { dt };
        let blend = eq::nu_dot_blend(elapsed, self.gains.nu_dot_filter_tc);
        let last = &self.memory.nu_dot;
        core::array::from_fn(|i| eq::nu_dot_entry(nu[i], nu0[i], last[i], elapsed, blend))
    }
}

impl Controller for NnBackstepping {
    type Diagnostics = NnBacksteppingDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
    ) -> ControlOutput<NnBacksteppingDiagnostics> {
        let g = self.gains;
        let opt = self.options;
        let st = &self.state;
        let u = m.nu[0];
        let nu: [f64; 6] = core::array::from_fn(|i| m.nu[i]);
        let nu_dot = self.nu_dot(m.t, &nu, dt);

        // Steps 1 and 2: errors, α₁, α₂ and the ĉ_z, ĉ_z2 rates.
        let Steps12 { s, b3, phi_q, x3 } = self.steps_1_2(m, r);

        // Step 3: Φ, τ_q (28), δs (42). Φ goes straight into the back buffer; the weight pass
        // gives ŴᵀΦ, |Ŵ|² (summed in index order, as `math::dot` does) and the law (30) step
        // of Ŵ, on the plane entries only while the motion and the weights off them allow.
        let plane = self
            .weights
            .plane_only(motion_in_plane(&nu, &nu_dot, m.eta[3]));
        let (w_hat, phi, w_next) = self.weights.back();
        let at = BasisInputs::at(nu, nu_dot, (m.eta[3], m.eta[4]), b3);
        let trig_theta = (s.sin_theta, s.cos_theta);
        let n = opt
            .basis
            .eval_trig(&at, crate::math::sincos(m.eta[3]), trig_theta, phi);
        let arrays = (w_next, w_hat, &*phi, &self.w0);
        let WeightPass {
            w_phi,
            w_sq,
            mut finite,
        } = if plane {
            plane_pass(&opt.basis, arrays, x3, &g, dt)
        } else {
            // n ≤ N_MAX already; saying so lets the compiler drop the bounds checks.
            weight_pass(0..n.min(N_MAX), arrays, x3, &g, dt)
        };
        let sw = eq::Step3Switching::new(x3, g.phi_b, phi_q, &g);
        let tau = eq::tau_q(
            s.x2, x3, w_phi, st.c_hat_b, st.c_hat_q, g.phi_b, phi_q, &sw, &g,
        );
        let delta_s_unsat = eq::delta_s(tau, g.m_uu_delta_s, u, g.u_floor);
        let (delta_s, saturated) = eq::fin_limited(delta_s_unsat, g.fin_limit);

        let next = adapt(st, &s, x3, phi_q, &sw, &g, dt);
        finite &= next.all_finite();

        let diagnostics = diagnostics(
            &s,
            st,
            &Step3 {
                x3,
                b3,
                phi_q,
                tau,
                w_phi,
                w_sq,
                delta_s_unsat,
                saturated,
            },
        );
        finite &= delta_s.is_finite() && diagnostics.all_finite();
        if !finite {
            // Overflow inside the law (finite but extreme inputs, or a runaway estimate):
            // hold the last command and leave every state as it was.
            return self.last.held(Health::HeldBadOutput);
        }

        self.state = next;
        self.weights.commit();
        self.memory = NuDotMemory {
            prev: Some((m.t, nu)),
            nu_dot,
        };
        self.last = ControlOutput::depth(delta_s, r.n_d, diagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<NnBacksteppingDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.state = Adaptive {
            c_hat_z: self.gains.c_z0,
            c_hat_z2: self.gains.c_z0,
            c_hat_b: self.gains.c_b0,
            c_hat_q: self.gains.c_q0,
        };
        self.weights = Weights::new(&self.w0, &self.options.basis);
        self.memory = NuDotMemory::default();
        self.last = ControlOutput::default();
    }
}

/// Steps 1 and 2 of one control period: the stabilizers (errors, α₁, α₂, the ĉ_z and ĉ_z2
/// rates), and the b₃, φ_q and x₃ step 3 needs.
struct Steps12 {
    s: eq::Stabilizers<f64>,
    b3: f64,
    phi_q: f64,
    x3: f64,
}

impl NnBackstepping {
    fn steps_1_2(&self, m: &Measurement, r: &Reference) -> Steps12 {
        let (g, opt, st) = (&self.gains, &self.options, &self.state);
        let (z, theta) = (m.eta[2], m.eta[4]);
        let (u, q) = (m.nu[0], m.nu[4]);
        let inputs = StabilizerInputs {
            z,
            theta,
            q,
            z_d: r.z_d[0],
            z_d1: r.z_d[1],
            z_d2: r.z_d[2],
            c_hat_z: st.c_hat_z,
            c_hat_z2: st.c_hat_z2,
            u,
        };
        let s = eq::stabilizers(&inputs, &self.params, opt.mode, opt.bounding);
        let parts =
            partials::stabilizer_partials(&inputs, &s, &self.params, opt.mode, opt.bounding);
        let b3 = partials::b3(
            &parts.alpha2,
            &B3Rates {
                theta,
                q,
                z_d1: r.z_d[1],
                z_d2: r.z_d[2],
                z_d3: r.z_d[3],
                c_hat_z_dot: s.c_hat_z_dot,
                c_hat_z2_dot: s.c_hat_z2_dot,
            },
            g.u0,
            opt.mode,
        );
        let phi_q = eq::phi_q(parts.alpha2[Var::Z as usize], s.phi_dz, opt.bounding);
        let x3 = eq::x3(q, s.alpha2);
        Steps12 { s, b3, phi_q, x3 }
    }
}

/// What step 3 computed, for the diagnostics.
struct Step3 {
    x3: f64,
    b3: f64,
    phi_q: f64,
    tau: f64,
    w_phi: f64,
    w_sq: f64,
    delta_s_unsat: f64,
    saturated: bool,
}

/// A step's diagnostics: its errors, estimates (as the command used them) and command.
fn diagnostics(s: &eq::Stabilizers<f64>, st: &Adaptive, o: &Step3) -> NnBacksteppingDiagnostics {
    NnBacksteppingDiagnostics {
        x1: s.x1,
        x2: s.x2,
        x3: o.x3,
        alpha1: s.alpha1,
        alpha2: s.alpha2,
        b3: o.b3,
        tau_q: o.tau,
        w_phi: o.w_phi,
        c_hat_z: st.c_hat_z,
        c_hat_z2: st.c_hat_z2,
        c_hat_b: st.c_hat_b,
        c_hat_q: st.c_hat_q,
        w_hat_norm: libm::sqrt(o.w_sq),
        saturated: if o.saturated { 1.0 } else { 0.0 },
        v_err: 0.5 * (s.x1 * s.x1 + s.x2 * s.x2 + o.x3 * o.x3),
        phi_dz: s.phi_dz,
        phi_q: o.phi_q,
        delta_s_unsat: o.delta_s_unsat,
    }
}

/// Adaptation laws (17), (25), (30): one forward-Euler step of length `dt` of ĉ_z, ĉ_z2, ĉ_b
/// and ĉ_q.
fn adapt(
    st: &Adaptive,
    s: &eq::Stabilizers<f64>,
    x3: f64,
    phi_q: f64,
    sw: &eq::Step3Switching,
    g: &NnBacksteppingGains,
    dt: f64,
) -> Adaptive {
    Adaptive {
        c_hat_z: eq::euler(st.c_hat_z, s.c_hat_z_dot, dt),
        c_hat_z2: eq::euler(st.c_hat_z2, s.c_hat_z2_dot, dt),
        c_hat_b: eq::euler(
            st.c_hat_b,
            eq::c_hat_b_dot(x3, g.phi_b, st.c_hat_b, sw, g),
            dt,
        ),
        c_hat_q: eq::euler(
            st.c_hat_q,
            eq::c_hat_q_dot(x3, phi_q, st.c_hat_q, sw, g),
            dt,
        ),
    }
}
