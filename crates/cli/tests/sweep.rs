//! End-to-end tests of `auvdive sweep`, `auvdive merge` and `auvdive run --from-sweep`:
//! determinism across thread counts, replay of one run, shards merged to the unsharded bytes,
//! resumption after an interruption, bad sweep files rejected before any run, and the example
//! sweeps parsed and run at small N. Scenarios are 1–2 s long so the file runs in seconds.

mod common;
use common::{FAILING_GRID_AXES, SHORT_BASE, auvdive, stderr, stdout};
use std::path::{Path, PathBuf};
use std::process::Output;

fn ok(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout: {}\nstderr: {}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(p: impl AsRef<Path>) -> String {
    std::fs::read_to_string(p.as_ref()).unwrap_or_else(|e| panic!("{}: {e}", p.as_ref().display()))
}

const DISPERSION: &str = r#"
name = "disp"
base = "base.toml"
seed = 11
runs = 24
envelope_points = 21
[[dispersion]]
keys = ["vehicle_file.hydrodynamics.m_uw", "vehicle_file.hydrodynamics.z_uw"]
relative = 30
[[dispersion]]
key = "environment.current_ned"
horizontal_speed = [0.0, 0.5]
[[dispersion]]
key = "initial.theta_deg"
normal = { std = 3.0 }
[[dispersion]]
key = "controller.gains.kp_z"
uniform = [0.05, 0.3]
"#;

/// A temporary directory with base.toml and `name` = `text`.
fn setup(name: &str, text: &str) -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("base.toml"), SHORT_BASE).unwrap();
    std::fs::write(d.path().join(name), text).unwrap();
    d
}

