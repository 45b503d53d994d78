//! Killing `auvdive run` (SIGKILL) at a random, seeded moment 20 times never leaves a
//! truncated or half-written result file: every result file present is complete
//! (`timeseries.csv` has the header's column count on every line and ends with a newline,
//! `summary.json` parses, PNGs end with their IEND chunk, SVGs with `</svg>`). Temporary
//! files (`.NAME.tmp-XXXXXX`) may remain; nothing else may. A set the kill cut short is
//! marked incomplete and `auvdive report` refuses it; a finished one has its manifest and
//! `report` renders it.
//!
//! The scenario is the paper's with `output.every = 1`, long enough that the kills land in
//! the simulation and in the writing of each file; the test prints where each kill landed.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

const KILLS: usize = 20;
const SEED: u64 = 0x6b69_6c6c;
const T_FINAL: f64 = 120.0;

/// SplitMix64: a seeded stream for the kill times.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn scenario_text() -> String {
    let (_, paper) = auvdive_sim::scenario::BUILTIN_SCENARIOS
        .iter()
        .find(|(n, _)| *n == "paper")
        .unwrap();
    let mut doc: toml::Table = paper.parse().unwrap();
    doc.insert("name".into(), "kill".into());
    let timing = doc["timing"].as_table_mut().unwrap();
    timing.insert("t_final".into(), T_FINAL.into());
    let mut metrics = toml::Table::new();
    metrics.insert("transient".into(), 0.0.into());
    doc.insert("metrics".into(), metrics.into());
    let mut output = toml::Table::new();
    output.insert("every".into(), 1.into());
    doc.insert("output".into(), output.into());
    toml::to_string(&doc).unwrap()
}

/// Why a file in the output directory is not acceptable, if it is not.
fn check_file(path: &Path) -> Result<(), String> {
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    if name.starts_with('.') && name.contains(".tmp-") {
        return Ok(()); // a temporary file of the atomic write: allowed to remain
    }
    if name == auvdive_sim::output::INCOMPLETE_FILE {
        return Ok(()); // the mark of an unfinished set: what it is for
    }
    let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
    match name.as_str() {
        "timeseries.csv" => {
            let text = String::from_utf8(bytes).map_err(|e| format!("{name}: {e}"))?;
            if !text.ends_with('\n') {
                return Err(format!("{name}: does not end with a newline"));
            }
            let mut lines = text.lines();
            let header = lines.next().ok_or(format!("{name}: empty"))?;
            let cols = header.split(',').count();
            let mut rows = 0;
            for (i, line) in lines.enumerate() {
                let cells: Vec<_> = line.split(',').collect();
                if cells.len() != cols {
                    return Err(format!(
                        "{name}: line {} has {} cells, the header {cols}",
                        i + 2,
                        cells.len()
                    ));
                }
                if let Some(c) = cells.iter().find(|c| c.parse::<f64>().is_err()) {
                    return Err(format!(
                        "{name}: line {}: cell {c:?} is not a number",
                        i + 2
                    ));
                }
                rows += 1;
            }
            // The whole run: t = 0 .. T_FINAL at h = 0.01 s, every step.
            let expected = (T_FINAL / 0.01).round() as usize + 1;
            if rows != expected {
                return Err(format!("{name}: {rows} rows, expected {expected}"));
            }
            Ok(())
        }
        "summary.json" | "manifest.json" => serde_json::from_slice::<serde_json::Value>(&bytes)
            .map(|_| ())
            .map_err(|e| format!("{name}: {e}")),
        n if n.ends_with(".png") => {
            const IEND: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xae, 0x42, 0x60, 0x82];
            if bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.ends_with(&IEND) {
                Ok(())
            } else {
                Err(format!(
                    "{name}: not a complete PNG ({} bytes)",
                    bytes.len()
                ))
            }
        }
        n if n.ends_with(".pdf") => {
            if bytes.starts_with(b"%PDF-") && bytes.trim_ascii_end().ends_with(b"%%EOF") {
                Ok(())
            } else {
                Err(format!(
                    "{name}: not a complete PDF ({} bytes)",
                    bytes.len()
                ))
            }
        }
        n if n.ends_with(".svg") => {
            let text = String::from_utf8_lossy(&bytes);
            if text.trim_end().ends_with("</svg>") {
                Ok(())
            } else {
                Err(format!(
                    "{name}: not a complete SVG ({} bytes)",
                    bytes.len()
                ))
            }
        }
        _ => Err(format!("{name}: unexpected file in the output directory")),
    }
}

