//! `[initial]`: the start state, inside the envelope and the fins' limits.

use super::*;

pub(super) fn initial(src: &TomlSource, f: &ScenarioFile, env: &Envelope) -> Result<PlantState> {
    let i = &f.initial;
    let k = |name: &str| format!("initial.{name}");
    let x = PlantState {
        eta: Vector6::new(
            src.finite(&k("x"), i.x)?,
            src.finite(&k("y"), i.y)?,
            src.finite(&k("z"), i.z)?,
            deg2rad(src.in_range(&k("phi_deg"), i.phi_deg, -180.0, 180.0)?),
            deg2rad(src.finite(&k("theta_deg"), i.theta_deg)?),
            deg2rad(src.finite(&k("psi_deg"), i.psi_deg)?),
        ),
        nu: Vector6::new(
            src.finite(&k("u"), i.u)?,
            src.finite(&k("v"), i.v)?,
            src.finite(&k("w"), i.w)?,
            deg2rad(src.finite(&k("p_deg_s"), i.p_deg_s)?),
            deg2rad(src.finite(&k("q_deg_s"), i.q_deg_s)?),
            deg2rad(src.finite(&k("r_deg_s"), i.r_deg_s)?),
        ),
        actuators: Actuators {
            delta_s: deg2rad(src.finite(&k("delta_s_deg"), i.delta_s_deg)?),
            delta_r: deg2rad(src.finite(&k("delta_r_deg"), i.delta_r_deg)?),
            n: src.in_range(&k("n_rpm"), i.n_rpm, -1e5, 1e5)?,
        },
    };
    if x.eta[4].abs() >= env.max_pitch {
        return Err(src.invalid(
            "initial.theta_deg",
            i.theta_deg,
            &format!(
                "must be inside the pitch envelope ±{} deg",
                f.envelope.max_pitch_deg
            ),
        ));
    }
    if x.eta[2] < env.min_z || x.eta[2] > env.max_z {
        return Err(src.invalid(
            "initial.z",
            i.z,
            &format!(
                "must be inside the depth envelope [{}, {}] m",
                env.min_z, env.max_z
            ),
        ));
    }
    for (j, name) in ["u", "v", "w"].iter().enumerate() {
        if x.nu[j].abs() > env.max_speed {
            return Err(src.invalid(&k(name), x.nu[j], "must be inside envelope.max_speed"));
        }
    }
    // The rates like the speeds: a start the envelope would end at t = 0 is refused up front.
    for (j, (name, deg)) in [
        ("p_deg_s", i.p_deg_s),
        ("q_deg_s", i.q_deg_s),
        ("r_deg_s", i.r_deg_s),
    ]
    .into_iter()
    .enumerate()
    {
        if x.nu[3 + j].abs() > env.max_rate {
            return Err(src.invalid(
                &k(name),
                deg,
                &format!(
                    "must be inside envelope.max_rate_deg_s = {}",
                    f.envelope.max_rate_deg_s
                ),
            ));
        }
    }
    Ok(x)
}

/// The initial fin angles inside the vehicle's limits (after the scenario's overrides).
pub(super) fn initial_fins_within_limits(
    src: &TomlSource,
    f: &ScenarioFile,
    x: &PlantState,
    vehicle: &Vehicle,
) -> Result<()> {
    let set = auvdive_core::vehicles::RigidBodyModel::actuators(&vehicle.model);
    for (key, value_deg, v, limit) in [
        (
            "initial.delta_s_deg",
            f.initial.delta_s_deg,
            x.actuators.delta_s,
            set.stern_plane.limit,
        ),
        (
            "initial.delta_r_deg",
            f.initial.delta_r_deg,
            x.actuators.delta_r,
            set.rudder.limit,
        ),
    ] {
        // Unlimited fins (the paper's setting) still start inside ±90 deg.
        let limit = limit.min(std::f64::consts::FRAC_PI_2);
        if v.abs() > limit {
            return Err(src.invalid(
                key,
                value_deg,
                &format!("must be within the fin limit ±{} deg", limit.to_degrees()),
            ));
        }
    }
    Ok(())
}
