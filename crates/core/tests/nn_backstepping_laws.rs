//! Single-step checks of the laws against the formulas written out here, independently of
//! the core's functions: α₁ (11), α₂'s ψ (20), τ_q (28), δs (42), and the adaptation laws
//! ĉ_z (17), ĉ_z2 (25), Ŵ, ĉ_b, ĉ_q (30) with one forward-Euler step; plus the bounding-
//! function equivalence (`Abs` = `Paper`), the fin limit, the u floor, reset and validation.

use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisBlock, BasisPreset, Bounding, DerivativeMode, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions,
};
use auvdive_core::controllers::{ControlOutput, Controller, Health, Measurement, Reference};
use auvdive_core::nalgebra::Vector6;

fn gains() -> NnBacksteppingGains {
    // σ's small enough that every tanh is in its non-linear range.
    NnBacksteppingGains {
        sigma_z: 0.05,
        sigma_z2: 0.3,
        sigma_b: 0.4,
        sigma_q: 0.02,
        c_z0: 0.4,
        c_b0: 0.7,
        c_q0: 1.1,
        a_z: 0.3,
        a_w: 0.05,
        gamma_z: 1.7,
        gamma_z2: 0.9,
        gamma_b: 1.3,
        gamma_q: 2.1,
        ..NnBacksteppingGains::default()
    }
}

fn frame(k: usize) -> (Measurement, Reference) {
    let t = 0.01 * k as f64;
    let m = Measurement::still_water(
        t,
        Vector6::new(3.0, 0.2, 7.3 + 0.1 * t, 0.05, 0.5 - 0.2 * t, 0.1),
        Vector6::new(1.0 + 0.1 * t, 0.03, -0.02, 0.01, -0.15 + 0.5 * t, 0.02),
    );
    let r = Reference {
        z_d: [7.0, 0.21, -0.04, 0.003],
        psi_d: 0.0,
        r_d: [0.0; 2],
        n_d: 1200.0,
    };
    (m, r)
}

