//! The sweep directory: the stored inputs (so any run can be replayed from the directory
//! alone), the streamed `runs.csv` and `depth_error.csv`, and resumption after a kill.
//!
//! ```text
//! DIR/sweep.toml        the sweep file, its `base` pointing at base.toml
//! DIR/base.toml         the base scenario, its vehicle pointing at vehicle.toml
//! DIR/vehicle.toml      the vehicle file
//! DIR/shard.json        {"index": I, "count": N}
//! DIR/runs.csv          one line per run, in run-index order
//! DIR/depth_error.csv   z − z_d of each run at the envelope times
//! DIR/summary.json      counts, fractions, percentiles, timing (when complete)
//! DIR/runs/run-000123/timeseries.csv   kept time series
//! ```

use super::plan::Plan;
use super::row::{errors_header, runs_header};
use crate::error::{Error, Location, Result};
use crate::output::write_atomic;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

/// Stored inputs.
pub const SWEEP_FILE: &str = "sweep.toml";
/// Stored base scenario.
pub const BASE_FILE: &str = "base.toml";
/// Stored vehicle.
pub const VEHICLE_FILE: &str = "vehicle.toml";
/// Which shard the directory holds.
pub const SHARD_FILE: &str = "shard.json";
/// One line per run.
pub const RUNS_CSV: &str = "runs.csv";
/// Depth errors at the envelope times, one line per run.
pub const ERRORS_CSV: &str = "depth_error.csv";
/// The summary.
pub const SUMMARY: &str = "summary.json";
/// Kept time series live under here.
pub const RUNS_DIR: &str = "runs";

/// Every file a sweep writes (for `--force` and the "already holds results" check), the
/// report page (`--html`) first so a refusal names the file `--html` would overwrite.
pub const SWEEP_FILES: &[&str] = &[
    crate::output::REPORT_FILE,
    RUNS_CSV,
    ERRORS_CSV,
    SUMMARY,
    SHARD_FILE,
];

/// Runs `i` with `i % count == index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// I.
    pub index: u64,
    /// N.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// Parse `I/N` (0 ≤ I < N).
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}`: expected I/N, e.g. 0/4"))?;
        let index: u64 = i
            .trim()
            .parse()
            .map_err(|_| format!("`{s}`: I is not a number"))?;
        let count: u64 = n
            .trim()
            .parse()
            .map_err(|_| format!("`{s}`: N is not a number"))?;
        if count == 0 || index >= count {
            return Err(format!("`{s}`: needs 0 <= I < N"));
        }
        Ok(Self { index, count })
    }

    /// Number of runs of a `total`-run sweep in this shard.
    pub fn len(&self, total: u64) -> u64 {
        if self.index >= total {
            0
        } else {
            (total - self.index).div_ceil(self.count)
        }
    }

    /// Whether the shard holds no run of a `total`-run sweep.
    pub fn is_empty(&self, total: u64) -> bool {
        self.len(total) == 0
    }

    /// The run index at position `k` of this shard.
    pub fn run_index(&self, k: u64) -> u64 {
        self.index + k * self.count
    }

    fn json(&self) -> String {
        format!("{{\"index\": {}, \"count\": {}}}\n", self.index, self.count)
    }

    /// Read `DIR/shard.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let p = dir.join(SHARD_FILE);
        let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| bad(&p, &e.to_string()))?;
        let get = |k: &str| v.get(k).and_then(serde_json::Value::as_u64);
        match (get("index"), get("count")) {
            (Some(index), Some(count)) if index < count => Ok(Self { index, count }),
            _ => Err(bad(&p, "needs {\"index\": I, \"count\": N} with I < N")),
        }
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A bad-input error about a file as a whole.
pub fn bad(path: &Path, message: &str) -> Error {
    Error::Parse {
        location: Location {
            file: path.display().to_string(),
            line_col: None,
        },
        message: message.to_owned(),
        quoted: None,
    }
}

fn set_key(doc: &mut toml_edit::DocumentMut, table: Option<&str>, key: &str, v: &str) {
    match table {
        None => doc[key] = toml_edit::value(v),
        Some(t) => {
            if let Some(tl) = doc[t].as_table_like_mut() {
                tl.remove("builtin");
                tl.insert(key, toml_edit::value(v));
            }
        }
    }
}

