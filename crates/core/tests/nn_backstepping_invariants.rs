//! Controller invariants: finite in → finite out over 100,000 random cases (random gains,
//! preset, mode, bounding, fin limit, two consecutive frames); a NaN or ±inf in any single
//! input field (or a bad dt) gives the held command with the Health flag and leaves the state
//! alone, and one bad frame does not poison later outputs; an overflow inside the law is held
//! and flagged too.

use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisPreset, Bounding, DerivativeMode, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions,
};
use auvdive_core::controllers::{Controller, Health, Measurement, Reference};
use auvdive_core::nalgebra::Vector6;
use proptest::prelude::*;

mod frames;
use frames::{FIELDS, bad_values, good, poisoned};

/// Mostly physical values, sometimes any finite f64 (including ±1e308 and subnormals).
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -20.0..20.0f64,
        1 => proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
    ]
}

fn frame() -> impl Strategy<Value = (Measurement, Reference)> {
    (
        finite(),
        proptest::array::uniform6(finite()),
        proptest::array::uniform6(finite()),
        proptest::array::uniform4(finite()),
        finite(),
        finite(),
    )
        .prop_map(|(t, eta, nu, z_d, psi_d, n_d)| {
            (
                Measurement::still_water(t, Vector6::from(eta), Vector6::from(nu)),
                Reference {
                    z_d,
                    psi_d,
                    r_d: [0.0; 2],
                    n_d,
                },
            )
        })
}

fn controller(choice: u8, k: f64, sigma: f64, limit: Option<f64>) -> NnBackstepping {
    let gains = NnBacksteppingGains {
        k1: k,
        k2: 2.0 * k,
        k3: 3.0 * k,
        sigma_z: sigma,
        sigma_z2: sigma,
        sigma_b: sigma,
        sigma_q: sigma,
        fin_limit: limit,
        nu_dot_filter_tc: if choice & 16 != 0 { 0.1 } else { 0.0 },
        ..NnBacksteppingGains::default()
    };
    let options = NnBacksteppingOptions {
        mode: DerivativeMode::ALL[(choice & 1) as usize],
        bounding: if choice & 2 != 0 {
            Bounding::Abs
        } else {
            Bounding::Paper
        },
        basis: Basis::preset(BasisPreset::ALL[((choice >> 2) % 3) as usize]),
    };
    NnBackstepping::new(gains, options).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100_000))]

    #[test]
    fn finite_in_finite_out(
        choice in any::<u8>(),
        k in 0.01..10.0f64,
        sigma in 1e-4..10.0f64,
        limit in proptest::option::of(0.01..1.0f64),
        f1 in frame(),
        f2 in frame(),
        dt1 in 1e-4..1.0f64,
        dt2 in 1e-4..1.0f64,
    ) {
        let mut c = controller(choice, k, sigma, limit);
        for ((m, r), dt) in [(f1, dt1), (f2, dt2)] {
            let o = c.step(&m, &r, dt);
            prop_assert!(o.command.is_finite(), "{o:?}");
            let mut d = [0.0; 19];
            auvdive_core::controllers::Diagnostics::write_values(&o.diagnostics, &mut d);
            prop_assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
            if let Some(l) = limit {
                prop_assert!(o.command.delta_s.abs() <= l);
            }
            prop_assert!(c.w_hat().iter().all(|w| w.is_finite()));
            prop_assert!(c.c_hat_z().is_finite() && c.c_hat_q().is_finite());
        }
    }
}

