//! `auvdive.SweepPlan`: a sweep as data — its size, the scenario and the runs.csv line of any
//! run — and `auvdive.SweepWriter`, the result directory of `auvdive sweep` written line by
//! line, so another engine (Dask, Ray) can run the lines and this process write them.

use crate::{PyScenario, py_err};
use auvdive_sim::sweep::Keep;
use auvdive_sim::sweep::Plan;
use auvdive_sim::sweep::row::{errors_header, runs_header};
use auvdive_sim::sweep::runner::execute;
use auvdive_sim::sweep::store::{self, ERRORS_CSV, Prepared, RUNS_CSV, Shard};
use auvdive_sim::sweep::summary::{Timing, summarize, write_summary};
use auvdive_sim::toml_input::TomlSource;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A validated sweep plan. Run `i` is a pure function of (sweep, seed, i), so any process
/// computes the same line for it; the plan pickles as its text and directory.
#[pyclass(module = "auvdive._auvdive", name = "SweepPlan", frozen)]
#[derive(Debug)]
pub struct PySweepPlan {
    plan: Arc<Plan>,
    /// The sweep text, its name and the directory its relative paths resolve against.
    source: (String, String, PathBuf),
}

impl PySweepPlan {
    fn from_parts(text: String, name: String, dir: PathBuf) -> PyResult<Self> {
        let plan =
            Plan::from_source(TomlSource::new(name.clone(), text.clone()), &dir).map_err(py_err)?;
        Ok(Self {
            plan: Arc::new(plan),
            source: (text, name, dir),
        })
    }

    fn index(&self, i: i64) -> PyResult<u64> {
        let n = self.plan.total;
        u64::try_from(i).ok().filter(|&i| i < n).ok_or_else(|| {
            PyIndexError::new_err(format!("run {i}: the sweep has runs 0 to {}", n - 1))
        })
    }
}

#[pymethods]
impl PySweepPlan {
    /// A sweep from a path (str or os.PathLike), TOML text or a dict, as `auvdive.sweep`.
    #[new]
    fn new(sweep: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (src, dir) = crate::sweep_source(sweep)?;
        let plan = Self::from_parts(src.text().to_owned(), src.name, dir)?;
        // As `auvdive.sweep`: the user's sweep, not a rebuilt pickle, warns of its notes.
        crate::scenario::warn_notes(sweep.py(), &plan.plan.notes())?;
        Ok(plan)
    }

    /// Rebuild from `(text, name, dir)` (what pickling stores).
    #[staticmethod]
    fn _from_source(text: String, name: String, dir: PathBuf) -> PyResult<Self> {
        Self::from_parts(text, name, dir)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let ctor = py.get_type::<Self>().getattr("_from_source")?;
        let (text, name, dir) = &self.source;
        (ctor, (text.as_str(), name.as_str(), dir.clone())).into_pyobject(py)
    }

    /// Number of runs.
    fn __len__(&self) -> usize {
        self.plan.total as usize
    }

    /// The sweep's name.
    #[getter]
    fn name(&self) -> &str {
        &self.plan.name
    }

    /// The scenario of run `i`, with its seed, exactly as `auvdive run --from-sweep DIR --run I`
    /// runs it; InputError if its values do not validate.
    fn scenario(&self, i: i64) -> PyResult<PyScenario> {
        let s = self.plan.scenario(self.index(i)?).map_err(py_err)?;
        Ok(PyScenario { inner: Arc::new(s) })
    }

    /// Run `i`: its runs.csv line and its depth_error.csv line (each with its newline), as
    /// `auvdive sweep` writes them (an invalid run gives its `invalid` line).
    fn run(&self, py: Python<'_>, i: i64) -> PyResult<(String, String)> {
        let i = self.index(i)?;
        let plan = Arc::clone(&self.plan);
        let e = py
            .detach(|| execute(&plan, i, Keep::None, Path::new(".")))
            .map_err(py_err)?;
        Ok((e.run, e.errors))
    }

