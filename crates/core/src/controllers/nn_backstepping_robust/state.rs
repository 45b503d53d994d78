//! What the saturation-aware law keeps between updates, and what one update's stages
//! produced: its diagnostics, whether all of it is finite, and the state it commits.

use super::diagnostics::NnBacksteppingRobustDiagnostics;
use super::filters::{CommandFilter, Prefilter};
use super::schedule::SpeedSchedule;
use super::stages::{Adaptation, Heave, Motion, Step1, Step2, Step3};
use crate::controllers::Diagnostics;
use crate::controllers::nn_backstepping::N_MAX;

/// Everything that evolves between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct State {
    pub started: bool,
    pub prefilter: Prefilter,
    /// Low-passed heave w_z [m/s].
    pub heave: f64,
    pub theta_filter: CommandFilter,
    pub q_filter: CommandFilter,
    pub xi: [f64; 3],
    pub w_hat: [f64; N_MAX],
    pub c_hat_z: f64,
    pub c_hat_b: f64,
    pub c_hat_q: f64,
    /// Adaptive trim moment b̂_τ [N·m].
    pub trim: f64,
    /// The last fin command \[rad\].
    pub delta_s: f64,
    /// (t, ν) of the last update, for ν̇ in Φ.
    pub prev_nu: Option<(f64, [f64; 6])>,
    /// u_r of the last update [m/s].
    pub u_prev: f64,
    /// Filtered u̇_r [m/s²].
    pub u_dot: f64,
    /// Cruise speed ū [m/s].
    pub u_cruise: f64,
}

/// Everything one update's stages returned.
pub(super) struct Results {
    pub sched: SpeedSchedule,
    pub pre: Prefilter,
    pub hv: Heave,
    /// The compensators the update used (zero without saturation compensation).
    pub xi: [f64; 3],
    pub s1: Step1,
    pub s2: Step2,
    pub s3: Step3,
    pub xi_next: [f64; 3],
    pub ad: Adaptation,
}

impl Results {
    /// The telemetry of the update; `x1` is the true depth error z − z_d \[m\], the estimates
    /// are those of `st`, the ones the command used.
    pub fn diagnostics(&self, x1: f64, st: &State) -> NnBacksteppingRobustDiagnostics {
        let (s1, s2, s3, xi) = (&self.s1, &self.s2, &self.s3, &self.xi);
        NnBacksteppingRobustDiagnostics {
            x1,
            z_r: self.pre.z,
            z_r_dot: self.pre.z_dot,
            x1_r: s1.x1_r,
            x2: s2.x2,
            x3: s3.x3,
            v1: s1.v1,
            v2: s2.v2,
            v3: s3.v3,
            xi1: xi[0],
            xi2: xi[1],
            xi3: xi[2],
            alpha1_raw: s1.alpha1_raw,
            theta_lim: self.sched.theta_lim,
            theta_c: s1.theta_filter.x,
            theta_c_dot: s1.theta_filter.v,
            alpha2_raw: s2.alpha2_raw,
            q_c: s2.q_filter.x,
            q_c_dot: s2.q_filter.v,
            tau_q_raw: s3.tau_raw,
            tau_q: s3.tau,
            w_phi: s3.w_phi,
            c_hat_z: st.c_hat_z,
            c_hat_b: st.c_hat_b,
            c_hat_q: st.c_hat_q,
            w_hat_norm: libm::sqrt(s3.w_sq),
            phi_dz: self.hv.phi_dz,
            heave_ff: self.hv.heave_ff,
            delta_s_unsat: s3.delta_s_unsat,
            saturated: if s3.saturated { 1.0 } else { 0.0 },
            projected: if self.ad.projected { 1.0 } else { 0.0 },
            trim_fraction: self.ad.trim_fraction,
        }
    }

    /// The command, the diagnostics and everything the update would commit are finite.
    /// (The diagnostics `d` already hold z_r, ż_r and both command filters' x and v.)
    pub fn all_finite(&self, d: &NnBacksteppingRobustDiagnostics) -> bool {
        let ad = &self.ad;
        let scalars = [
            self.s3.delta_s,
            self.hv.heave,
            self.sched.u_dot,
            self.sched.u_cruise,
            ad.c_hat_z,
            ad.c_hat_b,
            ad.c_hat_q,
            ad.trim,
        ];
        d.all_finite()
            && ad.w_finite
            && crate::math::all_finite_values(scalars.iter().chain(self.xi_next.iter()))
    }

    /// Make `state` the state after the update with motion `mo`, speed through water
    /// `u_r` [m/s] and next weights `w_next[..N]` (the weights past N stay W₀ = 0, so only
    /// N of them are copied).
    pub fn commit(&self, state: &mut State, w_next: &[f64; N_MAX], mo: &Motion, u_r: f64) {
        let n = self.s3.n;
        state.started = true;
        state.prefilter = self.pre;
        state.heave = self.hv.heave;
        state.theta_filter = self.s1.theta_filter;
        state.q_filter = self.s2.q_filter;
        state.xi = self.xi_next;
        state.w_hat[..n].copy_from_slice(&w_next[..n]);
        state.c_hat_z = self.ad.c_hat_z;
        state.c_hat_b = self.ad.c_hat_b;
        state.c_hat_q = self.ad.c_hat_q;
        state.trim = self.ad.trim;
        state.delta_s = self.s3.delta_s;
        state.prev_nu = Some((mo.t, mo.nu));
        state.u_prev = u_r;
        state.u_dot = self.sched.u_dot;
        state.u_cruise = self.sched.u_cruise;
    }
}
