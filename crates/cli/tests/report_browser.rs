//! `auvdive report` in a real headless browser (Debian's chromium), for the three kinds of
//! result directory (a run, a comparison, a sweep): the page loads with no script error,
//! draws every chart (the page's own `data-ok`/`data-plots` marker, read with `--dump-dom`)
//! and the screenshot has coloured plot lines, bars or cells, spread over the page. A copy of
//! the run page without plotly.js is the negative control: no marker, no coloured pixels.
//!
//! Skipped (with a printed reason) when no `chromium` is on PATH, unless
//! `AUVDIVE_REQUIRE_CHROMIUM=1`, which makes a missing browser a failure: `.ci/run` installs
//! chromium and sets it, so CI never passes on a skipped browser test.

mod common;
use common::{FAILING_GRID_AXES, SHORT_BASE};
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_auvdive"))
}

/// The browser, or `None` after saying the test is skipped (a failure instead with
/// `AUVDIVE_REQUIRE_CHROMIUM=1`).
fn chromium() -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|path| {
        ["chromium", "chromium-browser"].iter().find_map(|name| {
            std::env::split_paths(&path)
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        })
    });
    let required = std::env::var_os("AUVDIVE_REQUIRE_CHROMIUM").is_some_and(|v| v == "1");
    assert!(
        found.is_some() || !required,
        "AUVDIVE_REQUIRE_CHROMIUM=1 but no chromium on PATH"
    );
    if found.is_none() {
        println!("skipped: no chromium on PATH (apt-get install chromium to run this test)");
    }
    found
}

fn browser(chromium: &Path, profile: &Path, args: &[&str], page: &Path) -> std::process::Output {
    Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            // A container's small /dev/shm would crash the renderer on the tall screenshots.
            "--disable-dev-shm-usage",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--run-all-compositor-stages-before-draw",
            "--virtual-time-budget=10000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs")
}

/// (coloured pixels, 100-px bands of rows holding at least 50 of them).
fn coloured(png_path: &Path) -> (usize, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(png_path).expect("screenshot exists"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{:?}", info.color_type);
    let (w, h) = (info.width as usize, info.height as usize);
    let mut total = 0;
    let mut bands = vec![0usize; h.div_ceil(100)];
    for y in 0..h {
        for x in 0..w {
            let p = &buf[(y * w + x) * channels..][..3];
            let (mx, mn) = (p.iter().max().unwrap(), p.iter().min().unwrap());
            // Saturated colour: plotly's trace colours, not text, grid or background grey.
            if mx - mn > 80 {
                total += 1;
                bands[y / 100] += 1;
            }
        }
    }
    (total, bands.iter().filter(|&&n| n >= 50).count())
}

fn attr<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let start = body.find(&format!("{name}=\""))? + name.len() + 2;
    Some(&body[start..start + body[start..].find('"')?])
}

/// Window height that shows every chart of a page with `charts` charts (and its tables and
/// a 3-D view).
fn window(charts: usize) -> String {
    format!("--window-size=1200,{}", 1700 + 380 * charts)
}

