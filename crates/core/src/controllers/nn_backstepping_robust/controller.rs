//! The controller: its parameters, state and accessors, and `step`, which runs the stages of
//! [`super::stages`] in order and commits their results only when all are finite.

use super::diagnostics::NnBacksteppingRobustDiagnostics;
use super::filters::{CommandFilter, Prefilter};
use super::gains::{NnBacksteppingRobustGains, NnBacksteppingRobustOptions};
use super::schedule::{PitchLimitTop, SpeedSchedule};
use super::stages::{Motion, Update};
use super::state::{Results, State};
use crate::controllers::nn_backstepping::{
    BasisBlock, N_MAX, NnBacksteppingGains, StabilizerParams,
};
use crate::controllers::{ControlOutput, Controller, Health, Measurement, Reference};
use crate::vehicles::ParamError;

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
    /// The pitch limit at the fin's full authority (of the gains it does not change with).
    pitch_top: PitchLimitTop,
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
                w0[k] = -gains.design.inertia_nominal;
            }
            k += block.size();
        }
        let w0_norm = libm::sqrt(w0.iter().map(|w| w * w).sum::<f64>());
        if w0_norm >= gains.adaptation.w_max {
            return Err(ParamError {
                name: "w_max",
                value: gains.adaptation.w_max,
                requirement: "> the norm of the weight prior",
            });
        }
        let params = StabilizerParams {
            u0: gains.design.u0,
            k1: gains.design.k1,
            k2: gains.design.k2,
            sigma_z: gains.adaptation.sigma_z,
            sigma_z2: gains.adaptation.sigma_z,
            gamma_z: gains.adaptation.gamma_z,
            a_z: gains.adaptation.a_z,
            gamma_z2: gains.adaptation.gamma_z,
            a_z2: gains.adaptation.a_z,
            c_z0: gains.adaptation.c_z0,
        };
        let mut c = Self {
            gains,
            options,
            paper: gains.paper_view(),
            params,
            params_robust: StabilizerParams { k1: 0.0, ..params },
            w0,
            pitch_top: PitchLimitTop::new(&gains),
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
        self.gains.design.fin_limit = limit;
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
}

impl Controller for NnBacksteppingRobust {
    type Diagnostics = NnBacksteppingRobustDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
    ) -> ControlOutput<NnBacksteppingRobustDiagnostics> {
        let g = self.gains;
        let st = &self.state;
        let mo = Motion::new(m);
        let first = !st.started;
        // u₀ of the design model: the measured surge speed (floored) when scheduled.
        let (mut params, mut params_robust) = (self.params, self.params_robust);
        if g.design.schedule_speed {
            let u_s = if mo.u > g.design.u_floor {
                mo.u
            } else {
                g.design.u_floor
            };
            params.u0 = u_s;
            params_robust.u0 = u_s;
        }
        let u0 = params.u0;
        // Fin lift, the dive rate and the stall all go with the speed through water; the depth
        // kinematics (u₀ above) with the ground surge.
        let u_r = if g.design.schedule_on_ground_speed {
            mo.u
        } else {
            m.u_r
        };
        let sched = SpeedSchedule::new(
            &g,
            &self.pitch_top,
            (!first).then_some((st.u_prev, st.u_dot, st.u_cruise)),
            u_r,
            dt,
        );
        let up = Update {
            g: &g,
            st,
            first,
            dt,
            mo,
        };
        let pre = up.reference(&r.z_d, &sched);
        let hv = up.heave(u0);
        let xi = if g.command_filter.saturation_compensation {
            st.xi
        } else {
            [0.0; 3]
        };
        let s1 = up.step1((&params, &params_robust), &xi, &pre, &hv, sched.theta_lim);
        let s2 = up.step2(&xi, &s1, u0, sched.q_lim);
        // Ŵ⁺ of law (30), projected by `adapt`; past N it is never read.
        let mut w_next = [0.0; N_MAX];
        let basis = (&self.options.basis, &self.w0);
        let s3 = up.step3(basis, &self.paper, &xi, &s2, u_r, &mut w_next);
        let xi_next = up.compensators(&xi, u0, &s1, &s2, &s3);
        let ad = up.adapt(
            (&self.paper, &params),
            &mut w_next,
            &s1,
            hv.phi_dz,
            &s3,
            u_r,
        );
        let out = Results {
            sched,
            pre,
            hv,
            xi,
            s1,
            s2,
            s3,
            xi_next,
            ad,
        };
        let diagnostics = out.diagnostics(mo.z - r.z_d[0], st);
        if !out.all_finite(&diagnostics) {
            // Overflow inside the law (finite but extreme inputs): hold, commit nothing.
            return self.last.held(Health::HeldBadOutput);
        }
        out.commit(&mut self.state, &w_next, &mo, u_r);
        let ds = out.s3.delta_s;
        self.last = ControlOutput::depth(ds, r.n_d, diagnostics);
        self.last
    }

    fn last_output(&self) -> &ControlOutput<NnBacksteppingRobustDiagnostics> {
        &self.last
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
            c_hat_z: g.adaptation.c_z0,
            c_hat_b: g.adaptation.c_b0,
            c_hat_q: g.adaptation.c_q0,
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
