//! Every figure the CLI writes (`run`, `compare`, `sweep`, `reproduce`), read back from its
//! SVG: each legend entry is its whole label (nothing cut, no "…"), every character is one the
//! embedded font has, tick labels are readable, depth axes point down, and the PDF beside it
//! is whole. No golden images.

mod common;

use auvdive_core::controllers::nn_backstepping::{Basis, BasisPreset};
use common::{BASE, FAILING_GRID_AXES, SHORT_BASE};
use std::path::{Path, PathBuf};

use auvdive_plot::{SvgText as Text, svg_texts as texts};

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Checks one figure: every label in `labels` is a whole text element, nothing is cut or
/// drawn with a glyph DejaVu lacks, and tick labels are at least 12 px. Returns its texts.
fn check(path: &Path, labels: &[&str]) -> Vec<Text> {
    let svg = read(path);
    let t = texts(&svg);
    let name = path.display();
    // The same figure as a whole PDF beside it (a build with the `pdf` feature), none without.
    if cfg!(feature = "pdf") {
        let pdf = std::fs::read(path.with_extension("pdf"))
            .unwrap_or_else(|e| panic!("{name}: PDF: {e}"));
        assert!(
            pdf.starts_with(b"%PDF-") && pdf.trim_ascii_end().ends_with(b"%%EOF"),
            "{name}: PDF incomplete"
        );
    } else {
        assert!(
            !path.with_extension("pdf").exists(),
            "{name}: a PDF without the feature"
        );
    }
    for l in labels {
        assert!(
            t.iter().any(|x| x.text == *l),
            "{name}: no legend entry {l:?} in {:?}",
            t.iter().map(|x| &x.text).collect::<Vec<_>>()
        );
    }
    for x in &t {
        assert!(!x.text.contains('…'), "{name}: cut text {:?}", x.text);
        let missing = auvdive_plot::missing_glyphs(&x.text);
        assert!(missing.is_empty(), "{name}: {:?} lacks {missing:?}", x.text);
        if x.text.parse::<f64>().is_ok() {
            assert!(
                x.font_size >= 12.0,
                "{name}: tick {:?} at {} px",
                x.text,
                x.font_size
            );
        }
    }
    t
}