/// Every law, one step, from the formulas.
#[test]
fn adaptation_laws_match_a_hand_computed_step() {
    let g = gains();
    let basis = Basis::from_blocks(&[BasisBlock::V, BasisBlock::B3, BasisBlock::Bias]).unwrap();
    let w0: Vec<f64> = (0..basis.size()).map(|i| 0.1 * i as f64 - 0.3).collect();
    let options = NnBacksteppingOptions {
        basis,
        ..NnBacksteppingOptions::default()
    };
    let mut c = NnBackstepping::new(g, options)
        .unwrap()
        .with_w0(&w0)
        .unwrap();
    let dt = 0.01;
    // Step 0 moves every estimate off its prior, so the σ-modification terms act in step 1.
    let (m0, r0) = frame(0);
    c.step(&m0, &r0, dt);
    let (m, r) = frame(1);
    let (cz, cz2, cb, cq) = (c.c_hat_z(), c.c_hat_z2(), c.c_hat_b(), c.c_hat_q());
    assert!((cz - g.c_z0).abs() > 1e-6 && (cb - g.c_b0).abs() > 1e-6);
    let w: Vec<f64> = c.w_hat().to_vec();
    let out = c.step(&m, &r, dt);
    assert_eq!(out.health, Health::Ok);
    let d = out.diagnostics;

    let (z, theta, q, u) = (m.eta[2], m.eta[4], m.nu[4], m.nu[0]);
    let [z_d, z_d1, _, _] = r.z_d;
    let u0 = g.u0;
    // Step 1.
    let x1 = z - z_d;
    let phi = u0 * theta - u * theta.sin();
    let alpha1 = -((z_d1 - g.k1 * x1) - cz * phi * (x1 * phi / g.sigma_z).tanh()) / u0;
    let x2 = theta - alpha1;
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        );
    };
    close(d.x1, x1, "x1");
    close(d.phi_dz, phi, "phi_dz");
    close(d.alpha1, alpha1, "alpha1");
    close(d.x2, x2, "x2");
    let cz_next =
        cz + dt * g.gamma_z * (x1 * phi * (x1 * phi / g.sigma_z).tanh() - g.a_z * (cz - g.c_z0));
    close(c.c_hat_z(), cz_next, "c_hat_z (17)");
    // Step 2: ψ = (∂α₁/∂z)φ with ∂α₁/∂z = [k₁ + ĉ_z φ²/σ_z·sech²(x₁φ/σ_z)]/u₀.
    let sech2 = 1.0 / (x1 * phi / g.sigma_z).cosh().powi(2);
    let psi = (g.k1 + cz * phi * phi / g.sigma_z * sech2) / u0 * phi;
    let cz2_next = cz2
        + dt * g.gamma_z2 * (x2 * psi * (x2 * psi / g.sigma_z2).tanh() - g.a_z2 * (cz2 - g.c_z0));
    close(c.c_hat_z2(), cz2_next, "c_hat_z2 (25)");
    // Step 3, with x₃, φ_q and Φ as the controller reports them.
    let (x3, phi_q) = (d.x3, d.phi_q);
    close(x3, q - d.alpha2, "x3");
    let phi_vec = c.phi();
    assert_eq!(phi_vec.len(), 8);
    assert_eq!(&phi_vec[..6], m.nu.as_slice());
    assert_eq!(phi_vec[6], d.b3);
    assert_eq!(phi_vec[7], 1.0);
    let w_phi: f64 = w.iter().zip(phi_vec).map(|(a, b)| a * b).sum();
    close(d.w_phi, w_phi, "w_phi");
    let tau = -g.k3 * x3
        - x2
        - w_phi
        - 0.5 * cb * x3 * g.phi_b * (x3 * x3 * g.phi_b / g.sigma_b).tanh()
        - cq * phi_q * (x3 * phi_q / g.sigma_q).tanh();
    close(d.tau_q, tau, "tau_q (28)");
    close(
        out.command.delta_s,
        tau / (g.m_uu_delta_s * u * u),
        "delta_s (42)",
    );
    let cb_next = cb
        + dt * g.gamma_b
            * (0.5 * x3 * x3 * g.phi_b * (x3 * x3 * g.phi_b / g.sigma_b).tanh()
                - g.a_b * (cb - g.c_b0));
    close(c.c_hat_b(), cb_next, "c_hat_b (30)");
    let cq_next = cq
        + dt * g.gamma_q * (x3 * phi_q * (x3 * phi_q / g.sigma_q).tanh() - g.a_q * (cq - g.c_q0));
    close(c.c_hat_q(), cq_next, "c_hat_q (30)");
    for i in 0..w.len() {
        let next = w[i] + dt * g.gamma_w * (phi_vec[i] * x3 - g.a_w * (w[i] - w0[i]));
        close(c.w_hat()[i], next, "w_hat (30)");
    }
    // φ_q = (∂α₂/∂z)φ: check ∂α₂/∂z by a central difference in z.
    let h = 1e-6;
    let alpha2_at = |dz: f64| {
        let mut probe = NnBackstepping::new(g, options)
            .unwrap()
            .with_w0(&w0)
            .unwrap();
        probe.step(&m0, &r0, dt);
        let mut mm = m;
        mm.eta[2] += dz;
        probe.step(&mm, &r, dt).diagnostics.alpha2
    };
    let fd = (alpha2_at(h) - alpha2_at(-h)) / (2.0 * h);
    assert!(
        (phi_q - fd * phi).abs() < 1e-6 * (1.0 + phi_q.abs()),
        "phi_q {phi_q} vs {}",
        fd * phi
    );
    // The non-diagnostic outputs.
    assert_eq!(out.command.delta_r, 0.0);
    assert_eq!(out.command.n, 1200.0);
    close(d.v_err, 0.5 * (x1 * x1 + x2 * x2 + x3 * x3), "v_err");
}

/// A pitch-plane toy plant (ż = −u sinθ, θ̇ = q, q̇ = −0.5q − 0.3 sinθ + τ/8), closed by `c`.
fn closed_loop(
    mut c: NnBackstepping,
    steps: usize,
) -> Vec<ControlOutput<auvdive_core::controllers::NnBacksteppingDiagnostics>> {
    let dt = 0.01;
    let (mut z, mut theta, mut q) = (7.5, -0.3, 0.1);
    let u = 1.4;
    let mut outs = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * dt;
        let m = Measurement::still_water(
            t,
            Vector6::new(0.0, 0.0, z, 0.0, theta, 0.0),
            Vector6::new(u, 0.0, 0.0, 0.0, q, 0.0),
        );
        let r = Reference {
            z_d: [
                7.0 + (0.3 * t).sin(),
                0.3 * (0.3 * t).cos(),
                -0.09 * (0.3 * t).sin(),
                -0.027 * (0.3 * t).cos(),
            ],
            psi_d: 0.0,
            r_d: [0.0; 2],
            n_d: 0.0,
        };
        let o = c.step(&m, &r, dt);
        let tau = o.command.delta_s * (-6.15 * u * u);
        outs.push(o);
        let qd = -0.5 * q - 0.3 * theta.sin() + tau / 8.0;
        z += dt * (-u * theta.sin());
        theta += dt * q;
        q += dt * qd;
    }
    outs
}

