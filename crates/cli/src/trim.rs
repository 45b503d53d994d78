//! `auvdive trim` and `auvdive linearize`: steady flight of a scenario's vehicle and the linear
//! model about it (docs/trim-linearize.md).

use auvdive_sim::Error;
use auvdive_sim::analysis::linearize::{self, LinearModel, ModelReport};
use auvdive_sim::analysis::trim::{Trim, TrimRequest};
use auvdive_sim::output::{prepare_dir, write_atomic};
use auvdive_sim::scenario::Scenario;
use serde::Serialize;
use std::path::PathBuf;

/// The files `linearize` writes.
pub const LINEARIZE_FILES: &[&str] = &[
    "linearization.json",
    "A.csv",
    "B.csv",
    "A_longitudinal.csv",
    "B_longitudinal.csv",
];

/// Exit code when no trim exists (a result about the vehicle, like a divergence).
pub const NO_TRIM: i32 = 3;

/// Load the scenario and check the overrides.
fn setup(arg: &str, request: &TrimRequest) -> Result<Scenario, Error> {
    let scenario = crate::load_scenario(Some(arg), &[])?;
    for (flag, v) in [
        ("--speed", request.speed),
        ("--dive-rate", request.dive_rate),
        ("--buoyancy-error", request.buoyancy_error),
    ] {
        if let Some(v) = v
            && !v.is_finite()
        {
            return Err(Error::usage(format!("{flag} = {v}: must be finite")));
        }
    }
    if let Some(u) = request.speed
        && u <= 0.0
    {
        return Err(Error::usage(format!("--speed = {u}: must be > 0 m/s")));
    }
    let spec = scenario.trim_spec(request);
    if spec.speed <= 0.0 {
        return Err(Error::usage(format!(
            "the scenario starts at u = {} m/s: give the speed through water with --speed",
            spec.speed
        )));
    }
    if spec.dive_rate.abs() >= spec.speed {
        return Err(Error::usage(format!(
            "--dive-rate = {}: must be smaller in magnitude than the speed {} m/s",
            spec.dive_rate, spec.speed
        )));
    }
    Ok(scenario)
}

/// The trim as lines for the user.
fn describe(t: &Trim, buoyancy_error: f64) -> String {
    let propeller = if t.constant_thrust {
        format!(
            "thrust      {:.6} N (constant-thrust propeller: {:+.6} N beyond the vehicle's own)",
            t.thrust, t.thrust_deficit
        )
    } else {
        format!("rpm         {:.4} rpm (thrust {:.6} N)", t.n, t.thrust)
    };
    format!(
        "speed       {:.6} m/s (through water)\ndive rate   {:.6} m/s\nbuoyancy    {:+.6} N (B - W)\ntheta       {:.6} deg\ndelta_s     {:.6} deg\nw           {:.6} m/s\n{propeller}\nresidual    {:.3e} (max |u_dot, w_dot, q_dot, z_dot - W|), {} Newton iterations",
        t.speed,
        t.dive_rate + 0.0,
        buoyancy_error + 0.0,
        t.theta.to_degrees() + 0.0,
        t.delta_s.to_degrees() + 0.0,
        t.w + 0.0,
        t.residual,
        t.iterations
    )
}

/// The scenario `arg` and its trim for `request`; `None` when no trim exists (said on stdout:
/// a result about the vehicle, exit code [`NO_TRIM`]).
fn trimmed(arg: &str, request: &TrimRequest) -> Result<Option<(Scenario, Trim)>, Error> {
    let scenario = setup(arg, request)?;
    match scenario.trim(request) {
        Ok(t) => Ok(Some((scenario, t))),
        Err(e) => {
            println!("{}", e.describe());
            Ok(None)
        }
    }
}

/// `auvdive trim`; returns the exit code (0 trimmed, 3 no trim, 2 bad input).
pub fn trim(arg: &str, request: TrimRequest) -> Result<i32, Error> {
    let Some((scenario, t)) = trimmed(arg, &request)? else {
        return Ok(NO_TRIM);
    };
    let b = request
        .buoyancy_error
        .unwrap_or(scenario.file.vehicle.buoyancy_error_n);
    println!(
        "trim of {} ({}, 6-DOF):\n{}",
        scenario.name(),
        scenario.vehicle.name,
        describe(&t, b)
    );
    Ok(0)
}

