//! The peer step as first written, term for term in the peer's order: the reference that
//! [`Fossen::peer_step`]'s hoisted constants and shortcuts must match bit for bit (every NaN
//! counted as one), over fixed pseudo-random states with exact ±0, huge, overflowing and
//! non-finite entries.

use super::*;

/// PVS `remus100.dynamics` + `gnc.attitudeEuler` as first written (see [`Fossen::peer_step`]).
pub(super) fn peer_step(
    v: &Fossen,
    eta: &Vector6<f64>,
    nu: &Vector6<f64>,
    u_actual: &[f64; 3],
    u_control: &[f64; 3],
    current: &FossenCurrent,
    h: f64,
) -> (Vector6<f64>, Vector6<f64>, [f64; 3]) {
    let p = &v.params;
    let attitude = EulerTrig::of(eta);
    let sat = v.saturate(u_actual);
    let sat_again = v.saturate(&sat);
    let u_c = current.speed * libm::cos(current.direction - eta[5]);
    let v_c = current.speed * libm::sin(current.direction - eta[5]);
    let nu_c = Vector6::new(u_c, v_c, 0.0, 0.0, 0.0, 0.0);
    let dnu_c = Vector6::new(nu[5] * v_c, -nu[5] * u_c, 0.0, 0.0, 0.0, 0.0);
    let nu_r = nu - nu_c;
    let speed = libm::sqrt(sq(nu[0]) + sq(nu[1]) + sq(nu[2]));
    let nu_dot = dnu_c + v.m_inv * force(v, &attitude, &nu_r, sat_again, speed);
    let nu_next = nu + nu_dot * h;
    let d = eta_dot_with(&attitude, &nu_next);
    let mut eta_next = *eta;
    for i in 0..6 {
        eta_next[i] = eta[i] + h * d[i];
    }
    let dr_dot = (u_control[0] - sat[0]) / p.fin_time_constant;
    let ds_dot = (u_control[1] - sat[1]) / p.fin_time_constant;
    let n_dot = (u_control[2] - sat[2]) / p.propeller_time_constant;
    (
        eta_next,
        nu_next,
        [sat[0] + h * dr_dot, sat[1] + h * ds_dot, sat[2] + h * n_dot],
    )
}

