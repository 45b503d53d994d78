//! `auvdive.Scenario`: load a scenario (path, built-in name, text, dict), inspect it, pickle
//! it; `run_raw`, the run behind `auvdive.run`.

use crate::prelude::*;

/// Load a scenario the way the CLI does: a path when such a file exists, else a built-in name
/// (else an error that suggests the closest built-in name).
pub(crate) fn load_arg(arg: &str) -> auvdive_sim::Result<Scenario> {
    Scenario::from_arg(arg, &[])
}

pub(crate) fn from_text(name: &str, text: String) -> auvdive_sim::Result<Scenario> {
    let src = TomlSource::new(name, text);
    Scenario::from_source(&src, Path::new("."))
}

/// What pickling keeps of a scenario: its two texts (every default written out), its source
/// and its hash.
pub(crate) type ScenarioState = (String, String, String, String);

pub(crate) fn scenario_state(s: &Scenario) -> PyResult<ScenarioState> {
    let (scenario, vehicle) = s.to_texts().map_err(py_err)?;
    Ok((scenario, vehicle, s.source.clone(), s.hash().to_owned()))
}

/// The scenario of a [`ScenarioState`]; it keeps the hash of the scenario as first given.
pub(crate) fn scenario_from_state(state: ScenarioState) -> PyResult<Scenario> {
    let (scenario, vehicle, source, hash) = state;
    let vehicle = TomlSource::new(format!("{source} (its vehicle)"), vehicle);
    let mut s =
        Scenario::from_texts(&TomlSource::new(source, scenario), &vehicle).map_err(py_err)?;
    s.keep_hash(hash);
    Ok(s)
}

/// `__reduce__` of a class rebuilt by its `_from_state` static method.
pub(crate) fn reduce_with<'py, T: pyo3::PyTypeInfo>(
    py: Python<'py>,
    state: impl IntoPyObject<'py>,
) -> PyResult<Bound<'py, PyTuple>> {
    let ctor = py.get_type::<T>().getattr("_from_state")?;
    (ctor, (state,)).into_pyobject(py)
}

/// A scenario from a `Scenario`, a path (str or os.PathLike), a built-in name, TOML text or a
/// dict.
pub(crate) fn scenario_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Arc<Scenario>> {
    if let Ok(s) = obj.cast::<PyScenario>() {
        return Ok(s.get().inner.clone());
    }
    let loaded = if let Ok(d) = obj.cast::<PyDict>() {
        let text = table_text(&dict_to_table(d, "")?)?;
        py.detach(|| from_text("<dict>", text))
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s: String = s.extract()?;
        if s.contains('\n') || s.contains('=') {
            py.detach(|| from_text("<string>", s))
        } else {
            py.detach(|| load_arg(&s))
        }
    } else if obj.hasattr("__fspath__")? {
        let p: PathBuf = obj.extract()?;
        py.detach(|| Scenario::load(&p))
    } else {
        return Err(PyTypeError::new_err(format!(
            "scenario must be a path, a built-in name, TOML text, a dict or an auvdive.Scenario, \
             not {}",
            obj.get_type().name()?
        )));
    };
    let loaded = loaded.map_err(py_err)?;
    warn_notes(py, &loaded.notes)?;
    Ok(Arc::new(loaded))
}