/// Every output of a step, as bits.
fn output_bits(c: &mut NnBackstepping, m: &Measurement, r: &Reference, dt: f64) -> Vec<u64> {
    let o = c.step(m, r, dt);
    let mut d = [0.0; 19];
    auvdive_core::controllers::Diagnostics::write_values(&o.diagnostics, &mut d);
    let a = o.command;
    [a.delta_s, a.delta_r, a.n]
        .iter()
        .chain(&d)
        .chain(c.w_hat())
        .chain(c.phi())
        .map(|v| v.to_bits())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// In the longitudinal plane the weight pass visits the plane entries only: bit for bit
    /// what the pass over every entry gives (forced by a −0 prior off the plane, which keeps
    /// each weight there zero), frame after frame, also after a frame off the plane.
    #[test]
    fn the_plane_only_weight_pass_is_the_full_one(
        choice in any::<u8>(),
        k in 0.01..10.0f64,
        sigma in 1e-4..10.0f64,
        frames in proptest::collection::vec((frame(), any::<bool>(), 1e-4..1.0f64), 1..6),
    ) {
        let mut lean = controller(choice, k, sigma, None);
        let mut w0 = vec![0.0; lean.basis_size()];
        w0[1] = -0.0;
        let mut full = lean.clone().with_w0(&w0).unwrap();
        for ((mut m, r), in_plane, dt) in frames {
            if in_plane {
                for i in [1, 3, 5] {
                    m.nu[i] = 0.0;
                }
                m.eta[3] = 0.0;
            }
            let (a, mut b) = (output_bits(&mut lean, &m, &r, dt), output_bits(&mut full, &m, &r, dt));
            // The prior's −0 may stay or turn +0: that weight is zero either way.
            b[22 + 1] = a[22 + 1];
            prop_assert_eq!(a, b);
        }
    }
}

#[test]
fn a_bad_field_holds_flags_and_does_not_poison() {
    let mut cases = 0;
    for preset in BasisPreset::ALL {
        for mode in DerivativeMode::ALL {
            let options = NnBacksteppingOptions {
                mode,
                basis: Basis::preset(preset),
                ..NnBacksteppingOptions::default()
            };
            for field in 0..FIELDS {
                for &bad in bad_values(field) {
                    cases += 1;
                    let mut a =
                        NnBackstepping::new(NnBacksteppingGains::default(), options).unwrap();
                    let mut b = a.clone();
                    let mut last = None;
                    for k in 0..30 {
                        let (m, r, dt) = good(k);
                        let oa = a.step(&m, &r, dt);
                        assert_eq!(oa, b.step(&m, &r, dt));
                        last = Some(oa);
                    }
                    let last = last.unwrap();
                    let before = a.clone();
                    // The bad frame: only `a` sees it.
                    let (m, r, dt) = poisoned(30, field, bad);
                    let o = a.step(&m, &r, dt);
                    let expect = if field == FIELDS - 1 {
                        Health::HeldBadDt
                    } else {
                        Health::HeldBadInput
                    };
                    assert_eq!(o.health, expect, "field {field} = {bad}");
                    assert_eq!(
                        o.command, last.command,
                        "field {field} = {bad}: command not held"
                    );
                    assert_eq!(a, before, "field {field} = {bad}: state touched");
                    // Afterwards `a` behaves exactly like `b`, which never saw the bad frame.
                    for k in 31..80 {
                        let (m, r, dt) = good(k);
                        let oa = a.step(&m, &r, dt);
                        assert_eq!(oa.health, Health::Ok);
                        assert_eq!(oa, b.step(&m, &r, dt), "field {field} = {bad}: poisoned");
                    }
                }
            }
        }
    }
    assert_eq!(cases, 6 * ((FIELDS - 1) * 3 + bad_values(FIELDS - 1).len()));
}

/// Finite but extreme inputs that overflow inside the law: held, flagged (code 3), state
/// untouched, and the next sane frame is served normally.
#[test]
fn an_overflow_inside_the_law_is_held() {
    let mut c = NnBackstepping::new(
        NnBacksteppingGains::default(),
        NnBacksteppingOptions::default(),
    )
    .unwrap();
    let (m, r, dt) = good(0);
    let first = c.step(&m, &r, dt);
    let before = c.clone();
    let (mut m1, r1, dt1) = good(1);
    m1.nu[0] = 1e300; // u: v⊗v overflows
    m1.eta[4] = 1e200;
    let o = c.step(&m1, &r1, dt1);
    assert_eq!(o.health, Health::HeldBadOutput);
    assert_eq!(o.command, first.command);
    assert_eq!(c, before);
    let (m2, r2, dt2) = good(2);
    let o = c.step(&m2, &r2, dt2);
    assert_eq!(o.health, Health::Ok);
    assert!(o.command.is_finite());
}