/// f = τ + τ_liftdrag + τ_crossflow − (C + D)·ν_r − g(η), as first written.
fn force(
    v: &Fossen,
    attitude: &EulerTrig,
    nu_r: &Vector6<f64>,
    sat: [f64; 3],
    speed: f64,
) -> Vector6<f64> {
    let p = &v.params;
    let [delta_r, delta_s, n] = sat;
    let alpha = libm::atan2(nu_r[2], nu_r[0]);
    let u_r = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]) + sq(nu_r[2]));

    // Propeller.
    let v_a = p.advance_speed_factor * speed;
    let d = p.propeller_diameter;
    let n_rps = n / 60.0;
    let an = libm::fabs(n_rps);
    let (x_prop, k_prop) = if n_rps > 0.0 {
        (
            v.factors.rho_d4
                * (p.kt_0 * an * n_rps + (p.kt_max - p.kt_0) / p.ja_max * (v_a / d) * an),
            v.factors.rho_d5
                * (p.kq_0 * an * n_rps + (p.kq_max - p.kq_0) / p.ja_max * (v_a / d) * an),
        )
    } else {
        (
            v.factors.rho_d4 * p.kt_0 * an * n_rps,
            v.factors.rho_d5 * p.kq_0 * an * n_rps,
        )
    };

    // C_RB(ν_r)ν_r + C_A(ν_r)ν_r without the Munk terms.
    let a = v.m_a_diag.component_mul(nu_r);
    let (a1y, a1z) = (a[1], a[2]);
    let (a2x, a2y, a2z) = (a[3], a[4], a[5]);
    let (vv, w, pp, q, r) = (nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]);
    let c_a = Vector6::new(
        0.0,
        -a1z * pp,
        a1y * pp,
        a1z * vv - a1y * w + a2z * q - a2y * r,
        -a2z * pp + a2x * r,
        a2y * pp - a2x * q,
    );
    let coriolis = coriolis_force(&v.m_rb_sym, nu_r) + c_a;

    let fade = libm::exp(-p.damping_fade_rate * u_r);
    let mut damping = Vector6::from_fn(|i, _| v.d_lin[i] * nu_r[i]);
    damping[0] *= fade;
    damping[1] *= fade;

    // Lift and drag.
    let b = p.diameter;
    let s = v.s_lift;
    let ar = sq(b) / s;
    let cl_alpha = core::f64::consts::PI * ar / (1.0 + libm::sqrt(1.0 + sq(ar / 2.0)));
    let cl_lin = cl_alpha * alpha;
    let cd = v.cd_0 + sq(cl_lin) / (core::f64::consts::PI * p.oswald_efficiency * ar);
    let sigma = p.lift_stall_blend;
    let (sa, ca) = libm::sincos(alpha);
    let cl = (1.0 - sigma) * cl_lin + sigma * 2.0 * sign(alpha) * sq(sa) * ca;
    let f_drag = 1.0 / 2.0 * p.rho * sq(u_r) * s * cd;
    let f_lift = 1.0 / 2.0 * p.rho * sq(u_r) * s * cl;
    let tau_liftdrag = Vector6::new(
        ca * (-f_drag) - sa * (-f_lift),
        0.0,
        sa * (-f_drag) + ca * (-f_lift),
        0.0,
        0.0,
        0.0,
    );

    // Cross-flow drag.
    let t = p.diameter;
    let cd_2d = hoerner(p.diameter, p.diameter);
    let strips = p.crossflow_strips;
    let dx = p.length / f64::from(strips);
    let (v_r, r) = (nu_r[1], nu_r[5]);
    let mut yh = 0.0;
    let mut nh = 0.0;
    let mut x_l = -p.length / 2.0;
    for _ in 0..=strips {
        let vx = v_r + x_l * r;
        let ucf = libm::fabs(vx) * vx;
        yh -= 0.5 * p.rho * t * cd_2d * ucf * dx;
        nh -= 0.5 * p.rho * t * cd_2d * x_l * ucf * dx;
        x_l += dx;
    }
    let tau_crossflow = Vector6::new(0.0, yh, 0.0, 0.0, 0.0, nh);

    // Restoring forces.
    let (w, b) = (v.weight, v.weight);
    let (sth, cth) = (attitude.sth, attitude.cth);
    let (sphi, cphi) = (attitude.sphi, attitude.cphi);
    let (rg, rb) = (p.r_bg, p.r_bb);
    let g = Vector6::new(
        (w - b) * sth,
        -(w - b) * cth * sphi,
        -(w - b) * cth * cphi,
        -(rg[1] * w - rb[1] * b) * cth * cphi + (rg[2] * w - rb[2] * b) * cth * sphi,
        (rg[2] * w - rb[2] * b) * sth + (rg[0] * w - rb[0] * b) * cth * cphi,
        -(rg[0] * w - rb[0] * b) * cth * sphi - (rg[1] * w - rb[1] * b) * sth,
    );

    // Fins.
    let u_rh = libm::sqrt(sq(nu_r[0]) + sq(nu_r[1]));
    let u_rv = libm::sqrt(sq(nu_r[0]) + sq(nu_r[2]));
    let x_r = -0.5 * p.rho * sq(u_rh) * p.rudder_area * p.cl_rudder * sq(delta_r);
    let x_s = -0.5 * p.rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * sq(delta_s);
    let y_r = -0.5 * p.rho * sq(u_rh) * p.rudder_area * p.cl_rudder * delta_r;
    let z_s = -0.5 * p.rho * sq(u_rv) * p.stern_plane_area * p.cl_stern_plane * delta_s;

    let tau = Vector6::new(
        (1.0 - p.thrust_deduction) * x_prop + x_r + x_s,
        y_r,
        z_s,
        k_prop / p.roll_torque_divisor,
        -p.x_stern_plane * z_s,
        p.x_rudder * y_r,
    );
    tau + tau_liftdrag + tau_crossflow - (coriolis + damping) - g
}

/// A fixed xorshift stream of values with exact ±0, tiny, huge, overflowing and non-finite
/// ones, and the moderate values of a dive.
fn values(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        let u = crate::math::xorshift(&mut state);
        match state % 200 {
            0..=14 => 0.0,
            15..=29 => -0.0,
            30 => 1e200 * (u - 0.5),
            31 => 1e-310 * (u - 0.5),
            32 => f64::NAN,
            33 => f64::INFINITY,
            34 => f64::NEG_INFINITY,
            35..=39 => 3000.0 * (u - 0.5),
            _ => (u - 0.5) * 4.0,
        }
    }
}

/// Like [`values`] but mostly ±0, as at rest, so that sums of zero terms and their signs are
/// exercised.
fn mostly_zeros(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    let mut other = values(seed ^ 0x5555);
    move || {
        crate::math::xorshift(&mut state);
        match state % 10 {
            0..=3 => 0.0,
            4..=7 => -0.0,
            _ => other(),
        }
    }
}

