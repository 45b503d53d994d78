//! The diving model's step integrates only the entries it moves (`Longitudinal`): it must
//! give every entry of the state the bits the whole-state step gives, under every reduction,
//! vehicle, environment and integrator, for ordinary and for extreme states.
//! (`executor::step_plant` takes this step; `time_table.rs` checks whole runs bit for bit.)

use auvdive_core::environment::{Environment, PitchDisturbance};
use auvdive_core::integrators::Integrator;
use auvdive_core::nalgebra::{Vector3, Vector6};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use std::path::Path;

fn diving(builtin: &str, surge: &str, heave: &str, kinematics: &str) -> Scenario {
    let text = format!(
        "name = \"t\"\n[vehicle]\nbuiltin = \"{builtin}\"\nplant = \"diving\"\n\
         diving = {{ surge = \"{surge}\", heave = \"{heave}\", kinematics = \"{kinematics}\" }}\n\
         [initial]\nz = 5.0\nu = 1.5\n[controller]\nkind = \"nn-backstepping\"\n\
         [reference]\ndepth = {{ kind = \"paper\" }}\n[timing]\nt_final = 1.0\nh = 0.01\n"
    );
    Scenario::from_source(&TomlSource::new("<test>", text), Path::new(".")).unwrap()
}

fn environments() -> Vec<Environment> {
    let still = Environment::default();
    let disturbed = Environment {
        current_ned: Vector3::new(0.3, -0.2, 0.05),
        tau_disturbance: Vector6::new(2.0, 1.0, -3.0, 0.5, 4.0, -0.5),
        pitch_disturbance: PitchDisturbance::QCos {
            gain: 1.0,
            omega: 10.0,
        },
        buoyancy_delta: -4.0,
    };
    vec![still, disturbed]
}

/// A fixed pseudo-random stream (xorshift64), uniform on [−1, 1).
fn next(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Ordinary states, then states with a signed zero, a huge value or a non-finite value at
/// each entry in turn (the frozen entries among them: a −0 there must come out as +0).
fn states() -> Vec<PlantState> {
    let mut seed = 0x9e37_79b9_7f4a_7c15;
    let scale = [20.0, 5.0, 10.0, 0.3, 0.5, 3.0, 1.5, 0.3, 0.3, 0.2, 0.5, 0.2];
    let mut ordinary = Vec::new();
    for _ in 0..40 {
        let v: Vec<f64> = scale.iter().map(|s| s * next(&mut seed)).collect();
        ordinary.push(PlantState {
            eta: Vector6::from_column_slice(&v[..6]),
            nu: Vector6::from_column_slice(&v[6..]),
            actuators: Actuators {
                delta_s: 0.3 * next(&mut seed),
                delta_r: 0.3 * next(&mut seed),
                n: 1500.0 * (1.0 + next(&mut seed)),
            },
        });
    }
    let mut out = ordinary.clone();
    for special in [-0.0, 0.0, 1e300, -1e300, f64::INFINITY, f64::NAN] {
        for (i, &x) in ordinary.iter().enumerate().take(12) {
            let mut x = x;
            if i < 6 {
                x.eta[i] = special;
            } else {
                x.nu[i - 6] = special;
            }
            out.push(x);
        }
    }
    out
}

#[test]
fn the_longitudinal_step_gives_the_bits_of_the_whole_state_step() {
    let mut checked = 0;
    for builtin in ["remus100", "remus100-fossen"] {
        for (surge, heave, kinematics) in [
            ("held", "held", "paper"),
            ("dynamic", "held", "full"),
            ("held", "dynamic", "paper"),
            ("dynamic", "dynamic", "full"),
        ] {
            let scenario = diving(builtin, surge, heave, kinematics);
            let plant = &scenario.plant;
            for env in environments() {
                for integrator in [Integrator::Rk4, Integrator::Euler] {
                    for x in states() {
                        let (t, h) = (3.7, 0.01);
                        let reduced =
                            plant.integrate_at(integrator, |tt| env.at(tt), t, &x, &env, h);
                        let whole = integrator.step_at(
                            |tt| env.at(tt),
                            |a, s| plant.derivative_at(a, s, &env),
                            t,
                            &x,
                            h,
                        );
                        // A NaN's sign and payload depend on which operand the compiler put
                        // first; a run ends at its first NaN and never shows one, so every
                        // NaN counts as one value here.
                        let bits = |s: &PlantState| -> Vec<u64> {
                            let bit = |v: &f64| if v.is_nan() { u64::MAX } else { v.to_bits() };
                            s.eta.iter().chain(s.nu.iter()).map(bit).collect()
                        };
                        assert_eq!(
                            bits(&reduced),
                            bits(&whole),
                            "{builtin} {surge}/{heave}/{kinematics} {integrator:?} from {x:?}"
                        );
                        assert_eq!(reduced.actuators, x.actuators);
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 2 * 4 * 2 * 2 * (40 + 6 * 12));
}
