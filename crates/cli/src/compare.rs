//! `auvdive compare SCENARIO --controllers a,b,c`: the same scenario with each controller, a
//! metrics table (CSV and Markdown) and overlay plots of depth error, pitch and fin angle.

use crate::figures::{Figures, col, col_deg, fin_limit_lines, panel, stern_limit_deg};
use auvdive_core::controllers::ReferenceFilter;
use auvdive_plot::{Marker, Panel, Series};
use auvdive_sim::controller::{AnyController, ControllerKind};
use auvdive_sim::executor;
use auvdive_sim::metrics::{Metrics, MetricsAccumulator, SETTLING_BAND, StepInfo};
use auvdive_sim::output::{prepare_dir, timeseries_csv, write_atomic};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::file::ControllerSection;
use auvdive_sim::scenario::{Scenario, build_controller_for};
use auvdive_sim::toml_input::{TomlSource, parse_toml};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files `compare` writes.
pub const COMPARE_FILES: &[&str] = &[
    "compare.csv",
    "compare.md",
    "depth_error.png",
    "pitch.png",
    "fins.png",
];

/// One controller's run.
struct Entry {
    kind: String,
    /// [`AnyController::form`] and whose gains it ran.
    form: String,
    series: TimeSeries,
    metrics: Metrics,
    outcome: String,
    /// Where and why the run stopped early ([`crate::figures::outcome_marker`]).
    end: Option<(f64, String)>,
    /// The infeasibility event (a fin commanded past ±90°), if any.
    infeasible: Option<String>,
}

/// The controller `entry` (`KIND` or `KIND:FORM`) for `scenario`: the scenario's own (with its
/// gains) when it names that kind, otherwise that kind with its default gains; with the
/// vehicle's signs, and `FORM` the pvs-autopilot's `reference_filter` (`peer` or `none`).
/// Returns the controller and whose gains it runs.
fn controller_for(
    scenario: &Scenario,
    entry: &str,
) -> Result<(AnyController, &'static str), auvdive_sim::Error> {
    let (kind, form) = match entry.split_once(':') {
        Some((k, f)) => (k, Some(f)),
        None => (entry, None),
    };
    let src = TomlSource::new("--controllers", format!("kind = {kind:?}\n"));
    let Some(kind) = ControllerKind::from_name(kind) else {
        let known: Vec<_> = ControllerKind::ALL.iter().map(|k| k.name()).collect();
        return Err(src.invalid(
            "controllers",
            format!("{kind:?}"),
            &format!(
                "is not a controller; {}(known: {})",
                auvdive_sim::suggest::did_you_mean(kind, known.iter().copied()),
                known.join(", ")
            ),
        ));
    };
    let own = scenario.controller.kind() == kind;
    let gains = if own {
        "scenario gains"
    } else {
        "default gains"
    };
    let Some(form) = form else {
        if own {
            return Ok((scenario.controller.clone(), gains));
        }
        let section: ControllerSection = parse_toml(&src)?;
        return Ok((
            build_controller_for(&src, &section, &scenario.controller_context())?,
            gains,
        ));
    };
    if kind != ControllerKind::PvsAutopilot || !matches!(form, "peer" | "none") {
        return Err(src.invalid(
            "controllers",
            format!("{entry:?}"),
            "names a form only pvs-autopilot has (pvs-autopilot:peer or pvs-autopilot:none)",
        ));
    }
    let mut section = match &scenario.file.controller.law {
        s @ ControllerSection::PvsAutopilot { .. } => s.clone(),
        _ => parse_toml(&src)?,
    };
    if let ControllerSection::PvsAutopilot {
        reference_filter, ..
    } = &mut section
    {
        *reference_filter = if form == "none" {
            ReferenceFilter::None
        } else {
            ReferenceFilter::Peer
        };
    }
    Ok((
        build_controller_for(&src, &section, &scenario.controller_context())?,
        gains,
    ))
}

