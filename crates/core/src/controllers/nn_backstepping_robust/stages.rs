//! The stages of one update of [`super::NnBacksteppingRobust`], in the order the law runs them:
//! reference prefilter → heave → step 1 (α₁⁰, pitch limit, θ filter) → step 2 (α₂⁰, q filter)
//! → step 3 (Φ, τ_q⁰, δs within the fin limits) → compensators ξ → bounded adaptation. Each is
//! a pure function of the update's [`Update`] (gains, previous state, measured motion) and of
//! what the stages before it returned; none writes the state, so a bad frame commits nothing.

use super::filters::{CommandFilter, Prefilter, PrefilterGains, smooth_sat_with_slope};
use super::gains::NnBacksteppingRobustGains;
use super::schedule::SpeedSchedule;
use super::state::State;
use crate::controllers::Measurement;
use crate::controllers::nn_backstepping::{
    Basis, BasisInputs, N_MAX, NnBacksteppingGains, StabilizerParams, Step3Switching, alpha1,
    c_hat_b_dot, c_hat_q_dot, c_hat_z_dot, delta_s, euler, switching, tau_q, w_hat_dot, x1,
};
use crate::math::sat;

/// What one update reads of the measurement, resolved once.
#[derive(Debug, Clone, Copy)]
pub(super) struct Motion {
    /// Time of the measurement \[s\].
    pub t: f64,
    /// z \[m\].
    pub z: f64,
    /// φ \[rad\].
    pub roll: f64,
    /// θ \[rad\].
    pub theta: f64,
    /// (sinφ, cosφ).
    pub trig_roll: (f64, f64),
    /// sinθ.
    pub s_th: f64,
    /// cosθ.
    pub c_th: f64,
    /// Ground surge u [m/s].
    pub u: f64,
    /// q [rad/s].
    pub q: f64,
    /// ν = (u, v, w, p, q, r).
    pub nu: [f64; 6],
    /// θ̇ = q cosφ − r sinφ [rad/s]: the paper's θ̇ = q holds only wings level; in a turn
    /// q ≠ 0 at constant pitch.
    pub theta_dot: f64,
    /// Heave in the depth kinematics, w_z = (v sinφ + w cosφ)cosθ [m/s].
    pub w_z: f64,
    /// Measured depth rate ż = −u sinθ + w_z [m/s].
    pub z_dot: f64,
}

impl Motion {
    pub fn new(m: &Measurement) -> Self {
        let (z, roll, theta) = (m.eta[2], m.eta[3], m.eta[4]);
        let (u, v, w, q) = (m.nu[0], m.nu[1], m.nu[2], m.nu[4]);
        let (s_phi, c_phi) = sincos_roll(roll);
        let theta_dot = q * c_phi - m.nu[5] * s_phi;
        let (s_th, c_th) = libm::sincos(theta);
        let w_z = (v * s_phi + w * c_phi) * c_th;
        Self {
            t: m.t,
            z,
            roll,
            theta,
            trig_roll: (s_phi, c_phi),
            s_th,
            c_th,
            u,
            q,
            nu: core::array::from_fn(|i| m.nu[i]),
            theta_dot,
            w_z,
            z_dot: -u * s_th + w_z,
        }
    }
}

/// libm::sincos(φ), without the call at φ = ±0 (every step of a run in the vertical plane),
/// where it is (φ, 1).
fn sincos_roll(roll: f64) -> (f64, f64) {
    if roll == 0.0 {
        (roll, 1.0)
    } else {
        libm::sincos(roll)
    }
}

/// The heave stage's output.
#[derive(Debug, Clone, Copy)]
pub(super) struct Heave {
    /// Low-passed w_z [m/s].
    pub heave: f64,
    /// Its rate [m/s²].
    pub heave_dot: f64,
    /// λ_h·ŵ_z, fed forward in α₁ [m/s].
    pub heave_ff: f64,
    /// φ_Δz = |u₀θ − u sinθ| + |w_z − λ_h ŵ_z| + φ_z0 [m/s].
    pub phi_dz: f64,
}

/// Step 1's output.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step1 {
    pub x1_r: f64,
    pub v1: f64,
    /// tanh(v̄₁φ_Δz/σ_z).
    pub tanh_s1: f64,
    pub alpha1_raw: f64,
    /// ė₁ = ż − ż_r [m/s].
    pub e1_dot: f64,
    pub theta_filter: CommandFilter,
    /// θ̈_c [rad/s²].
    pub theta_c_ddot: f64,
    pub xi1_dot: f64,
}

