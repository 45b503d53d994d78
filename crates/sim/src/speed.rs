//! The speed channel of a scenario: `[reference] speed_mps` (a speed through water to hold)
//! and the `[controller] speed` law that holds it with the propeller beside any depth
//! controller.
//!
//! Without `speed_mps` the propeller runs at `[reference] rpm` as before. With it, the law is
//! designed on the scenario's vehicle at load: the trim rpm of level flight at u_d and the surge
//! row of the full linear model there (∂u̇/∂u, ∂u̇/∂n: docs/trim-linearize.md), taken on the
//! vehicle without its buoyancy error (a controller does not know it; the integral finds it).
//! It needs the 6-DOF plant and a propeller whose thrust the rpm sets.

use crate::Result;
use crate::analysis::linearize;
use crate::analysis::trim::{self, TrimSpec};
use crate::plant::AnyPlant;
use crate::toml_input::TomlSource;
use auvdive_core::controllers::speed::{SpeedController, SpeedPiGains, SurgeModel};
use auvdive_core::vehicles::RigidBodyModel;
use serde::{Deserialize, Serialize};

/// `[controller] speed`: the propeller law that holds `[reference] speed_mps`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SpeedSection {
    /// PI on the speed error about the trim rpm (`bandwidth` ω [rad/s], `zeta` ζ).
    Pi(SpeedPiGains),
}

/// The index of u in the full linear model's states, of n in its inputs.
const U: usize = 6;
const N: usize = 2;

/// The speed law of a scenario (copied fresh for each run), or `None` when the file asks for
/// none: validates `speed_mps` against `rpm`, the plant and the vehicle.
pub fn channel(
    src: &TomlSource,
    section: Option<&SpeedSection>,
    speed_mps: Option<f64>,
    rpm: f64,
    plant: &AnyPlant,
    buoyancy_error_n: f64,
) -> Result<Option<SpeedController>> {
    let Some(u_d) = speed_mps else {
        return match section {
            None => Ok(None),
            Some(_) => Err(src.invalid(
                "controller.speed",
                "{..}",
                "needs reference.speed_mps (the speed through water to hold)",
            )),
        };
    };
    let key = "reference.speed_mps";
    let u_d = src.in_range(key, u_d, 0.3, 5.0)?;
    if rpm != 0.0 {
        return Err(src.invalid(
            "reference.rpm",
            rpm,
            "cannot be given together with reference.speed_mps (the speed law sets the rpm)",
        ));
    }
    let AnyPlant::SixDof(p) = plant else {
        return Err(src.invalid(
            key,
            u_d,
            "needs plant = \"six-dof\" (the diving model flies at a constant speed)",
        ));
    };
    let vehicle = &p.vehicle;
    if trim::has_constant_thrust(vehicle) {
        return Err(src.invalid(
            key,
            u_d,
            "needs a propeller whose thrust the rpm sets (the vehicle's propulsion is \
             `constant`; use kind = \"rpm\", e.g. vehicles/remus100-rpm.toml)",
        ));
    }
    let spec = TrimSpec {
        speed: u_d,
        dive_rate: 0.0,
        buoyancy_delta: -buoyancy_error_n,
    };
    let level = trim::solve(vehicle, &spec).map_err(|e| {
        src.invalid(
            key,
            u_d,
            &format!(
                "has no level trim to design the speed law on: {}",
                e.describe()
            ),
        )
    })?;
    let linear = linearize::full(vehicle, &level);
    let model = SurgeModel {
        n_trim: level.n,
        a: linear.a[(U, U)],
        b: linear.b[(U, N)],
        n_max: RigidBodyModel::actuators(vehicle).propeller.limit,
    };
    let gains = match section {
        Some(SpeedSection::Pi(g)) => *g,
        None => SpeedPiGains::default(),
    };
    SpeedController::new(u_d, gains, model)
        .map(Some)
        .map_err(|e| match e.name {
            "bandwidth" | "zeta" => src.param_error("controller.speed", &e),
            _ => src.invalid(
                key,
                u_d,
                &format!(
                    "cannot be held by the speed law: its surge model's {} = {} must be {}",
                    e.name, e.value, e.requirement
                ),
            ),
        })
}
