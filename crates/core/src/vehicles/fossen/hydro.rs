//! The peer's force models: propeller, hull lift and drag, strip-theory cross-flow drag,
//! restoring forces, the total generalized force and the added-mass Coriolis term.

use super::*;

/// The digitized Hoerner curve of the 2-D cross-flow drag coefficient C_D versus B/(2T), as
/// tabulated in PVS `gnc.Hoerner` (S. F. Hoerner, *Fluid-Dynamic Drag*, 1965).
const HOERNER_B_2T: [f64; 20] = [
    0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336, 0.9880, 1.3081,
    1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
];
/// C_D values of [`HOERNER_B_2T`] (PVS `gnc.Hoerner`, `DATA2`).
const HOERNER_CD: [f64; 20] = [
    1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796, 0.8284, 0.7599,
    0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
];

/// 2-D cross-flow drag coefficient of a section of beam `b` and draft `t` from the Hoerner
/// curve, by linear interpolation with constant extrapolation (numpy `interp`, as PVS).
pub fn hoerner(b: f64, t: f64) -> f64 {
    let x = b / (2.0 * t);
    let (xp, fp) = (&HOERNER_B_2T, &HOERNER_CD);
    if !x.is_finite() {
        return f64::NAN;
    }
    if x <= xp[0] {
        return fp[0];
    }
    if x >= xp[xp.len() - 1] {
        return fp[fp.len() - 1];
    }
    let mut j = 0;
    while xp[j + 1] <= x {
        j += 1;
    }
    if xp[j] == x {
        return fp[j];
    }
    // numpy: slope·(x − x_j) + y_j with slope = (y_{j+1} − y_j)/(x_{j+1} − x_j).
    let slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    slope * (x - xp[j]) + fp[j]
}

/// The parameter-only factors of the force laws, evaluated once when the model is built: each
/// is the start of the peer's left-to-right product or a quotient it forms from parameters
/// alone, so the per-step products keep the peer's bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ForceFactors {
    /// ρ·D_prop⁴ and ρ·D_prop⁵ of the propeller law [kg/m, kg] (the peer's `rho * D_prop**4`
    /// evaluated once: a `pow` per step was a fifth of the step's cost).
    pub(super) rho_d4: f64,
    pub(super) rho_d5: f64,
    /// (K_Tmax − K_T0)/J_max and (K_Qmax − K_Q0)/J_max of the propeller law [-].
    kt_slope: f64,
    kq_slope: f64,
    /// Lift slope CL_α = π·AR/(1 + √(1 + (AR/2)²)) with AR = D²/S [1/rad].
    cl_alpha: f64,
    /// π·e·AR of the induced drag CL²/(π·e·AR) [-].
    induced_drag_divisor: f64,
    /// ½ρ and −½ρ [kg/m³].
    half_rho: f64,
    minus_half_rho: f64,
    /// 1 − t of the thrust deduction [-].
    one_minus_t: f64,
    /// W − B \[N\] of the restoring forces.
    w_minus_b: f64,
    /// r_g,i·W − r_b,i·B [N·m] of the restoring moments.
    moment_arms: [f64; 3],
    /// The cross-flow integral's n + 1 points, the first x = −L/2 \[m\] and the strip width
    /// dx = L/n \[m\].
    strip_points: u32,
    x_first_strip: f64,
    strip_width: f64,
    /// ½ρ·T·C_D of the cross-flow terms with T = D and the Hoerner C_D \[kg/m²\].
    half_rho_t_cd: f64,
}

impl ForceFactors {
    /// The factors of `p` with the hull's lift area `s_lift`, its weight (= buoyancy) `weight`
    /// and its 2-D cross-flow drag coefficient `cd_2d`.
    pub(super) fn of(p: &FossenParams, s_lift: f64, weight: f64, cd_2d: f64) -> Self {
        let ar = sq(p.diameter) / s_lift;
        let (w, b) = (weight, weight);
        let (rg, rb) = (p.r_bg, p.r_bb);
        Self {
            rho_d4: p.rho * libm::pow(p.propeller_diameter, 4.0),
            rho_d5: p.rho * libm::pow(p.propeller_diameter, 5.0),
            kt_slope: (p.kt_max - p.kt_0) / p.ja_max,
            kq_slope: (p.kq_max - p.kq_0) / p.ja_max,
            cl_alpha: core::f64::consts::PI * ar / (1.0 + libm::sqrt(1.0 + sq(ar / 2.0))),
            induced_drag_divisor: core::f64::consts::PI * p.oswald_efficiency * ar,
            half_rho: 1.0 / 2.0 * p.rho,
            minus_half_rho: -0.5 * p.rho,
            one_minus_t: 1.0 - p.thrust_deduction,
            w_minus_b: w - b,
            moment_arms: [
                rg[0] * w - rb[0] * b,
                rg[1] * w - rb[1] * b,
                rg[2] * w - rb[2] * b,
            ],
            // `crossflow_strips` is validated in [1, 1000].
            strip_points: p.crossflow_strips + 1,
            x_first_strip: -p.length / 2.0,
            strip_width: p.length / f64::from(p.crossflow_strips),
            half_rho_t_cd: 0.5 * p.rho * p.diameter * cd_2d,
        }
    }
}