/// The bits of `x`, every NaN as one (which NaN an operation returns depends on the order the
/// compiler gives its operands).
fn bits(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// REMUS 100 and variants with other strips, a stall blend, an off-axis CG and CB, a
/// heavier-than-water hull and fin limits that underflow to 0 rad, so no shortcut leans
/// on the peer's numbers.
fn vehicles() -> [Fossen; 5] {
    let p = FossenParams::remus100();
    let mut few_strips = p;
    few_strips.crossflow_strips = 1;
    let mut odd = p;
    odd.crossflow_strips = 37;
    odd.lift_stall_blend = 0.3;
    odd.r_bg = [0.01, -0.003, 0.03];
    odd.r_bb = [-0.002, 0.001, 0.005];
    let mut heavy = p;
    heavy.gravity = 9.9;
    heavy.crossflow_strips = 1000;
    let mut no_fins = p;
    no_fins.rudder_limit_deg = 1e-323;
    no_fins.stern_plane_limit_deg = 1e-323;
    [p, few_strips, odd, heavy, no_fins].map(|p| Fossen::new(p).unwrap())
}

#[test]
fn still_water_current_is_the_peers_products() {
    let mut value = values(0x9e37_79b9_7f4a_7c15);
    let mut checked = 0;
    for i in 0..200_000 {
        let speed = if i % 2 == 0 { 0.0 } else { -0.0 };
        // Headings over every quadrant and at the edges of the shortcut's ranges.
        let beta = match i % 5 {
            0 => value(),
            1 => 8.0 * (value() - 0.5),
            2 => 1.5 * (1.0 - 1e-16 * value()) * libm::copysign(1.0, value()),
            3 => [1.5, 1.65, 3.0, -1.5, -1.65, -3.0, 1.6, 3.1][i % 8] + 1e-15 * value(),
            _ => 1e-300 * value(),
        };
        if let Some((u_c, v_c)) = super::peer::still_water_current(speed, beta) {
            checked += 1;
            let (cu, cv) = (speed * libm::cos(beta), speed * libm::sin(beta));
            assert_eq!(
                (u_c.to_bits(), v_c.to_bits()),
                (cu.to_bits(), cv.to_bits()),
                "V_c {speed:e}, β {beta:e}"
            );
        }
    }
    assert!(checked > 100_000, "{checked}");
}

#[test]
fn the_shortcuts_are_taken_where_they_apply() {
    let [remus, _, _, _, no_fins] = vehicles();
    assert!(remus.saturation_is_idempotent() && !no_fins.saturation_is_idempotent());
}

#[test]
fn peer_step_is_the_peer_step_as_first_written() {
    let mut random = values(0x2545_f491_4f6c_dd1d);
    let mut zeros = mostly_zeros(0x9e37_79b9_7f4a_7c15);
    for (k, v) in vehicles().iter().enumerate() {
        for i in 0..40_000 {
            let mut value = || if i % 2 == 0 { random() } else { zeros() };
            let eta = Vector6::from_fn(|_, _| value());
            let nu = Vector6::from_fn(|_, _| value());
            // Actuator states inside and beyond the limits, and ±0.
            let u_actual = [0.3 * value(), 0.3 * value(), 500.0 * value()];
            let u_control = [value(), value(), 500.0 * value()];
            let current = match i % 4 {
                0 => FossenCurrent::default(),
                1 => FossenCurrent {
                    speed: -0.0,
                    direction: value(),
                },
                _ => FossenCurrent {
                    speed: libm::fabs(value()),
                    direction: value(),
                },
            };
            let h = if i % 7 == 0 { value() } else { 0.02 };
            let fast = v.peer_step(&eta, &nu, &u_actual, &u_control, &current, h);
            let slow = peer_step(v, &eta, &nu, &u_actual, &u_control, &current, h);
            let flat = |(e, n, a): &(Vector6<f64>, Vector6<f64>, [f64; 3])| {
                let mut out = [0u64; 15];
                for (o, x) in out.iter_mut().zip(e.iter().chain(n.iter()).chain(a.iter())) {
                    *o = bits(*x);
                }
                out
            };
            assert_eq!(
                flat(&fast),
                flat(&slow),
                "vehicle {k}, state {i}: η {eta:?} ν {nu:?} u {u_actual:?} c {current:?}"
            );
        }
    }
}