/// Load `page` and check it drew all of its charts without a script error and that its
/// screenshot has coloured pixels in at least as many 100-px bands as it has charts.
/// Returns the number of charts.
fn check_page(chromium: &Path, page: &Path, min_charts: usize) -> usize {
    let html = std::fs::read_to_string(page).unwrap();
    assert!(!html.contains("<script src="), "the page loads a script");
    let charts = html.matches("Plotly.newPlot(\"chart-").count();
    assert!(charts >= min_charts, "{}: {charts} charts", page.display());

    let profile = tempfile::tempdir().unwrap();
    let out = browser(chromium, profile.path(), &["--dump-dom"], page);
    let dom = String::from_utf8_lossy(&out.stdout);
    assert_eq!(attr(&dom, "data-error"), None, "script error in the page");
    assert_eq!(
        attr(&dom, "data-ok"),
        Some("1"),
        "{}: page did not finish drawing",
        page.display()
    );
    assert_eq!(attr(&dom, "data-plots"), Some(charts.to_string().as_str()));
    // A page with the 3-D view (run pages) says it drew it.
    let drawn = attr(&dom, "data-trajectory");
    if html.contains("<canvas id=\"trajectory-0\"") {
        assert_eq!(drawn, Some("drawn"), "{}: no 3-D view", page.display());
    } else {
        assert_eq!(drawn, None);
    }

    let shot = page.with_extension("png");
    let profile = tempfile::tempdir().unwrap();
    let arg = format!("--screenshot={}", shot.display());
    browser(chromium, profile.path(), &[&arg, &window(charts)], page);
    let (pixels, bands) = coloured(&shot);
    println!(
        "{}: {charts} charts, {pixels} coloured pixels in {bands} bands of 100 px",
        page.display()
    );
    assert!(
        pixels > 5_000,
        "{pixels} coloured pixels: the plot areas are blank"
    );
    assert!(bands >= charts, "coloured pixels in only {bands} bands");
    charts
}

fn auvdive(args: &[&str], cwd: &Path) {
    let out = Command::new(bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    assert!(
        out.status.code().is_some_and(|c| c == 0 || c == 3),
        "auvdive {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A sweep over a 2 x 2 grid of the 2 s base with 3 dispersed runs per point: both maps, the
/// histograms and the depth-error band.
fn sweep_file() -> String {
    format!(
        "name = \"grid\"\nbase = \"base.toml\"\nruns = 3\nenvelope_points = 21\n\
         {FAILING_GRID_AXES}[[dispersion]]\nkey = \"controller.gains.kp_z\"\nuniform = [0.1, 0.2]\n"
    )
}

#[test]
fn report_renders_in_headless_chromium() {
    let Some(chromium) = chromium() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("paper");
    auvdive(
        &["run", "paper", "--html", "--out", dir.to_str().unwrap()],
        tmp.path(),
    );
    let page = dir.join("report.html");
    check_page(&chromium, &page, 6);
    let html = std::fs::read_to_string(&page).unwrap();

    // Negative control: without plotly.js and the 3-D view's script nothing is drawn and the
    // checks above fail.
    let cut = |html: &str, from: &str| {
        let start = html.find(from).expect("script block");
        let end = start + html[start..].find("</script>").unwrap() + "</script>".len();
        format!("{}{}", &html[..start], &html[end..])
    };
    let broken = dir.join("broken.html");
    let stripped = cut(
        &cut(&html, "<script type=\"text/javascript\">/**"),
        "<script>\n(function(){var D=",
    );
    std::fs::write(&broken, stripped).unwrap();
    let profile = tempfile::tempdir().unwrap();
    let out = browser(&chromium, profile.path(), &["--dump-dom"], &broken);
    let dom = String::from_utf8_lossy(&out.stdout);
    assert_ne!(attr(&dom, "data-ok"), Some("1"));
    assert_eq!(attr(&dom, "data-trajectory"), None);
    assert!(attr(&dom, "data-error").is_some(), "no error recorded");
    let shot2 = tmp.path().join("broken.png");
    let arg = format!("--screenshot={}", shot2.display());
    let profile = tempfile::tempdir().unwrap();
    browser(&chromium, profile.path(), &[&arg, &window(6)], &broken);
    let (pixels, _) = coloured(&shot2);
    assert!(pixels < 500, "{pixels} coloured pixels without plotly.js");
}

/// A 6-DOF run (a lawn-mower survey: turns, a depth change) draws its 3-D view: the page says
/// so, and the canvas has the path's colour where the view sits.
#[test]
fn a_six_dof_run_page_draws_its_3d_view() {
    let Some(chromium) = chromium() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/remus-survey-waypoints.toml");
    let dir = tmp.path().join("survey");
    auvdive(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--html",
            "--out",
            dir.to_str().unwrap(),
        ],
        tmp.path(),
    );
    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<canvas id=\"trajectory-0\""));
    check_page(&chromium, &page, 5);
    // The screenshot stays in the test artefacts (target/tmp/) for a look at the 3-D view.
    let kept = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-3d-survey.png");
    std::fs::copy(page.with_extension("png"), &kept).unwrap();
    println!("screenshot of the 3-D view: {}", kept.display());
}

