//! The controller: prefilter → step 1 (α₁⁰, pitch limit, θ filter) → step 2 (α₂⁰, q filter)
//! → step 3 (Φ, τ_q⁰, δs with fin limits) → compensators ξ and bounded adaptation.

use super::diagnostics::NnBacksteppingRobustDiagnostics;
use super::filters::{CommandFilter, Prefilter, PrefilterGains, smooth_sat, smooth_sat_slope};
use super::gains::{NnBacksteppingRobustGains, NnBacksteppingRobustOptions};
use super::schedule::SpeedSchedule;
use crate::controllers::nn_backstepping::{
    BasisBlock, BasisInputs, N_MAX, NnBacksteppingGains, StabilizerParams, Step3Switching, alpha1,
    c_hat_b_dot, c_hat_q_dot, c_hat_z_dot, delta_s, euler, switching, tau_q, w_hat_dot, x1,
};
use crate::controllers::{
    ControlOutput, Controller, Diagnostics, Health, Measurement, Reference, check_inputs,
};
use crate::math::{dot, sat};
use crate::vehicles::ParamError;

/// Everything that evolves between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    started: bool,
    prefilter: Prefilter,
    heave: f64,
    theta_filter: CommandFilter,
    q_filter: CommandFilter,
    xi: [f64; 3],
    w_hat: [f64; N_MAX],
    c_hat_z: f64,
    c_hat_b: f64,
    c_hat_q: f64,
    trim: f64,
    delta_s: f64,
    prev_nu: Option<(f64, [f64; 6])>,
    u_prev: f64,
    u_dot: f64,
    u_cruise: f64,
}

/// The saturation-aware neural-network adaptive backstepping depth controller: the design
/// of Li, Lee & Jun (2004) made command-filtered (Farrell, Polycarpou, Sharma & Dong 2009)
/// with compensated tracking errors, a smooth pitch limit, projection-bounded adaptation, a
/// heave-covering bounding function and a reference prefilter (docs/robust-controller.md).
/// Outputs δs (always within ±`fin_limit`), δr = 0 and n = n_d.
#[derive(Debug, Clone, PartialEq)]
pub struct NnBacksteppingRobust {
    gains: NnBacksteppingRobustGains,
    options: NnBacksteppingRobustOptions,
    paper: NnBacksteppingGains,
    params: StabilizerParams,
    params_robust: StabilizerParams,
    w0: [f64; N_MAX],
    state: State,
    last: ControlOutput<NnBacksteppingRobustDiagnostics>,
}

impl NnBacksteppingRobust {
    /// Build with validated gains. W₀ = 0 except the b₃ weight, whose prior is −1/b̂ =
    /// −`inertia_nominal` (the known part of F = b⁻¹(f_q − q̇_c)); Ŵ(0) = W₀, ĉ(0) = c₀.
    pub fn new(
        gains: NnBacksteppingRobustGains,
        options: NnBacksteppingRobustOptions,
    ) -> Result<Self, ParamError> {
        gains.validate()?;
        let mut w0 = [0.0; N_MAX];
        let mut k = 0;
        for block in options.basis.blocks() {
            if *block == BasisBlock::B3 {
                w0[k] = -gains.inertia_nominal;
            }
            k += block.size();
        }
        let w0_norm = libm::sqrt(w0.iter().map(|w| w * w).sum::<f64>());
        if w0_norm >= gains.w_max {
            return Err(ParamError {
                name: "w_max",
                value: gains.w_max,
                requirement: "> the norm of the weight prior",
            });
        }
        let params = StabilizerParams {
            u0: gains.u0,
            k1: gains.k1,
            k2: gains.k2,
            sigma_z: gains.sigma_z,
            sigma_z2: gains.sigma_z,
            gamma_z: gains.gamma_z,
            a_z: gains.a_z,
            gamma_z2: gains.gamma_z,
            a_z2: gains.a_z,
            c_z0: gains.c_z0,
        };
        let mut c = Self {
            gains,
            options,
            paper: gains.paper_view(),
            params,
            params_robust: StabilizerParams { k1: 0.0, ..params },
            w0,
            state: State {
                started: false,
                prefilter: Prefilter::default(),
                heave: 0.0,
                theta_filter: CommandFilter::default(),
                q_filter: CommandFilter::default(),
                xi: [0.0; 3],
                w_hat: w0,
                c_hat_z: 0.0,
                c_hat_b: 0.0,
                c_hat_q: 0.0,
                trim: 0.0,
                delta_s: 0.0,
                prev_nu: None,
                u_prev: 0.0,
                u_dot: 0.0,
                u_cruise: 0.0,
            },
            last: ControlOutput::default(),
        };
        c.reset();
        Ok(c)
    }

