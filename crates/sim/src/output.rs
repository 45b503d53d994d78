//! Result files, written atomically: each file goes to a temporary name in the output
//! directory and is renamed into place only when complete, so a killed run never leaves a
//! truncated result, and an existing result is never overwritten without `force`.
//!
//! A result *set* (all the files one command writes) is complete or marked incomplete: the
//! writer puts [`INCOMPLETE_FILE`] into the directory before its first result file
//! ([`DirLock::begin`]) and removes it only after writing [`MANIFEST_FILE`], which lists every
//! result file with its size ([`DirLock::finish`]). A kill, a full disk or a sweep stopped by
//! `--max-runs` leaves the marker, and the readers (`report`, `merge`) refuse the directory
//! ([`check_complete`]).

use crate::error::{Error, Result};
use crate::recorder::TimeSeries;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The interactive HTML page of a result directory (`auvdive report`, `--html`): a view of
/// the other files there, so whatever replaces or continues them drops it.
pub const REPORT_FILE: &str = "report.html";

/// The lock file of an output directory. Hidden, and never a result: the "already holds
/// results" check looks for result files only, and the readers of results (`report`, `merge`)
/// read the files they know by name.
pub const LOCK_FILE: &str = ".auvdive.lock";

/// Present while a command writes its result set, and left behind if it never finished. It
/// holds the writer's pid and command line.
pub const INCOMPLETE_FILE: &str = ".auvdive-incomplete";

/// Written last into a finished result directory: the files of the set and their sizes.
pub const MANIFEST_FILE: &str = "manifest.json";

/// `manifest.json`.
#[derive(Debug, Serialize, Deserialize)]
pub struct Manifest {
    /// auvdive version that wrote the set.
    pub auvdive_version: String,
    /// The command line that wrote it.
    pub command: String,
    /// Result files directly in the directory (not [`REPORT_FILE`], a view rewritten by
    /// `report`), sorted by name.
    pub files: Vec<ManifestFile>,
    /// Subdirectories (kept sweep runs, the 6-DOF runs of `reproduce`, ...), sorted.
    pub dirs: Vec<String>,
}

/// One file of a [`Manifest`].
#[derive(Debug, Serialize, Deserialize)]
pub struct ManifestFile {
    /// File name.
    pub name: String,
    /// Size \[bytes\].
    pub bytes: u64,
}

/// An exclusive advisory lock on an output directory: two commands writing into one
/// directory at once would mix their results. Held until dropped, so the command keeps it for
/// as long as it writes. The file is left in place when released: deleting it would let a
/// third command lock a new file while a second still waits on the old one.
#[derive(Debug)]
#[must_use = "the directory is unlocked as soon as the guard is dropped"]
pub struct DirLock {
    _file: std::fs::File,
    dir: PathBuf,
    holder: String,
}

