//! Merging shard directories into one, as if the sweep had run unsharded: the shards must
//! hold the same stored inputs and together every run exactly once; their lines are copied
//! byte for byte in run-index order.

use super::plan::Plan;
use super::store::{
    BASE_FILE, ERRORS_CSV, RUNS_CSV, RUNS_DIR, SHARD_FILE, SWEEP_FILE, SWEEP_FILES, Shard,
    VEHICLE_FILE, bad,
};
use crate::error::{Error, Result};
use crate::output::{DirLock, prepare_dir, write_atomic};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

struct Lines {
    path: PathBuf,
    reader: BufReader<std::fs::File>,
    line: Vec<u8>,
    index: Option<u64>,
}

impl Lines {
    fn open(path: PathBuf) -> Result<(Self, Vec<u8>)> {
        let f = std::fs::File::open(&path).map_err(|e| Error::io(&path, e))?;
        let mut reader = BufReader::new(f);
        let mut header = Vec::new();
        reader
            .read_until(b'\n', &mut header)
            .map_err(|e| Error::io(&path, e))?;
        let mut l = Self {
            path,
            reader,
            line: Vec::new(),
            index: None,
        };
        l.advance()?;
        Ok((l, header))
    }

    fn advance(&mut self) -> Result<()> {
        self.line.clear();
        let n = self
            .reader
            .read_until(b'\n', &mut self.line)
            .map_err(|e| Error::io(&self.path, e))?;
        self.index = None;
        if n == 0 {
            return Ok(());
        }
        if !self.line.ends_with(b"\n") {
            return Err(bad(
                &self.path,
                "ends in a partial line: finish the shard with --resume first",
            ));
        }
        let first = self.line.split(|b| *b == b',').next().unwrap_or_default();
        self.index = Some(
            std::str::from_utf8(first)
                .ok()
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad(&self.path, "a line does not start with a run index"))?,
        );
        Ok(())
    }
}

/// Merge the sweep directories `dirs` into `out`; returns the plan (loaded from `out`) and
/// the lock on `out`, for the caller to hold while it writes the summary.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<(Plan, DirLock)> {
    let Some(first) = dirs.first() else {
        return Err(bad(out, "merge needs at least one shard directory"));
    };
    let (inputs, shards) = read_shards(first, dirs)?;
    let plan = Plan::load(&first.join(SWEEP_FILE))?;
    if canonical(out).is_some_and(|o| dirs.iter().any(|d| canonical(d) == Some(o.clone()))) {
        return Err(bad(
            out,
            "the merged directory must not be one of the shards",
        ));
    }
    // Everything that can refuse the shards is checked before `out` is touched: a refused
    // merge (exit 2) must leave nothing a corrected merge would then trip over.
    for file in [RUNS_CSV, ERRORS_CSV] {
        merge_lines(
            &shards,
            &plan,
            &out.join(file),
            &mut std::io::sink(),
            &|e| Error::io(out, e),
        )?;
    }
    for (d, _) in &shards {
        super::aggregate::aggregate(d, &plan)?;
    }
    let lock = prepare_dir(out, SWEEP_FILES, force)?;
    if force {
        let _ = std::fs::remove_dir_all(out.join(RUNS_DIR));
    }
    for (f, text) in &inputs {
        write_atomic(&out.join(f), text)?;
    }
    write_atomic(&out.join(SHARD_FILE), b"{\"index\": 0, \"count\": 1}\n")?;
    for file in [RUNS_CSV, ERRORS_CSV] {
        merge_file(&shards, &plan, out, file)?;
    }
    for (d, _) in &shards {
        copy_kept(&d.join(RUNS_DIR), &out.join(RUNS_DIR))?;
    }
    Ok((plan, lock))
}