/// Step 2's output.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step2 {
    pub x2: f64,
    pub v2: f64,
    pub alpha2_raw: f64,
    pub q_filter: CommandFilter,
}

/// Step 3's output.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step3 {
    pub x3: f64,
    pub v3: f64,
    /// N.
    pub n: usize,
    /// Ŵᵀ·Φ.
    pub w_phi: f64,
    /// |Ŵ|² of the weights the command used.
    pub w_sq: f64,
    /// |Ŵ⁺|² of the law (30) step Ŵ⁺, before the projection.
    pub w_next_sq: f64,
    /// φ_q = φ_q0 + |q|.
    pub phi_q: f64,
    pub sw: Step3Switching,
    /// τ_q⁰ [N·m].
    pub tau_raw: f64,
    /// δs before the fin limits \[rad\].
    pub delta_s_unsat: f64,
    /// δs \[rad\].
    pub delta_s: f64,
    pub saturated: bool,
    /// What the fin delivers at the true speed [N·m].
    pub tau: f64,
}

/// The adaptation stage's output: the estimates for the next update.
#[derive(Debug, Clone, Copy)]
pub(super) struct Adaptation {
    pub c_hat_z: f64,
    pub c_hat_b: f64,
    pub c_hat_q: f64,
    /// Every next weight is finite.
    pub w_finite: bool,
    pub trim: f64,
    /// b̂_τ over its bound.
    pub trim_fraction: f64,
    /// A projection acted.
    pub projected: bool,
}

/// One update's inputs that every stage reads.
pub(super) struct Update<'a> {
    pub g: &'a NnBacksteppingRobustGains,
    pub st: &'a State,
    pub first: bool,
    pub dt: f64,
    pub mo: Motion,
}

