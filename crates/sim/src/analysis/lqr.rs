//! The design of the `lqr` controller: at each design speed, the trim, the pitch/heave/depth
//! model [w, q, z, θ] linearised there and augmented with the depth-error integral ξ, discretised
//! by zero-order hold at the controller period, and the discrete-time algebraic Riccati
//! equation solved by the structure-preserving doubling algorithm.

use super::linearize;
use super::trim::{self, TrimSpec};
use crate::vehicle::VehicleModel;
use auvdive_core::controllers::{AntiWindup, LQR_MAX_SPEEDS, LqrGains, LqrPoint};
use auvdive_core::nalgebra::{DMatrix, DVector};
use auvdive_core::vehicles::RigidBodyModel;
use serde::{Deserialize, Serialize};

/// The `lqr` controller's `gains` table in a scenario file: the design weights and limits.
/// Q = diag(q_w, q_q, q_z, q_theta, q_xi) on [w, q, z − z_d, θ, ξ], R = r_delta_s; the defaults
/// follow Bryson's rule (1/max²) with w 0.2 m/s, q 0.1 rad/s, z 0.1 m, θ 0.3 rad, ξ 3.2 m·s and
/// δs 0.35 rad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LqrDesign {
    /// Weight on w [s²/m²]. Default 25.
    pub q_w: f64,
    /// Weight on q [s²/rad²]. Default 100.
    pub q_q: f64,
    /// Weight on the depth error [1/m²]. Default 100.
    pub q_z: f64,
    /// Weight on θ [1/rad²]. Default 11.1.
    pub q_theta: f64,
    /// Weight on ξ = ∫(z − z_d)dt [1/(m·s)²]. Default 0.1.
    pub q_xi: f64,
    /// Weight on δs [1/rad²]. Default 8.2.
    pub r_delta_s: f64,
    /// Design speeds through water [m/s], strictly increasing, at most 16. Default 0.8, 1.0,
    /// …, 2.2. Speeds without a trim (e.g. beyond the propeller) are left out of the
    /// schedule; at least one must trim.
    pub speeds: Vec<f64>,
    /// Stern-plane limit \[rad\]. Default: the vehicle's (45° if unlimited).
    pub fin_limit: Option<f64>,
    /// Pitch excursion from trim that a clamped depth error may command in a steady dive
    /// \[rad\]; sets e_max at each speed. Default 0.35.
    pub pitch_max: f64,
    /// |ξ| limit [m·s]. Default 30.
    pub integral_limit: f64,
    /// `{ kind = "conditional" }` (default) or `{ kind = "back-calculation",
    /// tracking_time = T }` \[s\].
    pub anti_windup: AntiWindup,
}

impl Default for LqrDesign {
    fn default() -> Self {
        Self {
            q_w: 25.0,
            q_q: 100.0,
            q_z: 100.0,
            q_theta: 1.0 / (0.3 * 0.3),
            q_xi: 0.1,
            r_delta_s: 1.0 / (0.35 * 0.35),
            speeds: (0..8).map(|i| 0.8 + 0.2 * f64::from(i)).collect(),
            fin_limit: None,
            pitch_max: 0.35,
            integral_limit: 30.0,
            anti_windup: AntiWindup::Conditional,
        }
    }
}

/// A design that could not be made: the `gains` key and value at fault, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignError {
    /// The key under `controller.gains`.
    pub key: String,
    /// The value.
    pub value: f64,
    /// Why.
    pub message: String,
}

fn err(key: &str, value: f64, message: impl Into<String>) -> DesignError {
    DesignError {
        key: key.into(),
        value,
        message: message.into(),
    }
}

/// Φ = e^{A·T}, Γ = ∫₀ᵀ e^{A·s}ds·B: the exact zero-order-hold discretisation.
pub fn zoh(a: &DMatrix<f64>, b: &DMatrix<f64>, ts: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * ts));
    big.view_mut((0, n), (n, m)).copy_from(&(b * ts));
    let e = big.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// The stabilising solution P of the discrete-time algebraic Riccati equation
/// P = Q + ΦᵀPΦ − ΦᵀPΓ(R + ΓᵀPΓ)⁻¹ΓᵀPΦ by structure-preserving doubling (quadratic
/// convergence), or `None` when it does not converge (not stabilisable/detectable).
pub fn dare(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = phi.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let r_inv = r.clone().try_inverse()?;
    let mut a = phi.clone();
    let mut g = gamma * r_inv * gamma.transpose();
    let mut h = q.clone();
    for _ in 0..100 {
        let w_inv = (&id + &g * &h).try_inverse()?;
        let a_next = &a * &w_inv * &a;
        let g_next = &g + &a * &w_inv * &g * a.transpose();
        let h_next = &h + a.transpose() * &h * &w_inv * &a;
        let change = (&h_next - &h).amax();
        a = a_next;
        g = (&g_next + g_next.transpose()) * 0.5;
        h = (&h_next + h_next.transpose()) * 0.5;
        if !h.iter().all(|v| v.is_finite()) {
            return None;
        }
        if change <= 1e-13 * h.amax() {
            return (dare_residual(phi, gamma, q, r, &h) <= 1e-9 * h.amax()).then_some(h);
        }
    }
    None
}

