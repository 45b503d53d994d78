//! A `#![no_std]` staticlib with its own panic handler that calls into auvdive-core. If core
//! (or any of its dependencies) pulled in std, this crate would fail to link with E0152
//! (duplicate lang item `panic_impl`). Build: `cargo build -p nostd-check --profile nostd`.
#![no_std]
#![allow(unsafe_code)]

use auvdive_core::actuators::{ActuatorParams, ActuatorSet};
use auvdive_core::controllers::{
    Controller, DepthPid, DepthPidGains, Measurement, NnBackstepping, NnBacksteppingGains,
    NnBacksteppingOptions, NnBacksteppingRobust, NnBacksteppingRobustGains,
    NnBacksteppingRobustOptions, Reference,
};
use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{Plant, Prestero, PresteroParams, Propulsion, SixDof};

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Exercise the model, the integrator and a controller so the linker keeps them.
#[unsafe(no_mangle)]
pub extern "C" fn auvdive_nostd_smoke(z_d: f64) -> f64 {
    let Ok(vehicle) = Prestero::new(toy_vehicle(), toy_actuators()) else {
        return f64::NAN;
    };
    let plant = SixDof::new(vehicle);
    let env = Environment::default();
    let Ok(mut pid) = DepthPid::new(DepthPidGains::default()) else {
        return f64::NAN;
    };
    let mut x = PlantState::default();
    x.nu[0] = 1.5;
    let reference = Reference {
        z_d: [z_d, 0.0, 0.0, 0.0],
        ..Reference::default()
    };
    for k in 0..100 {
        let t = k as f64 * 0.01;
        let out = pid.step(&Measurement::still_water(t, x.eta, x.nu), &reference, 0.01);
        x.actuators = plant.actuators().step(&x.actuators, &out.command, 0.01);
        x = Integrator::Rk4.step(|t, s| plant.derivative(t, s, &env), t, &x, 0.01);
    }
    // The neural-network backstepping controller (paper-69 basis, both derivative modes via
    // the default options) must link without std too.
    let Ok(mut nn) = NnBackstepping::new(
        NnBacksteppingGains::default(),
        NnBacksteppingOptions::default(),
    ) else {
        return f64::NAN;
    };
    let out = nn.step(
        &Measurement::still_water(1.0, x.eta, x.nu),
        &reference,
        0.01,
    );
    // The saturation-aware robust form must link without std too.
    let Ok(mut robust) = NnBacksteppingRobust::new(
        NnBacksteppingRobustGains::default(),
        NnBacksteppingRobustOptions::default(),
    ) else {
        return f64::NAN;
    };
    let robust_out = robust.step(
        &Measurement::still_water(1.0, x.eta, x.nu),
        &reference,
        0.01,
    );
    x.eta[2] + out.command.delta_s + robust_out.command.delta_s
}

/// A small made-up vehicle: this crate proves linking, not physics (the real coefficients live
/// in `vehicles/*.toml`, which need std to parse).
fn toy_vehicle() -> PresteroParams {
    PresteroParams {
        weight: 300.0,
        buoyancy: 300.0,
        gravity: 9.81,
        r_g: [0.0, 0.0, 0.02],
        r_b: [0.0; 3],
        inertia: [0.2, 3.5, 3.5],
        x_udot: -1.0,
        y_vdot: -35.0,
        y_rdot: 2.0,
        z_wdot: -35.0,
        z_qdot: -2.0,
        k_pdot: -0.07,
        m_wdot: -2.0,
        m_qdot: -5.0,
        n_vdot: 2.0,
        n_rdot: -5.0,
        x_uu: -1.6,
        y_vv: -1300.0,
        y_rr: 0.6,
        z_ww: -130.0,
        z_qq: -0.6,
        k_pp: -0.13,
        m_ww: 3.0,
        m_qq: -190.0,
        n_vv: -3.0,
        n_rr: -94.0,
        y_uv: -28.0,
        y_ur: 5.0,
        z_uw: -28.0,
        z_uq: -5.0,
        m_uw: 24.0,
        m_uq: -2.0,
        n_uv: -24.0,
        n_ur: -2.0,
        z_uu_ds: -9.6,
        m_uu_ds: -6.2,
        y_uu_dr: 9.6,
        n_uu_dr: -6.2,
        propulsion: Propulsion::Constant {
            x_prop: 3.9,
            k_prop: -0.5,
        },
    }
}

fn toy_actuators() -> ActuatorSet {
    ActuatorSet {
        stern_plane: ActuatorParams::ideal(0.35),
        rudder: ActuatorParams::ideal(0.35),
        propeller: ActuatorParams::ideal(1500.0),
    }
}