impl Update<'_> {
    /// The reference prefilter (smooth start from the measured depth and depth rate), or the
    /// reference itself when it is off.
    pub fn reference(&self, z_d: &[f64; 4], sched: &SpeedSchedule) -> Prefilter {
        let g = self.g;
        if !g.prefilter.reference_prefilter {
            Prefilter {
                z: z_d[0],
                z_dot: z_d[1],
                z_ddot: z_d[2],
            }
        } else if self.first {
            Prefilter {
                z: self.mo.z,
                z_dot: sat(self.mo.z_dot, sched.max_rate),
                z_ddot: 0.0,
            }
        } else {
            self.st.prefilter.step(
                z_d,
                self.dt,
                &PrefilterGains {
                    omega: g.prefilter.prefilter_omega,
                    accel: g.prefilter.prefilter_accel,
                    jerk: g.prefilter.prefilter_jerk,
                    max_rate: sched.max_rate,
                    max_accel: sched.max_accel,
                    max_correction: g.prefilter.prefilter_max_correction,
                },
            )
        }
    }

    /// Heave: the measured w_z (low-passed) is fed forward; the bounding function covers the
    /// kinematic residual u₀θ − u sinθ and what the feedforward misses.
    pub fn heave(&self, u0: f64) -> Heave {
        let (g, mo) = (self.g, &self.mo);
        let filtered = !self.first && g.heave.heave_filter_tc != 0.0;
        let heave = if filtered {
            self.st.heave + self.dt / (g.heave.heave_filter_tc + self.dt) * (mo.w_z - self.st.heave)
        } else {
            mo.w_z
        };
        let heave_ff = g.heave.heave_feedforward * heave;
        Heave {
            heave,
            heave_dot: if filtered {
                (mo.w_z - heave) / g.heave.heave_filter_tc
            } else {
                0.0
            },
            heave_ff,
            phi_dz: libm::fabs(u0 * mo.theta - mo.u * mo.s_th)
                + libm::fabs(mo.w_z - heave_ff)
                + g.adaptation.phi_z0,
        }
    }

    /// Step 1: x̃₁ on the raw error, the robust term on the compensated one (eq. 11 twice:
    /// once with ĉ_z = 0 for −(ż_r − λ_h ŵ_z − k₁x̃₁)/u₀, once with k₁ = 0 for the tanh term),
    /// through the pitch limit θ_lim and the θ command filter.
    pub fn step1(
        &self,
        params: (&StabilizerParams, &StabilizerParams),
        xi: &[f64; 3],
        pre: &Prefilter,
        hv: &Heave,
        theta_lim: f64,
    ) -> Step1 {
        let (g, st) = (self.g, self.st);
        let (params, params_robust) = params;
        let u0 = params.u0;
        let x1_r = x1(self.mo.z, pre.z);
        let v1 = x1_r - xi[0];
        let tanh_s1 = switching(v1 * hv.phi_dz, params.sigma_z);
        let alpha1_raw = alpha1(x1_r, pre.z_dot - hv.heave_ff, 0.0, hv.phi_dz, 0.0, params)
            + alpha1(v1, 0.0, st.c_hat_z, hv.phi_dz, tanh_s1, params_robust);
        let (alpha1_sat, alpha1_slope) =
            smooth_sat_with_slope(alpha1_raw, theta_lim, g.design.sat_order);
        // The known rate of α₁⁰ (ż measured; z̈_r and ŵ̇_z from their filters; the rates of ĉ_z
        // and u are left out), through the limit: α̇₁ˢ = S′(α₁⁰)·α̇₁⁰.
        let e1_dot = self.mo.z_dot - pre.z_dot;
        let alpha1_dot =
            (-pre.z_ddot + g.design.k1 * e1_dot + g.heave.heave_feedforward * hv.heave_dot) / u0;
        let alpha1_sat_dot = alpha1_slope * alpha1_dot;
        let theta_filter = if self.first {
            CommandFilter::at(alpha1_sat, alpha1_sat_dot)
        } else {
            st.theta_filter.step(
                alpha1_sat,
                alpha1_sat_dot,
                self.dt,
                g.command_filter.filter_omega_theta,
                g.command_filter.filter_zeta,
                g.limits.theta_max,
                None,
            )
        };
        let theta_c_ddot = if self.first {
            0.0
        } else {
            (theta_filter.v - st.theta_filter.v) / self.dt
        };
        let xi1_dot = if g.command_filter.saturation_compensation {
            -g.design.k1 * xi[0] - u0 * (theta_filter.x - alpha1_raw + xi[1])
        } else {
            0.0
        };
        Step1 {
            x1_r,
            v1,
            tanh_s1,
            alpha1_raw,
            e1_dot,
            theta_filter,
            theta_c_ddot,
            xi1_dot,
        }
    }

    /// Step 2: no unknown term left (θ̇_c is known from the filter); through the pitch-rate
    /// limit q_lim and the q command filter.
    pub fn step2(&self, xi: &[f64; 3], s1: &Step1, u0: f64, q_lim: f64) -> Step2 {
        let g = self.g;
        let (theta_c, theta_c_dot) = (s1.theta_filter.x, s1.theta_filter.v);
        let x2 = self.mo.theta - theta_c;
        let v2 = x2 - xi[1];
        let alpha2_raw = theta_c_dot - g.design.k2 * x2 + u0 * s1.v1;
        let alpha2_dot = s1.theta_c_ddot - g.design.k2 * (self.mo.theta_dot - theta_c_dot)
            + u0 * (s1.e1_dot - s1.xi1_dot);
        let (alpha2_sat, alpha2_slope) =
            smooth_sat_with_slope(alpha2_raw, q_lim, g.design.sat_order);
        let alpha2_sat_dot = alpha2_slope * alpha2_dot;
        let q_filter = if self.first {
            CommandFilter::at(alpha2_sat, alpha2_sat_dot)
        } else {
            self.st.q_filter.step(
                alpha2_sat,
                alpha2_sat_dot,
                self.dt,
                g.command_filter.filter_omega_q,
                g.command_filter.filter_zeta,
                q_lim,
                None,
            )
        };
        Step2 {
            x2,
            v2,
            alpha2_raw,
            q_filter,
        }
    }

    /// Step 3: Φ with b₃ = q̇_c, τ_q⁰ (eq. 28 on compensated errors plus −k₃x̃₃ and the trim
    /// moment), δs by eq. 42 at the speed through water within the amplitude (and optional
    /// rate) limit the design knows.
    /// The law (30) step of Ŵ goes into `w_next[..N]` (see [`weight_pass`]).
    pub fn step3(
        &self,
        (basis, w0): (&Basis, &[f64; N_MAX]),
        p: &NnBacksteppingGains,
        xi: &[f64; 3],
        s2: &Step2,
        u_r: f64,
        w_next: &mut [f64; N_MAX],
    ) -> Step3 {
        let (g, st, mo) = (self.g, self.st, &self.mo);
        let (q_c, q_c_dot) = (s2.q_filter.x, s2.q_filter.v);
        let x3 = mo.theta_dot - q_c;
        let v3 = x3 - xi[2];
        let mut at = BasisInputs::at(mo.nu, [0.0; 6], (mo.roll, mo.theta), q_c_dot);
        // libm::sincos of φ and θ, which `Basis::eval` would call again.
        let trig_theta = (mo.s_th, mo.c_th);
        let (n, (w_phi, w_sq, w_next_sq)) =
            if let Some(phi) = basis.eval_trig_lon18(&at, mo.trig_roll, trig_theta) {
                // The default basis: 18 entries, no v̇, no N_MAX-long Φ to clear.
                let pass = weight_pass(&phi, &st.w_hat, w0, v3, p, self.dt, w_next);
                (phi.len(), pass)
            } else {
                if let (true, Some((t0, nu0))) = (basis.uses_nu_dot(), st.prev_nu) {
                    let h = if mo.t - t0 > 0.0 { mo.t - t0 } else { self.dt };
                    at.nu_dot = core::array::from_fn(|i| (mo.nu[i] - nu0[i]) / h);
                }
                let mut phi = [0.0; N_MAX];
                let n = basis.eval_trig(&at, mo.trig_roll, trig_theta, &mut phi);
                let pass = weight_pass(&phi[..n], &st.w_hat, w0, v3, p, self.dt, w_next);
                (n, pass)
            };
        let phi_q = g.adaptation.phi_q0 + libm::fabs(mo.q);
        let sw = Step3Switching::new(v3, g.adaptation.phi_b, phi_q, p);
        let trim_used = if g.adaptation.trim_bias { st.trim } else { 0.0 };
        let tau_raw = tau_q(
            s2.v2,
            v3,
            w_phi,
            st.c_hat_b,
            st.c_hat_q,
            g.adaptation.phi_b,
            phi_q,
            &sw,
            p,
        ) - g.design.k3 * x3
            - trim_used;
        let delta_s_unsat = delta_s(tau_raw, g.design.m_uu_delta_s, u_r, g.design.u_floor);
        let mut ds = sat(delta_s_unsat, g.design.fin_limit);
        if let (Some(rate), false) = (g.design.fin_rate_limit, self.first) {
            ds = sat(
                st.delta_s + sat(ds - st.delta_s, rate * self.dt),
                g.design.fin_limit,
            );
        }
        Step3 {
            x3,
            v3,
            n,
            w_phi,
            w_sq,
            w_next_sq,
            phi_q,
            sw,
            tau_raw,
            delta_s_unsat,
            delta_s: ds,
            saturated: ds != delta_s_unsat,
            // What the fin delivers at the true speed (not the floored one of the inversion):
            // below u_floor the shortfall is a deficit for ξ₃, not an error the weights adapt on.
            tau: g.design.m_uu_delta_s * u_r * u_r * ds,
        }
    }

    /// The compensators for the next update (implicit in the decay, so stable for any k·dt):
    /// ξ̇₁ = −k₁ξ₁ − u₀(θ_c − α₁⁰ + ξ₂), ξ̇₂ = −k₂ξ₂ + (q_c − α₂⁰) + ξ₃,
    /// ξ̇₃ = b̂(−k₃ξ₃ + τ_q − τ_q⁰).
    pub fn compensators(
        &self,
        xi: &[f64; 3],
        u0: f64,
        s1: &Step1,
        s2: &Step2,
        s3: &Step3,
    ) -> [f64; 3] {
        let (g, dt) = (self.g, self.dt);
        if !g.command_filter.saturation_compensation {
            return [0.0; 3];
        }
        let b_hat = 1.0 / g.design.inertia_nominal;
        [
            (xi[0] - dt * u0 * (s1.theta_filter.x - s1.alpha1_raw + xi[1]))
                / (1.0 + g.design.k1 * dt),
            (xi[1] + dt * (s2.q_filter.x - s2.alpha2_raw + xi[2])) / (1.0 + g.design.k2 * dt),
            (xi[2] + dt * b_hat * (s3.tau - s3.tau_raw)) / (1.0 + b_hat * g.design.k3 * dt),
        ]
    }

    /// The trim moment b̂_τ and its fraction of the bound: integral action on v̄₃ (so the fin's
    /// deficit, which ξ₃ carries, does not wind it up), projected onto what the fin can give at
    /// this speed, |b̂_τ| ≤ |M_uuδs|·u_r²·δ_max; at the bound the fin has no trim left for the
    /// loop.
    fn trim_moment(&self, v3: f64, u_r: f64) -> (f64, f64) {
        let g = self.g;
        if !g.adaptation.trim_bias {
            return (0.0, 0.0);
        }
        let trim_bound = libm::fabs(g.design.m_uu_delta_s) * u_r * u_r * g.design.fin_limit;
        let b = euler(self.st.trim, g.adaptation.gamma_trim * v3, self.dt);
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
    }

    /// Bounded adaptation: the paper's laws (17), (30) on the compensated errors, one Euler
    /// step, then projection onto [0, c_max] and ‖Ŵ‖ ≤ W_max, and the trim moment.
    /// `w_next[..N]` holds the law (30) step of Ŵ ([`Self::step3`]); it is projected in place.
    pub fn adapt(
        &self,
        (p, params): (&NnBacksteppingGains, &StabilizerParams),
        w_next: &mut [f64; N_MAX],
        s1: &Step1,
        phi_dz: f64,
        s3: &Step3,
        u_r: f64,
    ) -> Adaptation {
        let (g, st, dt) = (self.g, self.st, self.dt);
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
                c_hat_z_dot(s1.v1, phi_dz, st.c_hat_z, s1.tanh_s1, params),
                dt,
            ),
            g.adaptation.c_z_max,
        );
        let c_hat_b = clamp(
            euler(
                st.c_hat_b,
                c_hat_b_dot(s3.v3, g.adaptation.phi_b, st.c_hat_b, &s3.sw, p),
                dt,
            ),
            g.adaptation.c_b_max,
        );
        let c_hat_q = clamp(
            euler(
                st.c_hat_q,
                c_hat_q_dot(s3.v3, s3.phi_q, st.c_hat_q, &s3.sw, p),
                dt,
            ),
            g.adaptation.c_q_max,
        );
        let (trim, trim_fraction) = self.trim_moment(s3.v3, u_r);
        let (w_projected, w_finite) =
            project_weights(&mut w_next[..s3.n], s3.w_next_sq, g.adaptation.w_max);
        projected |= w_projected;
        Adaptation {
            c_hat_z,
            c_hat_b,
            c_hat_q,
            w_finite,
            trim,
            trim_fraction,
            projected,
        }
    }
}