/// K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ.
pub fn gain(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let s = r + gamma.transpose() * p * gamma;
    Some(s.try_inverse()? * gamma.transpose() * p * phi)
}

/// max|P − (Q + ΦᵀPΦ − ΦᵀPΓ(R + ΓᵀPΓ)⁻¹ΓᵀPΦ)|.
pub fn dare_residual(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let Some(k) = gain(phi, gamma, r, p) else {
        return f64::INFINITY;
    };
    let rhs = q + phi.transpose() * p * phi - phi.transpose() * p * gamma * k;
    (p - rhs).amax()
}

/// One speed's design and what it was designed from (for tests and docs).
#[derive(Debug, Clone)]
pub struct SpeedDesign {
    /// The schedule row.
    pub point: LqrPoint,
    /// Continuous [w, q, z, θ, ξ] model: A.
    pub a: DMatrix<f64>,
    /// … and B.
    pub b: DMatrix<f64>,
    /// ZOH Φ at the controller period.
    pub phi: DMatrix<f64>,
    /// ZOH Γ.
    pub gamma: DMatrix<f64>,
    /// The Riccati solution.
    pub p: DMatrix<f64>,
    /// Discrete closed-loop eigenvalue magnitudes |eig(Φ − ΓK)|.
    pub closed_loop: Vec<f64>,
}

/// Design at one speed U [m/s] (see the module doc).
pub fn design_at(
    vehicle: &VehicleModel,
    buoyancy_delta: f64,
    ts: f64,
    d: &LqrDesign,
    speed: f64,
) -> Result<SpeedDesign, DesignError> {
    let spec = |w: f64| TrimSpec {
        speed,
        dive_rate: w,
        buoyancy_delta,
    };
    let no_trim = |e: trim::NoTrim| err("speeds", speed, format!("has no trim: {}", e.describe()));
    let level = trim::solve(vehicle, &spec(0.0)).map_err(no_trim)?;
    let dw = 0.02 * speed;
    let down = trim::solve(vehicle, &spec(dw)).map_err(no_trim)?;
    let up = trim::solve(vehicle, &spec(-dw)).map_err(no_trim)?;
    let lon = linearize::full(vehicle, &level).longitudinal();
    if !lon.a.iter().chain(lon.b.iter()).all(|v| v.is_finite()) {
        return Err(err("speeds", speed, "the linear model is not finite here"));
    }
    // The longitudinal model (w, q, z, θ) with the depth error's integral ξ̇ = z − z_d.
    let mut a = DMatrix::zeros(5, 5);
    a.view_mut((0, 0), (4, 4)).copy_from(&lon.a);
    a[(4, 2)] = 1.0;
    let mut b = DMatrix::zeros(5, 1);
    b.view_mut((0, 0), (4, 1)).copy_from(&lon.b);
    let (phi, gamma) = zoh(&a, &b, ts);
    let Regulator { k, p, closed_loop } = regulator(&phi, &gamma, d, speed)?;
    let kk = [k[(0, 0)], k[(0, 1)], k[(0, 2)], k[(0, 3)], k[(0, 4)]];
    let s_theta = (down.theta - up.theta) / (2.0 * dw);
    let s_w = (down.w - up.w) / (2.0 * dw);
    let s_delta = (down.delta_s - up.delta_s) / (2.0 * dw);
    // A depth error e held at its clamp flies a steady dive W with δs following the law
    // (q = 0, the integral held): s_δ·W = −(K_w·s_w + K_θ·s_θ)·W − K_z·e.
    let denominator = s_delta + kk[0] * s_w + kk[3] * s_theta;
    let pitch_per_error = (s_theta * kk[2] / denominator).abs();
    let depth_error_max = if pitch_per_error.is_finite() && pitch_per_error > 1e-9 {
        d.pitch_max / pitch_per_error
    } else {
        1e3
    };
    Ok(SpeedDesign {
        point: LqrPoint {
            speed,
            k: kk,
            theta_trim: level.theta,
            w_trim: level.w,
            delta_s_trim: level.delta_s,
            theta_per_dive_rate: s_theta,
            w_per_dive_rate: s_w,
            delta_s_per_dive_rate: s_delta,
            depth_error_max,
        },
        a,
        b,
        phi,
        gamma,
        p,
        closed_loop,
    })
}