impl Fossen {
    /// Propeller force X_prop \[N\] and torque K_prop [N·m] (before the thrust deduction and the
    /// torque divisor) at propeller speed `n` \[rpm\] and advance speed V_a [m/s] (PVS `dynamics`):
    /// for n > 0, X = ρD⁴(K_T0·|n|n + (K_Tmax − K_T0)/J_max·(V_a/D)·|n|) with n in rps, and K
    /// alike with ρD⁵ and K_Q; else (reverse, braking) X = ρD⁴K_T0·|n|n and K = ρD⁵K_Q0·|n|n.
    pub fn propeller(&self, n: f64, v_a: f64) -> (f64, f64) {
        let p = &self.params;
        let c = &self.factors;
        let d = p.propeller_diameter;
        let n_rps = n / 60.0;
        let an = libm::fabs(n_rps);
        if n_rps > 0.0 {
            let x = c.rho_d4 * (p.kt_0 * an * n_rps + c.kt_slope * (v_a / d) * an);
            let k = c.rho_d5 * (p.kq_0 * an * n_rps + c.kq_slope * (v_a / d) * an);
            (x, k)
        } else {
            (
                c.rho_d4 * p.kt_0 * an * n_rps,
                c.rho_d5 * p.kq_0 * an * n_rps,
            )
        }
    }

    /// Hull lift and drag (PVS `gnc.forceLiftDrag(D, S, CD_0, α, U_r)`, after Beard & McLain
    /// 2012): AR = b²/S, CL_α = π·AR/(1 + √(1 + (AR/2)²)), CL = CL_α·α,
    /// CD = CD_0 + CL²/(π·e·AR), forces ½ρU_r²·S·(CD, CL) rotated from flow to body axes by α.
    pub fn lift_drag(&self, alpha: f64, u_r: f64) -> Vector6<f64> {
        let c = &self.factors;
        let s = self.s_lift;
        let cl_lin = c.cl_alpha * alpha;
        let cd = self.cd_0 + sq(cl_lin) / c.induced_drag_divisor;
        let (sa, ca) = libm::sincos(alpha);
        let sigma = self.params.lift_stall_blend;
        let cl = if sigma == 0.0 && cl_lin != 0.0 {
            // σ = ±0: (1 − σ)·CL_lin is CL_lin and the stall term σ·2·sign(α)·sin²α·cosα is
            // ±0 (α from atan2 is finite or NaN, and NaN α makes CL_lin NaN), which leaves a
            // nonzero CL_lin as it is.
            cl_lin
        } else {
            (1.0 - sigma) * cl_lin + sigma * 2.0 * sign(alpha) * sq(sa) * ca
        };
        let f_drag = c.half_rho * sq(u_r) * s * cd;
        let f_lift = c.half_rho * sq(u_r) * s * cl;
        Vector6::new(
            ca * (-f_drag) - sa * (-f_lift),
            0.0,
            sa * (-f_drag) + ca * (-f_lift),
            0.0,
            0.0,
            0.0,
        )
    }

    /// Strip-theory cross-flow drag in sway and yaw (PVS `gnc.crossFlowDrag(L, D, D, ν_r)`):
    /// Y = −Σ ½ρ·T·C_D·|v_r + x·r|(v_r + x·r)·dx and N = −Σ ½ρ·T·C_D·x·|…|(…)·dx over the
    /// n + 1 points x = −L/2, −L/2 + dx, …, +L/2 with dx = L/n and T = D.
    pub fn cross_flow(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let c = &self.factors;
        let (k, dx) = (c.half_rho_t_cd, c.strip_width);
        let (v_r, r) = (nu_r[1], nu_r[5]);
        let mut yh = 0.0;
        let mut nh = 0.0;
        let mut x_l = c.x_first_strip;
        for _ in 0..c.strip_points {
            let vx = v_r + x_l * r;
            let ucf = libm::fabs(vx) * vx;
            yh -= k * ucf * dx;
            nh -= k * x_l * ucf * dx;
            x_l += dx;
        }
        Vector6::new(0.0, yh, 0.0, 0.0, 0.0, nh)
    }

