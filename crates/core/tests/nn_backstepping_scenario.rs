//! The paper's simulation (sec. 4.2) on the REMUS 100 reduced diving plant: z_d = 5 +
//! sin(0.3t) + 2cos(0.1t), z(0) = z_d(0) = 7 m, u = u₀ = 1.5 m/s, θ = q = w = 0, Δq =
//! q·cos(10t), paper kinematics (ż = −u·sinθ), eq. (43) gains, no fin limit, 200 s,
//! Ts = h = 0.01 s, RK4. For every basis preset and derivative mode the loop stays bounded
//! and tracks: RMS x₁ over the last 100 s is printed and bounded.
mod common;

use auvdive_core::controllers::nn_backstepping::{
    Basis, BasisPreset, DerivativeMode, NnBackstepping, NnBacksteppingGains, NnBacksteppingOptions,
};
use auvdive_core::controllers::{Controller, Health, Measurement, Reference};
use auvdive_core::environment::{Environment, PitchDisturbance};
use auvdive_core::integrators::Integrator;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{
    DivingModel, DivingOptions, HeaveMode, Kinematics, Plant, Prestero, RigidBodyModel, SurgeMode,
};

/// z_d and its three derivatives (analytic).
fn reference(t: f64) -> Reference {
    let (s3, c3) = (0.3 * t).sin_cos();
    let (s1, c1) = (0.1 * t).sin_cos();
    Reference {
        z_d: [
            5.0 + s3 + 2.0 * c1,
            0.3 * c3 - 0.2 * s1,
            -0.09 * s3 - 0.02 * c1,
            -0.027 * c3 + 0.002 * s1,
        ],
        ..Reference::default()
    }
}

#[derive(Debug)]
struct Run {
    rms_x1_last_100: f64,
    max_abs_x1_last_100: f64,
    max_abs_delta_s: f64,
    max_abs_theta: f64,
    final_w_hat_norm: f64,
    max_w_hat_norm: f64,
    all_ok: bool,
}

fn run(preset: BasisPreset, mode: DerivativeMode) -> Run {
    // "No fin limit": an actuator limit far beyond anything the law asks for.
    let vehicle = Prestero::new(common::remus100_params(), common::actuators(1e9)).unwrap();
    let gains = NnBacksteppingGains {
        m_uu_delta_s: vehicle.m_uu_delta_s(),
        ..NnBacksteppingGains::default()
    };
    let plant = DivingModel::new(
        vehicle,
        DivingOptions {
            surge: SurgeMode::Held,
            heave: HeaveMode::Held,
            kinematics: Kinematics::Paper,
        },
    );
    let env = Environment {
        pitch_disturbance: PitchDisturbance::QCos {
            gain: 1.0,
            omega: 10.0,
        },
        ..Environment::default()
    };
    let options = NnBacksteppingOptions {
        mode,
        basis: Basis::preset(preset),
        ..NnBacksteppingOptions::default()
    };
    let mut ctrl = NnBackstepping::new(gains, options).unwrap();
    let mut x = PlantState::default();
    x.eta[2] = reference(0.0).z_d[0];
    x.nu[0] = 1.5;
    let h = 0.01;
    let n = 20_000;
    let mut r = Run {
        rms_x1_last_100: 0.0,
        max_abs_x1_last_100: 0.0,
        max_abs_delta_s: 0.0,
        max_abs_theta: 0.0,
        final_w_hat_norm: 0.0,
        max_w_hat_norm: 0.0,
        all_ok: true,
    };
    let mut sum_sq = 0.0;
    let mut count = 0;
    for k in 0..n {
        let t = k as f64 * h;
        let m = Measurement::still_water(t, x.eta, x.nu);
        let out = ctrl.step(&m, &reference(t), h);
        r.all_ok &= out.health == Health::Ok;
        r.max_abs_delta_s = r.max_abs_delta_s.max(out.command.delta_s.abs());
        r.max_w_hat_norm = r.max_w_hat_norm.max(out.diagnostics.w_hat_norm);
        if t >= 100.0 {
            let x1 = out.diagnostics.x1;
            sum_sq += x1 * x1;
            count += 1;
            r.max_abs_x1_last_100 = r.max_abs_x1_last_100.max(x1.abs());
        }
        x.actuators = plant.actuators().step(&x.actuators, &out.command, h);
        x = Integrator::Rk4.step(|t, s| plant.derivative(t, s, &env), t, &x, h);
        r.max_abs_theta = r.max_abs_theta.max(x.eta[4].abs());
        if !x.is_finite() || x.eta[4].abs() > 1.5 {
            r.all_ok = false;
            break;
        }
    }
    r.final_w_hat_norm = ctrl.w_hat().iter().map(|w| w * w).sum::<f64>().sqrt();
    r.rms_x1_last_100 = if count > 0 {
        (sum_sq / count as f64).sqrt()
    } else {
        f64::INFINITY
    };
    r
}

#[test]
fn paper_scenario_tracks_for_every_preset_and_mode() {
    let mut rms = Vec::new();
    for preset in BasisPreset::ALL {
        for mode in DerivativeMode::ALL {
            let r = run(preset, mode);
            println!(
                "{:>9} {:>8}: RMS x1(100..200 s) = {:.3e} m, max |x1| = {:.3e} m, \
                 max |δs| = {:.1} deg, max |θ| = {:.1} deg, ‖Ŵ‖ final {:.3} (max {:.3})",
                preset.name(),
                mode.name(),
                r.rms_x1_last_100,
                r.max_abs_x1_last_100,
                r.max_abs_delta_s.to_degrees(),
                r.max_abs_theta.to_degrees(),
                r.final_w_hat_norm,
                r.max_w_hat_norm,
            );
            // Bounded: every step healthy, pitch and weights stay moderate.
            assert!(r.all_ok, "{preset:?}/{mode:?} left the envelope");
            assert!(r.max_abs_theta < 45f64.to_radians());
            assert!(r.max_w_hat_norm < 50.0);
            // Tracks. The printed law drops −z̈_d/u₀ from α̇₁ (≈ 0.07 rad/s here), which costs
            // centimetres; the complete law tracks to millimetres.
            let limit = match mode {
                DerivativeMode::Paper => 0.05,
                DerivativeMode::Complete => 0.005,
            };
            assert!(
                r.rms_x1_last_100 < limit,
                "{preset:?}/{mode:?}: RMS x1 {} m",
                r.rms_x1_last_100
            );
            rms.push((preset, mode, r.rms_x1_last_100));
        }
    }
    let get = |p, m| rms.iter().find(|e| e.0 == p && e.1 == m).unwrap().2;
    for p in BasisPreset::ALL {
        assert!(get(p, DerivativeMode::Complete) < 0.2 * get(p, DerivativeMode::Paper));
    }
    // In pure diving the entries `diving` drops are identically zero, so their weights stay
    // at W₀ = 0 and the two bases give bit-identical runs.
    for m in DerivativeMode::ALL {
        assert_eq!(get(BasisPreset::Diving, m), get(BasisPreset::Paper69, m));
    }
}
