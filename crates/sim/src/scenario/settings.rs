//! `[timing]`, `[output]`, `[envelope]` and `[metrics]` as the run's settings: steps, periods,
//! limits, and the bounds every run must keep.

use super::*;
use crate::scenario::file::TimingSection;

/// Largest recorded time series a run may hold in memory \[bytes\] (about 2 GB: 5 million rows
/// of the paper run's 50 columns).
pub const MAX_RECORDED_BYTES: u64 = 2_000_000_000;

/// Largest number of plant steps one run may take (10⁹ ≈ 116 days at h = 0.01 s).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// Coarsest plant step accepted \[s\]: REMUS's fastest mode (roll, ≈ 5 rad/s) needs h ≪ 0.2 s.
pub const MAX_H: f64 = 0.1;

/// Limits that end a run, in SI units and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// |θ| limit \[rad\].
    pub max_pitch: f64,
    /// Shallowest z \[m\].
    pub min_z: f64,
    /// Deepest z \[m\].
    pub max_z: f64,
    /// |z − z_d| limit \[m\].
    pub max_depth_error: f64,
    /// Linear speed limit [m/s].
    pub max_speed: f64,
    /// Angular rate limit [rad/s].
    pub max_rate: f64,
}

/// How the plant advances one step h.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stepping {
    /// Actuators by their exact zero-order-hold update, then the ODE by an integrator.
    Integrate(Integrator),
    /// Fossen's PythonVehicleSimulator's own forward-Euler order (see
    /// [`crate::plant::AnyPlant::peer_step`]).
    PeerEuler,
}

/// How a run is done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Duration \[s\].
    pub t_final: f64,
    /// Plant step h \[s\].
    pub h: f64,
    /// Controller period Ts \[s\].
    pub ts: f64,
    /// Ts/h.
    pub control_every: u64,
    /// Number of plant steps.
    pub steps: u64,
    /// How the plant is stepped.
    pub stepping: Stepping,
    /// Record every k-th plant step.
    pub record_every: u64,
    /// Limits.
    pub envelope: Envelope,
    /// Start of the "after transient" metrics \[s\].
    pub transient: f64,
}

pub(super) fn settings(src: &TomlSource, f: &ScenarioFile) -> Result<RunSettings> {
    let t = &f.timing;
    let Timing {
        t_final,
        h,
        ts,
        steps,
        control_every,
    } = timing(src, t)?;
    if f.output.every == 0 {
        return Err(src.invalid("output.every", 0, "must be >= 1"));
    }
    let envelope = envelope(src, f)?;
    let transient = src.non_negative("metrics.transient", f.metrics.transient)?;
    if transient >= t_final {
        return Err(src.invalid(
            "metrics.transient",
            transient,
            &format!("must be < timing.t_final = {t_final}"),
        ));
    }
    Ok(RunSettings {
        t_final,
        h,
        ts,
        control_every,
        steps,
        stepping: match t.integrator {
            IntegratorKind::Rk4 => Stepping::Integrate(Integrator::Rk4),
            IntegratorKind::Euler => Stepping::Integrate(Integrator::Euler),
            IntegratorKind::PeerEuler => Stepping::PeerEuler,
        },
        record_every: f.output.every,
        envelope,
        transient,
    })
}

/// The checked `[timing]` section.
struct Timing {
    t_final: f64,
    h: f64,
    ts: f64,
    steps: u64,
    control_every: u64,
}

/// `[timing]`: t_final, h, ts, each checked, with the number of steps and ts/h.
fn timing(src: &TomlSource, t: &TimingSection) -> Result<Timing> {
    let t_final = src.positive("timing.t_final", t.t_final)?;
    let h = src.positive("timing.h", t.h)?;
    if h > MAX_H {
        return Err(src.invalid(
            "timing.h",
            h,
            &format!("must be <= {MAX_H} s (coarser steps do not resolve the vehicle's dynamics)"),
        ));
    }
    if t_final < h {
        return Err(src.invalid("timing.t_final", t_final, &format!("must be >= h = {h}")));
    }
    let steps_f = (t_final / h).round();
    if (steps_f * h - t_final).abs() > 1e-9 * t_final {
        return Err(src.invalid(
            "timing.t_final",
            t_final,
            &format!("must be a whole number of plant steps h = {h}"),
        ));
    }
    if steps_f > MAX_STEPS as f64 {
        return Err(src.invalid(
            "timing.t_final",
            t_final,
            &format!("needs {steps_f} steps; at most {MAX_STEPS} are allowed"),
        ));
    }
    let ts = match t.ts {
        Some(ts) => src.positive("timing.ts", ts)?,
        None => h,
    };
    if ts > auvdive_core::controllers::MAX_DT {
        return Err(src.invalid(
            "timing.ts",
            ts,
            &format!(
                "must be <= {} s (the longest control period a controller accepts)",
                auvdive_core::controllers::MAX_DT
            ),
        ));
    }
    let ratio_f = (ts / h).round();
    if ratio_f < 1.0 || (ratio_f * h - ts).abs() > 1e-9 * ts {
        return Err(src.invalid(
            "timing.ts",
            ts,
            &format!("must be a whole multiple (>= 1) of h = {h}"),
        ));
    }
    Ok(Timing {
        t_final,
        h,
        ts,
        steps: steps_f as u64,
        control_every: ratio_f as u64,
    })
}

/// `[envelope]`: the bounds a run must stay within, checked (radians inside).
fn envelope(src: &TomlSource, f: &ScenarioFile) -> Result<Envelope> {
    let e = &f.envelope;
    let envelope = Envelope {
        max_pitch: deg2rad(src.in_range("envelope.max_pitch_deg", e.max_pitch_deg, 1.0, 89.0)?),
        min_z: src.finite("envelope.min_z", e.min_z)?,
        max_z: src.finite("envelope.max_z", e.max_z)?,
        max_depth_error: src.positive("envelope.max_depth_error", e.max_depth_error)?,
        max_speed: src.positive("envelope.max_speed", e.max_speed)?,
        max_rate: deg2rad(src.positive("envelope.max_rate_deg_s", e.max_rate_deg_s)?),
    };
    if envelope.max_z <= envelope.min_z {
        // Blame the bound the file wrote (a huge min_z against the default max_z is min_z's
        // fault, and only a written key has a line).
        use crate::toml_input::Shown;
        let (min, max) = (Shown(envelope.min_z), Shown(envelope.max_z));
        let (key, value, message) = if src.locate("envelope.max_z").is_some() {
            (
                "envelope.max_z",
                max,
                format!("must be > envelope.min_z = {min}"),
            )
        } else {
            (
                "envelope.min_z",
                min,
                format!("must be < envelope.max_z = {max} (its default)"),
            )
        };
        return Err(src.invalid(key, value, &message));
    }
    Ok(envelope)
}
