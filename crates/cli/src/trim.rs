//! `auvdive trim` and `auvdive linearize`: steady flight of a scenario's vehicle and the linear
//! model about it (docs/trim-linearize.md).

use auvdive_sim::analysis::linearize::{self, ModelReport};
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

/// Load the scenario and check the overrides; `Err(exit code)` after printing why.
fn setup(arg: &str, request: &TrimRequest) -> Result<Scenario, i32> {
    let scenario = crate::load_scenario(Some(arg), &[]).map_err(|e| {
        eprintln!("error: {e}");
        e.exit_code()
    })?;
    for (flag, v) in [
        ("--speed", request.speed),
        ("--dive-rate", request.dive_rate),
        ("--buoyancy-error", request.buoyancy_error),
    ] {
        if let Some(v) = v
            && !v.is_finite()
        {
            eprintln!("error: {flag} = {v}: must be finite");
            return Err(2);
        }
    }
    if let Some(u) = request.speed
        && u <= 0.0
    {
        eprintln!("error: --speed = {u}: must be > 0 m/s");
        return Err(2);
    }
    let spec = scenario.trim_spec(request);
    if spec.speed <= 0.0 {
        eprintln!(
            "error: the scenario starts at u = {} m/s: give the speed through water with --speed",
            spec.speed
        );
        return Err(2);
    }
    if spec.dive_rate.abs() >= spec.speed {
        eprintln!(
            "error: --dive-rate = {}: must be smaller in magnitude than the speed {} m/s",
            spec.dive_rate, spec.speed
        );
        return Err(2);
    }
    Ok(scenario)
}

fn solve(scenario: &Scenario, request: &TrimRequest) -> Result<Trim, i32> {
    scenario.trim(request).map_err(|e| {
        println!("{}", e.describe());
        NO_TRIM
    })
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

/// The scenario `arg` and its trim for `request`, or the exit code already reported.
fn trimmed(arg: &str, request: &TrimRequest) -> Result<(Scenario, Trim), i32> {
    let scenario = setup(arg, request)?;
    let t = solve(&scenario, request)?;
    Ok((scenario, t))
}

/// `auvdive trim`; returns the exit code (0 trimmed, 3 no trim, 2 bad input).
pub fn trim(arg: &str, request: TrimRequest) -> i32 {
    let (scenario, t) = match trimmed(arg, &request) {
        Ok(st) => st,
        Err(code) => return code,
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
    0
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
pub fn linearize(arg: &str, request: TrimRequest, out: Option<PathBuf>, force: bool) -> i32 {
    let (scenario, t) = match trimmed(arg, &request) {
        Ok(st) => st,
        Err(code) => return code,
    };
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("linearize-{}", scenario.name())));
    // Held until the results are complete: another writer into `dir` would mix them.
    let lock = match prepare_dir(&dir, LINEARIZE_FILES, force) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return e.exit_code();
        }
    };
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
    let mut json = serde_json::to_vec_pretty(&report).unwrap_or_default();
    json.push(b'\n');
    let files: [(&str, Vec<u8>); 5] = [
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
    ];
    let written = files
        .into_iter()
        .try_for_each(|(name, bytes)| write_atomic(&dir.join(name), &bytes))
        .and_then(|()| lock.finish());
    if let Err(e) = written {
        eprintln!("error: {e}");
        return e.exit_code();
    }
    println!(
        "trim of {} ({}):\n{}",
        scenario.name(),
        scenario.vehicle.name,
        describe(&t, report.buoyancy_error_n)
    );
    let fmt = |m: &ModelReport| {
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
    };
    println!(
        "eigenvalues (pitch/heave/depth [w, q, z, theta]): {}",
        fmt(&report.longitudinal)
    );
    println!("eigenvalues (12 states): {}", fmt(&report.full));
    println!("wrote {}", dir.display());
    0
}
