//! Result files, written atomically: each file goes to a temporary name in the output
//! directory and is renamed into place only when complete, so a killed run never leaves a
//! truncated result, and an existing result is never overwritten without `force`.

use crate::error::{Error, Result};
use crate::recorder::TimeSeries;
use std::io::Write;
use std::path::Path;

/// The interactive HTML page of a result directory (`auvdive report`, `--html`): a view of
/// the other files there, so whatever replaces or continues them drops it.
pub const REPORT_FILE: &str = "report.html";

/// Fail if `dir` already holds any of `files` (unless `force`); create it otherwise.
pub fn prepare_dir(dir: &Path, files: &[&str], force: bool) -> Result<()> {
    if !force && let Some(f) = files.iter().find(|f| dir.join(f).exists()) {
        return Err(Error::OutputExists {
            dir: dir.to_path_buf(),
            file: (*f).to_owned(),
        });
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// Write `bytes` to `path` atomically: a temporary file in the same directory, created
/// exclusively under an unpredictable name (so a planted symlink is never followed), fsynced,
/// then renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let result = (|| {
        let mut f = tempfile::Builder::new()
            .prefix(&format!(".{name}.tmp-"))
            .tempfile_in(dir)?;
        f.write_all(bytes)?;
        f.as_file().sync_all()?;
        f.persist(path).map_err(|e| e.error)?;
        Ok::<(), std::io::Error>(())
    })();
    result.map_err(|e| Error::io(path, e))
}

/// Shortest round-trip text of a finite f64 (deterministic across platforms); a non-finite
/// value is spelled `NaN`, `inf` or `-inf` (never a finite-looking number: the executor ends a
/// run before one is recorded, and a reader must see it if one ever slips through).
pub fn fmt_f64(v: f64, buf: &mut ryu::Buffer) -> &str {
    if v.is_nan() {
        "NaN"
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }
    } else if v == 0.0 {
        // One spelling of zero, whatever its sign.
        "0"
    } else {
        buf.format_finite(v)
    }
}

/// `series` as CSV text (header + one line per row).
pub fn timeseries_csv(series: &TimeSeries) -> Vec<u8> {
    let mut out = Vec::with_capacity(series.data.len() * 20 + 256);
    out.extend_from_slice(series.columns.join(",").as_bytes());
    out.push(b'\n');
    let mut buf = ryu::Buffer::new();
    for i in 0..series.rows() {
        for (j, v) in series.row(i).iter().enumerate() {
            if j > 0 {
                out.push(b',');
            }
            out.extend_from_slice(fmt_f64(*v, &mut buf).as_bytes());
        }
        out.push(b'\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 14 item 5: the temporary file had the predictable name `.<name>.tmp-<pid>` and was
    /// opened with a plain create, so a symlink planted there made auvdive overwrite its target.
    #[cfg(unix)]
    #[test]
    fn a_planted_symlink_at_the_old_temp_name_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        let planted = dir
            .path()
            .join(format!(".summary.json.tmp-{}", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        let target = dir.path().join("summary.json");
        write_atomic(&target, b"{}").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(&target).unwrap(), b"{}");
        // No temporary file of ours is left behind.
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(".summary.json.tmp-") && !planted.ends_with(n))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn non_finite_values_are_spelled_out() {
        let mut buf = ryu::Buffer::new();
        assert_eq!(fmt_f64(f64::NAN, &mut buf), "NaN");
        assert_eq!(fmt_f64(f64::INFINITY, &mut buf), "inf");
        assert_eq!(fmt_f64(f64::NEG_INFINITY, &mut buf), "-inf");
        assert_eq!(fmt_f64(-0.0, &mut buf), "0");
        assert_eq!(fmt_f64(1.5, &mut buf), "1.5");
    }
}