impl DirLock {
    /// Start a result set in the locked directory: mark it incomplete, drop the manifest of
    /// an earlier set and remove the temporary files a killed auvdive left there.
    pub fn begin(&self) -> Result<()> {
        remove_stale_temps(&self.dir, STALE_SCAN_DEPTH);
        let manifest = self.dir.join(MANIFEST_FILE);
        match std::fs::remove_file(&manifest) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(Error::io(&manifest, e));
            }
            _ => {}
        }
        write_atomic(&self.dir.join(INCOMPLETE_FILE), self.holder.as_bytes())
    }

    /// End the result set: write [`MANIFEST_FILE`], then remove the incomplete mark. Call it
    /// after the last result file; dropping the lock without it leaves the set incomplete.
    pub fn finish(self) -> Result<()> {
        let (mut files, mut dirs) = (Vec::new(), Vec::new());
        let entries = std::fs::read_dir(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| Error::io(&self.dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') || name == REPORT_FILE || name == MANIFEST_FILE {
                continue;
            }
            let meta = entry.metadata().map_err(|e| Error::io(entry.path(), e))?;
            if meta.is_dir() {
                dirs.push(name);
            } else if meta.is_file() {
                files.push(ManifestFile {
                    name,
                    bytes: meta.len(),
                });
            }
        }
        files.sort_by(|a, b| a.name.cmp(&b.name));
        dirs.sort();
        let manifest = Manifest {
            auvdive_version: env!("CARGO_PKG_VERSION").into(),
            command: self.holder.trim_end().into(),
            files,
            dirs,
        };
        let mut json = serde_json::to_vec_pretty(&manifest).unwrap_or_default();
        json.push(b'\n');
        write_atomic(&self.dir.join(MANIFEST_FILE), &json)?;
        let marker = self.dir.join(INCOMPLETE_FILE);
        std::fs::remove_file(&marker).map_err(|e| Error::io(&marker, e))?;
        // The removal must reach the disk after the manifest, or a crash could keep neither.
        if let Ok(d) = std::fs::File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

/// How deep [`DirLock::begin`] looks for stale temporary files: the directory, its
/// subdirectories (`reproduce`'s runs, `compare`'s per-controller series) and theirs (a
/// sweep's kept `runs/NNNNNN/`).
const STALE_SCAN_DEPTH: usize = 3;

/// Remove the temporary files of auvdive's own atomic writes (`.NAME.tmp-XXXXXX`) and merges
/// (`.NAME.merge-PID`) under `dir`. Only the lock holder calls it, so none of them is being
/// written; a subdirectory with a lock of its own belongs to its own writer and is skipped.
/// Best effort: a file that cannot be removed stays, as it would have without this.
fn remove_stale_temps(dir: &Path, depth: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if kind.is_dir() && depth > 1 && !entry.path().join(LOCK_FILE).exists() {
            remove_stale_temps(&entry.path(), depth - 1);
        } else if kind.is_file() && is_own_temp(&name) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Whether `name` is a temporary file of auvdive's own writes.
fn is_own_temp(name: &str) -> bool {
    name.starts_with('.') && (name.contains(".tmp-") || name.contains(".merge-"))
}

/// Refuse a result directory that its writer left unfinished ([`INCOMPLETE_FILE`]), or
/// whose files no longer match its [`MANIFEST_FILE`]. A directory with neither (written
/// before auvdive kept manifests, or by hand) is accepted as it is.
pub fn check_complete(dir: &Path) -> Result<()> {
    let incomplete = |reason: String| Error::Incomplete {
        dir: dir.to_path_buf(),
        reason,
    };
    let marker = dir.join(INCOMPLETE_FILE);
    if marker.exists() {
        let holder = std::fs::read_to_string(&marker).unwrap_or_default();
        let holder: String = holder.trim().chars().take(MAX_HOLDER_CHARS).collect();
        let again = if dir.join("runs.csv").exists() {
            "continue the sweep with `auvdive sweep SWEEP --out DIR --resume`, or run it again \
             with --force"
        } else {
            "run that command again with --force"
        };
        return Err(incomplete(format!(
            "the command that wrote it ({}) did not finish (killed, out of disk space, a \
             failed write, or a sweep stopped early); {again}",
            if holder.is_empty() {
                "unknown"
            } else {
                &holder
            }
        )));
    }
    let path = dir.join(MANIFEST_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(Error::io(&path, e)),
    };
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| incomplete(format!("{MANIFEST_FILE} is not a manifest ({e})")))?;
    for f in &manifest.files {
        match std::fs::metadata(dir.join(&f.name)) {
            Ok(m) if m.len() == f.bytes => {}
            Ok(m) => {
                return Err(incomplete(format!(
                    "{} has {} bytes where {MANIFEST_FILE} says {}: changed or cut since it \
                     was written (delete {MANIFEST_FILE} to read the files as they are)",
                    f.name,
                    m.len(),
                    f.bytes
                )));
            }
            Err(_) => {
                return Err(incomplete(format!(
                    "{} is missing ({MANIFEST_FILE} lists it)",
                    f.name
                )));
            }
        }
    }
    Ok(())
}

/// Create `dir` and lock it (see [`DirLock`]); a directory another process holds is an
/// [`Error::Locked`] naming the holder the lock file records (its pid and command line).
pub fn lock_dir(dir: &Path) -> Result<DirLock> {
    // Results spread over `/` cannot be told from the system's files, nor cleaned up.
    if dir.canonicalize().is_ok_and(|p| p.parent().is_none()) {
        return Err(Error::Invalid {
            location: crate::error::Location {
                file: "--out".into(),
                line_col: None,
            },
            key: "--out".into(),
            value: dir.display().to_string(),
            message: "is the filesystem root: choose a directory of its own for the results".into(),
        });
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let path = dir.join(LOCK_FILE);
    let mut file = open_lock_file(&path).map_err(|e| Error::io(&path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            let holder = holder.trim();
            return Err(Error::Locked {
                dir: dir.to_path_buf(),
                holder: if holder.is_empty() {
                    "unknown holder".into()
                } else {
                    holder.chars().take(MAX_HOLDER_CHARS).collect()
                },
            });
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(Error::io(&path, e)),
    }
    let args: Vec<String> = std::env::args().collect();
    let holder = format!("pid {}: {}\n", std::process::id(), args.join(" "));
    let holder: String = holder.chars().take(MAX_HOLDER_CHARS).collect();
    file.set_len(0)
        .and_then(|()| file.write_all(holder.as_bytes()))
        .map_err(|e| Error::io(&path, e))?;
    Ok(DirLock {
        _file: file,
        dir: dir.to_path_buf(),
        holder,
    })
}

/// Most characters of the holder line written and quoted (a command line may be long).
const MAX_HOLDER_CHARS: usize = 300;

/// Open (or create) the lock file for writing without following a planted symlink or
/// writing through a hard link: the opened file must be the regular, singly linked file at
/// `path` itself.
fn open_lock_file(path: &Path) -> std::io::Result<std::fs::File> {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let (opened, at_path) = (file.metadata()?, std::fs::symlink_metadata(path)?);
        if !at_path.file_type().is_file()
            || (opened.dev(), opened.ino()) != (at_path.dev(), at_path.ino())
            || opened.nlink() != 1
        {
            return Err(std::io::Error::other(
                "is not a regular file of its own (a symlink or hard link?): remove it",
            ));
        }
    }
    Ok(file)
}

/// Lock `dir` (see [`lock_dir`]), then fail if it already holds any of `files` (unless
/// `force`), and begin a result set there ([`DirLock::begin`]). The check runs under the
/// lock, so two commands cannot both find it empty. With `force`, `files` and an old
/// [`REPORT_FILE`] are removed first, so the new set never sits beside pieces of the old.
pub fn prepare_dir(dir: &Path, files: &[&str], force: bool) -> Result<DirLock> {
    let lock = lock_dir(dir)?;
    if !force && let Some(f) = files.iter().find(|f| dir.join(f).exists()) {
        return Err(Error::OutputExists {
            dir: dir.to_path_buf(),
            file: (*f).to_owned(),
        });
    }
    if force {
        for f in files.iter().chain(&[REPORT_FILE]) {
            let p = dir.join(f);
            match std::fs::remove_file(&p) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(Error::io(&p, e));
                }
                _ => {}
            }
        }
    }
    lock.begin()?;
    Ok(lock)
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
        let prefix = format!(".{name}.tmp-");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix);
        // tempfile creates 0600; a result file gets the mode a plain create would (0666 less
        // the umask), so the results stay readable by whoever could read them before.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut f = builder.tempfile_in(dir)?;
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

    /// A result file is as readable as a plain create makes it (tempfile's own 0600 made
    /// every result private to its writer).
    #[cfg(unix)]
    #[test]
    fn a_result_file_gets_the_mode_of_a_plain_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let ours = dir.path().join("summary.json");
        write_atomic(&ours, b"{}").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&ours), mode(&plain));
    }

    /// Issue 14 item 18: `--out /` would spread results over the filesystem root.
    #[test]
    fn the_filesystem_root_is_not_an_output_directory() {
        let e = prepare_dir(Path::new("/"), &["summary.json"], true).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert!(e.to_string().contains("filesystem root"), "{e}");
    }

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

    /// Issue 14 item 4: a locked directory is refused with an error naming it and the
    /// holder (this process), exit code 4; released with the guard.
    #[test]
    fn a_locked_dir_is_refused_naming_the_holder_until_released() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let held = prepare_dir(&out, &["a.csv"], false).unwrap();
        let e = prepare_dir(&out, &["a.csv"], false).unwrap_err();
        assert_eq!(e.exit_code(), 4);
        let msg = e.to_string();
        assert!(msg.contains(&out.display().to_string()), "{msg}");
        assert!(
            msg.contains(&format!("pid {}", std::process::id())),
            "{msg}"
        );
        drop(held);
        let _again = prepare_dir(&out, &["a.csv"], false).unwrap();
    }

    /// A symlink planted at the lock file's name is not written through.
    #[cfg(unix)]
    #[test]
    fn a_planted_symlink_at_the_lock_file_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        std::os::unix::fs::symlink(&victim, dir.path().join(LOCK_FILE)).unwrap();
        let e = lock_dir(dir.path()).unwrap_err();
        assert_eq!(e.exit_code(), 4, "{e}");
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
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
