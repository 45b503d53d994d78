//! The speed channel of a scenario: `[reference] speed_mps` (a speed through water to hold)
//! and the `[controller] speed` law that holds it with the propeller beside any depth
//! controller.
//!
//! Without `speed_mps` the propeller runs at `[reference] rpm` as before. With it, the law is
//! designed at load on the vehicle as the scenario names it (in a sweep that perturbs its
//! coefficients, the nominal one: a design knows the nominal model only, as `lqr`'s does): the
//! trim rpm of level flight at u_d and the surge row of the full linear model there (∂u̇/∂u,
//! ∂u̇/∂n: docs/trim-linearize.md), without the buoyancy error (a controller does not know it;
//! the integral finds it). It needs the 6-DOF plant and a propeller whose thrust the rpm sets.

use crate::Result;
use crate::analysis::linearize::{self, PROPELLER_INPUT, SURGE_STATE};
use crate::analysis::trim::{self, TrimSpec};
use crate::plant::AnyPlant;
use crate::toml_input::TomlSource;
use crate::vehicle::VehicleModel;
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

/// What a scenario asks of its propeller: the file's `[controller] speed`, `[reference]
/// speed_mps` and `[reference] rpm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedRequest<'a> {
    /// `[controller] speed`.
    pub section: Option<&'a SpeedSection>,
    /// `[reference] speed_mps` \[m/s\].
    pub speed_mps: Option<f64>,
    /// `[reference] rpm` \[rpm\].
    pub rpm: f64,
}

/// The largest ω·Ts the law takes: a discrete PI at a tenth of its sample rate and faster
/// swings the propeller from limit to limit.
pub const MAX_BANDWIDTH_TIMES_TS: f64 = 0.2;

const KEY: &str = "reference.speed_mps";

/// The speed law of a scenario (copied fresh for each run), or `None` when the file asks for
/// none: `request` validated against the plant, and the law placed on `design` (the vehicle
/// as named, carrying the scenario's `buoyancy_error_n` \[N\]) for the control period `ts` \[s\].
pub fn channel(
    src: &TomlSource,
    request: SpeedRequest<'_>,
    plant: &AnyPlant,
    design: &VehicleModel,
    buoyancy_error_n: f64,
    ts: f64,
) -> Result<Option<SpeedController>> {
    let Some(u_d) = checked_demand(src, &request, plant, design)? else {
        return Ok(None);
    };
    let gains = match request.section {
        Some(SpeedSection::Pi(g)) => *g,
        None => SpeedPiGains::default(),
    };
    if gains.bandwidth * ts > MAX_BANDWIDTH_TIMES_TS {
        return Err(src.invalid(
            "controller.speed.bandwidth",
            gains.bandwidth,
            &format!(
                "must be at most {MAX_BANDWIDTH_TIMES_TS}/timing.ts = {} rad/s (a faster loop \
                 swings the propeller between its limits at this control period)",
                MAX_BANDWIDTH_TIMES_TS / ts
            ),
        ));
    }
    let model = surge_model(src, design, u_d, buoyancy_error_n)?;
    SpeedController::new(u_d, gains, model)
        .map(Some)
        .map_err(|e| match e.name {
            "bandwidth" | "zeta" => src.param_error("controller.speed", &e),
            _ => src.invalid(
                KEY,
                u_d,
                &format!(
                    "cannot be held by the speed law: its surge model's {} = {} must be {}",
                    e.name, e.value, e.requirement
                ),
            ),
        })
}

/// u_d \[m/s\] when the file asks for a speed law and may have one, `None` when it asks for
/// none; an error for a law without a demand, a demand beside an rpm, off the 6-DOF plant or
/// on a constant-thrust vehicle.
fn checked_demand(
    src: &TomlSource,
    request: &SpeedRequest<'_>,
    plant: &AnyPlant,
    design: &VehicleModel,
) -> Result<Option<f64>> {
    let Some(u_d) = request.speed_mps else {
        return match request.section {
            None => Ok(None),
            Some(_) => Err(src.invalid(
                "controller.speed",
                "{..}",
                "needs reference.speed_mps (the speed through water to hold)",
            )),
        };
    };
    let u_d = src.in_range(KEY, u_d, 0.3, 5.0)?;
    if request.rpm != 0.0 {
        return Err(src.invalid(
            "reference.rpm",
            request.rpm,
            "cannot be given together with reference.speed_mps (the speed law sets the rpm)",
        ));
    }
    if !matches!(plant, AnyPlant::SixDof(_)) {
        return Err(src.invalid(
            KEY,
            u_d,
            "needs plant = \"six-dof\" (the diving model flies at a constant speed)",
        ));
    }
    if trim::has_constant_thrust(design) {
        return Err(src.invalid(
            KEY,
            u_d,
            "needs a propeller whose thrust the rpm sets (the vehicle's propulsion is \
             `constant`; use kind = \"rpm\", e.g. vehicles/remus100-rpm.toml)",
        ));
    }
    Ok(Some(u_d))
}

/// The surge model the law is placed on: `vehicle` without its buoyancy error, trimmed level at
/// `u_d`, and the surge row of the full linear model there.
fn surge_model(
    src: &TomlSource,
    vehicle: &VehicleModel,
    u_d: f64,
    buoyancy_error_n: f64,
) -> Result<SurgeModel> {
    let spec = TrimSpec {
        speed: u_d,
        dive_rate: 0.0,
        buoyancy_delta: -buoyancy_error_n,
    };
    let level = trim::solve(vehicle, &spec).map_err(|e| {
        src.invalid(
            KEY,
            u_d,
            &format!(
                "has no level trim to design the speed law on: {}",
                e.describe()
            ),
        )
    })?;
    let linear = linearize::full(vehicle, &level);
    Ok(SurgeModel {
        n_trim: level.n,
        a: linear.a[(SURGE_STATE, SURGE_STATE)],
        b: linear.b[(SURGE_STATE, PROPELLER_INPUT)],
        n_max: RigidBodyModel::actuators(vehicle).propeller.limit,
    })
}