    /// The gains.
    pub fn gains(&self) -> &NnBacksteppingRobustGains {
        &self.gains
    }

    /// The options.
    pub fn options(&self) -> &NnBacksteppingRobustOptions {
        &self.options
    }

    /// Change the fin limit the design knows (e.g. when a fault manager reports reduced
    /// authority); later commands stay within it.
    pub fn set_fin_limit(&mut self, limit: f64) -> Result<(), ParamError> {
        ParamError::positive("fin_limit", limit)?;
        self.gains.fin_limit = limit;
        self.paper.fin_limit = Some(limit);
        Ok(())
    }

    /// N.
    pub fn basis_size(&self) -> usize {
        self.options.basis.size()
    }

    /// Ŵ, length N.
    pub fn w_hat(&self) -> &[f64] {
        &self.state.w_hat[..self.basis_size()]
    }

    /// ‖Ŵ‖₂.
    pub fn w_hat_norm(&self) -> f64 {
        libm::sqrt(self.w_hat().iter().map(|w| w * w).sum::<f64>())
    }

    /// W₀, length N.
    pub fn w0(&self) -> &[f64] {
        &self.w0[..self.basis_size()]
    }

    /// ĉ_z.
    pub fn c_hat_z(&self) -> f64 {
        self.state.c_hat_z
    }

    /// ĉ_b.
    pub fn c_hat_b(&self) -> f64 {
        self.state.c_hat_b
    }

    /// ĉ_q.
    pub fn c_hat_q(&self) -> f64 {
        self.state.c_hat_q
    }

    /// b̂_τ, the adaptive trim moment [N·m].
    pub fn trim_moment(&self) -> f64 {
        self.state.trim
    }

    /// ξ = (ξ₁, ξ₂, ξ₃).
    pub fn xi(&self) -> [f64; 3] {
        self.state.xi
    }

    /// The last output (what a bad frame holds).
    pub fn last_output(&self) -> &ControlOutput<NnBacksteppingRobustDiagnostics> {
        &self.last
    }
}

impl Controller for NnBacksteppingRobust {
    type Diagnostics = NnBacksteppingRobustDiagnostics;

