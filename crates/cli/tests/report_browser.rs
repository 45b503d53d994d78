//! `auvdive report` in a real headless browser (Debian's chromium): the page loads with no
//! script error, draws every chart (the page's own `data-ok`/`data-plots` marker, read with
//! `--dump-dom`) and the screenshot has coloured plot lines, spread over the page. A copy of
//! the page without plotly.js is the negative control: no marker, no coloured pixels.
//!
//! Opt-in: skipped (with a printed reason) when no `chromium` is on PATH; `.ci/run` installs
//! it and runs this test.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_auvdive"))
}

fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser"].iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

fn browser(chromium: &Path, profile: &Path, args: &[&str], page: &Path) -> std::process::Output {
    Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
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

#[test]
fn report_renders_in_headless_chromium() {
    let Some(chromium) = chromium() else {
        println!("skipped: no chromium on PATH (apt-get install chromium to run this test)");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("paper");
    let st = Command::new(bin())
        .args(["run", "paper", "--html", "--out"])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(st.success());
    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(!html.contains("<script src="), "the page loads a script");
    let charts = html.matches("Plotly.newPlot(\"chart-").count();
    assert!(charts >= 6, "{charts} charts");

    let profile = tempfile::tempdir().unwrap();
    let out = browser(&chromium, profile.path(), &["--dump-dom"], &page);
    let dom = String::from_utf8_lossy(&out.stdout);
    assert_eq!(attr(&dom, "data-error"), None, "script error in the page");
    assert_eq!(
        attr(&dom, "data-ok"),
        Some("1"),
        "page did not finish drawing"
    );
    assert_eq!(attr(&dom, "data-plots"), Some(charts.to_string().as_str()));

    let shot = tmp.path().join("report.png");
    let profile = tempfile::tempdir().unwrap();
    let arg = format!("--screenshot={}", shot.display());
    browser(
        &chromium,
        profile.path(),
        &[&arg, "--window-size=1200,3400"],
        &page,
    );
    let (pixels, bands) = coloured(&shot);
    println!("report: {charts} charts, {pixels} coloured pixels in {bands} bands of 100 px");
    assert!(
        pixels > 5_000,
        "{pixels} coloured pixels: the plot areas are blank"
    );
    assert!(bands >= charts, "coloured pixels in only {bands} bands");

    // Negative control: without plotly.js nothing is drawn and the checks above fail.
    let start = html
        .find("<script type=\"text/javascript\">/**")
        .expect("plotly block");
    let end = start + html[start..].find("</script>").unwrap() + "</script>".len();
    let broken = dir.join("broken.html");
    std::fs::write(&broken, format!("{}{}", &html[..start], &html[end..])).unwrap();
    let profile = tempfile::tempdir().unwrap();
    let out = browser(&chromium, profile.path(), &["--dump-dom"], &broken);
    let dom = String::from_utf8_lossy(&out.stdout);
    assert_ne!(attr(&dom, "data-ok"), Some("1"));
    assert!(attr(&dom, "data-error").is_some(), "no error recorded");
    let shot2 = tmp.path().join("broken.png");
    let arg = format!("--screenshot={}", shot2.display());
    let profile = tempfile::tempdir().unwrap();
    browser(
        &chromium,
        profile.path(),
        &[&arg, "--window-size=1200,3400"],
        &broken,
    );
    let (pixels, _) = coloured(&shot2);
    assert!(pixels < 500, "{pixels} coloured pixels without plotly.js");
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
        err.contains("timeseries.csv: no such file (not a result directory of `auvdive run`)"),
        "{err}"
    );
    assert!(!tmp.path().join("report.html").exists());
}