    /// Runs `start` to `stop` − 1, as `run` gives each (the GIL released throughout).
    fn runs(&self, py: Python<'_>, start: i64, stop: i64) -> PyResult<Vec<(String, String)>> {
        if start > stop || start < 0 || stop as u64 > self.plan.total {
            return Err(PyIndexError::new_err(format!(
                "runs({start}, {stop}): the sweep has runs 0 to {}",
                self.plan.total - 1
            )));
        }
        let plan = Arc::clone(&self.plan);
        py.detach(|| {
            (start as u64..stop as u64)
                .map(|i| execute(&plan, i, Keep::None, Path::new(".")).map(|e| (e.run, e.errors)))
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(py_err)
    }

    /// The run indices of shard `index` of `count` (as `auvdive sweep --shard I/N`).
    fn shard(&self, index: u64, count: u64) -> PyResult<Vec<u64>> {
        if count == 0 || index >= count {
            return Err(PyValueError::new_err(format!(
                "shard {index}/{count}: needs 0 <= index < count"
            )));
        }
        let s = Shard { index, count };
        Ok((0..s.len(self.plan.total))
            .map(|k| s.run_index(k))
            .collect())
    }

    /// The headers of runs.csv and depth_error.csv (each with its newline).
    fn headers(&self) -> (String, String) {
        (runs_header(&self.plan), errors_header(&self.plan))
    }

    fn __repr__(&self) -> String {
        format!("SweepPlan({:?}, {} runs)", self.plan.name, self.plan.total)
    }
}

/// The result directory of a sweep, written by this process from lines computed anywhere:
/// the same files as `auvdive sweep` (inputs, shard.json, runs.csv, depth_error.csv; the
/// directory lock held while it is open, the manifest written by `finish`).
#[pyclass(module = "auvdive._auvdive", name = "SweepWriter")]
#[derive(Debug)]
pub struct PySweepWriter {
    plan: Arc<Plan>,
    dir: PathBuf,
    /// The open files and the lock; `None` once finished or closed.
    prepared: Option<Prepared>,
    next: u64,
    /// Runs already there when the writer opened, and when (for summary.json's timing).
    first: u64,
    started: std::time::Instant,
}

#[pymethods]
impl PySweepWriter {
    /// Open `out` for `plan`: fresh (refusing existing results unless `force`) or, with
    /// `resume`, continuing the runs already there (`done` says how many).
    #[new]
    #[pyo3(signature = (plan, out, force = false, resume = false))]
    fn new(plan: &PySweepPlan, out: PathBuf, force: bool, resume: bool) -> PyResult<Self> {
        let prepared =
            store::prepare(&out, &plan.plan, Shard::ALL, force, resume).map_err(py_err)?;
        Ok(Self {
            plan: Arc::clone(&plan.plan),
            dir: out,
            next: prepared.done,
            first: prepared.done,
            started: std::time::Instant::now(),
            prepared: Some(prepared),
        })
    }

    /// Runs already written (the next `append` must be this run).
    #[getter]
    fn done(&self) -> u64 {
        self.next
    }

    /// Append run `i`'s two lines (from `SweepPlan.run`); runs must come in index order.
    fn append(
        &mut self,
        i: u64,
        run: &Bound<'_, PyString>,
        errors: &Bound<'_, PyString>,
    ) -> PyResult<()> {
        if i != self.next {
            return Err(PyValueError::new_err(format!(
                "append({i}): the next run to write is {}",
                self.next
            )));
        }
        let (run, errors): (String, String) = (run.extract()?, errors.extract()?);
        let prefix = format!("{i},");
        if !run.starts_with(&prefix) || !errors.starts_with(&prefix) || !run.ends_with('\n') {
            return Err(PyValueError::new_err(format!(
                "append({i}): the lines are not run {i}'s (use SweepPlan.run({i}))"
            )));
        }
        let p = self
            .prepared
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the writer is finished"))?;
        // depth_error.csv first, as the CLI's runner: resumption keeps the rows both hold.
        store::append_line(&mut p.errors, &self.dir.join(ERRORS_CSV), &errors).map_err(py_err)?;
        store::append_line(&mut p.runs, &self.dir.join(RUNS_CSV), &run).map_err(py_err)?;
        self.next += 1;
        Ok(())
    }

    /// End the sweep: every run must be written. Writes summary.json as `auvdive sweep` does
    /// (aggregate, sensitivity, and the timing of the runs this writer wrote; `threads`: the
    /// workers' threads, when known), then the manifest, and releases the lock.
    #[pyo3(signature = (threads = None))]
    fn finish(&mut self, threads: Option<usize>) -> PyResult<()> {
        if self.next != self.plan.total {
            return Err(PyValueError::new_err(format!(
                "finish: {} of {} runs written (the directory stays marked incomplete; resume \
                 it with resume=True)",
                self.next, self.plan.total
            )));
        }
        let Some(p) = self.prepared.take() else {
            return Ok(());
        };
        let wall = self.started.elapsed().as_secs_f64();
        let ran = self.next - self.first;
        let timing = Timing {
            wall_time_s: Some(wall),
            runs_timed: Some(ran),
            runs_per_second: Some(ran as f64 / wall.max(1e-9)),
            threads,
            merged_shards: None,
        };
        let (agg, sens) = summarize(&self.dir, &self.plan).map_err(py_err)?;
        write_summary(&self.dir, &self.plan, Shard::ALL, &agg, timing, &sens).map_err(py_err)?;
        p.lock.finish().map_err(py_err)?;
        Ok(())
    }

    /// Release the lock without finishing (the directory stays marked incomplete).
    fn close(&mut self) {
        self.prepared = None;
    }
}