/// The reproduction's page: Figures 3–6 and the bound, and the first 6-DOF run in 3-D.
#[test]
fn the_reproduction_page_draws_its_figures_and_3d_view() {
    let Some(chromium) = chromium() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rep");
    auvdive(
        &["reproduce", "--html", "--out", dir.to_str().unwrap()],
        tmp.path(),
    );
    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("The 6-DOF run paper-6dof-level in 3-D"));
    check_page(&chromium, &page, 4);
}

#[test]
fn compare_and_sweep_reports_render_in_headless_chromium() {
    let Some(chromium) = chromium() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("base.toml"),
        format!("{SHORT_BASE}[metrics]\ntransient = 0.0\n"),
    )
    .unwrap();
    std::fs::write(tmp.path().join("grid.toml"), sweep_file()).unwrap();

    auvdive(
        &[
            "compare",
            "base.toml",
            "--controllers",
            "depth-pid,nn-backstepping",
            "--out",
            "cmp",
            "--html",
        ],
        tmp.path(),
    );
    let page = tmp.path().join("cmp/report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    for what in [
        "Depth error",
        "Pitch angle",
        "Stern plane",
        "<h2>Metrics</h2>",
    ] {
        assert!(html.contains(what), "compare page without {what}");
    }
    // Both controllers in every overlay and in the table.
    assert!(html.matches("\"name\":\"nn-backstepping\"").count() >= 4);
    assert!(html.contains("<td>depth-pid</td>"));
    assert_eq!(check_page(&chromium, &page, 4), 4);

    auvdive(
        &[
            "sweep",
            "grid.toml",
            "--out",
            "sw",
            "--threads",
            "2",
            "--html",
        ],
        tmp.path(),
    );
    let page = tmp.path().join("sw/report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("Outcome map"), "no outcome map");
    assert_eq!(html.matches("\"type\":\"heatmap\"").count(), 2);
    assert!(
        html.matches("\"type\":\"bar\"").count() >= 5,
        "no histograms"
    );
    // The 1 cm limit makes the runs with amplitude 2 diverge: 9 completed of 12.
    assert!(
        html.contains("12 runs: 9 completed, 3 diverged"),
        "outcome counts"
    );
    assert!(html.contains("<h2>Outcomes</h2>"));
    // 2 maps, 9 histograms (one per metric, the heading metrics included), the depth-error
    // band.
    assert_eq!(check_page(&chromium, &page, 12), 12);

    // `auvdive report` on the same directory writes the same page.
    let again = Command::new(bin())
        .arg("report")
        .arg(tmp.path().join("sw"))
        .output()
        .unwrap();
    assert!(again.status.success());
    assert_eq!(std::fs::read_to_string(&page).unwrap(), html);
}

#[test]
fn report_of_a_directory_without_results_is_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let out = Command::new(bin())
        .arg("report")
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "{}: holds no results: no timeseries.csv (`auvdive run`), compare.csv \
             (`auvdive compare`) or runs.csv (`auvdive sweep`)",
            tmp.path().display()
        )),
        "{err}"
    );
    assert!(!tmp.path().join("report.html").exists());
    // A sweep directory missing its sweep.toml is named as such.
    std::fs::write(tmp.path().join("runs.csv"), "run\n").unwrap();
    let out = Command::new(bin())
        .arg("report")
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("sweep.toml: no such file"), "{err}");
    assert!(!tmp.path().join("report.html").exists());
}