/// A sweep's input files by name, as bytes.
type Inputs = Vec<(&'static str, Vec<u8>)>;

/// The sweep's input files (from the first shard) and every shard with its index, checked:
/// complete, the same inputs, no index twice.
fn read_shards(first: &Path, dirs: &[PathBuf]) -> Result<(Inputs, Vec<(PathBuf, Shard)>)> {
    // A directory without the sweep's files is not a sweep (bad input, exit 2), not an I/O
    // failure.
    let read = |d: &Path, f: &str| {
        let p = d.join(f);
        std::fs::read(&p).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => bad(
                &p,
                "no such file: not a sweep directory (`auvdive sweep` writes it)",
            ),
            _ => Error::io(&p, e),
        })
    };
    let inputs: Inputs = [SWEEP_FILE, BASE_FILE, VEHICLE_FILE]
        .iter()
        .map(|f| read(first, f).map(|t| (*f, t)))
        .collect::<Result<_>>()?;
    let mut shards = Vec::new();
    for d in dirs {
        // A shard killed or stopped early would merge as a sweep with runs missing.
        crate::output::check_complete(d)?;
        for (f, text) in &inputs {
            if &read(d, f)? != text {
                return Err(bad(
                    &d.join(f),
                    &format!(
                        "differs from {}: not a shard of the same sweep",
                        first.join(f).display()
                    ),
                ));
            }
        }
        let s = Shard::read(d)?;
        if let Some((_, o)) = shards
            .iter()
            .find(|(_, o): &&(PathBuf, Shard)| o.index == s.index)
        {
            return Err(bad(
                &d.join(SHARD_FILE),
                &format!("shard {s} is given twice ({o})"),
            ));
        }
        shards.push((d.clone(), s));
    }
    Ok((inputs, shards))
}

fn canonical(p: &Path) -> Option<PathBuf> {
    std::fs::canonicalize(p).ok()
}

fn merge_file(shards: &[(PathBuf, Shard)], plan: &Plan, out: &Path, file: &str) -> Result<()> {
    let tmp = out.join(format!(".{file}.merge-{}", std::process::id()));
    let dst = out.join(file);
    let result = (|| -> Result<()> {
        let f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
        let mut w = std::io::BufWriter::new(f);
        merge_lines(shards, plan, &dst, &mut w, &|e| Error::io(&tmp, e))?;
        let f = w
            .into_inner()
            .map_err(|e| Error::io(&tmp, e.into_error()))?;
        f.sync_all().map_err(|e| Error::io(&tmp, e))?;
        std::fs::rename(&tmp, &dst).map_err(|e| Error::io(&dst, e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Write the shards' lines of `dst`'s file name into `w` in run-index order (`io` names a
/// write error); refuses a header mismatch, a missing run and a run out of order or twice.
fn merge_lines(
    shards: &[(PathBuf, Shard)],
    plan: &Plan,
    dst: &Path,
    w: &mut dyn Write,
    io: &dyn Fn(std::io::Error) -> Error,
) -> Result<()> {
    let file = dst.file_name().unwrap_or_default();
    let mut lines = Vec::new();
    let mut header: Option<Vec<u8>> = None;
    for (d, _) in shards {
        let (l, h) = Lines::open(d.join(file))?;
        if header.as_ref().is_some_and(|x| *x != h) {
            return Err(bad(&l.path, "has another header than the first shard's"));
        }
        header = Some(h);
        lines.push(l);
    }
    w.write_all(header.as_deref().unwrap_or_default())
        .map_err(io)?;
    for i in 0..plan.total {
        let Some(l) = lines.iter_mut().find(|l| l.index == Some(i)) else {
            let holder = shards
                .iter()
                .map(|(_, s)| s.count)
                .next()
                .map(|n| format!(" (shard {}/{n})", i % n))
                .unwrap_or_default();
            return Err(bad(
                dst,
                &format!(
                    "run {i} is missing from the shards{holder}: is a shard absent or unfinished?"
                ),
            ));
        };
        w.write_all(&l.line).map_err(io)?;
        l.advance()?;
    }
    if let Some(l) = lines.iter().find(|l| l.index.is_some()) {
        return Err(bad(
            &l.path,
            &format!("holds run {:?} out of order or twice", l.index),
        ));
    }
    Ok(())
}

fn copy_kept(from: &Path, to: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(from) else {
        return Ok(());
    };
    for e in entries {
        let e = e.map_err(|err| Error::io(from, err))?;
        let src = e.path();
        if !src.is_dir() {
            continue;
        }
        let dst = to.join(e.file_name());
        std::fs::create_dir_all(&dst).map_err(|err| Error::io(&dst, err))?;
        for f in std::fs::read_dir(&src).map_err(|err| Error::io(&src, err))? {
            let f = f.map_err(|err| Error::io(&src, err))?;
            if f.path().is_file() {
                let t = dst.join(f.file_name());
                std::fs::copy(f.path(), &t).map_err(|err| Error::io(&t, err))?;
            }
        }
    }
    Ok(())
}