impl LqrDesign {
    /// Every weight and limit in range; the error names the key.
    pub fn validate(&self) -> Result<(), DesignError> {
        for (key, v) in [
            ("q_w", self.q_w),
            ("q_q", self.q_q),
            ("q_z", self.q_z),
            ("q_theta", self.q_theta),
            ("q_xi", self.q_xi),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(err(key, v, "must be finite and >= 0"));
            }
        }
        for (key, v) in [
            ("q_z", self.q_z),
            ("q_xi", self.q_xi),
            ("r_delta_s", self.r_delta_s),
            ("pitch_max", self.pitch_max),
            ("integral_limit", self.integral_limit),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(key, v, "must be finite and > 0"));
            }
        }
        if self.speeds.is_empty() || self.speeds.len() > LQR_MAX_SPEEDS {
            return Err(err(
                "speeds",
                self.speeds.len() as f64,
                format!("must list 1 to {LQR_MAX_SPEEDS} speeds"),
            ));
        }
        let mut last = 0.0;
        for (i, &u) in self.speeds.iter().enumerate() {
            if !(u.is_finite() && u > last && u <= 10.0) {
                return Err(err(
                    &format!("speeds.{i}"),
                    u,
                    "must be in (0, 10] m/s and strictly increasing",
                ));
            }
            last = u;
        }
        if let Some(l) = self.fin_limit
            && !(l.is_finite() && l > 0.0)
        {
            return Err(err("fin_limit", l, "must be finite and > 0 [rad]"));
        }
        if let AntiWindup::BackCalculation { tracking_time } = self.anti_windup
            && !(tracking_time.is_finite() && tracking_time > 0.0)
        {
            return Err(err(
                "anti_windup.tracking_time",
                tracking_time,
                "must be finite and > 0 [s]",
            ));
        }
        Ok(())
    }
}

/// The discrete LQR of one speed.
struct Regulator {
    /// The gain K (1 × 5).
    k: DMatrix<f64>,
    /// The Riccati solution P.
    p: DMatrix<f64>,
    /// |eigenvalues| of Φ − ΓK, each below 1.
    closed_loop: Vec<f64>,
}

/// The LQR of (Φ, Γ) with the design's weights, checked finite and stable at `speed`.
fn regulator(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    d: &LqrDesign,
    speed: f64,
) -> Result<Regulator, DesignError> {
    let q = DMatrix::from_diagonal(&DVector::from_vec(vec![
        d.q_w, d.q_q, d.q_z, d.q_theta, d.q_xi,
    ]));
    let r = DMatrix::from_element(1, 1, d.r_delta_s);
    let p = dare(phi, gamma, &q, &r).ok_or_else(|| {
        err(
            "speeds",
            speed,
            "the Riccati equation has no stabilising solution here (no fin authority?)",
        )
    })?;
    let k = gain(phi, gamma, &r, &p)
        .ok_or_else(|| err("r_delta_s", d.r_delta_s, "makes R + ΓᵀPΓ singular"))?;
    if !k.iter().all(|v| v.is_finite()) {
        return Err(err("speeds", speed, "the gains are not finite here"));
    }
    let closed_loop: Vec<f64> = (phi - gamma * &k)
        .complex_eigenvalues()
        .iter()
        .map(|c| c.norm())
        .collect();
    if !closed_loop.iter().all(|m| *m < 1.0) {
        return Err(err("speeds", speed, "the designed loop is not stable"));
    }
    Ok(Regulator { k, p, closed_loop })
}

/// The `lqr` gains for `vehicle` (its 6-DOF model with `buoyancy_delta` added, 0 for the
/// nominal vehicle) at controller period `ts` \[s\].
pub fn design(
    vehicle: &VehicleModel,
    buoyancy_delta: f64,
    ts: f64,
    d: &LqrDesign,
) -> Result<LqrGains, DesignError> {
    d.validate()?;
    let vehicle_limit = RigidBodyModel::actuators(vehicle).stern_plane.limit;
    let fin_limit = match d.fin_limit {
        Some(l) => l,
        None if vehicle_limit.is_finite() => vehicle_limit,
        None => core::f64::consts::FRAC_PI_4,
    };
    let mut points = Vec::with_capacity(d.speeds.len());
    let mut first_error = None;
    for &u in &d.speeds {
        match design_at(vehicle, buoyancy_delta, ts, d, u) {
            Ok(s) => points.push(s.point),
            // A speed the vehicle cannot fly steadily is no design point.
            Err(e) if e.message.starts_with("has no trim") => {
                first_error.get_or_insert(e);
            }
            Err(e) => return Err(e),
        }
    }
    if points.is_empty()
        && let Some(e) = first_error
    {
        return Err(e);
    }
    LqrGains::from_points(&points, fin_limit, d.integral_limit, d.anti_windup)
        .map_err(|e| err(e.name, e.value, e.requirement))
}