/// The outcome as compare.md shows it: marked when the run is infeasible (its numbers stay,
/// but they are not a vehicle's).
fn outcome_cell(e: &Entry) -> String {
    match &e.infeasible {
        Some(why) => format!(
            "{} — **{}**",
            e.outcome,
            why.replacen("infeasible", "INFEASIBLE", 1)
        ),
        None => e.outcome.clone(),
    }
}

fn opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map_or("n/a".into(), |v| format!("{:.*}", digits, v * scale))
}

/// `auvdive compare` (with `html`, also `report.html`); returns the exit code (0 when every
/// run completed, 3 otherwise).
pub fn compare(
    arg: &str,
    sets: &[String],
    controllers: &str,
    out: Option<PathBuf>,
    force: bool,
    html: bool,
) -> Result<i32, auvdive_sim::Error> {
    let scenario = crate::load_scenario(Some(arg), sets)?;
    let built = build_controllers(&scenario, controllers)?;
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("compare-{}", scenario.name())));
    let mut files = COMPARE_FILES.to_vec();
    if html {
        files.push(crate::report::REPORT_FILE);
    }
    // Held until the results are complete: another writer into `dir` would mix them.
    let lock = prepare_dir(&dir, &files, force)?;
    let entries: Vec<Entry> = built
        .into_iter()
        .map(|(kind, form, c)| run_entry(&scenario, kind, form, c))
        .collect();
    let md = compare_md(&scenario, &entries);
    let mut results = vec![
        write_atomic(&dir.join("compare.csv"), compare_csv(&entries).as_bytes()),
        write_atomic(&dir.join("compare.md"), md.as_bytes()),
    ];
    results.push(write_overlays(&dir, &scenario, &entries));
    for e in &entries {
        let sub = dir.join(&e.kind);
        results.push(
            std::fs::create_dir_all(&sub)
                .map_err(|err| auvdive_sim::Error::io(&sub, err))
                .and_then(|_| {
                    write_atomic(&sub.join("timeseries.csv"), &timeseries_csv(&e.series))
                }),
        );
    }
    if let Some(e) = results.into_iter().find_map(Result::err) {
        return Err(e);
    }
    // From the files just written, so the page shows exactly what `auvdive report` would.
    crate::report::finish_results(&dir, lock, html)?;
    println!("{md}");
    println!("wrote {}", dir.display());
    Ok(if entries.iter().all(|e| e.outcome == "completed") {
        0
    } else {
        3
    })
}

