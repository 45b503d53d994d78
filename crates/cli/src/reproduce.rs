//! `auvdive reproduce`: the paper's scenario and its Figures 3–6, the guarantee of its theorem
//! made visible, the same controller on the full 6-DOF REMUS, and the basis-preset × derivative-
//! mode comparison — with the data behind every figure and a `report.md`.

use crate::figures::{Figures, col, panel};
use crate::run::{RESULT_FILES, metrics_line, simulate, write_results};
use auvdive_core::controllers::NnBacksteppingOptions;
use auvdive_core::controllers::nn_backstepping::{Basis, BasisPreset, DerivativeMode};
use auvdive_plot::{Panel, Series, SeriesStyle};
use auvdive_sim::controller::AnyController;
use auvdive_sim::executor::{self, Outcome, RunReport};
use auvdive_sim::metrics::{Metrics, MetricsAccumulator};
use auvdive_sim::output::{fmt_f64, prepare_dir, write_atomic};
use auvdive_sim::paper::{Guarantee, PaperObserver, PaperSamples, guarantee};
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Files `reproduce` writes at the top of its directory.
const FILES: &[&str] = &[
    "report.md",
    "figures.csv",
    "presets.md",
    "figure3.png",
    "figure4.png",
];

/// Number of weight histories drawn in Figure 6 (the largest at the end of the run).
const FIG6_WEIGHTS: usize = 8;

fn builtin(name: &str) -> Result<Scenario, auvdive_sim::Error> {
    Scenario::builtin(name).unwrap_or_else(|| {
        Err(auvdive_sim::Error::Io {
            path: PathBuf::from(name),
            source: std::io::Error::other("built-in scenario missing"),
        })
    })
}

/// Indices of the `k` weights largest in magnitude at the end.
fn largest_weights(s: &PaperSamples, k: usize) -> Vec<usize> {
    let last = &s.w_hat[s.w_hat.len() - s.n..];
    let mut idx: Vec<usize> = (0..s.n).collect();
    idx.sort_by(|a, b| last[*b].abs().total_cmp(&last[*a].abs()).then(a.cmp(b)));
    idx.truncate(k);
    idx.sort_unstable();
    idx
}

