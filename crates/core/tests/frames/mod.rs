//! Test support: a smooth, physical frame sequence for stepping a controller, and the same
//! frames with one input field made bad (the invariant tests of every controller use them).
#![allow(dead_code)]

use auvdive_core::controllers::{Measurement, Reference};
use auvdive_core::nalgebra::Vector6;

/// Input fields a frame has: 0 t, 1–6 η, 7–12 ν, 13–16 z_d, 17 ψ_d, 18 n_d, 19 u_r,
/// 20–21 r_d, 22 dt.
pub const FIELDS: usize = 23;

/// Frame `k` of a smooth dive at 1.5 m/s with a 100 Hz step.
pub fn good(k: usize) -> (Measurement, Reference, f64) {
    let t = 0.01 * k as f64;
    (
        Measurement {
            t,
            eta: Vector6::new(
                t,
                0.0,
                7.0 + 0.3 * (0.2 * t).sin(),
                0.01,
                0.05 * (0.5 * t).cos(),
                0.0,
            ),
            nu: Vector6::new(1.5, 0.0, 0.01, 0.0, 0.02 * (0.5 * t).sin(), 0.0),
            u_r: 1.5,
        },
        Reference {
            z_d: [
                7.0 + (0.3 * t).sin(),
                0.3 * (0.3 * t).cos(),
                -0.09 * (0.3 * t).sin(),
                -0.027,
            ],
            psi_d: 0.0,
            r_d: [0.0; 2],
            n_d: 1500.0,
        },
        0.01,
    )
}

/// The bad values tried in `field`: non-finite everywhere, and also zero, negative and
/// out-of-band dt (issue 14 item 9: dt = 1e308 poisoned the depth PID's integrator).
pub fn bad_values(field: usize) -> &'static [f64] {
    if field == FIELDS - 1 {
        &[
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.01,
            1e308,
            11.0,
            1e-300,
        ]
    } else {
        &[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
    }
}

/// Frame `k` with `field` (numbered as in [`FIELDS`]) set to `bad`.
pub fn poisoned(k: usize, field: usize, bad: f64) -> (Measurement, Reference, f64) {
    let (mut m, mut r, mut dt) = good(k);
    match field {
        0 => m.t = bad,
        1..=6 => m.eta[field - 1] = bad,
        7..=12 => m.nu[field - 7] = bad,
        13..=16 => r.z_d[field - 13] = bad,
        17 => r.psi_d = bad,
        18 => r.n_d = bad,
        19 => m.u_r = bad,
        20 | 21 => r.r_d[field - 20] = bad,
        _ => dt = bad,
    }
    (m, r, dt)
}