/// The controllers `--controllers` names, each with its form ("peer reference filter; gains
/// …"), built for the scenario.
fn build_controllers(
    scenario: &Scenario,
    controllers: &str,
) -> Result<Vec<(String, String, AnyController)>, auvdive_sim::Error> {
    let mut built = Vec::new();
    for k in controllers
        .split(',')
        .map(str::trim)
        .filter(|k| !k.is_empty())
    {
        let (c, gains) = controller_for(scenario, k)?;
        let form = [auvdive_sim::controller::form(&c), gains.to_owned()]
            .into_iter()
            .filter(|f| !f.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        built.push((k.to_string(), form, c));
    }
    if built.is_empty() {
        return Err(auvdive_sim::Error::usage(
            "--controllers names no controller",
        ));
    }
    Ok(built)
}

/// One controller's run of the scenario.
fn run_entry(scenario: &Scenario, kind: String, form: String, c: AnyController) -> Entry {
    eprintln!("running {} with {kind} ...", scenario.name());
    let mut obs = (
        TimeSeries::new(
            scenario.settings.record_every,
            &scenario.diagnostic_names(&c),
        ),
        MetricsAccumulator::for_scenario(scenario),
    );
    let report = executor::run_with(scenario, c, &mut obs, &mut |_| {});
    let (mut series, m) = obs;
    series.finish();
    Entry {
        kind,
        form,
        series,
        metrics: m.metrics(),
        outcome: report.outcome.describe(),
        end: crate::figures::outcome_marker(&report.outcome),
        infeasible: report
            .events
            .infeasible
            .map(|(t, what)| format!("{what} at t = {t:.2} s")),
    }
}

/// compare.csv: one row per controller (the column names are a contract: append only).
fn compare_csv(entries: &[Entry]) -> String {
    let mut csv = String::from(
        "controller,outcome,rms_depth_error,max_depth_error,settling_time,max_abs_theta,saturation_fraction,control_effort,delta_s_total_variation,max_abs_delta_s_cmd,rms_heading_error,max_heading_error,form,feasible,iae_depth,ise_depth,itae_depth,iae_heading,ise_heading,itae_heading,step_rise_time,step_settling_time,step_overshoot,heading_step_rise_time,heading_step_settling_time,heading_step_overshoot\n",
    );
    for e in entries {
        let m = &e.metrics;
        let cell = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let _ = writeln!(
            csv,
            "{},\"{}\",{},{},{},{},{},{},{},{},{},{},\"{}\",{},{},{},{},{},{},{},{},{},{},{},{},{}",
            e.kind,
            e.outcome.replace('"', "'"),
            cell(m.rms_depth_error),
            cell(m.max_depth_error),
            cell(m.settling_time),
            m.max_abs_theta,
            m.saturation_fraction,
            m.control_effort,
            m.delta_s_total_variation,
            m.max_abs_delta_s_cmd,
            cell(m.rms_heading_error),
            cell(m.max_heading_error),
            e.form.replace('"', "'"),
            e.infeasible.is_none(),
            cell(m.iae_depth),
            cell(m.ise_depth),
            cell(m.itae_depth),
            cell(m.iae_heading),
            cell(m.ise_heading),
            cell(m.itae_heading),
            cell(m.step_info.and_then(|i| i.rise_time)),
            cell(m.step_info.and_then(|i| i.settling_time)),
            cell(m.step_info.map(|i| i.overshoot)),
            cell(m.heading_step_info.and_then(|i| i.rise_time)),
            cell(m.heading_step_info.and_then(|i| i.settling_time)),
            cell(m.heading_step_info.map(|i| i.overshoot)),
        );
    }
    csv
}

/// compare.md: the metrics table and the integral criteria.
fn compare_md(scenario: &Scenario, entries: &[Entry]) -> String {
    let tr = scenario.settings.transient;
    let mut md = format!(
        "# {} — controller comparison\n\nDepth-error metrics after t = {tr} s; settling = |z − z_d| ≤ {SETTLING_BAND} m for the rest of the run.\n\n| controller | form | outcome | RMS depth error [m] | max depth error [m] | settling time [s] | max abs theta [deg] | fin saturated [%] | control effort RMS delta_s [deg] | TV of delta_s [rad] | max abs delta_s command [deg] | RMS heading error [deg] | max heading error [deg] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        scenario.name()
    );
    for e in entries {
        let m = &e.metrics;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.2} | {:.1} | {:.2} | {:.3} | {:.2} | {} | {} |",
            e.kind,
            e.form,
            outcome_cell(e),
            opt(m.rms_depth_error, 1.0, 4),
            opt(m.max_depth_error, 1.0, 4),
            opt(m.settling_time, 1.0, 1),
            m.max_abs_theta.to_degrees(),
            100.0 * m.saturation_fraction,
            m.control_effort.to_degrees(),
            m.delta_s_total_variation,
            m.max_abs_delta_s_cmd.to_degrees(),
            opt(m.rms_heading_error, 180.0 / std::f64::consts::PI, 2),
            opt(m.max_heading_error, 180.0 / std::f64::consts::PI, 2)
        );
    }
    md.push_str(&integral_table(entries, tr));
    md
}