fn figures_csv(s: &PaperSamples, g: Option<&Guarantee>, weights: &[usize]) -> Vec<u8> {
    let mut out = String::from("t,f_true,w_phi,x1,x2,x3,c_hat_z,c_hat_z2,c_hat_b,c_hat_q,v3");
    for w in weights {
        let _ = write!(out, ",w_hat_{w}");
    }
    out.push('\n');
    let mut buf = ryu::Buffer::new();
    for i in 0..s.t.len() {
        let mut vals = vec![
            s.t[i],
            s.f_true[i],
            s.w_phi[i],
            s.x[0][i],
            s.x[1][i],
            s.x[2][i],
        ];
        vals.extend(s.c_hat.iter().map(|c| c[i]));
        vals.push(g.map_or(f64::NAN, |g| g.v3[i]));
        vals.extend(weights.iter().map(|w| s.w_hat[i * s.n + w]));
        let cells: Vec<String> = vals
            .iter()
            .map(|v| {
                if v.is_finite() {
                    fmt_f64(*v, &mut buf).to_owned()
                } else {
                    String::new()
                }
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out.into_bytes()
}

/// Subscript digits of `k` (Ŵ₁₂).
fn subscript(k: usize) -> String {
    k.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// A weight's legend entry: its index and the basis term it multiplies, "Ŵ₁₂ (u·q)".
pub fn weight_label(basis: Option<&Basis>, k: usize) -> String {
    match basis.and_then(|b| b.term_name(k)) {
        Some(term) => format!("Ŵ{} ({term})", subscript(k)),
        None => format!("Ŵ{}", subscript(k)),
    }
}

fn paper_figures(
    dir: &Path,
    s: &PaperSamples,
    g: Option<&Guarantee>,
    series: &TimeSeries,
    weights: &[usize],
    basis: Option<&Basis>,
) -> Result<(), auvdive_sim::Error> {
    let t = s.t.clone();
    let mut figures = Figures::default();
    figures.add(
        "figure3",
        "Figure 3: functional approximation of the network",
        vec![panel(
            "True F (eq. 4) and its approximation",
            "F [N m]",
            vec![
                Series::line("true F", t.clone(), s.f_true.clone()),
                Series::line("Ŵᵀφ", t.clone(), s.w_phi.clone()).with_style(SeriesStyle::Dashed),
            ],
        )],
    );
    figures.add(
        "figure4",
        "Figure 4: tracking errors",
        vec![
            panel(
                "x₁ = z − z_d",
                "x₁ [m]",
                vec![Series::line("x₁", t.clone(), s.x[0].clone())],
            ),
            panel(
                "x₂ = θ − α₁",
                "x₂ [rad]",
                vec![Series::line("x₂", t.clone(), s.x[1].clone())],
            ),
            panel(
                "x₃ = q − α₂",
                "x₃ [rad/s]",
                vec![Series::line("x₃", t.clone(), s.x[2].clone())],
            ),
        ],
    );
    figures.add(
        "figure5",
        "Figure 5: actual control input",
        vec![panel(
            "Stern-plane angle, eq. (42)",
            "δₛ [deg]",
            vec![Series::line(
                "δₛ",
                col(series, "t"),
                crate::figures::col_deg(series, "delta_s"),
            )],
        )],
    );
    figures.add(
        "figure6",
        "Figure 6: network weight estimates",
        vec![figure6_panel(s, weights, basis)],
    );
    if let Some(g) = g {
        figures.add(
            "guarantee",
            "The theorem's bounds against the measured errors",
            guarantee_panels(s, g),
        );
    }
    figures.write(dir)
}

/// Figure 6: the weights largest at the end, named by their basis terms.
fn figure6_panel(s: &PaperSamples, weights: &[usize], basis: Option<&Basis>) -> Panel {
    let t = s.t.clone();
    let lines = weights
        .iter()
        .map(|w| {
            Series::line(
                weight_label(basis, *w),
                t.clone(),
                (0..s.t.len()).map(|i| s.w_hat[i * s.n + w]).collect(),
            )
        })
        .collect();
    panel(
        &format!(
            "The {} weights largest at t = {} s",
            weights.len(),
            t.last().copied().unwrap_or(0.0)
        ),
        "Ŵ [-]",
        lines,
    )
}

/// V₃ against its ultimate bound μ, and |x₁| against √(ζ/k₁).
fn guarantee_panels(s: &PaperSamples, g: &Guarantee) -> Vec<Panel> {
    let t = s.t.clone();
    let abs_x1: Vec<f64> = s.x[0].iter().map(|v| v.abs()).collect();
    let mut v3 = panel(
        "V₃ (eq. 31) along the run",
        "V₃",
        vec![Series::line("V₃", t.clone(), g.v3.clone())],
    );
    v3.hlines = vec![(g.mu, "μ = ρ/λ (eq. 36)".into())];
    let mut x1 = panel(
        "Depth error against the guarantee",
        "|x₁| [m]",
        vec![Series::line("|x₁|", t, abs_x1)],
    );
    x1.hlines = vec![(g.x1_bound, "√(ζ/k₁) (eqs. 38–39)".into())];
    vec![v3, x1]
}

/// RMS over the samples with t ≥ `from`.
fn rms_from(t: &[f64], v: &[f64], from: f64) -> f64 {
    let sel: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from - 1e-9)
        .map(|(_, v)| v * v)
        .collect();
    (sel.iter().sum::<f64>() / sel.len().max(1) as f64).sqrt()
}

/// The preset × mode table: RMS x₁ over the last 100 s, max |δs|, RMS(F − ŴᵀΦ).
fn presets_table(base: &Scenario) -> String {
    let mut md = String::from(
        "| basis | mode | outcome | RMS x1, last 100 s [m] | max abs delta_s [deg] | RMS(F - W_hat^T Phi) [N m] |\n|---|---|---|---|---|---|\n",
    );
    let AnyController::NnBackstepping(c0) = &base.controller else {
        return md;
    };
    for preset in BasisPreset::ALL {
        for mode in DerivativeMode::ALL {
            let options = NnBacksteppingOptions {
                mode,
                basis: Basis::preset(preset),
                ..*c0.options()
            };
            let Ok(c) = auvdive_core::controllers::NnBackstepping::new(*c0.gains(), options) else {
                continue;
            };
            let mut obs = (
                PaperObserver::new(base, 1),
                MetricsAccumulator::new(
                    base.settings.t_final - 100.0,
                    auvdive_core::vehicles::Plant::actuators(&base.plant).stern_plane,
                ),
            );
            let report = executor::run_with(
                base,
                AnyController::NnBackstepping(c),
                &mut obs,
                &mut |_| {},
            );
            let (p, m) = obs;
            let s = &p.samples;
            let approx: Vec<f64> = s.f_true.iter().zip(&s.w_phi).map(|(a, b)| a - b).collect();
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {:.2} | {:.4} |",
                preset.name(),
                mode.name(),
                report.outcome.kind(),
                m.metrics()
                    .rms_depth_error
                    .map_or("n/a".into(), |v| format!("{v:.3e}")),
                m.metrics().max_abs_delta_s.to_degrees(),
                rms_from(&s.t, &approx, 0.0),
            );
        }
    }
    md
}

/// `auvdive reproduce`; returns the exit code.
pub fn reproduce(out: Option<PathBuf>, force: bool, html: bool) -> Result<i32, auvdive_sim::Error> {
    let dir = out.unwrap_or_else(|| PathBuf::from("out/paper-reproduction"));
    let scenarios = ["paper", "paper-6dof-level", "paper-6dof-on-reference"]
        .iter()
        .map(|n| builtin(n))
        .collect::<Result<Vec<_>, _>>()?;
    let mut all_files: Vec<&str> = FILES.to_vec();
    all_files.extend(RESULT_FILES);
    if html {
        all_files.push(crate::report::REPORT_FILE);
    }
    // Held until the results are complete: another writer into `dir` would mix them.
    let lock = prepare_dir(&dir, &all_files, force)?;
    let paper = &scenarios[0];
    eprintln!(
        "reproducing Li, Lee & Jun (2004), sec. 4.2: {} ...",
        paper.file.description
    );
    // The paper run, with its standard results and the paper's quantities every 10th step.
    let PaperRun {
        series,
        samples: s,
        metrics,
        report,
        wall,
    } = run_paper(paper);
    let g = guarantee(paper, &s);
    let weights = largest_weights(&s, FIG6_WEIGHTS);
    let basis = match &paper.controller {
        AnyController::NnBackstepping(c) => Some(c.options().basis),
        _ => None,
    };
    let steps = [
        write_results(&dir, paper, &series, metrics, &report, wall),
        write_atomic(
            &dir.join("figures.csv"),
            &figures_csv(&s, g.as_ref(), &weights),
        ),
        paper_figures(&dir, &s, g.as_ref(), &series, &weights, basis.as_ref()),
    ];
    if let Some(e) = steps.into_iter().find_map(Result::err) {
        return Err(e);
    }
    let mut md = format!(
        "# Reproduction of Li, Lee & Jun (2004), sec. 4.2\n\nProduced by `auvdive reproduce` (auvdive {}). Scenario `scenarios/paper.toml`: {}\n\nThe paper simulates KRISO's ASUM AUV but publishes none of its coefficients; these runs use the same equations (40)-(43) on the REMUS 100 of Prestero (2001), the published vehicle of the same class. docs/paper-reproduction.md lists what the paper gives, what it leaves open and what auvdive chose.\n\n",
        env!("CARGO_PKG_VERSION"),
        paper.file.description
    );
    let _ = writeln!(
        md,
        "## The paper's scenario\n\n- outcome: {}\n- {}\n",
        report.outcome.describe(),
        metrics_line(&metrics)
    );
    md.push_str("Figures: `figure3` (true F and its approximation W_hat^T Phi), `figure4` (x1, x2, x3), `figure5` (delta_s), `figure6` (the weights largest at the end), as PNG and SVG; data in `figures.csv` (every 10th control step) and `timeseries.csv`.\n\n");
    if let Some(g) = &g {
        md.push_str(&guarantee_md(g, &metrics));
    }
    md.push_str(
        "## The same controller on the full 6-DOF REMUS (true kinematics, 20 deg fins)\n\n",
    );
    for s6 in &scenarios[1..] {
        md.push_str(&six_dof_run(&dir, s6)?);
    }
    eprintln!("comparing basis presets and derivative modes (6 runs) ...");
    let table = presets_table(paper);
    write_atomic(&dir.join("presets.md"), table.as_bytes())?;
    let _ = write!(
        md,
        "\n## Basis presets and derivative modes on the paper scenario\n\n{table}\n`paper` keeps exactly the printed terms; `complete` adds every known term the paper drops (docs/nn-backstepping.md).\n"
    );
    write_atomic(&dir.join("report.md"), md.as_bytes())
        .and_then(|()| crate::report::finish_results(&dir, lock, html))?;
    println!("{md}");
    println!("wrote {}", dir.display());
    Ok(match report.outcome {
        Outcome::Completed => 0,
        _ => 3,
    })
}

/// The paper scenario's run: its time series and metrics, and the paper's quantities every
/// 10th step.
struct PaperRun {
    series: TimeSeries,
    samples: PaperSamples,
    metrics: Metrics,
    report: RunReport,
    /// Wall time of the simulation [s].
    wall: f64,
}

fn run_paper(paper: &Scenario) -> PaperRun {
    let names = paper.diagnostic_names(&paper.controller);
    let mut obs = (
        (
            TimeSeries::new(paper.settings.record_every, &names),
            PaperObserver::new(paper, 10),
        ),
        MetricsAccumulator::for_scenario(paper),
    );
    let start = std::time::Instant::now();
    let report = executor::run(paper, &mut obs, &mut |_| {});
    let wall = start.elapsed().as_secs_f64();
    let ((mut series, pobs), metrics) = obs;
    series.finish();
    let metrics = metrics.metrics();
    PaperRun {
        series,
        samples: pobs.samples,
        metrics,
        report,
        wall,
    }
}

/// The guarantee section of report.md (eqs. 31–39), its constants estimated after the run.
fn guarantee_md(g: &Guarantee, metrics: &Metrics) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## The guarantee (eqs. 31-39), constants estimated after the run\n\n\
         W by least squares of F on Phi (RMS reconstruction error epsilon = {:.4} N m; the network's own RMS(F - W_hat^T Phi) = {:.4} N m); c_z = {} (Delta_z = phi_Dz exactly when u = u0), c_b = {} (b constant), c_q = {:.4e} (max |eps + Delta_q/b - phi_q/b| / |phi_q| where |phi_q| > 1 % of its max: the paper's phi_q does not bound Delta_q = q cos(10t), so Assumption 3 holds only with a large c_q), b = {:.5} 1/(kg m^2).\n\n\
         - lambda = {:.4} 1/s (eq. 34), rho = {:.4e} (eq. 35), mu = rho/lambda = {:.4e} (eq. 36); V3 ends at {:.4e} and peaks at {:.4e}.\n\
         - zeta = {:.4e} (eq. 39): |x1| <= sqrt(zeta/k1) = {:.3} m (eq. 38), against a measured max |x1| after 100 s of {}.\n\n\
         The bounds are valid but loose: see `guarantee.png`.\n",
        g.eps_rms,
        g.approx_rms,
        g.c_z,
        g.c_b,
        g.c_q,
        g.b,
        g.lambda,
        g.rho,
        g.mu,
        g.v3.last().copied().unwrap_or(f64::NAN),
        g.v3.iter().fold(0.0f64, |a, b| a.max(*b)),
        g.zeta,
        g.x1_bound,
        metrics
            .max_depth_error
            .map_or("n/a".into(), |v| format!("{v:.4} m")),
    );
    md
}

/// One 6-DOF run of the paper's controller, written to its subdirectory, as a report.md line.
fn six_dof_run(dir: &Path, s6: &Scenario) -> Result<String, auvdive_sim::Error> {
    let sub = dir.join(s6.name());
    let sub_lock = prepare_dir(&sub, RESULT_FILES, true)?;
    let (series, m, rep, wall) = simulate(s6);
    write_results(&sub, s6, &series, m, &rep, wall).and_then(|()| sub_lock.finish())?;
    let why = match &rep.outcome {
        Outcome::Completed => "it tracks".to_owned(),
        _ => format!(
            "the fins saturate ({:.0} % of the time at the limit), the adaptation winds up and the vehicle leaves its envelope",
            100.0 * m.saturation_fraction
        ),
    };
    Ok(format!(
        "- `{}` ({}): **{}** — {}. {}\n",
        s6.name(),
        s6.file.description,
        rep.outcome.describe(),
        why,
        metrics_line(&m)
    ))
}