/// Check every file of `dir`; returns (result files, temporary files). Where a kill left
/// results without the manifest, the set must be marked incomplete and `report` must refuse
/// it; a finished set (manifest, no mark) must be accepted.
fn check_dir(dir: &Path) -> Result<(Vec<String>, usize), String> {
    let (results, temps) = check_files(dir)?;
    let marked = dir.join(auvdive_sim::output::INCOMPLETE_FILE).exists();
    let finished = results.iter().any(|f| f == "manifest.json");
    if results.is_empty() && !marked {
        return Ok((results, temps)); // killed before the set began
    }
    if !marked && !finished {
        return Err(format!(
            "results {results:?} with neither the mark nor a manifest"
        ));
    }
    let o = Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .arg("report")
        .arg(dir)
        .output()
        .expect("start auvdive report");
    let err = String::from_utf8_lossy(&o.stderr);
    match (marked, o.status.code()) {
        (true, Some(2)) if err.contains("incomplete") => {}
        (false, Some(0)) => {}
        (_, code) => {
            return Err(format!(
                "report on a set {} exited {code:?}: {err}",
                if marked {
                    "marked incomplete"
                } else {
                    "finished"
                }
            ));
        }
    }
    Ok((results, temps))
}

/// Check every file of `dir`; returns (result files, temporary files).
fn check_files(dir: &Path) -> Result<(Vec<String>, usize), String> {
    let mut results = Vec::new();
    let mut temps = 0;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok((results, temps)); // killed before the directory was made
    };
    for e in entries {
        let p = e.map_err(|e| e.to_string())?.path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        // The output lock is left in place by design (issue 14 item 4): not a result.
        if name == auvdive_sim::output::LOCK_FILE || name == auvdive_sim::output::INCOMPLETE_FILE {
            continue;
        }
        check_file(&p)?;
        if name.starts_with('.') {
            temps += 1;
        } else {
            results.push(name);
        }
    }
    results.sort();
    Ok((results, temps))
}

fn spawn(work: &Path, out: &str) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_auvdive"))
        .args(["run", "s.toml", "--out", out])
        .current_dir(work)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start auvdive")
}

#[test]
fn the_checker_rejects_truncated_files() {
    // The check must be able to fail: a complete CSV cut anywhere but at a line end is caught.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("timeseries.csv");
    let mut text = String::from("t,z\n");
    for k in 0..=(T_FINAL / 0.01).round() as usize {
        text.push_str(&format!("{},{}\n", k as f64 * 0.01, 7.0));
    }
    std::fs::write(&p, &text).unwrap();
    assert_eq!(check_file(&p), Ok(()));
    for cut in [text.len() - 1, text.len() - 3, text.len() / 2, 3] {
        std::fs::write(&p, &text[..cut]).unwrap();
        assert!(check_file(&p).is_err(), "cut at {cut} accepted");
    }
    let j = dir.path().join("summary.json");
    std::fs::write(&j, "{\"a\": [1, 2").unwrap();
    assert!(check_file(&j).is_err());
    let other = dir.path().join("timeseries.csv.part");
    std::fs::write(&other, "x").unwrap();
    assert!(check_file(&other).is_err());
}

#[test]
fn killing_a_run_never_leaves_a_half_written_result() {
    let work = tempfile::tempdir().unwrap();
    std::fs::write(work.path().join("s.toml"), scenario_text()).unwrap();

    // One complete run: how long a run takes, and that its results pass the checks.
    let start = Instant::now();
    let status = spawn(work.path(), "full").wait().unwrap();
    let full = start.elapsed();
    assert_eq!(status.code(), Some(0), "the uncut run failed");
    let (files, temps) = check_dir(&work.path().join("full")).unwrap();
    // 8 result files (11 with PDF output), and the manifest.
    let expected = if cfg!(feature = "pdf") { 12 } else { 9 };
    assert_eq!(files.len(), expected, "uncut run wrote {files:?}");
    assert_eq!(temps, 0);

    let mut state = SEED;
    let mut landed = Vec::new();
    for i in 0..KILLS {
        // A moment uniformly in [0, 1.05 x the uncut run's time].
        let frac = (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64 * 1.05;
        let at = full.mul_f64(frac);
        let out = format!("out-{i:02}");
        let mut child = spawn(work.path(), &out);
        std::thread::sleep(at);
        let finished = child.try_wait().unwrap().is_some();
        if !finished {
            child.kill().unwrap();
        }
        child.wait().unwrap();
        match check_dir(&work.path().join(&out)) {
            Ok((files, temps)) => landed.push(format!(
                "kill {i:2} at {:5.0} ms: {} result files, {temps} temporary{}",
                at.as_secs_f64() * 1e3,
                files.len(),
                if finished { " (had finished)" } else { "" }
            )),
            Err(e) => panic!("kill {i} at {at:?}: {e}"),
        }
    }
    eprintln!(
        "uncut run {:.0} ms; where the {KILLS} kills landed:\n{}",
        full.as_secs_f64() * 1e3,
        landed.join("\n")
    );
}