/// The overlays of every controller: depth error, pitch and stern plane.
fn write_overlays(
    dir: &Path,
    scenario: &Scenario,
    entries: &[Entry],
) -> Result<(), auvdive_sim::Error> {
    let overlay = |f: &dyn Fn(&TimeSeries) -> Vec<f64>| -> Vec<Series> {
        entries
            .iter()
            .map(|e| Series::line(e.kind.clone(), col(&e.series, "t"), f(&e.series)))
            .collect()
    };
    let depth_err = |s: &TimeSeries| {
        col(s, "z")
            .iter()
            .zip(col(s, "z_d"))
            .map(|(z, d)| z - d)
            .collect()
    };
    let name = scenario.name();
    // A run that stopped early: a marker at its end, in its line's colour.
    let markers: Vec<Marker> = entries
        .iter()
        .enumerate()
        .filter_map(|(i, e)| {
            let (t, why) = e.end.as_ref()?;
            Some(Marker {
                x: *t,
                label: format!("{}: {why}", e.kind),
                color: Some(i),
            })
        })
        .collect();
    let marked = |p: Panel| {
        vec![Panel {
            markers: markers.clone(),
            ..p
        }]
    };
    let mut fins = panel(
        "Stern plane (actual)",
        "δₛ [deg]",
        overlay(&|s| col_deg(s, "delta_s")),
    );
    if let Some(l) = stern_limit_deg(scenario) {
        fins.hlines = fin_limit_lines(l);
    }
    let mut figures = Figures::default();
    figures.add(
        "depth_error",
        &format!("{name}: depth error"),
        marked(panel("Depth error", "z − z_d [m]", overlay(&depth_err))),
    );
    figures.add(
        "pitch",
        &format!("{name}: pitch"),
        marked(panel(
            "Pitch angle",
            "θ [deg]",
            overlay(&|s| col_deg(s, "theta")),
        )),
    );
    figures.add("fins", &format!("{name}: stern plane"), marked(fins));
    figures.write(dir)
}

/// The integral criteria of every controller and, for a step reference, its step response
/// (python-control's `step_info` definitions), as Markdown tables.
fn integral_table(entries: &[Entry], transient: f64) -> String {
    let mut md = format!(
        "\nIntegral criteria of the errors after t = {transient} s (trapezoidal rule over the plant steps; ITAE weights by the time since t = {transient} s).\n\n| controller | IAE depth [m·s] | ISE depth [m²·s] | ITAE depth [m·s²] | IAE heading [deg·s] |\n|---|---|---|---|---|\n"
    );
    for e in entries {
        let m = &e.metrics;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            e.kind,
            opt(m.iae_depth, 1.0, 4),
            opt(m.ise_depth, 1.0, 4),
            opt(m.itae_depth, 1.0, 1),
            opt(m.iae_heading, 180.0 / std::f64::consts::PI, 2)
        );
    }
    md.push_str(&step_table(
        entries,
        "the depth (python-control `step_info`: 10–90 % rise, 2 % settling band; times after the step, values from the depth before it)",
        ("m", 1.0, 3),
        |m| m.step_info,
    ));
    md.push_str(&step_table(
        entries,
        "the heading (the same definitions on ssa(ψ − ψ0); times after the step)",
        ("deg", 180.0 / std::f64::consts::PI, 2),
        |m| m.heading_step_info,
    ));
    md
}

/// The step-response table of `what` (empty when no controller has one): each controller's
/// `info`, the peak in `peak` = (unit, factor from SI, decimals).
fn step_table(
    entries: &[Entry],
    what: &str,
    (unit, scale, digits): (&str, f64, usize),
    info: fn(&Metrics) -> Option<StepInfo>,
) -> String {
    if !entries.iter().any(|e| info(&e.metrics).is_some()) {
        return String::new();
    }
    let mut md = format!(
        "\nStep response of {what}.\n\n| controller | rise time [s] | settling time [s] | overshoot [%] | undershoot [%] | peak [{unit}] | peak time [s] |\n|---|---|---|---|---|---|---|\n"
    );
    for e in entries {
        let Some(i) = info(&e.metrics) else {
            continue;
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {:.2} | {:.*} | {:.1} |",
            e.kind,
            opt(i.rise_time, 1.0, 1),
            opt(i.settling_time, 1.0, 1),
            i.overshoot,
            i.undershoot,
            digits,
            i.peak * scale,
            i.peak_time
        );
    }
    md
}