/// The texts stored in a sweep directory: (file name, text).
pub fn stored_inputs(plan: &Plan) -> Result<Vec<(&'static str, String)>> {
    let edit = |src: &crate::toml_input::TomlSource, table: Option<&str>, key: &str, v: &str| {
        let mut doc: toml_edit::DocumentMut = src
            .text()
            .parse()
            .map_err(|e: toml_edit::TomlError| bad(Path::new(&src.name), &e.to_string()))?;
        set_key(&mut doc, table, key, v);
        Ok::<_, Error>(doc.to_string())
    };
    Ok(vec![
        (SWEEP_FILE, edit(&plan.sweep_src, None, "base", BASE_FILE)?),
        (
            BASE_FILE,
            edit(&plan.base_src, Some("vehicle"), "file", VEHICLE_FILE)?,
        ),
        (VEHICLE_FILE, plan.vehicle_src.text().to_owned()),
    ])
}

/// The header of `path` and the number of complete lines after it (each ending in a
/// newline; a trailing partial line is not counted), checking that line `k` holds the shard's
/// `k`-th run.
fn complete_lines(path: &Path, shard: Shard) -> Result<(Vec<u8>, u64)> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut r = BufReader::new(f);
    let mut header = Vec::new();
    r.read_until(b'\n', &mut header)
        .map_err(|e| Error::io(path, e))?;
    if !header.ends_with(b"\n") {
        return Ok((Vec::new(), 0));
    }
    let mut rows = 0u64;
    let mut line = Vec::new();
    loop {
        line.clear();
        let n = r
            .read_until(b'\n', &mut line)
            .map_err(|e| Error::io(path, e))?;
        if n == 0 || !line.ends_with(b"\n") {
            return Ok((header, rows));
        }
        let first = line.split(|b| *b == b',').next().unwrap_or_default();
        let i = std::str::from_utf8(first)
            .ok()
            .and_then(|s| s.parse::<u64>().ok());
        let want = shard.run_index(rows);
        if i != Some(want) {
            return Err(bad(
                path,
                &format!("line {} does not hold run {want}", rows + 2),
            ));
        }
        rows += 1;
    }
}

/// Byte offset of the end of line `rows` (after the header) in `path`.
fn offset_after(path: &Path, rows: u64) -> Result<u64> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut r = BufReader::new(f);
    let mut off = 0u64;
    let mut line = Vec::new();
    for _ in 0..=rows {
        line.clear();
        off += r
            .read_until(b'\n', &mut line)
            .map_err(|e| Error::io(path, e))? as u64;
    }
    Ok(off)
}

/// What [`prepare`] found.
#[derive(Debug)]
pub struct Prepared {
    /// Runs of the shard already in runs.csv (0 unless resuming).
    pub done: u64,
    /// runs.csv, open for appending.
    pub runs: std::fs::File,
    /// depth_error.csv, open for appending.
    pub errors: std::fs::File,
    /// The directory's lock: whoever holds this value is the only writer.
    pub lock: crate::output::DirLock,
}

fn open_append(p: &Path) -> Result<std::fs::File> {
    std::fs::OpenOptions::new()
        .append(true)
        .open(p)
        .map_err(|e| Error::io(p, e))
}

/// Make `dir` ready for `plan`'s `shard`: fresh (refusing to overwrite results unless
/// `force`), or, with `resume`, continuing the runs already there after dropping a partial
/// last line.
pub fn prepare(
    dir: &Path,
    plan: &Plan,
    shard: Shard,
    force: bool,
    resume: bool,
) -> Result<Prepared> {
    let runs_p = dir.join(RUNS_CSV);
    let err_p = dir.join(ERRORS_CSV);
    let inputs = stored_inputs(plan)?;
    if resume && runs_p.exists() {
        return resume_in(dir, plan, shard, &inputs);
    }
    let lock = crate::output::prepare_dir(dir, SWEEP_FILES, force)?;
    if force {
        let _ = std::fs::remove_dir_all(dir.join(RUNS_DIR));
    }
    for (name, text) in &inputs {
        write_atomic(&dir.join(name), text.as_bytes())?;
    }
    write_atomic(&dir.join(SHARD_FILE), shard.json().as_bytes())?;
    write_atomic(&runs_p, runs_header(plan).as_bytes())?;
    write_atomic(&err_p, errors_header(plan).as_bytes())?;
    Ok(Prepared {
        done: 0,
        runs: open_append(&runs_p)?,
        errors: open_append(&err_p)?,
        lock,
    })
}