fn without_timing(summary: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(summary).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn runs_csv_is_byte_identical_for_one_and_two_threads() {
    let d = setup("s.toml", DISPERSION);
    ok(&auvdive(
        &["sweep", "s.toml", "--out", "t1", "--threads", "1"],
        d.path(),
    ));
    ok(&auvdive(
        &["sweep", "s.toml", "--out", "t2", "--threads", "2"],
        d.path(),
    ));
    let (a, b) = (
        read(d.path().join("t1/runs.csv")),
        read(d.path().join("t2/runs.csv")),
    );
    assert_eq!(a, b);
    assert_eq!(a.lines().count(), 25);
    // The draws really vary: 24 distinct m_uw values within +-30 % of 24.0.
    let m_uw: Vec<f64> = a
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let mut distinct = m_uw.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    assert_eq!(distinct.len(), 24);
    assert!(m_uw.iter().all(|v| (16.8..=31.2).contains(v)), "{m_uw:?}");
    assert_eq!(
        read(d.path().join("t1/depth_error.csv")),
        read(d.path().join("t2/depth_error.csv"))
    );
    assert_eq!(
        without_timing(&read(d.path().join("t1/summary.json"))),
        without_timing(&read(d.path().join("t2/summary.json")))
    );
    // Another seed gives other runs.
    std::fs::write(
        d.path().join("s2.toml"),
        DISPERSION.replace("seed = 11", "seed = 12"),
    )
    .unwrap();
    ok(&auvdive(&["sweep", "s2.toml", "--out", "t3"], d.path()));
    assert_ne!(read(d.path().join("t3/runs.csv")), a);
}

#[test]
fn a_run_replays_alone_bit_identical_to_its_row() {
    let d = setup("s.toml", DISPERSION);
    ok(&auvdive(&["sweep", "s.toml", "--out", "res"], d.path()));
    let runs = read(d.path().join("res/runs.csv"));
    // The inputs are stored in the directory: the replay needs nothing else.
    std::fs::remove_file(d.path().join("base.toml")).unwrap();
    for i in [0usize, 17] {
        let out = ok(&auvdive(
            &[
                "run",
                "--from-sweep",
                "res",
                "--run",
                &i.to_string(),
                "--out",
                &format!("r{i}"),
            ],
            d.path(),
        ));
        assert!(out.contains("identical to its line in runs.csv"), "{out}");
        let row = read(d.path().join(format!("r{i}/row.csv")));
        assert_eq!(row.lines().next(), runs.lines().next());
        assert_eq!(row.lines().nth(1), runs.lines().nth(i + 1), "run {i}");
        assert!(d.path().join(format!("r{i}/timeseries.csv")).exists());
        // The replay's summary carries the same metric values.
        let s: serde_json::Value =
            serde_json::from_str(&read(d.path().join(format!("r{i}/summary.json")))).unwrap();
        let rms = s["metrics"]["rms_depth_error"].as_f64().unwrap();
        let col: f64 = runs
            .lines()
            .nth(i + 1)
            .unwrap()
            .split(',')
            .nth(11)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(rms.to_bits(), col.to_bits());
    }
    let bad = auvdive(&["run", "--from-sweep", "res", "--run", "24"], d.path());
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn shards_merge_to_the_unsharded_sweep() {
    let d = setup("s.toml", DISPERSION);
    ok(&auvdive(&["sweep", "s.toml", "--out", "all"], d.path()));
    ok(&auvdive(
        &["sweep", "s.toml", "--out", "a", "--shard", "0/2"],
        d.path(),
    ));
    ok(&auvdive(
        &[
            "sweep",
            "s.toml",
            "--out",
            "b",
            "--shard",
            "1/2",
            "--threads",
            "1",
        ],
        d.path(),
    ));
    let a = read(d.path().join("a/runs.csv"));
    assert_eq!(a.lines().count(), 13);
    assert!(
        a.lines()
            .skip(1)
            .all(|l| l.split(',').next().unwrap().parse::<u64>().unwrap() % 2 == 0)
    );
    ok(&auvdive(&["merge", "b", "a", "--out", "m"], d.path()));
    for f in ["runs.csv", "depth_error.csv"] {
        assert_eq!(
            read(d.path().join("m").join(f)),
            read(d.path().join("all").join(f)),
            "{f}"
        );
    }
    assert_eq!(
        without_timing(&read(d.path().join("m/summary.json"))),
        without_timing(&read(d.path().join("all/summary.json")))
    );
    // A missing shard is an error naming the first absent run.
    let o = auvdive(&["merge", "a", "--out", "m2"], d.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("run 1 is missing"));
}

#[test]
fn resume_completes_an_interrupted_sweep_without_redoing_runs() {
    let d = setup("s.toml", DISPERSION);
    ok(&auvdive(&["sweep", "s.toml", "--out", "full"], d.path()));
    let full = read(d.path().join("full/runs.csv"));

    let out = ok(&auvdive(
        &["sweep", "s.toml", "--out", "part", "--max-runs", "7"],
        d.path(),
    ));
    assert!(out.contains("7 of 24 runs done"), "{out}");
    assert!(!d.path().join("part/summary.json").exists());
    assert_eq!(read(d.path().join("part/runs.csv")).lines().count(), 8);
    // Without --resume the directory is not overwritten.
    let o = auvdive(&["sweep", "s.toml", "--out", "part"], d.path());
    assert_eq!(o.status.code(), Some(2));
    let out = ok(&auvdive(
        &["sweep", "s.toml", "--out", "part", "--resume"],
        d.path(),
    ));
    assert!(out.contains("ran 17 runs"), "{out}");
    assert_eq!(read(d.path().join("part/runs.csv")), full);

    // A kill mid-line: the partial last line is dropped and that run done again.
    let cut = full.len() - full.lines().last().unwrap().len() / 2;
    std::fs::write(d.path().join("part/runs.csv"), &full.as_bytes()[..cut]).unwrap();
    let out = ok(&auvdive(
        &["sweep", "s.toml", "--out", "part", "--resume"],
        d.path(),
    ));
    assert!(out.contains("ran 1 runs"), "{out}");
    assert_eq!(read(d.path().join("part/runs.csv")), full);
    assert_eq!(
        read(d.path().join("part/depth_error.csv")),
        read(d.path().join("full/depth_error.csv"))
    );

    // Resuming with another sweep is refused.
    std::fs::write(
        d.path().join("s.toml"),
        DISPERSION.replace("seed = 11", "seed = 5"),
    )
    .unwrap();
    let o = auvdive(&["sweep", "s.toml", "--out", "part", "--resume"], d.path());
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_grid_sweep_marks_failed_cells_keeps_their_series_and_plots() {
    // A 1 cm divergence limit makes the larger amplitude diverge.
    let grid = format!("name = \"grid\"\nbase = \"base.toml\"\n{FAILING_GRID_AXES}");
    let d = setup("g.toml", &grid);
    let out = ok(&auvdive(&["sweep", "g.toml", "--out", "res"], d.path()));
    assert!(out.contains("3 completed, 1 diverged"), "{out}");
    let runs = read(d.path().join("res/runs.csv"));
    let row1: Vec<&str> = runs.lines().nth(2).unwrap().split(',').collect();
    assert_eq!(
        &row1[..6],
        ["1", "0.01", "2.0", "diverged", "depth_error", row1[5]]
    );
    assert!(row1[5].parse::<f64>().unwrap() > 0.0);
    let kept: Vec<_> = std::fs::read_dir(d.path().join("res/runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(kept, ["run-000001"]);
    for f in [
        "heatmap_outcome.png",
        "heatmap_outcome.svg",
        "heatmap_rms.png",
        "heatmap_rms.svg",
    ] {
        assert!(
            d.path().join("res").join(f).metadata().unwrap().len() > 1000,
            "{f}"
        );
    }
    let s: serde_json::Value =
        serde_json::from_str(&read(d.path().join("res/summary.json"))).unwrap();
    assert_eq!(s["outcomes"]["diverged"], 1);
    assert_eq!(s["fraction_bounded"], 0.75);
    assert_eq!(s["failed_runs"], serde_json::json!([1]));
    assert_eq!(s["metrics"]["rms_depth_error"]["n"], 3);
    // The control metrics appended to runs.csv have their percentiles too; a reference that
    // is no step has no step metrics.
    assert_eq!(s["metrics"]["iae_depth"]["n"], 3);
    assert!(s["metrics"]["iae_depth"]["p50"].as_f64().unwrap() > 0.0);
    assert!(s["metrics"]["step_rise_time"].is_null());

    ok(&auvdive(
        &[
            "sweep",
            "g.toml",
            "--out",
            "all",
            "--keep-timeseries",
            "all",
        ],
        d.path(),
    ));
    assert_eq!(
        std::fs::read_dir(d.path().join("all/runs"))
            .unwrap()
            .count(),
        4
    );
}

/// The `data` of every chart in a report page, in page order.
fn charts(html: &str) -> Vec<Vec<serde_json::Value>> {
    html.split("Plotly.newPlot(\"chart-")
        .skip(1)
        .map(|rest| {
            let json = &rest[rest.find(", ").unwrap() + 2..];
            let v: serde_json::Value = serde_json::Deserializer::from_str(json)
                .into_iter()
                .next()
                .unwrap()
                .unwrap();
            v["data"].as_array().unwrap().clone()
        })
        .collect()
}

#[test]
fn sweep_html_maps_the_grid_and_histograms_count_every_completed_run() {
    let grid = format!("name = \"grid\"\nbase = \"base.toml\"\n{FAILING_GRID_AXES}");
    let d = setup("g.toml", &grid);
    ok(&auvdive(
        &["sweep", "g.toml", "--out", "res", "--html"],
        d.path(),
    ));
    let html = read(d.path().join("res/report.html"));
    let charts = charts(&html);
    // Rows: max_depth_error (the first axis), columns: amplitude; run 1 (0.01, 2.0) diverged.
    let map = &charts[0][0];
    assert_eq!(map["type"], "heatmap");
    // Labels are the runs.csv cells of the values.
    assert_eq!(map["x"], serde_json::json!(["0", "2.0"]));
    assert_eq!(map["y"], serde_json::json!(["0.01", "50.0"]));
    assert_eq!(map["z"], serde_json::json!([[1.0, 0.0], [1.0, 1.0]]));
    let rms = &charts[1][0];
    assert!(rms["z"][0][1].is_null(), "the failed cell is not blank");
    assert!(rms["z"][1][1].as_f64().unwrap() > 0.0);
    let bars: Vec<_> = charts
        .iter()
        .flatten()
        .filter(|t| t["type"] == "bar" && t["name"] == "runs")
        .collect();
    // One histogram per metric, or its single value stated in a table.
    let single = html
        .split("Metrics with one value over the completed runs")
        .nth(1)
        .map_or(0, |t| {
            t[..t.find("</table>").unwrap()]
                .matches("all 3 runs: ")
                .count()
        });
    assert_eq!(bars.len() + single, 9, "one histogram per metric");
    assert!(
        single > 0,
        "no constant metric: the test no longer covers them"
    );
    // A pure grid: no 5–95 % band across its points.
    assert!(
        charts.iter().flatten().all(|t| t["name"] != "95 %"),
        "a percentile band drawn across a grid"
    );
    for b in bars {
        let n: f64 = b["y"]
            .as_array()
            .unwrap()
            .iter()
            .map(|y| y.as_f64().unwrap())
            .sum();
        assert_eq!(n, 3.0, "{b}");
    }
    assert!(html.contains("<td>diverged</td><td>1</td>"));

    // An existing page is not overwritten without --force, and `report` rewrites it the same.
    let o = auvdive(&["sweep", "g.toml", "--out", "res", "--html"], d.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("report.html"));
    ok(&auvdive(&["report", "res"], d.path()));
    assert_eq!(read(d.path().join("res/report.html")), html);
}

/// Average ranks by counting (independent of the sorting in the library).
fn ranks(v: &[f64]) -> Vec<f64> {
    v.iter()
        .map(|a| {
            let less = v.iter().filter(|b| *b < a).count() as f64;
            let equal = v.iter().filter(|b| *b == a).count() as f64;
            less + (equal + 1.0) / 2.0
        })
        .collect()
}

fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = rx.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = ry.iter().map(|b| (b - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

#[test]
fn sensitivity_ranks_every_dispersed_value_against_every_metric() {
    let d = setup("disp.toml", DISPERSION);
    let out = ok(&auvdive(
        &["sweep", "disp.toml", "--out", "res", "--html"],
        d.path(),
    ));
    assert!(
        out.contains("sensitivity: Spearman rank correlation over"),
        "{out}"
    );
    let text = read(d.path().join("res/summary.json"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // Appended: the keys before it keep their places.
    assert!(text.find("\"timing\"").unwrap() < text.find("\"sensitivity\"").unwrap());
    let s = &v["sensitivity"];
    let runs = read(d.path().join("res/runs.csv"));
    let mut lines = runs.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| r[header.iter().position(|h| *h == "outcome").unwrap()] == "completed")
        .collect();
    assert_eq!(s["runs"], rows.len() as u64);
    assert!(
        rows.len() >= 10,
        "too few completed runs to test: {}",
        rows.len()
    );
    let col = |name: &str| -> Vec<f64> {
        let c = header.iter().position(|h| *h == name).unwrap();
        rows.iter().map(|r| r[c].parse().unwrap()).collect()
    };
    let params = s["parameters"].as_array().unwrap();
    let keys: Vec<&str> = params.iter().map(|p| p["key"].as_str().unwrap()).collect();
    assert_eq!(
        keys,
        [
            "vehicle_file.hydrodynamics.m_uw",
            "vehicle_file.hydrodynamics.z_uw",
            "environment.current_ned.0",
            "environment.current_ned.1",
            "initial.theta_deg",
            "controller.gains.kp_z",
        ]
    );
    for p in params {
        let x = col(p["key"].as_str().unwrap());
        for m in ["rms_depth_error", "max_depth_error", "max_abs_theta"] {
            let want = spearman(&x, &col(m));
            let got = p["spearman"][m].as_f64().unwrap();
            assert!(
                (got - want).abs() < 1e-12,
                "{} {m}: {got} vs {want}",
                p["key"]
            );
        }
    }
    // The page has the table and the bar chart of the RMS and the largest depth error.
    let html = read(d.path().join("res/report.html"));
    assert!(html.contains("Sensitivity: Spearman rank correlation"));
    let bars: Vec<_> = charts(&html)
        .into_iter()
        .flatten()
        .filter(|t| t["name"] == "ρ with rms_depth_error")
        .collect();
    assert_eq!(bars.len(), 1);
    assert_eq!(bars[0]["x"].as_array().unwrap().len(), 6);
    // Charts before tables.
    assert!(html.find("chart-0").unwrap() < html.find("<table").unwrap());
}

#[test]
fn heat_maps_put_uneven_grids_on_category_axes_titled_by_name_and_unit() {
    let grid = "name = \"cat\"\nbase = \"base.toml\"\n\
                [[grid]]\nkey = \"initial.z\"\nlinspace = { start = 9.0, stop = 11.0, n = 3 }\n\
                [[grid]]\nkey = \"controller.gains.kp_z\"\nvalues = [0.1, 0.2, 1.0, 5.0]\n";
    let d = setup("c.toml", grid);
    ok(&auvdive(
        &["sweep", "c.toml", "--out", "res", "--html"],
        d.path(),
    ));
    let svg = read(d.path().join("res/heatmap_rms.svg"));
    let texts = auvdive_plot::svg_texts(&svg);
    let has = |t: &str| texts.iter().any(|x| x.text == t);
    // Uneven values: one equal cell each, labelled with the value.
    for t in ["0.1", "0.2", "1.0", "5.0"] {
        assert!(has(t), "no category {t:?} in {texts:?}");
    }
    assert!(has("kp_z (controller.gains)"), "{texts:?}");
    // The linspace stays a continuous axis with its unit.
    assert!(has("z (initial) [m]"), "{texts:?}");
    assert!(
        has("9.5") || has("10.5"),
        "the linspace axis is not continuous: {texts:?}"
    );
    let html = read(d.path().join("res/report.html"));
    assert!(html.contains("kp_z (controller.gains)"));
}

#[test]
fn bad_sweep_files_fail_before_any_run_naming_file_line_key_and_value() {
    let head = "name = \"b\"\nbase = \"base.toml\"\n";
    let grid =
        |key: &str, values: &str| format!("{head}[[grid]]\nkey = \"{key}\"\nvalues = {values}\n");
    let disp = |body: &str| format!("{head}runs = 4\n[[dispersion]]\n{body}\n");
    let cases: Vec<(String, &[&str])> = vec![
        (
            grid("controller.gains.kp_zz", "[1.0]"),
            &[
                "b.toml:4:",
                "grid.0.key",
                "controller.gains.kp_zz",
                "unknown field `kp_zz`",
            ],
        ),
        (
            grid("reference.depth", "[1.0]"),
            &["reference.depth", "not a scalar"],
        ),
        (
            grid("timing.h", "[]"),
            &["b.toml:5:", "grid.0.values", "must not be empty"],
        ),
        (
            grid("timing.h", "[0.01, nan]"),
            &["grid.0.values.1", "NaN", "finite"],
        ),
        (
            grid("timing.h", "[0.01, -0.01]"),
            &["grid.0.values.1", "timing.h = -0.01", "timing.h"],
        ),
        (
            grid("reference.depth.terms.3.amplitude", "[1.0]"),
            &["index 3 is out of range"],
        ),
        (
            disp("key = \"vehicle_file.hydrodynamics.m_uw\"\nrelative = 100"),
            &["b.toml:6:", "dispersion.0.relative", "= 100", "(0, 100)"],
        ),
        (
            disp("key = \"vehicle_file.hydrodynamics.m_uww\"\nrelative = 10"),
            &["dispersion.0.key", "m_uww", "no value"],
        ),
        (
            disp("key = \"initial.z\"\nuniform = [5.0, inf]"),
            &["dispersion.0.uniform.1", "inf"],
        ),
        (
            disp("key = \"initial.z\"\nuniform = [5.0, 4.0]"),
            &["dispersion.0.uniform.1", "must be >"],
        ),
        (
            disp("key = \"initial.z\"\nnormal = { std = 0.0 }"),
            &["dispersion.0.normal.std", "> 0"],
        ),
        (
            disp("key = \"initial.z\"\nuniform = [1, 2]\nrelative = 5"),
            &["exactly one of"],
        ),
        (
            disp("key = \"initial.z\"\nuniform = [-900.0, -800.0]"),
            &["run 0", "initial.z"],
        ),
        (
            disp("key = \"initial.z\"\nuniform = [1.0, 2.0]\nspread = 3"),
            &["b.toml:7:", "unknown field `spread`"],
        ),
        (
            format!("{head}runs = 0\n[[dispersion]]\nkey = \"initial.z\"\nuniform = [1.0, 2.0]\n"),
            &["b.toml:3:", "runs", "= 0"],
        ),
        (
            format!(
                "{head}runs = 10000001\n[[dispersion]]\nkey = \"initial.z\"\nuniform = [1.0, 2.0]\n"
            ),
            &["runs", "10000001", "10000000"],
        ),
        (
            format!("{head}runs = 3\n[[grid]]\nkey = \"timing.h\"\nvalues = [0.01]\n"),
            &["runs", "identical runs"],
        ),
        (
            format!(
                "{head}[[grid]]\nkey = \"timing.h\"\nlinspace = {{ start = 0.01, stop = 0.02, n = 4000 }}\n[[grid]]\nkey = \"initial.z\"\nlinspace = {{ start = 1.0, stop = 2.0, n = 4000 }}\n"
            ),
            &["exceeds 10000000 runs"],
        ),
        (head.to_owned(), &["at least one"]),
        (
            "name = \"b\"\nbase = \"nope.toml\"\n[[grid]]\nkey = \"timing.h\"\nvalues = [0.01]\n"
                .to_owned(),
            &[
                "b.toml:2:",
                "nope.toml",
                "is neither a file",
                "built-in scenario",
            ],
        ),
    ];
    for (text, want) in cases {
        let d = setup("b.toml", &text);
        let o = auvdive(&["sweep", "b.toml", "--out", "res"], d.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}\n{err}");
        for w in want {
            assert!(err.contains(w), "missing {w:?} in:\n{err}\nfor:\n{text}");
        }
        assert!(!d.path().join("res").exists(), "{text}: output written");
    }
}

/// Copy an example sweep (and its base, if a file) into a temporary directory, its text
/// changed by `edit` (to a few short runs).
fn small_example(name: &str, edit: impl Fn(&str) -> String) -> tempfile::TempDir {
    let dir = repo().join("scenarios/sweeps");
    let text = read(dir.join(name));
    let d = tempfile::tempdir().unwrap();
    let base = text
        .lines()
        .find_map(|l| l.strip_prefix("base = "))
        .unwrap()
        .trim_matches('"');
    if dir.join(base).exists() {
        std::fs::copy(dir.join(base), d.path().join(base)).unwrap();
    }
    std::fs::write(d.path().join(name), edit(&text)).unwrap();
    d
}

/// Two more single-value grid axes: 1 s runs, metrics from t = 0.
const SHORT: &str = "\n[[grid]]\nkey = \"timing.t_final\"\nvalues = [1.0]\n\
                     [[grid]]\nkey = \"metrics.transient\"\nvalues = [0.0]\n";

#[test]
fn the_example_sweeps_parse_and_run_at_small_n() {
    for name in ["paper-amplitude-frequency.toml", "remus-dispersion.toml"] {
        // As shipped: validated (every grid value, run 0) and the header written, no run.
        let d = small_example(name, str::to_owned);
        let out = ok(&auvdive(
            &["sweep", name, "--out", "check", "--max-runs", "0"],
            d.path(),
        ));
        assert!(out.contains("0 of"), "{out}");
        let header = read(d.path().join("check/runs.csv"));
        assert!(header.starts_with("run,"), "{header}");
        assert_eq!(header.lines().count(), 1);
    }
    let d = small_example("paper-amplitude-frequency.toml", |t| {
        let lines: Vec<String> = t
            .lines()
            .map(|l| match l.strip_prefix("values = [") {
                // The first two values of each axis.
                Some(v) => format!(
                    "values = [{}]",
                    v.split(',').take(2).collect::<Vec<_>>().join(",")
                ),
                None => l.to_owned(),
            })
            .collect();
        lines.join("\n") + SHORT
    });
    ok(&auvdive(
        &["sweep", "paper-amplitude-frequency.toml", "--out", "res"],
        d.path(),
    ));
    let runs = read(d.path().join("res/runs.csv"));
    assert_eq!(runs.lines().count(), 5, "{runs}");
    assert!(runs.starts_with(
        "run,reference.depth.terms.0.amplitude,reference.depth.terms.0.omega,timing.t_final,metrics.transient,outcome"
    ));
    assert!(d.path().join("res/heatmap_rms.png").exists());

    let d = small_example("remus-dispersion.toml", |t| {
        assert!(t.contains("runs = 1000\n"));
        t.replace("runs = 1000\n", "runs = 3\n") + SHORT
    });
    ok(&auvdive(
        &["sweep", "remus-dispersion.toml", "--out", "res"],
        d.path(),
    ));
    let runs = read(d.path().join("res/runs.csv"));
    assert_eq!(runs.lines().count(), 4, "{runs}");
    let header: Vec<&str> = runs.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"vehicle_file.hydrodynamics.m_uw"));
    assert!(header.contains(&"environment.current_ned.1"));
    // Linked keys share their factor: N_vdot = Y_rdot in every run.
    let (y, n) = (
        header
            .iter()
            .position(|h| *h == "vehicle_file.hydrodynamics.y_rdot")
            .unwrap(),
        header
            .iter()
            .position(|h| *h == "vehicle_file.hydrodynamics.n_vdot")
            .unwrap(),
    );
    for l in runs.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f[y], f[n]);
        assert_ne!(f[y], "1.93");
    }
    for f in [
        "rms_histogram.png",
        "depth_error_envelope.svg",
        "summary.json",
    ] {
        assert!(d.path().join("res").join(f).exists(), "{f}");
    }
}

/// Issue 15 item 5: a `sampling = "saltelli"` sweep reports first-order and total Sobol
/// indices per metric in summary.json and on stdout. A dispersion that cannot act on the depth
/// (the start's north position) gets exactly 0; the depth gain explains most of the variance.
#[test]
fn saltelli_sweeps_report_sobol_indices() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "name = \"salt\"\nbase = \"depth-pid-step\"\nseed = 3\nruns = 96\nsampling = \"saltelli\"\n\
         [[dispersion]]\nkey = \"initial.z\"\nuniform = [8.0, 12.0]\n\
         [[dispersion]]\nkey = \"initial.theta_deg\"\nuniform = [-5.0, 5.0]\n\
         [[dispersion]]\nkey = \"initial.x\"\nuniform = [0.0, 100.0]\n\
         [[dispersion]]\nkey = \"controller.gains.kp_z\"\nuniform = [0.1, 0.3]\n",
    )
    .unwrap();
    let o = auvdive(
        &[
            "sweep",
            "s.toml",
            "--out",
            "out",
            "--keep-timeseries",
            "none",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("Sobol indices of rms_depth_error"),
        "{}",
        stdout(&o)
    );
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["sampling"], "saltelli");
    let sobol = &s["sensitivity"]["sobol_indices"];
    assert_eq!(sobol["base_rows"], 16);
    let point = &sobol["points"][0];
    assert_eq!(point["rows"], 16);
    let factor = |key: &str| {
        point["factors"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["key"] == key)
            .unwrap_or_else(|| panic!("no factor {key}: {point}"))
            .clone()
    };
    let x = factor("initial.x");
    assert_eq!(x["first_order"]["rms_depth_error"], 0.0);
    assert_eq!(x["total"]["rms_depth_error"], 0.0);
    let st = |key: &str| factor(key)["total"]["rms_depth_error"].as_f64().unwrap();
    assert!(st("controller.gains.kp_z") > 0.5, "{point}");
    assert!(st("initial.theta_deg") < 0.1, "{point}");
    assert!(st("controller.gains.kp_z") > st("initial.z"), "{point}");
    // Both as figures, every parameter named under its bars.
    for stem in ["sensitivity", "sobol_indices"] {
        assert!(
            dir.path().join(format!("out/{stem}.png")).is_file(),
            "{stem}.png"
        );
        let svg = std::fs::read_to_string(dir.path().join(format!("out/{stem}.svg"))).unwrap();
        let texts: Vec<String> = auvdive_plot::svg_texts(&svg)
            .into_iter()
            .map(|t| t.text)
            .collect();
        for name in ["kp_z", "theta_deg", "x", "z"] {
            assert!(
                texts.iter().any(|t| t == name),
                "{stem}: {name} in {texts:?}"
            );
        }
    }
}
