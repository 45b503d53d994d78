//! The peer-compatible path: the peer's current, its ν̇ and its forward Euler step at the
//! peer's order of operations (reproduces PythonVehicleSimulator to round-off).

use super::*;

impl Fossen {
    /// The peer's current in body axes at heading ψ: ν_c = [V_c·cos(β_c − ψ), V_c·sin(β_c − ψ),
    /// 0, 0, 0, 0] and its rate Dν_c = [r·v_c, −r·u_c, 0, 0, 0, 0] (PVS `dynamics`).
    pub fn peer_current(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        current: &FossenCurrent,
    ) -> (Vector6<f64>, Vector6<f64>) {
        let beta = current.direction - eta[5];
        let (u_c, v_c) = still_water_current(current.speed, beta).unwrap_or_else(|| {
            (
                current.speed * libm::cos(beta),
                current.speed * libm::sin(beta),
            )
        });
        (
            Vector6::new(u_c, v_c, 0.0, 0.0, 0.0, 0.0),
            Vector6::new(nu[5] * v_c, -nu[5] * u_c, 0.0, 0.0, 0.0, 0.0),
        )
    }

    /// The peer's continuous ν̇ [m/s², rad/s²] at (η, ν) with actuator state `u_actual`
    /// `[δr, δs, n]` (saturated here first, as PVS does) in a current `current`:
    /// ν̇ = Dν_c + M⁻¹·f(η, ν − ν_c, δ_sat) with the propeller's advance speed from the speed
    /// over ground U = |ν[0..3]|.
    pub fn peer_nu_dot(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        u_actual: &[f64; 3],
        current: &FossenCurrent,
    ) -> Vector6<f64> {
        let sat = self.saturate(u_actual);
        self.peer_nu_dot_at(&EulerTrig::of(eta), eta, nu, sat, current)
    }

    /// [`Self::peer_nu_dot`] with the attitude's trigonometry already computed and the
    /// actuator state `sat` already saturated.
    fn peer_nu_dot_at(
        &self,
        attitude: &EulerTrig,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        sat: [f64; 3],
        current: &FossenCurrent,
    ) -> Vector6<f64> {
        let (nu_c, dnu_c) = self.peer_current(eta, nu, current);
        let nu_r = nu - nu_c;
        let speed = libm::sqrt(sq(nu[0]) + sq(nu[1]) + sq(nu[2]));
        let f = self.force(attitude, &nu_r, sat, speed);
        // M⁻¹ by reference: a copy of the 6×6 matrix was half the product's instructions.
        let m_inv = &self.m_inv;
        dnu_c + m_inv * f
    }

    /// One step of PVS `remus100.dynamics(eta, nu, u_actual, u_control, h)`:
    /// 1. the actual actuator state `[δr, δs, n]` is saturated at the limits;
    /// 2. ν̇ from the saturated state ([`Self::peer_nu_dot`]);
    /// 3. forward Euler: ν ← ν + h·ν̇; δ ← δ_sat + h·(δ_c − δ_sat)/T_δ; n ← n_sat + h·(n_c − n_sat)/T_n.
    ///
    /// 4. the peer's main loop then moves η with the updated ν ([`peer_attitude_euler`]).
    ///
    /// Returns (η_{k+1}, ν_{k+1}, u_actual_{k+1}); the returned actuator state is not
    /// re-saturated. `u_control` is `[δr_c, δs_c, n_c]` (rad, rad, rpm). Steps 2 and 4 share
    /// the trigonometry of η_k.
    pub fn peer_step(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        u_actual: &[f64; 3],
        u_control: &[f64; 3],
        current: &FossenCurrent,
        h: f64,
    ) -> (Vector6<f64>, Vector6<f64>, [f64; 3]) {
        let p = &self.params;
        let attitude = EulerTrig::of(eta);
        let sat = self.saturate(u_actual);
        // The peer's ν̇ saturates the saturated state once more; see `saturation_is_idempotent`.
        let sat_again = if self.saturation_is_idempotent() {
            sat
        } else {
            self.saturate(&sat)
        };
        let nu_dot = self.peer_nu_dot_at(&attitude, eta, nu, sat_again, current);
        let nu_next = nu + nu_dot * h;
        let eta_next = peer_attitude_euler(&attitude, eta, &nu_next, h);
        let dr_dot = (u_control[0] - sat[0]) / p.fin_time_constant;
        let ds_dot = (u_control[1] - sat[1]) / p.fin_time_constant;
        let n_dot = (u_control[2] - sat[2]) / p.propeller_time_constant;
        (
            eta_next,
            nu_next,
            [sat[0] + h * dr_dot, sat[1] + h * ds_dot, sat[2] + h * n_dot],
        )
    }
}

/// PVS `gnc.attitudeEuler(eta, nu, h)`: η_{k+1} = η_k + h·J(η_k)·ν with J = blockdiag(R_zyx,
/// T_zyx). Called with the already-updated ν_{k+1}, this makes the peer's kinematics
/// semi-implicit (symplectic) Euler. `attitude` is the trigonometry of η_k.
pub fn peer_attitude_euler(
    attitude: &EulerTrig,
    eta: &Vector6<f64>,
    nu: &Vector6<f64>,
    h: f64,
) -> Vector6<f64> {
    let d = eta_dot_with(attitude, nu);
    let mut next = *eta;
    for i in 0..6 {
        next[i] = eta[i] + h * d[i];
    }
    next
}

/// V_c·cos β and V_c·sin β for a current of speed V_c = ±0 (the still water of most runs)
/// without the two calls, bit for bit: for finite β with |β| ≤ 1.5 or 1.65 ≤ |β| ≤ 3, cos β
/// is a nonzero number of known sign (positive, negative) and sin β has the sign of β (it
/// is β itself at ±0 and tiny β), so the products are the zeros V_c·(±1) and V_c·β. `None`
/// otherwise (any other speed, β near ±π/2 or ±π, or not finite).
#[inline]
pub(super) fn still_water_current(speed: f64, beta: f64) -> Option<(f64, f64)> {
    if speed != 0.0 {
        return None;
    }
    let b = libm::fabs(beta);
    if b <= 1.5 {
        Some((speed, speed * beta))
    } else if (1.65..=3.0).contains(&b) {
        Some((-speed, speed * beta))
    } else {
        None
    }
}