/// Law (30)'s step of each Ŵᵢ into `w_next[i]` (Ŵ = `w_hat`, Φ = `phi`, N = its length) and
/// (ŴᵀΦ, |Ŵ|², |Ŵ⁺|²) in one loop, Ŵᵢ and Φᵢ loaded once for all of them; each sum is formed
/// in index order from +0, as `math::dot` does.
fn weight_pass(
    phi: &[f64],
    w_hat: &[f64; N_MAX],
    w0: &[f64; N_MAX],
    v3: f64,
    p: &NnBacksteppingGains,
    dt: f64,
    w_next: &mut [f64; N_MAX],
) -> (f64, f64, f64) {
    let n = phi.len();
    let (mut w_phi, mut w_sq, mut w_next_sq) = (0.0, 0.0, 0.0);
    let (w_next, w_hat, w0) = (&mut w_next[..n], &w_hat[..n], &w0[..n]);
    for i in 0..n {
        let (w, phi_i) = (w_hat[i], phi[i]);
        let next = euler(w, w_hat_dot(phi_i, v3, w, w0[i], p), dt);
        w_next[i] = next;
        w_phi += w * phi_i;
        w_sq += w * w;
        w_next_sq += next * next;
    }
    (w_phi, w_sq, w_next_sq)
}

