//! `step_checked` (inputs already checked, as the simulator's guard leaves them) gives the
//! bits `step` gives, step after step, for the controllers that override it: every option of
//! the paper's law and the robust form, on a dive with a moving reference.

use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisPreset, Bounding, DerivativeMode, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions,
};
use auvdive_core::controllers::{
    AnyController, Measurement, NnBacksteppingRobust, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, Reference,
};
use auvdive_core::nalgebra::Vector6;

/// Frame k of a dive: pitch and depth oscillating, surge slightly varying, a ramped z_d.
fn frame(k: usize) -> (Measurement, Reference) {
    let t = k as f64 * 0.01;
    let eta = Vector6::new(
        1.5 * t,
        0.0,
        5.0 + 0.3 * t.sin(),
        0.0,
        0.2 * (1.3 * t).sin(),
        0.0,
    );
    let nu = Vector6::new(
        1.5 + 0.01 * t.cos(),
        0.0,
        0.02,
        0.0,
        0.26 * (1.3 * t).cos(),
        0.0,
    );
    let r = Reference {
        z_d: [5.0 + 0.1 * t, 0.1, 0.0, 0.0],
        n_d: 1500.0,
        ..Reference::default()
    };
    (Measurement::still_water(t, eta, nu), r)
}

fn controllers() -> Vec<AnyController> {
    let mut out = Vec::new();
    for mode in DerivativeMode::ALL {
        for bounding in [Bounding::Paper, Bounding::Abs] {
            for preset in BasisPreset::ALL {
                let options = NnBacksteppingOptions {
                    mode,
                    bounding,
                    basis: Basis::preset(preset),
                };
                let c = NnBackstepping::new(NnBacksteppingGains::default(), options).unwrap();
                out.push(c.into());
            }
        }
    }
    for schedule_speed in [false, true] {
        let mut g = NnBacksteppingRobustGains::default();
        g.design.schedule_speed = schedule_speed;
        let c = NnBacksteppingRobust::new(g, NnBacksteppingRobustOptions::default()).unwrap();
        out.push(c.into());
    }
    out
}

#[test]
fn step_checked_gives_the_bits_of_step() {
    for c in controllers() {
        let (mut plain, mut checked) = (c.clone(), c);
        let n = plain.diagnostic_names().len();
        let (mut d_plain, mut d_checked) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..2000 {
            let (m, r) = frame(k);
            let a = plain.step(&m, &r, 0.01, &mut d_plain);
            let b = checked.step_checked(&m, &r, 0.01, &mut d_checked);
            assert_eq!(a, b, "{} at step {k}", plain.name());
            let bits = |d: &[f64]| d.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&d_plain),
                bits(&d_checked),
                "{} at step {k}",
                plain.name()
            );
        }
    }
}