/// `--resume` in a directory holding runs: the same sweep and shard, or an error; both files
/// cut back to the rows they both hold.
fn resume_in(
    dir: &Path,
    plan: &Plan,
    shard: Shard,
    inputs: &[(&'static str, String)],
) -> Result<Prepared> {
    let runs_p = dir.join(RUNS_CSV);
    let err_p = dir.join(ERRORS_CSV);
    let lock = crate::output::lock_dir(dir)?;
    // Incomplete until the continued sweep finishes, even if it was complete before.
    lock.begin()?;
    for (name, text) in inputs {
        let p = dir.join(name);
        let stored = std::fs::read_to_string(&p).unwrap_or_default();
        if &stored != text {
            return Err(bad(
                &p,
                "differs from the sweep being resumed: --resume continues only the same sweep \
                 (use --force to start over)",
            ));
        }
    }
    let stored_shard = Shard::read(dir)?;
    if stored_shard != shard {
        return Err(bad(
            &dir.join(SHARD_FILE),
            &format!("holds shard {stored_shard}, not {shard}"),
        ));
    }
    let (h1, n1) = complete_lines(&runs_p, shard)?;
    let (h2, n2) = if err_p.exists() {
        complete_lines(&err_p, shard)?
    } else {
        (Vec::new(), 0)
    };
    if h1 != runs_header(plan).as_bytes() {
        return Err(bad(&runs_p, "has another header than this sweep's"));
    }
    // Rows both files hold (depth_error.csv is written first, runs.csv second).
    let done = if h2 == errors_header(plan).as_bytes() {
        n1.min(n2)
    } else {
        0
    };
    if done > shard.len(plan.total) {
        return Err(bad(&runs_p, "holds more runs than the sweep has"));
    }
    for (p, header) in [(&runs_p, runs_header(plan)), (&err_p, errors_header(plan))] {
        if done == 0 {
            write_atomic(p, header.as_bytes())?;
        } else {
            let off = offset_after(p, done)?;
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(p)
                .map_err(|e| Error::io(p, e))?;
            f.set_len(off).map_err(|e| Error::io(p, e))?;
        }
    }
    // Both describe the finished sweep, which the runs now continued are not (yet).
    let _ = std::fs::remove_file(dir.join(SUMMARY));
    let _ = std::fs::remove_file(dir.join(crate::output::REPORT_FILE));
    Ok(Prepared {
        done,
        runs: open_append(&runs_p)?,
        errors: open_append(&err_p)?,
        lock,
    })
}

/// Append one line with a single write call (a kill leaves whole lines, or a partial last
/// line that resumption drops).
pub fn append_line(f: &mut std::fs::File, path: &Path, line: &str) -> Result<()> {
    f.write_all(line.as_bytes()).map_err(|e| Error::io(path, e))
}

/// Directory of run `i`'s kept files.
pub fn run_dir(dir: &Path, i: u64) -> PathBuf {
    dir.join(RUNS_DIR).join(format!("run-{i:06}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        let total = 10;
        let mut seen = Vec::new();
        for i in 0..3 {
            let s = Shard::parse(&format!("{i}/3")).unwrap();
            seen.extend((0..s.len(total)).map(|k| s.run_index(k)));
        }
        seen.sort_unstable();
        assert_eq!(seen, (0..total).collect::<Vec<_>>());
        assert_eq!(Shard::parse("5/4").unwrap_err(), "`5/4`: needs 0 <= I < N");
        assert!(Shard::parse("1").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert_eq!(Shard::parse("3/4").unwrap().len(2), 0);
    }
}
