//! The sections validated as a whole: `[sensors]`, `[fallbacks]`, `[[faults]]` and
//! `[environment]`.

use super::*;

pub(super) fn validate_sensors(src: &TomlSource, s: &crate::sensors::SensorsSection) -> Result<()> {
    for c in crate::channel::Channel::ALL {
        let Some(spec) = s.get(c) else { continue };
        let k = |n: &str| format!("sensors.{}.{n}", c.name());
        src.non_negative(&k("noise_std"), spec.noise_std)?;
        src.finite(&k("bias"), spec.bias)?;
        src.finite(&k("drift_per_s"), spec.drift_per_s)?;
        src.non_negative(&k("quantization"), spec.quantization)?;
        src.in_range(&k("delay_s"), spec.delay_s, 0.0, 10.0)?;
        if !(spec.dropout.is_finite() && (0.0..1.0).contains(&spec.dropout)) {
            return Err(src.invalid(&k("dropout"), spec.dropout, "must be in [0, 1)"));
        }
        src.non_negative(&k("rate_hz"), spec.rate_hz)?;
    }
    Ok(())
}

pub(super) fn validate_fallbacks(
    src: &TomlSource,
    f: &crate::supervisor::FallbacksSection,
) -> Result<()> {
    if let Some(d) = f.depth_dead_reckoning {
        src.positive(
            "fallbacks.depth_dead_reckoning.max_duration",
            d.max_duration,
        )?;
    }
    if let Some(s) = f.surface {
        let k = |n: &str| format!("fallbacks.surface.{n}");
        src.positive(&k("after_held"), s.after_held)?;
        src.in_range(&k("fin_error_deg"), s.fin_error_deg, 0.1, 90.0)?;
        src.positive(&k("fin_error_time"), s.fin_error_time)?;
        src.in_range(&k("stern_plane_deg"), s.stern_plane_deg, -90.0, 90.0)?;
        if let Some(rpm) = s.rpm {
            src.in_range(&k("rpm"), rpm, -1e5, 1e5)?;
        }
    }
    Ok(())
}

pub(super) fn validate_faults(src: &TomlSource, f: &ScenarioFile) -> Result<()> {
    use crate::faults::FaultKind as K;
    if !f.faults.is_empty() && f.timing.integrator == IntegratorKind::PeerEuler {
        return Err(src.invalid(
            "faults",
            f.faults.len(),
            "cannot be combined with integrator = \"peer-euler\"",
        ));
    }
    for (i, fault) in f.faults.iter().enumerate() {
        let k = |n: &str| format!("faults.{i}.{n}");
        src.non_negative(&k("t_start"), fault.t_start)?;
        if let Some(d) = fault.duration {
            src.positive(&k("duration"), d)?;
        }
        match fault.kind {
            K::SensorGlitch { offset, .. } => {
                src.finite(&k("offset"), offset)?;
            }
            K::SensorDelayed { delay_s, .. } => {
                src.in_range(&k("delay_s"), delay_s, 0.0, 10.0)?;
            }
            K::FinStuck { angle_deg, .. } => {
                src.in_range(&k("angle_deg"), angle_deg, -90.0, 90.0)?;
            }
            K::FinSlow { rate_deg_s, .. } => {
                src.positive(&k("rate_deg_s"), rate_deg_s)?;
            }
            K::FinWeak { effectiveness, .. } => {
                src.in_range(&k("effectiveness"), effectiveness, 0.0, 1.0)?;
            }
            K::CurrentStep { delta_ned } => {
                for (j, v) in delta_ned.iter().enumerate() {
                    src.in_range(&k(&format!("delta_ned.{j}")), *v, -5.0, 5.0)?;
                }
            }
            K::BuoyancyStep { delta_n } => {
                src.in_range(&k("delta_n"), delta_n, -1000.0, 1000.0)?;
            }
            K::SensorOff { .. }
            | K::SensorStuck { .. }
            | K::SensorNan { .. }
            | K::FinJammed { .. }
            | K::PropellerLoss {} => {}
        }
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
        None => PitchDisturbance::None,
        Some(PitchDisturbanceFile::QCos { gain, omega }) => PitchDisturbance::QCos {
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