/// A scenario's notes (deprecated keys) as `DeprecationWarning`s.
pub(crate) fn warn_notes(py: Python<'_>, notes: &[String]) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyDeprecationWarning>();
    for n in notes {
        let message = std::ffi::CString::new(n.as_str())
            .map_err(|_| PyValueError::new_err("a note holds a NUL byte"))?;
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(())
}

/// A validated scenario: parse once, run or inspect many times.
#[pyclass(module = "auvdive._auvdive", name = "Scenario", frozen)]
#[derive(Debug)]
pub(crate) struct PyScenario {
    pub(crate) inner: Arc<Scenario>,
}

#[pymethods]
impl PyScenario {
    /// `copy.copy`: the same immutable, validated object.
    fn __copy__(&self) -> Self {
        Self {
            inner: Arc::clone(&self.inner),
        }
    }

    /// `copy.deepcopy`: as `copy.copy` (it is immutable, so sharing is a deep copy).
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.__copy__()
    }

    #[new]
    fn new(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: scenario_arg(py, scenario)?,
        })
    }

    /// Rebuild from what pickling stores.
    #[staticmethod]
    fn _from_state(state: ScenarioState) -> PyResult<Self> {
        Ok(Self {
            inner: Arc::new(scenario_from_state(state)?),
        })
    }

    /// Pickles as the validated scenario's texts (every default written out), its source and
    /// its hash: the unpickled scenario runs the same, wherever its files are.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce_with::<Self>(py, scenario_state(&self.inner)?)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Where it came from (a path, `<built-in scenario NAME>`, `<string>` or `<dict>`).
    #[getter]
    fn source(&self) -> &str {
        &self.inner.source
    }

    /// SHA-256 (hex) of the scenario text and its vehicle text, as summary.json's
    /// `scenario_hash`; a pickled scenario keeps it.
    #[getter]
    fn hash(&self) -> &str {
        self.inner.hash()
    }

    /// Plant step h [s].
    #[getter]
    fn h(&self) -> f64 {
        self.inner.settings.h
    }

    /// Controller period Ts [s].
    #[getter]
    fn ts(&self) -> f64 {
        self.inner.settings.ts
    }

    /// Duration [s].
    #[getter]
    fn t_final(&self) -> f64 {
        self.inner.settings.t_final
    }

    /// Number of plant steps.
    #[getter]
    fn steps(&self) -> u64 {
        self.inner.settings.steps
    }

    /// Ts/h: the controller acts every this many plant steps.
    #[getter]
    fn control_every(&self) -> u64 {
        self.inner.settings.control_every
    }

    /// The controller's kind.
    #[getter]
    fn controller_kind(&self) -> &'static str {
        self.inner.controller.name()
    }

    /// The initial state [x, y, z, phi, theta, psi, u, v, w, p, q, r] (SI, rad).
    #[getter]
    fn initial_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let x = &self.inner.initial;
        let v: Vec<f64> = x.eta.iter().chain(x.nu.iter()).copied().collect();
        PyArray1::from_vec(py, v)
    }

    /// The reference at time t: (z_d[4] = [z_d, z_d', z_d'', z_d'''], psi_d [rad], n_d [rpm]).
    fn reference(&self, t: f64) -> ([f64; 4], f64, f64) {
        let r = self.inner.reference.sample(t);
        (r.z_d, r.psi_d, r.n_d)
    }

    /// A fresh copy of the scenario's controller.
    fn controller(&self) -> PyController {
        PyController::of_scenario(Arc::clone(&self.inner))
    }

    /// The scenario's plant (vehicle, plant form and environment).
    fn vehicle(&self) -> PyVehicle {
        PyVehicle {
            scenario: self.inner.clone(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, {} s, h = {} s, Ts = {} s, {} on {})",
            self.inner.name(),
            self.inner.settings.t_final,
            self.inner.settings.h,
            self.inner.settings.ts,
            self.inner.controller.kind(),
            self.inner.vehicle.name
        )
    }
}

/// Parse and validate a scenario; returns an `auvdive.Scenario`.
#[pyfunction]
pub(crate) fn load(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
    PyScenario::new(py, scenario)
}

// ---------------------------------------------------------------------------------------------
// Runs

/// Run a scenario. Returns a dict: `columns` (list), `data` (2-D float64 array, one row per
/// recorded step, the columns of `timeseries.csv`), `state_columns` (how many leading columns
/// are the fixed ones), `summary` (the fields of `summary.json`, as JSON text).
#[pyfunction]
pub(crate) fn run_raw<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario_arg(py, scenario)?;
    let out = py.detach(|| auvdive_sim::run::simulate(&s, &mut |_| {}));
    let summary = auvdive_sim::run::Summary::new(
        &s,
        &out.report,
        out.metrics,
        out.series.rows(),
        out.wall_time_s,
    );
    let summary = serde_json::to_string(&summary)
        .map_err(|e| PyValueError::new_err(format!("summary: {e}")))?;
    let series = out.series;
    let rows = series.rows();
    let ncols = series.columns.len();
    let out = PyDict::new(py);
    out.set_item("columns", &series.columns)?;
    out.set_item("state_columns", auvdive_sim::recorder::STATE_COLUMNS.len())?;
    let data = PyArray1::from_vec(py, series.data).reshape([rows, ncols])?;
    out.set_item("data", data)?;
    out.set_item("summary", summary)?;
    Ok(out)
}
