//! Checks across sections: `[[faults]]` against the timing, the current and the buoyancy
//! error; `[environment]`. (`[sensors]`, `[fallbacks]` and each fault check themselves beside
//! their types.)

use super::*;

/// `[[faults]]`: each fault on its own, then what they do together with the rest of the file.
pub(super) fn validate_faults(src: &TomlSource, f: &ScenarioFile) -> Result<()> {
    if !f.faults.is_empty() && f.timing.integrator == IntegratorKind::PeerEuler {
        return Err(src.invalid(
            "faults",
            f.faults.len(),
            "cannot be combined with integrator = \"peer-euler\"",
        ));
    }
    for (i, fault) in f.faults.iter().enumerate() {
        fault.validate(src, i)?;
    }
    check_fault_sums(src, f)
}

/// Steps stack: each within its limit, many together could still exceed it. Refuse what they
/// can add up to if all were active at once (with the scenario's own current and buoyancy
/// error), so the limits mean what they say.
fn check_fault_sums(src: &TomlSource, f: &ScenarioFile) -> Result<()> {
    use crate::faults::FaultKind as K;
    let mut current = f.environment.current_ned.map(f64::abs);
    let mut buoyancy = f.vehicle.buoyancy_error_n.abs();
    for fault in &f.faults {
        match fault.kind {
            K::CurrentStep { delta_ned } => {
                for (c, d) in current.iter_mut().zip(delta_ned) {
                    *c += d.abs();
                }
            }
            K::BuoyancyStep { delta_n } => buoyancy += delta_n.abs(),
            _ => {}
        }
    }
    let speed = Vector3::from(current).norm();
    if speed > 5.0 {
        return Err(src.invalid(
            "faults",
            crate::toml_input::Shown(speed),
            "current-step faults can add up (with environment.current_ned) to a current above \
             5 m/s",
        ));
    }
    if buoyancy > 1000.0 {
        return Err(src.invalid(
            "faults",
            crate::toml_input::Shown(buoyancy),
            "buoyancy-step faults can add up (with vehicle.buoyancy_error_n) to more than \
             1000 N",
        ));
    }
    Ok(())
}

pub(super) fn environment(src: &TomlSource, f: &ScenarioFile) -> Result<Environment> {
    let e = &f.environment;
    let vec3 = |key: &str, v: [f64; 3]| -> Result<Vector3<f64>> {
        for (i, x) in v.iter().enumerate() {
            src.finite(&format!("environment.{key}.{i}"), *x)?;
        }
        Ok(Vector3::from(v))
    };
    let current = vec3("current_ned", e.current_ned)?;
    if current.norm() > 5.0 {
        return Err(src.invalid(
            "environment.current_ned",
            current.norm(),
            "has a speed above 5 m/s",
        ));
    }
    let force = vec3("force_body", e.force_body)?;
    let moment = vec3("moment_body", e.moment_body)?;
    let pitch_disturbance = match e.pitch_disturbance {
        PitchDisturbance::None => PitchDisturbance::None,
        PitchDisturbance::QCos { gain, omega } => PitchDisturbance::QCos {
            gain: src.finite("environment.pitch_disturbance.gain", gain)?,
            omega: src.non_negative("environment.pitch_disturbance.omega", omega)?,
        },
    };
    Ok(Environment {
        current_ned: current,
        tau_disturbance: Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z),
        pitch_disturbance,
        buoyancy_delta: 0.0,
    })
}
