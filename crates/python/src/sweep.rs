//! `sweep_raw`, the sweep behind `auvdive.sweep`.

use crate::prelude::*;

/// A directory under the system's temporary directory for a sweep's files.
pub(crate) fn temp_sweep_dir() -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    std::env::temp_dir().join(format!("auvdive-sweep-{}-{nanos}", std::process::id()))
}

/// A sweep's source (path, os.PathLike, TOML text or dict) and the directory its relative paths
/// resolve against (absolute, so a plan sent to another process resolves them the same).
pub(crate) fn sweep_source(obj: &Bound<'_, PyAny>) -> PyResult<(TomlSource, PathBuf)> {
    let here = || std::path::absolute(".").unwrap_or_default();
    let from_path = |p: &Path| -> PyResult<(TomlSource, PathBuf)> {
        let src = TomlSource::read(p).map_err(py_err)?;
        let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok((src, std::path::absolute(&dir).unwrap_or(dir)))
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        let text = table_text(&dict_to_table(d, "")?)?;
        Ok((TomlSource::new("<dict>", text), here()))
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s: String = s.extract()?;
        if s.contains('\n') || s.contains('=') {
            Ok((TomlSource::new("<string>", s), here()))
        } else {
            from_path(Path::new(&s))
        }
    } else if obj.hasattr("__fspath__")? {
        let p: PathBuf = obj.extract()?;
        from_path(&p)
    } else {
        Err(PyTypeError::new_err(format!(
            "sweep must be a path, TOML text or a dict, not {}",
            obj.get_type().name()?
        )))
    }
}

pub(crate) fn sweep_plan(obj: &Bound<'_, PyAny>) -> PyResult<auvdive_sim::sweep::Plan> {
    let (src, dir) = sweep_source(obj)?;
    auvdive_sim::sweep::Plan::from_source(src, &dir).map_err(py_err)
}

/// `threads` (default: the machine's) and `keep` checked; `keep` other than "none" needs an
/// output directory (`has_out`).
fn sweep_options(
    threads: Option<usize>,
    keep: &str,
    has_out: bool,
) -> PyResult<(usize, auvdive_sim::sweep::Keep)> {
    use auvdive_sim::sweep::Keep;
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if threads == 0 || threads > 1024 {
        return Err(PyValueError::new_err(format!(
            "threads = {threads}: must be in [1, 1024]"
        )));
    }
    let keep = match keep {
        "none" => Keep::None,
        "failed" => Keep::Failed,
        "all" => Keep::All,
        other => {
            return Err(PyValueError::new_err(format!(
                "keep = {other:?}: must be \"none\", \"failed\" or \"all\""
            )));
        }
    };
    if !has_out && keep != Keep::None {
        return Err(PyValueError::new_err(
            "keep = \"failed\" or \"all\" needs out = DIR (time series are kept there)",
        ));
    }
    Ok((threads, keep))
}

/// The summary `sweep_raw` returns: the plan, then the aggregate's fields at the top level and
/// the sensitivity last, in the order of the CLI's summary.json. It is not that file: it has
/// no version, shard, timing or sampling, names the dispersions by key only, and adds the
/// base's source.
fn summary_json(
    plan: &auvdive_sim::sweep::plan::Plan,
    agg: &auvdive_sim::sweep::aggregate::Aggregate,
    sens: &auvdive_sim::sweep::sensitivity::Sensitivity,
) -> serde_json::Value {
    let mut summary = serde_json::json!({
        "sweep": plan.name,
        "description": plan.description,
        "base_scenario": plan.base.name(),
        "base_source": plan.base_src.name,
        "seed": plan.seed,
        "runs_in_sweep": plan.total,
        "runs_per_point": plan.runs_per_point,
        "grid": plan.axes.iter().map(|a| serde_json::json!({
            "key": a.key.full,
            "values": a.values,
        })).collect::<Vec<_>>(),
        "dispersions": plan.draws.iter().map(|d| d.key.full.clone()).collect::<Vec<_>>(),
    });
    if let (Some(m), Ok(serde_json::Value::Object(a))) =
        (summary.as_object_mut(), serde_json::to_value(agg))
    {
        m.extend(a);
        // As the CLI's summary.json: the sensitivity last.
        if let Ok(v) = serde_json::to_value(sens) {
            m.insert("sensitivity".into(), v);
        }
    }
    summary
}

/// Run a sweep file with the CLI's runner (rayon workers, without the GIL) into `out` (or a
/// temporary directory, removed afterwards). Returns a dict: `runs_csv` (the text of
/// runs.csv), `summary` (JSON text of the summary above), `ran`, `wall_time_s`,
/// `threads`, `dir` (None when temporary).
#[pyfunction]
#[pyo3(signature = (sweep, threads = None, out = None, force = false, keep = "none"))]
pub(crate) fn sweep_raw<'py>(
    py: Python<'py>,
    sweep: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<PathBuf>,
    force: bool,
    keep: &str,
) -> PyResult<Bound<'py, PyDict>> {
    use auvdive_sim::sweep::RunConfig;
    use auvdive_sim::sweep::runner::run_sweep;
    use auvdive_sim::sweep::store::{self, RUNS_CSV, Shard};
    let plan = sweep_plan(sweep)?;
    crate::scenario::warn_notes(py, &plan.notes())?;
    let (threads, keep) = sweep_options(threads, keep, out.is_some())?;
    let temporary = out.is_none();
    let dir = out.clone().unwrap_or_else(temp_sweep_dir);
    let result = py.detach(|| {
        let mut prepared = store::prepare(&dir, &plan, Shard::ALL, force, false)?;
        let cfg = RunConfig {
            threads,
            shard: Shard::ALL,
            keep,
            max_runs: None,
        };
        let stats = run_sweep(&plan, &dir, &mut prepared, cfg, &mut |_, _| {})?;
        let (agg, sens) = auvdive_sim::sweep::summary::summarize(&dir, &plan)?;
        // Every run is done (no max_runs): `auvdive report DIR` may render it.
        prepared.lock.finish()?;
        let runs = std::fs::read_to_string(dir.join(RUNS_CSV))
            .map_err(|e| auvdive_sim::Error::io(dir.join(RUNS_CSV), e))?;
        Ok::<_, auvdive_sim::Error>((stats, agg, sens, runs))
    });
    if temporary {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (stats, agg, sens, runs) = result.map_err(py_err)?;
    let summary = summary_json(&plan, &agg, &sens);
    let d = PyDict::new(py);
    d.set_item("runs_csv", runs)?;
    d.set_item("summary", summary.to_string())?;
    d.set_item("ran", stats.ran)?;
    d.set_item("wall_time_s", stats.wall_time_s)?;
    d.set_item("threads", threads)?;
    d.set_item("dir", out)?;
    Ok(d)
}
