//! Test support: load the REMUS 100 (Prestero) vehicle file without the sim crate.
#![allow(dead_code)]

use auvdive_core::actuators::{ActuatorParams, ActuatorSet};
use auvdive_core::math::deg2rad;
use auvdive_core::vehicles::{Prestero, PresteroParams};

#[derive(serde::Deserialize)]
struct File {
    hydrodynamics: PresteroParams,
}

/// Prestero's coefficients from `vehicles/remus100.toml`.
pub fn remus100_params() -> PresteroParams {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vehicles/remus100.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let file: File = toml::from_str(&text).unwrap();
    file.hydrodynamics
}

/// Actuators with a stern-plane and rudder limit of `limit_deg` and a 1525 rpm propeller.
pub fn actuators(limit_deg: f64) -> ActuatorSet {
    ActuatorSet {
        stern_plane: ActuatorParams::ideal(deg2rad(limit_deg)),
        rudder: ActuatorParams::ideal(deg2rad(limit_deg)),
        propeller: ActuatorParams::ideal(1525.0),
    }
}

/// REMUS 100 with 20° fins.
pub fn remus100() -> Prestero {
    Prestero::new(remus100_params(), actuators(20.0)).unwrap()
}