    /// Restoring forces g(η) about the CO (PVS `gnc.gvect(W, B, θ, φ, r_bg, r_bb)`, Fossen
    /// 2021 eq. 4.6); enters as −g(η).
    pub fn restoring(&self, attitude: &EulerTrig) -> Vector6<f64> {
        let (w_b, m) = (self.factors.w_minus_b, self.factors.moment_arms);
        let (sth, cth) = (attitude.sth, attitude.cth);
        let (sphi, cphi) = (attitude.sphi, attitude.cphi);
        Vector6::new(
            w_b * sth,
            -w_b * cth * sphi,
            -w_b * cth * cphi,
            -m[1] * cth * cphi + m[2] * cth * sphi,
            m[2] * sth + m[0] * cth * cphi,
            -m[0] * cth * sphi - m[1] * sth,
        )
    }

    /// f = τ + τ_liftdrag + τ_crossflow − (C + D)·ν_r − g(η) for *already saturated* actuator
    /// positions `[δr, δs, n]`, with propeller advance speed V_a = (1 − w)·`speed` [m/s].
    /// Summation order as in PVS `dynamics`.
    pub(super) fn force(
        &self,
        attitude: &EulerTrig,
        nu_r: &Vector6<f64>,
        sat: [f64; 3],
        speed: f64,
    ) -> Vector6<f64> {
        let p = &self.params;
        let [delta_r, delta_s, n] = sat;
        let alpha = libm::atan2(nu_r[2], nu_r[0]);
        let u_r = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]) + sq(nu_r[2]));

        // The library calls first: what is computed before a call and used after it would
        // wait on the stack (the terms are independent, so their order changes no bit).
        let fade = libm::exp(-p.damping_fade_rate * u_r);
        let tau_liftdrag = self.lift_drag(alpha, u_r);

        let (x_prop, k_prop) = self.propeller(n, p.advance_speed_factor * speed);

        let coriolis =
            coriolis_force(&self.m_rb_sym, nu_r) + self.added_mass_coriolis_without_munk(nu_r);

        // Linear damping; surge and sway fade out with exp(−k·U_r).
        let mut damping = Vector6::from_fn(|i, _| self.d_lin[i] * nu_r[i]);
        damping[0] *= fade;
        damping[1] *= fade;

        let tau_crossflow = self.cross_flow(nu_r);
        let g = self.restoring(attitude);

        // Fins: ½ρU²·A·C_L·δ at x = −L/2, with the horizontal (rudder) and vertical (stern
        // plane) relative speeds; drag −½ρU²·A·C_L·δ².
        let u_rh = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]));
        let u_rv = libm::sqrt(sq(nu_r[0]) + sq(nu_r[2]));
        let c = &self.factors;
        let x_r = c.minus_half_rho * sq(u_rh) * p.rudder_area * p.cl_rudder * sq(delta_r);
        let x_s = c.minus_half_rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * sq(delta_s);
        let y_r = c.minus_half_rho * sq(u_rh) * p.rudder_area * p.cl_rudder * delta_r;
        let z_s = c.minus_half_rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * delta_s;

        let tau = Vector6::new(
            c.one_minus_t * x_prop + x_r + x_s,
            y_r,
            z_s,
            k_prop / p.roll_torque_divisor,
            -p.x_stern_plane * z_s,
            p.x_rudder * y_r,
        );
        tau + tau_liftdrag + tau_crossflow - (coriolis + damping) - g
    }

    /// C_A(ν_r)ν_r of the diagonal M_A with the Munk cross terms of C_A in (5,1), (1,5), (5,3),
    /// (3,5), (6,1), (1,6), (6,2), (2,6) (1-based) zeroed, as PVS does, written out: with
    /// a₁ = M_A,11·v₁ and a₂ = M_A,22·v₂ the remaining entries of
    /// C_A = [0, −S(a₁); −S(a₁), −S(a₂)] give
    /// [0, −a₁z·p, a₁y·p, a₁z·v − a₁y·w + a₂z·q − a₂y·r, −a₂z·p + a₂x·r, a₂y·p − a₂x·q].
    pub fn added_mass_coriolis_without_munk(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let a = self.m_a_diag.component_mul(nu_r);
        let (a1y, a1z) = (a[1], a[2]);
        let (a2x, a2y, a2z) = (a[3], a[4], a[5]);
        let (v, w, p, q, r) = (nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
        Vector6::new(
            0.0,
            -a1z * p,
            a1y * p,
            a1z * v - a1y * w + a2z * q - a2y * r,
            -a2z * p + a2x * r,
            a2y * p - a2x * q,
        )
    }
}