/// ‖Ŵ‖ ≤ W_max on `w_hat` (|Ŵ|² = `w_sq`): (whether it acted, whether every weight is finite
/// after it). A finite norm means finite weights, and scaling by 0 < W_max/‖Ŵ‖ < 1 keeps them
/// so; only an infinite or NaN norm needs the weights looked at (finite weights whose squares
/// overflow are projected onto zeros).
fn project_weights(w_hat: &mut [f64], w_sq: f64, w_max: f64) -> (bool, bool) {
    let norm = libm::sqrt(w_sq);
    let projected = norm > w_max;
    if projected {
        let k = w_max / norm;
        w_hat.iter_mut().for_each(|w| *w *= k);
    }
    (
        projected,
        norm.is_finite() || crate::math::all_finite_values(&*w_hat),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{all_finite_values, dot};

    /// A fixed xorshift stream of values with exact ±0, huge, overflowing and non-finite ones.
    fn values(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            let u = crate::math::xorshift(&mut state);
            match state % 200 {
                0..=9 => 0.0,
                10..=19 => -0.0,
                20 => 1e200 * (u - 0.5),
                21 => f64::NAN,
                22 => f64::INFINITY,
                23 => f64::NEG_INFINITY,
                _ => (u - 0.5) * 10.0,
            }
        }
    }

    /// The bits of `x`, every NaN as one: which NaN an operation returns depends on the order
    /// the compiler gives its operands, and a NaN never reaches an output (the step is held).
    fn bits(x: f64) -> u64 {
        if x.is_nan() {
            f64::NAN.to_bits()
        } else {
            x.to_bits()
        }
    }

    #[test]
    fn sincos_roll_is_libm_sincos() {
        for roll in [0.0, -0.0, 5e-324, -1e-9, 0.3, -3.0, f64::NAN] {
            let (s, c) = sincos_roll(roll);
            let (ls, lc) = libm::sincos(roll);
            assert_eq!((s.to_bits(), c.to_bits()), (ls.to_bits(), lc.to_bits()));
        }
    }

    /// The fused pass is law (30) entry by entry and the three `dot`s, bit for bit.
    #[test]
    fn weight_pass_is_the_update_and_its_dots() {
        let mut value = values(0x9e37_79b9_7f4a_7c15);
        let p = NnBacksteppingGains::default();
        for i in 0..4_000 {
            let n = [18, 1, 69, N_MAX, 7][i % 5];
            let w_hat: [f64; N_MAX] = core::array::from_fn(|_| value());
            let w0: [f64; N_MAX] = core::array::from_fn(|_| value());
            let phi: [f64; N_MAX] = core::array::from_fn(|_| value());
            let (v3, dt) = (value(), 0.01);
            let mut fused = [7.0; N_MAX];
            let (w_phi, w_sq, w_next_sq) =
                weight_pass(&phi[..n], &w_hat, &w0, v3, &p, dt, &mut fused);
            let mut step = [7.0; N_MAX];
            for k in 0..n {
                step[k] = euler(w_hat[k], w_hat_dot(phi[k], v3, w_hat[k], w0[k], &p), dt);
            }
            assert_eq!(fused.map(bits), step.map(bits));
            assert_eq!(bits(w_phi), bits(dot(&w_hat[..n], &phi[..n])));
            assert_eq!(bits(w_sq), bits(dot(&w_hat[..n], &w_hat[..n])));
            assert_eq!(bits(w_next_sq), bits(dot(&step[..n], &step[..n])));
        }
    }

    /// The projection and its finiteness are those of scaling by W_max/‖Ŵ‖ and checking
    /// every weight, also when the squares overflow or a weight is not finite.
    #[test]
    fn projected_weights_are_finite_exactly_when_checked_one_by_one() {
        let mut value = values(0x2545_f491_4f6c_dd1d);
        for i in 0..4_000 {
            let n = [18, 1, 69][i % 3];
            let w: [f64; N_MAX] = core::array::from_fn(|_| value());
            let w_max = [0.5, 3.0, 1e3][i % 3];
            let mut fast = w;
            let (projected, finite) = project_weights(&mut fast[..n], dot(&w[..n], &w[..n]), w_max);
            let mut each = w;
            let norm = libm::sqrt(dot(&each[..n], &each[..n]));
            if norm > w_max {
                let k = w_max / norm;
                each[..n].iter_mut().for_each(|x| *x *= k);
            }
            assert_eq!(fast.map(bits), each.map(bits));
            assert_eq!(projected, norm > w_max);
            assert_eq!(finite, all_finite_values(&each[..n]));
        }
    }
}