/// The y values of the y-axis ticks drawn above `below` px, sorted by value.
fn y_ticks(t: &[Text], below: f64) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = t
        .iter()
        .filter(|x| x.end && x.x < 200.0 && x.y < below)
        .filter_map(|x| Some((x.text.parse::<f64>().ok()?, x.y)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The run figures of `dir` (`depth`, `pitch`, `fins`); `limited`: a fin limit is drawn.
fn check_run_figures(dir: &Path, limited: bool, six_dof: bool) {
    let depth = check(&dir.join("depth.svg"), &["z", "z_d (reference)", "z − z_d"]);
    // The depth panel (the upper half) points down: a larger depth has its tick lower.
    let ticks = y_ticks(&depth, 330.0);
    assert!(ticks.len() >= 3, "{}: ticks {ticks:?}", dir.display());
    assert!(
        ticks.windows(2).all(|w| w[1].1 > w[0].1),
        "{}: depth axis not inverted: {ticks:?}",
        dir.display()
    );
    check(&dir.join("pitch.svg"), &["θ", "q"]);
    let fins = check(
        &dir.join("fins.svg"),
        &["δₛ command", "δₛ actual", "δᵣ command", "δᵣ actual"],
    );
    assert_eq!(
        fins.iter().any(|x| x.text.starts_with("fin limit ±")),
        limited,
        "{}: fin limit line",
        dir.display()
    );
    // The horizontal plane of a 6-DOF run (issue 15 item 3); none for the diving plant.
    assert_eq!(
        dir.join("heading.svg").exists(),
        six_dof,
        "{}: heading",
        dir.display()
    );
    assert_eq!(
        dir.join("track.svg").exists(),
        six_dof,
        "{}: track",
        dir.display()
    );
    if six_dof {
        check(
            &dir.join("heading.svg"),
            &["ψ", "ψ_d (reference)", "ψ − ψ_d"],
        );
        let track = check(&dir.join("track.svg"), &["track"]);
        assert!(
            track.iter().any(|x| x.text == "east y [m]"),
            "{}: track axes",
            dir.display()
        );
    }
    // A run that stopped early says where, on each of its figures.
    let summary: serde_json::Value =
        serde_json::from_str(&read(&dir.join("summary.json"))).unwrap();
    let kind = summary["outcome"]["kind"].as_str().unwrap_or("completed");
    for f in ["depth.svg", "pitch.svg", "fins.svg"] {
        let marked = texts(&read(&dir.join(f)))
            .iter()
            .any(|x| x.text.contains(" at ") && x.text.ends_with(" s"));
        assert_eq!(
            marked,
            kind != "completed",
            "{}/{f}: marker ({kind})",
            dir.display()
        );
    }
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `auvdive` (or the binary `AUVDIVE_FIGURES_BIN` names, to check another build's
/// figures) and expects exit 0 or 3.
fn ok(args: &[&str], cwd: &Path) {
    let bin = std::env::var_os("AUVDIVE_FIGURES_BIN")
        .unwrap_or_else(|| env!("CARGO_BIN_EXE_auvdive").into());
    let o = std::process::Command::new(bin)
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run auvdive");
    assert!(
        matches!(o.status.code(), Some(0) | Some(3)),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn run_figures_have_whole_legends_and_depth_down() {
    let d = tempfile::tempdir().unwrap();
    // The paper's scenario, shortened; and a 6-DOF one with 20° fins that stops early.
    let paper = read(&repo().join("scenarios/paper.toml"))
        .replace("t_final = 200.0", "t_final = 20.0")
        .replace("transient = 100.0", "transient = 5.0");
    std::fs::write(d.path().join("p.toml"), paper).unwrap();
    ok(&["run", "p.toml", "--out", "p", "--html"], d.path());
    check_run_figures(&d.path().join("p"), false, false);
    ok(
        &["run", "paper-6dof-level", "--out", "lvl", "--html"],
        d.path(),
    );
    check_run_figures(&d.path().join("lvl"), true, true);
    // Its page marks the end on every chart, with the PNG's words.
    let marker = texts(&read(&d.path().join("lvl/depth.svg")))
        .into_iter()
        .find(|x| x.text.contains(" at ") && x.text.ends_with(" s"))
        .unwrap()
        .text;
    let html = read(&d.path().join("lvl/report.html"));
    let charts = html.matches("Plotly.newPlot(\"chart-").count();
    assert!(charts >= 4, "{charts} charts");
    assert_eq!(
        html.matches(&format!("\"text\":\"{marker}\"")).count(),
        charts,
        "marker {marker:?} not on every chart"
    );
    std::fs::write(d.path().join("b.toml"), BASE).unwrap();
    ok(&["run", "b.toml", "--out", "b"], d.path());
    check_run_figures(&d.path().join("b"), true, true);
    // Another process draws the same bytes, PDF included.
    ok(&["run", "paper-6dof-level", "--out", "lvl2"], d.path());
    for f in ["depth", "pitch", "fins"] {
        let exts: &[&str] = if cfg!(feature = "pdf") {
            &["png", "svg", "pdf"]
        } else {
            &["png", "svg"]
        };
        for ext in exts {
            let name = format!("{f}.{ext}");
            let a = std::fs::read(d.path().join("lvl").join(&name)).unwrap();
            let b = std::fs::read(d.path().join("lvl2").join(&name)).unwrap();
            assert!(a == b, "{name} differs between two runs");
        }
    }
    // The HTML report draws its depth chart downwards, in the figures' colours.
    let html = read(&d.path().join("p/report.html"));
    assert_eq!(html.matches("\"autorange\":\"reversed\"").count(), 1);
    assert!(html.contains("\"colorway\":[\"#0072B2\",\"#D55E00\",\"#009E73\""));
}

#[test]
fn compare_figures_have_whole_legends() {
    let d = tempfile::tempdir().unwrap();
    let step = BASE
        .replace(
            "depth = { kind = \"constant\", z = 10.0 }",
            "depth = { kind = \"step\", z0 = 10.0, z1 = 14.0, t_step = 1.0 }",
        )
        .replace("t_final = 2.0", "t_final = 8.0");
    std::fs::write(d.path().join("s.toml"), step).unwrap();
    let kinds = [
        "depth-pid",
        "nn-backstepping-robust",
        "sliding-mode",
        "pvs-autopilot",
        "nn-backstepping",
    ];
    ok(
        &[
            "compare",
            "s.toml",
            "--controllers",
            &kinds.join(","),
            "--out",
            "cmp",
            "--html",
        ],
        d.path(),
    );
    let dir = d.path().join("cmp");
    check(&dir.join("depth_error.svg"), &kinds);
    check(&dir.join("pitch.svg"), &kinds);
    let fins = check(&dir.join("fins.svg"), &kinds);
    assert!(fins.iter().any(|x| x.text.starts_with("fin limit ±")));
    let html = read(&dir.join("report.html"));
    assert_eq!(html.matches("\"autorange\":\"reversed\"").count(), 1);
}

#[test]
fn sweep_figures_have_whole_legends() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("base.toml"), SHORT_BASE).unwrap();
    let grid = format!("name = \"grid\"\nbase = \"base.toml\"\n{FAILING_GRID_AXES}");
    std::fs::write(d.path().join("g.toml"), grid).unwrap();
    ok(&["sweep", "g.toml", "--out", "g"], d.path());
    check(&d.path().join("g/heatmap_outcome.svg"), &[]);
    check(&d.path().join("g/heatmap_rms.svg"), &["failed (1)"]);
    let line = "name = \"line\"\nbase = \"base.toml\"\n[[grid]]\nkey = \"reference.depth.terms.0.amplitude\"\nvalues = [0.0, 1.0, 2.0]\n";
    std::fs::write(d.path().join("l.toml"), line).unwrap();
    ok(&["sweep", "l.toml", "--out", "l"], d.path());
    check(&d.path().join("l/grid_rms.svg"), &["RMS", "completed"]);
    let disp = "name = \"disp\"\nbase = \"base.toml\"\nseed = 3\nruns = 12\nenvelope_points = 21\n[[dispersion]]\nkey = \"controller.gains.kp_z\"\nuniform = [0.05, 0.3]\n";
    std::fs::write(d.path().join("d.toml"), disp).unwrap();
    ok(&["sweep", "d.toml", "--out", "d"], d.path());
    check(&d.path().join("d/rms_histogram.svg"), &["n = 12, 40 bins"]);
    check(
        &d.path().join("d/depth_error_envelope.svg"),
        &["min / max", "5 % / 95 %", "median"],
    );
}

/// Subscript digits (Ŵ₁₂).
fn subscript(k: usize) -> String {
    k.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap()).unwrap())
        .collect()
}

#[test]
fn reproduce_figures_have_whole_legends_and_named_weights() {
    let d = tempfile::tempdir().unwrap();
    ok(&["reproduce", "--out", "rep", "--html"], d.path());
    let dir = d.path().join("rep");
    // Its page draws Figures 3-6 and lists the 6-DOF runs (issue 15 item 2).
    let page = read(&dir.join("report.html"));
    for title in [
        "Figure 3",
        "Figure 4",
        "Figure 5",
        "Figure 6",
        "paper-6dof-level",
    ] {
        assert!(page.contains(title), "report.html lacks {title:?}");
    }
    // The report says which vehicle stands in for the paper's (issue 15 item 2).
    let report = read(&dir.join("report.md"));
    assert!(
        report.contains("ASUM")
            && report.contains("REMUS 100")
            && report.contains("docs/paper-reproduction.md"),
        "{report}"
    );
    check(&dir.join("figure3.svg"), &["true F", "Ŵᵀφ"]);
    check(&dir.join("figure4.svg"), &["x₁", "x₂", "x₃"]);
    check(&dir.join("figure5.svg"), &["δₛ"]);
    check(
        &dir.join("guarantee.svg"),
        &["V₃", "μ = ρ/λ (eq. 36)", "|x₁|", "√(ζ/k₁) (eqs. 38–39)"],
    );
    // Figure 6 names each weight drawn (the w_hat_K columns of figures.csv) by its basis term.
    let csv = read(&dir.join("figures.csv"));
    let basis = Basis::preset(BasisPreset::Paper69);
    let labels: Vec<String> = csv
        .lines()
        .next()
        .unwrap()
        .split(',')
        .filter_map(|c| c.strip_prefix("w_hat_")?.parse::<usize>().ok())
        .map(|k| format!("Ŵ{} ({})", subscript(k), basis.term_name(k).unwrap()))
        .collect();
    assert_eq!(labels.len(), 8, "{labels:?}");
    let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
    check(&dir.join("figure6.svg"), &labels);
    check_run_figures(&dir, false, false);
    check_run_figures(&dir.join("paper-6dof-level"), true, true);
    check_run_figures(&dir.join("paper-6dof-on-reference"), true, true);
}