    fn step(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
    ) -> ControlOutput<NnBacksteppingRobustDiagnostics> {
        if let Some(health) = check_inputs(m, r, dt) {
            return self.last.held(health);
        }
        let g = self.gains;
        let st = &self.state;
        let (z, roll, theta) = (m.eta[2], m.eta[3], m.eta[4]);
        let (u, v, w, q) = (m.nu[0], m.nu[1], m.nu[2], m.nu[4]);
        // θ̇ = q cosφ − r sinφ: the paper's θ̇ = q holds only wings level; in a turn (the
        // spiral of a vehicle without a heading loop) q ≠ 0 at constant pitch.
        let theta_dot = q * libm::cos(roll) - m.nu[5] * libm::sin(roll);
        let (s_phi, c_phi) = libm::sincos(roll);
        let (s_th, c_th) = libm::sincos(theta);
        let nu: [f64; 6] = core::array::from_fn(|i| m.nu[i]);
        let first = !st.started;
        // u₀ of the design model: the measured surge speed (floored) when scheduled.
        let (mut params, mut params_robust) = (self.params, self.params_robust);
        if g.schedule_speed {
            let u_s = if u > g.u_floor { u } else { g.u_floor };
            params.u0 = u_s;
            params_robust.u0 = u_s;
        }
        let u0 = params.u0;
        // Fin lift, the dive rate and the stall all go with the speed through water; the depth
        // kinematics (u₀ above) with the ground surge.
        let u_r = if g.schedule_on_ground_speed { u } else { m.u_r };

        let sched = SpeedSchedule::new(
            &g,
            (!first).then_some((st.u_prev, st.u_dot, st.u_cruise)),
            u_r,
            dt,
        );
        let (theta_lim, max_rate, q_lim, max_accel) = (
            sched.theta_lim,
            sched.max_rate,
            sched.q_lim,
            sched.max_accel,
        );
        let (u_dot, u_cruise) = (sched.u_dot, sched.u_cruise);

        // Reference prefilter (smooth start): from the measured depth and depth rate.
        let w_z = (v * s_phi + w * c_phi) * c_th;
        let z_dot_meas = -u * s_th + w_z;
        let pre = if !g.reference_prefilter {
            Prefilter {
                z: r.z_d[0],
                z_dot: r.z_d[1],
                z_ddot: r.z_d[2],
            }
        } else if first {
            Prefilter {
                z,
                z_dot: sat(z_dot_meas, max_rate),
                z_ddot: 0.0,
            }
        } else {
            st.prefilter.step(
                &r.z_d,
                dt,
                &PrefilterGains {
                    omega: g.prefilter_omega,
                    accel: g.prefilter_accel,
                    jerk: g.prefilter_jerk,
                    max_rate,
                    max_accel,
                    max_correction: g.prefilter_max_correction,
                },
            )
        };

        // Heave: the measured w_z (low-passed) is fed forward; the bounding function covers
        // the kinematic residual u₀θ − u sinθ and what the feedforward misses.
        let heave = if first || g.heave_filter_tc == 0.0 {
            w_z
        } else {
            st.heave + dt / (g.heave_filter_tc + dt) * (w_z - st.heave)
        };
        let heave_ff = g.heave_feedforward * heave;
        let phi_dz = libm::fabs(u0 * theta - u * s_th) + libm::fabs(w_z - heave_ff) + g.phi_z0;

        // Step 1. x̃₁ on the raw error, the robust term on the compensated one (eq. 11 twice:
        // once with ĉ_z = 0 for −(ż_r − λ_h ŵ_z − k₁x̃₁)/u₀, once with k₁ = 0 for the tanh term).
        let x1_r = x1(z, pre.z);
        let xi = if g.saturation_compensation {
            st.xi
        } else {
            [0.0; 3]
        };
        let v1 = x1_r - xi[0];
        // The first term has no robust part (ĉ_z = 0), the second is the robust part on v₁.
        let tanh_s1 = switching(v1 * phi_dz, params.sigma_z);
        let alpha1_raw = alpha1(x1_r, pre.z_dot - heave_ff, 0.0, phi_dz, 0.0, &params)
            + alpha1(v1, 0.0, st.c_hat_z, phi_dz, tanh_s1, &params_robust);
        let alpha1_sat = smooth_sat(alpha1_raw, theta_lim, g.sat_order);
        // The known rate of α₁⁰ (ż measured; z̈_r and ŵ̇_z from their filters; the rates of ĉ_z
        // and u are left out), through the limit: α̇₁ˢ = S′(α₁⁰)·α̇₁⁰.
        let z_r_ddot = pre.z_ddot;
        let heave_dot = if first || g.heave_filter_tc == 0.0 {
            0.0
        } else {
            (w_z - heave) / g.heave_filter_tc
        };
        let e1_dot = z_dot_meas - pre.z_dot;
        let alpha1_dot = (-z_r_ddot + g.k1 * e1_dot + g.heave_feedforward * heave_dot) / u0;
        let alpha1_sat_dot = smooth_sat_slope(alpha1_raw, theta_lim, g.sat_order) * alpha1_dot;
        let theta_f = if first {
            CommandFilter::at(alpha1_sat, alpha1_sat_dot)
        } else {
            st.theta_filter.step(
                alpha1_sat,
                alpha1_sat_dot,
                dt,
                g.filter_omega_theta,
                g.filter_zeta,
                g.theta_max,
                None,
            )
        };
        let (theta_c, theta_c_dot) = (theta_f.x, theta_f.v);
        let theta_c_ddot = if first {
            0.0
        } else {
            (theta_f.v - st.theta_filter.v) / dt
        };
        let xi1_dot = if g.saturation_compensation {
            -g.k1 * xi[0] - u0 * (theta_c - alpha1_raw + xi[1])
        } else {
            0.0
        };

        // Step 2: no unknown term left (θ̇_c is known from the filter).
        let x2 = theta - theta_c;
        let v2 = x2 - xi[1];
        let alpha2_raw = theta_c_dot - g.k2 * x2 + u0 * v1;
        let alpha2_dot = theta_c_ddot - g.k2 * (theta_dot - theta_c_dot) + u0 * (e1_dot - xi1_dot);
        let alpha2_sat = smooth_sat(alpha2_raw, q_lim, g.sat_order);
        let alpha2_sat_dot = smooth_sat_slope(alpha2_raw, q_lim, g.sat_order) * alpha2_dot;
        let q_f = if first {
            CommandFilter::at(alpha2_sat, alpha2_sat_dot)
        } else {
            st.q_filter.step(
                alpha2_sat,
                alpha2_sat_dot,
                dt,
                g.filter_omega_q,
                g.filter_zeta,
                q_lim,
                None,
            )
        };
        let (q_c, q_c_dot) = (q_f.x, q_f.v);

        // Step 3: Φ with b₃ = q̇_c, τ_q⁰ (eq. 28 on compensated errors plus −k₃x̃₃).
        let x3 = theta_dot - q_c;
        let v3 = x3 - xi[2];
        let nu_dot = match (self.options.basis.uses_nu_dot(), st.prev_nu) {
            (true, Some((t0, nu0))) => {
                let h = if m.t - t0 > 0.0 { m.t - t0 } else { dt };
                core::array::from_fn(|i| (nu[i] - nu0[i]) / h)
            }
            _ => [0.0; 6],
        };
        let mut phi = [0.0; N_MAX];
        let n = self.options.basis.eval(
            &BasisInputs {
                nu,
                nu_dot,
                roll,
                theta,
                b3: q_c_dot,
            },
            &mut phi,
        );
        let w_phi = dot(&st.w_hat[..n], &phi[..n]);
        let phi_q = g.phi_q0 + libm::fabs(q);
        let p = &self.paper;
        let sw = Step3Switching::new(v3, g.phi_b, phi_q, p);
        let trim_used = if g.trim_bias { st.trim } else { 0.0 };
        let tau_raw = tau_q(
            v2, v3, w_phi, st.c_hat_b, st.c_hat_q, g.phi_b, phi_q, &sw, p,
        ) - g.k3 * x3
            - trim_used;

        // Fin: amplitude and optional rate limit the design knows.
        let delta_s_unsat = delta_s(tau_raw, g.m_uu_delta_s, u_r, g.u_floor);
        let mut ds = sat(delta_s_unsat, g.fin_limit);
        if let (Some(rate), false) = (g.fin_rate_limit, first) {
            ds = sat(st.delta_s + sat(ds - st.delta_s, rate * dt), g.fin_limit);
        }
        let saturated = ds != delta_s_unsat;
        // What the fin delivers at the true speed (not the floored one of the inversion): below
        // u_floor the shortfall is a deficit for ξ₃, not an error the weights adapt on.
        let tau = g.m_uu_delta_s * u_r * u_r * ds;

        // Compensators (implicit in the decay, so stable for any k·dt):
        // ξ̇₁ = −k₁ξ₁ − u₀(θ_c − α₁⁰ + ξ₂), ξ̇₂ = −k₂ξ₂ + (q_c − α₂⁰) + ξ₃,
        // ξ̇₃ = b̂(−k₃ξ₃ + τ_q − τ_q⁰).
        let xi_next = if g.saturation_compensation {
            let b_hat = 1.0 / g.inertia_nominal;
            [
                (xi[0] - dt * u0 * (theta_c - alpha1_raw + xi[1])) / (1.0 + g.k1 * dt),
                (xi[1] + dt * (q_c - alpha2_raw + xi[2])) / (1.0 + g.k2 * dt),
                (xi[2] + dt * b_hat * (tau - tau_raw)) / (1.0 + b_hat * g.k3 * dt),
            ]
        } else {
            [0.0; 3]
        };

        // Bounded adaptation: the paper's laws (17), (30) on the compensated errors, one Euler
        // step, then projection onto [0, c_max] and ‖Ŵ‖ ≤ W_max.
        let mut projected = false;
        let mut clamp = |x: f64, hi: f64| {
            if x < 0.0 {
                projected = true;
                0.0
            } else if x > hi {
                projected = true;
                hi
            } else {
                x
            }
        };
        let c_hat_z = clamp(
            euler(
                st.c_hat_z,
                c_hat_z_dot(v1, phi_dz, st.c_hat_z, tanh_s1, &params),
                dt,
            ),
            g.c_z_max,
        );
        let c_hat_b = clamp(
            euler(st.c_hat_b, c_hat_b_dot(v3, g.phi_b, st.c_hat_b, &sw, p), dt),
            g.c_b_max,
        );
        let c_hat_q = clamp(
            euler(st.c_hat_q, c_hat_q_dot(v3, phi_q, st.c_hat_q, &sw, p), dt),
            g.c_q_max,
        );
        let mut w_next = st.w_hat;
        for i in 0..n {
            w_next[i] = euler(
                st.w_hat[i],
                w_hat_dot(phi[i], v3, st.w_hat[i], self.w0[i], p),
                dt,
            );
        }
        // Trim moment: integral action on v̄₃ (so the fin's deficit, which ξ₃ carries, does
        // not wind it up), projected onto what the fin can give at this speed; at the bound the
        // fin has no trim left for the loop.
        let trim_bound = libm::fabs(g.m_uu_delta_s) * u_r * u_r * g.fin_limit;
        let (trim, trim_fraction) = if g.trim_bias {
            let b = euler(st.trim, g.gamma_trim * v3, dt);
            let b = if b > trim_bound {
                trim_bound
            } else if b < -trim_bound {
                -trim_bound
            } else {
                b
            };
            let fraction = if trim_bound > 0.0 {
                b / trim_bound
            } else {
                0.0
            };
            (b, fraction)
        } else {
            (0.0, 0.0)
        };
        let norm2_old = dot(&st.w_hat[..n], &st.w_hat[..n]);
        let norm = libm::sqrt(dot(&w_next[..n], &w_next[..n]));
        if norm > g.w_max {
            projected = true;
            let k = g.w_max / norm;
            w_next[..n].iter_mut().for_each(|w| *w *= k);
        }

        let diagnostics = NnBacksteppingRobustDiagnostics {
            x1: z - r.z_d[0],
            z_r: pre.z,
            z_r_dot: pre.z_dot,
            x1_r,
            x2,
            x3,
            v1,
            v2,
            v3,
            xi1: xi[0],
            xi2: xi[1],
            xi3: xi[2],
            alpha1_raw,
            theta_lim,
            theta_c,
            theta_c_dot,
            alpha2_raw,
            q_c,
            q_c_dot,
            tau_q_raw: tau_raw,
            tau_q: tau,
            w_phi,
            c_hat_z: st.c_hat_z,
            c_hat_b: st.c_hat_b,
            c_hat_q: st.c_hat_q,
            w_hat_norm: libm::sqrt(norm2_old),
            phi_dz,
            heave_ff,
            delta_s_unsat,
            saturated: if saturated { 1.0 } else { 0.0 },
            projected: if projected { 1.0 } else { 0.0 },
            trim_fraction,
        };
        let finite = ds.is_finite()
            && diagnostics.all_finite()
            && w_next[..n].iter().all(|x| x.is_finite())
            && xi_next.iter().all(|x| x.is_finite())
            && heave.is_finite()
            && u_dot.is_finite()
            && u_cruise.is_finite()
            && pre.z.is_finite()
            && pre.z_dot.is_finite()
            && theta_f.v.is_finite()
            && q_f.v.is_finite()
            && c_hat_z.is_finite()
            && c_hat_b.is_finite()
            && c_hat_q.is_finite()
            && trim.is_finite();
        if !finite {
            // Overflow inside the law (finite but extreme inputs): hold, commit nothing.
            return self.last.held(Health::HeldBadOutput);
        }

        self.state = State {
            started: true,
            prefilter: pre,
            heave,
            theta_filter: theta_f,
            q_filter: q_f,
            xi: xi_next,
            w_hat: w_next,
            c_hat_z,
            c_hat_b,
            c_hat_q,
            trim,
            delta_s: ds,
            prev_nu: Some((m.t, nu)),
            u_prev: u_r,
            u_dot,
            u_cruise,
        };
        self.last = ControlOutput::depth(ds, r.n_d, diagnostics);
        self.last
    }

    fn reset(&mut self) {
        let g = &self.gains;
        self.state = State {
            started: false,
            prefilter: Prefilter::default(),
            heave: 0.0,
            theta_filter: CommandFilter::default(),
            q_filter: CommandFilter::default(),
            xi: [0.0; 3],
            w_hat: self.w0,
            c_hat_z: g.c_z0,
            c_hat_b: g.c_b0,
            c_hat_q: g.c_q0,
            trim: 0.0,
            delta_s: 0.0,
            prev_nu: None,
            u_prev: 0.0,
            u_dot: 0.0,
            u_cruise: 0.0,
        };
        self.last = ControlOutput::default();
    }
}