/// `linearization.json`.
#[derive(Debug, Serialize)]
struct Report<'a> {
    scenario: &'a str,
    source: &'a str,
    vehicle: &'a str,
    auvdive_version: &'static str,
    /// The buoyancy error B − W of the trim [N].
    buoyancy_error_n: f64,
    trim: &'a Trim,
    /// ẋ at the trim (the full model's state order): zero where the trim balances the
    /// equations; the propeller's roll torque shows in ṗ and the dive rate in ż.
    x_dot_at_trim: Vec<f64>,
    /// Relative step of the central differences.
    step: f64,
    /// All twelve states, inputs [δs, δr, n].
    full: ModelReport,
    /// Pitch/heave/depth: states [w, q, z, θ], input δs (u, v, p, r, φ, ψ held at trim).
    longitudinal: ModelReport,
}

/// `auvdive linearize`; returns the exit code.
pub fn linearize(
    arg: &str,
    request: TrimRequest,
    out: Option<PathBuf>,
    force: bool,
) -> Result<i32, Error> {
    let Some((scenario, t)) = trimmed(arg, &request)? else {
        return Ok(NO_TRIM);
    };
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("linearize-{}", scenario.name())));
    // Held until the results are complete: another writer into `dir` would mix them.
    let lock = prepare_dir(&dir, LINEARIZE_FILES, force)?;
    let vehicle = scenario.plant.vehicle();
    let full = linearize::full(vehicle, &t);
    let lon = full.longitudinal();
    let report = Report {
        scenario: scenario.name(),
        source: &scenario.source,
        vehicle: &scenario.vehicle.name,
        auvdive_version: env!("CARGO_PKG_VERSION"),
        buoyancy_error_n: request
            .buoyancy_error
            .unwrap_or(scenario.file.vehicle.buoyancy_error_n),
        trim: &t,
        x_dot_at_trim: linearize::drift(vehicle, &t).iter().copied().collect(),
        step: linearize::DEFAULT_STEP,
        full: ModelReport::from(&full),
        longitudinal: ModelReport::from(&lon),
    };
    let files = linearize_files(&report, &full, &lon);
    let written = files
        .into_iter()
        .try_for_each(|(name, bytes)| write_atomic(&dir.join(name), &bytes))
        .and_then(|()| lock.finish());
    written?;
    println!(
        "trim of {} ({}):\n{}",
        scenario.name(),
        scenario.vehicle.name,
        describe(&t, report.buoyancy_error_n)
    );
    println!(
        "eigenvalues (pitch/heave/depth [w, q, z, theta]): {}",
        eigenvalues_text(&report.longitudinal)
    );
    println!(
        "eigenvalues (12 states): {}",
        eigenvalues_text(&report.full)
    );
    println!("wrote {}", dir.display());
    Ok(0)
}

/// The files of `auvdive linearize`: the report as JSON, A and B of both models as CSV.
fn linearize_files(
    report: &Report,
    full: &LinearModel,
    lon: &LinearModel,
) -> [(&'static str, Vec<u8>); 5] {
    let mut json = serde_json::to_vec_pretty(report).unwrap_or_default();
    json.push(b'\n');
    [
        ("linearization.json", json),
        (
            "A.csv",
            linearize::matrix_csv(&full.a, &full.states, &full.states),
        ),
        (
            "B.csv",
            linearize::matrix_csv(&full.b, &full.states, &full.inputs),
        ),
        (
            "A_longitudinal.csv",
            linearize::matrix_csv(&lon.a, &lon.states, &lon.states),
        ),
        (
            "B_longitudinal.csv",
            linearize::matrix_csv(&lon.b, &lon.states, &lon.inputs),
        ),
    ]
}

/// Eigenvalues as `re` or `re±imi`, four decimals, comma-separated.
fn eigenvalues_text(m: &ModelReport) -> String {
    m.eigenvalues
        .iter()
        .map(|e| {
            if e.im == 0.0 {
                format!("{:.4}", e.re)
            } else {
                format!("{:.4}{:+.4}i", e.re, e.im)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}