/// Every term is even in φ_Δz and φ_q, so |·| gives the same law (docs/nn-backstepping.md, item 5), with φ
/// changing sign along the run.
#[test]
fn abs_bounding_gives_identical_results() {
    for mode in DerivativeMode::ALL {
        for preset in BasisPreset::ALL {
            let g = NnBacksteppingGains {
                sigma_z: 0.01,
                sigma_z2: 0.05,
                sigma_q: 0.05,
                ..NnBacksteppingGains::default()
            };
            let mk = |bounding| {
                NnBackstepping::new(
                    g,
                    NnBacksteppingOptions {
                        mode,
                        bounding,
                        basis: Basis::preset(preset),
                    },
                )
                .unwrap()
            };
            let a = closed_loop(mk(Bounding::Paper), 3000);
            let b = closed_loop(mk(Bounding::Abs), 3000);
            let (mut pos, mut neg) = (0, 0);
            for (oa, ob) in a.iter().zip(&b) {
                assert_eq!(oa.health, Health::Ok);
                let (da, db) = (oa.command.delta_s, ob.command.delta_s);
                assert!(
                    (da - db).abs() <= 1e-9 * (1.0 + da.abs()),
                    "{mode:?} {preset:?}: {da} vs {db}"
                );
                assert!((oa.diagnostics.c_hat_z - ob.diagnostics.c_hat_z).abs() < 1e-12);
                assert_eq!(ob.diagnostics.phi_dz.abs(), ob.diagnostics.phi_dz);
                if oa.diagnostics.phi_dz > 0.0 {
                    pos += 1;
                } else if oa.diagnostics.phi_dz < 0.0 {
                    neg += 1;
                }
            }
            assert!(pos > 100 && neg > 100, "φ_Δz kept one sign: {pos} {neg}");
            // The robust terms are active (not identically zero).
            assert!(a.last().unwrap().diagnostics.c_hat_z > 1e-9);
        }
    }
}

#[test]
fn fin_limit_saturates_and_flags() {
    let g = NnBacksteppingGains {
        fin_limit: Some(0.05),
        ..NnBacksteppingGains::default()
    };
    let mut c = NnBackstepping::new(g, NnBacksteppingOptions::default()).unwrap();
    let (mut m, r) = frame(0);
    m.eta[2] = 12.0; // 5 m too deep
    let o = c.step(&m, &r, 0.01);
    assert!(o.diagnostics.delta_s_unsat.abs() > 0.05);
    assert_eq!(o.command.delta_s.abs(), 0.05);
    assert_eq!(
        o.command.delta_s.signum(),
        o.diagnostics.delta_s_unsat.signum()
    );
    assert_eq!(o.diagnostics.saturated, 1.0);
    // Without a limit the same step is not flagged.
    let mut free = NnBackstepping::new(
        NnBacksteppingGains::default(),
        NnBacksteppingOptions::default(),
    )
    .unwrap();
    let o = free.step(&m, &r, 0.01);
    assert_eq!(o.diagnostics.saturated, 0.0);
    assert_eq!(o.command.delta_s, o.diagnostics.delta_s_unsat);
}

#[test]
fn u_floor_bounds_the_fin_inversion() {
    let g = NnBacksteppingGains::default();
    let mut c = NnBackstepping::new(g, NnBacksteppingOptions::default()).unwrap();
    let (mut m, r) = frame(0);
    m.nu[0] = 0.1;
    let o = c.step(&m, &r, 0.01);
    let expect = o.diagnostics.tau_q / (g.m_uu_delta_s * g.u_floor * g.u_floor);
    assert!((o.command.delta_s - expect).abs() <= 1e-12 * expect.abs());
}

#[test]
fn reset_restores_the_initial_state() {
    let options = NnBacksteppingOptions {
        basis: Basis::preset(BasisPreset::Unique34),
        mode: DerivativeMode::Complete,
        ..NnBacksteppingOptions::default()
    };
    let fresh = NnBackstepping::new(gains(), options).unwrap();
    let mut used = fresh.clone();
    for k in 0..50 {
        let (m, r) = frame(k);
        used.step(&m, &r, 0.01);
    }
    assert_ne!(used.w_hat(), fresh.w_hat());
    used.reset();
    assert_eq!(used, fresh);
    let mut a = fresh.clone();
    for k in 0..20 {
        let (m, r) = frame(k);
        assert_eq!(used.step(&m, &r, 0.01), a.step(&m, &r, 0.01));
    }
}

#[test]
fn bad_gains_and_w0_are_refused() {
    let g = NnBacksteppingGains {
        sigma_z2: 0.0,
        ..NnBacksteppingGains::default()
    };
    let e = NnBackstepping::new(g, NnBacksteppingOptions::default()).unwrap_err();
    assert_eq!(e.name, "sigma_z2");
    let c = NnBackstepping::new(
        NnBacksteppingGains::default(),
        NnBacksteppingOptions::default(),
    )
    .unwrap();
    assert_eq!(c.basis_size(), 69);
    assert_eq!(c.clone().with_w0(&[0.0; 3]).unwrap_err().name, "w0");
    let mut w0 = [0.0; 69];
    w0[5] = f64::NAN;
    assert_eq!(c.with_w0(&w0).unwrap_err().name, "w0");
}
