//! Python bindings of auvdive: the native module `auvdive._auvdive` behind the Python package
//! `auvdive` (see `docs/python.md`). Everything here wraps `auvdive-sim` and `auvdive-core`:
//! scenarios are parsed and validated by the same code as the CLI's, runs go through the same
//! executor, recorder and metrics, so the arrays equal `timeseries.csv` and errors carry the
//! CLI's messages. Runs release the GIL.

mod sweep_plan;

use auvdive_core::controllers::{Health, Measurement, Reference};
use auvdive_core::nalgebra::Vector6;
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::Plant;
use auvdive_sim::controller::AnyController;
use auvdive_sim::scenario::Scenario;
use auvdive_sim::toml_input::TomlSource;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::Arc;

// Created in module `auvdive` (where users meet them), so they print as
// `auvdive.InputError`, not `_auvdive.InputError`.
create_exception!(
    auvdive,
    AuvdiveError,
    PyException,
    "Base class of auvdive's errors."
);
create_exception!(
    auvdive,
    InputError,
    AuvdiveError,
    "Bad input (the CLI's exit code 2): the message names the file, line:column, key and value."
);
create_exception!(
    auvdive,
    OutputError,
    AuvdiveError,
    "A file could not be read or written (the CLI's exit code 4). `auvdive.IOError` is an alias \
     kept for one release: it shadowed the builtin."
);

/// An `auvdive_sim::Error` as the Python exception of its exit code, with the CLI's message.
fn py_err(e: auvdive_sim::Error) -> PyErr {
    match e.kind() {
        auvdive_sim::ErrorKind::Output => OutputError::new_err(e.to_string()),
        auvdive_sim::ErrorKind::Input => InputError::new_err(e.to_string()),
    }
}

// ---------------------------------------------------------------------------------------------
// Python values -> TOML

/// Deepest nesting of dicts and lists a Python value may have: far more than any scenario
/// (which nests 4 deep), and the bound that turns a list or dict that contains itself into an
/// error instead of a stack overflow.
const MAX_NESTING: usize = 64;

/// A Python value at nesting `depth` as TOML (`key` names it in errors). `None` is "absent"
/// (only valid in a dict).
fn to_toml_at(v: &Bound<'_, PyAny>, key: &str, depth: usize) -> PyResult<Option<toml::Value>> {
    if depth > MAX_NESTING {
        return Err(InputError::new_err(format!(
            "{key}: nested deeper than {MAX_NESTING} levels (a list or dict that contains itself?)"
        )));
    }
    if v.is_none() {
        return Ok(None);
    }
    let value = if v.is_instance_of::<PyBool>() {
        toml::Value::Boolean(v.extract()?)
    } else if v.is_instance_of::<PyInt>() {
        toml::Value::Integer(v.extract().map_err(|_| {
            PyValueError::new_err(format!("{key}: integer out of the 64-bit range"))
        })?)
    } else if v.is_instance_of::<PyFloat>() {
        toml::Value::Float(v.extract()?)
    } else if v.is_instance_of::<PyString>() {
        toml::Value::String(v.extract()?)
    } else if let Ok(d) = v.cast::<PyDict>() {
        toml::Value::Table(dict_to_table_at(d, key, depth + 1)?)
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            let k = format!("{key}.{i}");
            match to_toml_at(&item?, &k, depth + 1)? {
                Some(x) => out.push(x),
                None => return Err(PyValueError::new_err(format!("{k}: None in a list"))),
            }
        }
        toml::Value::Array(out)
    } else if v.hasattr("tolist")? {
        // NumPy arrays and scalars.
        return to_toml_at(&v.call_method0("tolist")?, key, depth + 1);
    } else {
        return Err(PyTypeError::new_err(format!(
            "{key}: cannot be written as TOML (a {} value)",
            v.get_type().name()?
        )));
    };
    Ok(Some(value))
}

fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    dict_to_table_at(d, prefix, 0)
}

/// [`dict_to_table`] at nesting `depth` (see [`MAX_NESTING`]).
fn dict_to_table_at(d: &Bound<'_, PyDict>, prefix: &str, depth: usize) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let name: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{prefix}: keys must be strings")))?;
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        if let Some(x) = to_toml_at(&v, &key, depth)? {
            t.insert(name, x);
        }
    }
    Ok(t)
}

fn table_text(t: &toml::Table) -> PyResult<String> {
    toml::to_string(t).map_err(|e| PyValueError::new_err(format!("cannot write TOML: {e}")))
}

/// `dict` as TOML text.
#[pyfunction]
fn dict_to_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    table_text(&dict_to_table(d, "")?)
}

// ---------------------------------------------------------------------------------------------
// Scenarios

/// Load a scenario the way the CLI does: a path when such a file exists, else a built-in name
/// (else an error that suggests the closest built-in name).
fn load_arg(arg: &str) -> auvdive_sim::Result<Scenario> {
    Scenario::from_arg(arg, &[])
}

fn from_text(name: &str, text: String) -> auvdive_sim::Result<Scenario> {
    let src = TomlSource::new(name, text);
    Scenario::from_source(&src, Path::new("."))
}

/// What pickling keeps of a scenario: its two texts (every default written out), its source
/// and its hash.
type ScenarioState = (String, String, String, String);

fn scenario_state(s: &Scenario) -> PyResult<ScenarioState> {
    let (scenario, vehicle) = s.to_texts().map_err(py_err)?;
    Ok((scenario, vehicle, s.source.clone(), s.hash.clone()))
}

/// The scenario of a [`ScenarioState`]; it keeps the hash of the scenario as first given.
fn scenario_from_state(state: ScenarioState) -> PyResult<Scenario> {
    let (scenario, vehicle, source, hash) = state;
    let vehicle = TomlSource::new(format!("{source} (its vehicle)"), vehicle);
    let mut s =
        Scenario::from_texts(&TomlSource::new(source, scenario), &vehicle).map_err(py_err)?;
    s.hash = hash;
    Ok(s)
}

/// `__reduce__` of a class rebuilt by its `_from_state` static method.
fn reduce_with<'py, T: pyo3::PyTypeInfo>(
    py: Python<'py>,
    state: impl IntoPyObject<'py>,
) -> PyResult<Bound<'py, PyTuple>> {
    let ctor = py.get_type::<T>().getattr("_from_state")?;
    (ctor, (state,)).into_pyobject(py)
}

/// A scenario from a `Scenario`, a path (str or os.PathLike), a built-in name, TOML text or a
/// dict.
fn scenario_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Arc<Scenario>> {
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
    loaded.map(Arc::new).map_err(py_err)
}

/// A validated scenario: parse once, run or inspect many times.
#[pyclass(module = "auvdive._auvdive", name = "Scenario", frozen)]
#[derive(Debug)]
struct PyScenario {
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
        &self.inner.hash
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
fn load(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
    PyScenario::new(py, scenario)
}

// ---------------------------------------------------------------------------------------------
// Runs

/// Run a scenario. Returns a dict: `columns` (list), `data` (2-D float64 array, one row per
/// recorded step, the columns of `timeseries.csv`), `state_columns` (how many leading columns
/// are the fixed ones), `summary` (the fields of `summary.json`, as JSON text).
#[pyfunction]
fn run_raw<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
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

// ---------------------------------------------------------------------------------------------
// Controller

/// Up to `N` floats (at least `min`) from a list, tuple, float64 array or other sequence;
/// returns them and their count. Lists, tuples and float64 arrays take a fast path that
/// creates no Python exception on the way (failed `extract`s do, and cost microseconds).
fn floats<const N: usize>(
    v: &Bound<'_, PyAny>,
    min: usize,
    what: &str,
) -> PyResult<([f64; N], usize)> {
    let mut out = [0.0; N];
    let wrong = |n: usize| {
        let want = if min == N {
            format!("{N}")
        } else {
            format!("{min} to {N}")
        };
        PyValueError::new_err(format!("{what} must have {want} entries, not {n}"))
    };
    let n = if let Ok(l) = v.cast::<PyList>() {
        let n = l.len();
        if n < min || n > N {
            return Err(wrong(n));
        }
        for (i, o) in out.iter_mut().enumerate().take(n) {
            *o = l.get_item(i)?.extract()?;
        }
        n
    } else if let Ok(t) = v.cast::<PyTuple>() {
        let n = t.len();
        if n < min || n > N {
            return Err(wrong(n));
        }
        for (i, o) in out.iter_mut().enumerate().take(n) {
            *o = t.get_item(i)?.extract()?;
        }
        n
    } else if let Ok(a) = v.cast::<PyArray1<f64>>() {
        let ro = a.readonly();
        let view = ro.as_array();
        let n = view.len();
        if n < min || n > N {
            return Err(wrong(n));
        }
        for (o, x) in out.iter_mut().zip(view.iter()) {
            *o = *x;
        }
        n
    } else {
        let l: Vec<f64> = v.extract().map_err(|_| {
            PyTypeError::new_err(format!("{what} must be a sequence of {N} floats"))
        })?;
        if l.len() < min || l.len() > N {
            return Err(wrong(l.len()));
        }
        out[..l.len()].copy_from_slice(&l);
        l.len()
    };
    Ok((out, n))
}

/// Six floats from a NumPy array or any sequence.
fn vec6(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vector6<f64>> {
    Ok(Vector6::from(floats::<6>(v, 6, what)?.0))
}

fn measurement(m: &Bound<'_, PyAny>) -> PyResult<Measurement> {
    let (t, eta, nu) = if let Ok(d) = m.cast::<PyDict>() {
        let get = |k: &str| {
            d.get_item(k)?.ok_or_else(|| {
                PyValueError::new_err(format!("measurement dict needs key {k:?} (t, eta, nu)"))
            })
        };
        (get("t")?, get("eta")?, get("nu")?)
    } else if let Ok(t) = m.cast::<PyTuple>()
        && t.len() == 3
    {
        (t.get_item(0)?, t.get_item(1)?, t.get_item(2)?)
    } else if let Ok(l) = m.cast::<PyList>()
        && l.len() == 3
    {
        (l.get_item(0)?, l.get_item(1)?, l.get_item(2)?)
    } else {
        return Err(PyTypeError::new_err(
            "measurement must be (t, eta[6], nu[6]) or a dict with t, eta, nu",
        ));
    };
    Ok(Measurement::still_water(
        t.extract()?,
        vec6(&eta, "measurement eta")?,
        vec6(&nu, "measurement nu")?,
    ))
}

fn z_d(v: &Bound<'_, PyAny>) -> PyResult<[f64; 4]> {
    if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() {
        return Ok([v.extract()?, 0.0, 0.0, 0.0]);
    }
    Ok(floats::<4>(v, 1, "reference z_d")?.0)
}

fn reference(r: &Bound<'_, PyAny>) -> PyResult<Reference> {
    let (zd, psi, n) = if let Ok(d) = r.cast::<PyDict>() {
        let zd = d.get_item("z_d")?.ok_or_else(|| {
            PyValueError::new_err("reference dict needs key \"z_d\" (and optionally psi_d, n_d)")
        })?;
        (zd, d.get_item("psi_d")?, d.get_item("n_d")?)
    } else if let Ok(t) = r.cast::<PyTuple>()
        && t.len() == 3
    {
        (t.get_item(0)?, Some(t.get_item(1)?), Some(t.get_item(2)?))
    } else if let Ok(l) = r.cast::<PyList>()
        && l.len() == 3
    {
        (l.get_item(0)?, Some(l.get_item(1)?), Some(l.get_item(2)?))
    } else {
        return Err(PyTypeError::new_err(
            "reference must be (z_d[4], psi_d, n_d) or a dict with z_d, psi_d, n_d",
        ));
    };
    let f = |v: Option<Bound<'_, PyAny>>| -> PyResult<f64> {
        v.map_or(Ok(0.0), |v| if v.is_none() { Ok(0.0) } else { v.extract() })
    };
    Ok(Reference {
        z_d: z_d(&zd)?,
        psi_d: f(psi)?,
        r_d: [0.0; 2],
        n_d: f(n)?,
    })
}

/// The health's variant name in kebab case ("ok", "held-bad-input", ...), from its `Debug`
/// spelling so that new variants need no change here.
fn health_name(h: Health) -> String {
    let mut out = String::new();
    for (i, c) in format!("{h:?}").chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 {
            out.push('-');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}

/// A scenario text around a `[controller]` and `[vehicle]` table, so both are parsed and
/// validated by the scenario code (and errors read like the CLI's).
fn wrap_sections(
    name: &str,
    controller: Option<toml::Table>,
    vehicle: Option<toml::Table>,
    environment: Option<toml::Table>,
) -> PyResult<String> {
    let mut doc = toml::Table::new();
    doc.insert("name".into(), toml::Value::String(name.into()));
    let controller = controller.unwrap_or_else(|| {
        let mut t = toml::Table::new();
        t.insert("kind".into(), toml::Value::String("open-loop".into()));
        let mut seg = toml::Table::new();
        seg.insert("t".into(), toml::Value::Float(0.0));
        t.insert(
            "schedule".into(),
            toml::Value::Array(vec![toml::Value::Table(seg)]),
        );
        t
    });
    doc.insert("controller".into(), toml::Value::Table(controller));
    let vehicle = vehicle.unwrap_or_else(|| {
        let mut t = toml::Table::new();
        t.insert("builtin".into(), toml::Value::String("remus100".into()));
        t
    });
    doc.insert("vehicle".into(), toml::Value::Table(vehicle));
    if let Some(e) = environment {
        doc.insert("environment".into(), toml::Value::Table(e));
    }
    let text = table_text(&doc)?;
    Ok(format!(
        "{text}\n[reference]\ndepth = {{ kind = \"constant\", z = 0.0 }}\n\n[timing]\nt_final = 1.0\nh = 0.01\n"
    ))
}

/// One of auvdive's controllers, stepped from Python: `step(measurement, reference, dt)`
/// returns the command (delta_s [rad], delta_r [rad], n [rpm]).
#[pyclass(module = "auvdive._auvdive", name = "Controller")]
#[derive(Debug, Clone)]
struct PyController {
    /// The scenario whose controller this is (what pickling stores).
    scenario: Arc<Scenario>,
    template: AnyController,
    c: AnyController,
    diagnostics: Vec<f64>,
    health: Health,
    /// Stepped since construction or the last reset (its state is then not picklable).
    stepped: bool,
}

impl PyController {
    fn of_scenario(scenario: Arc<Scenario>) -> Self {
        let c = scenario.controller.clone();
        let n = c.diagnostic_names().len();
        Self {
            scenario,
            template: c.clone(),
            c,
            diagnostics: vec![0.0; n],
            health: Health::Ok,
            stepped: false,
        }
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (kind, gains = None, **options))]
    fn new(
        kind: &str,
        gains: Option<&Bound<'_, PyDict>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut t = match options {
            Some(o) => dict_to_table(o, "controller")?,
            None => toml::Table::new(),
        };
        t.insert("kind".into(), toml::Value::String(kind.into()));
        if let Some(g) = gains {
            t.insert(
                "gains".into(),
                toml::Value::Table(dict_to_table(g, "controller.gains")?),
            );
        }
        let text = wrap_sections("python-controller", Some(t), None, None)?;
        let s = from_text("<auvdive.Controller>", text).map_err(py_err)?;
        Ok(Self::of_scenario(Arc::new(s)))
    }

    /// Rebuild from what pickling stores.
    #[staticmethod]
    fn _from_state(state: ScenarioState) -> PyResult<Self> {
        Ok(Self::of_scenario(Arc::new(scenario_from_state(state)?)))
    }

    /// Pickles as its configuration (kind, gains, options), before it has stepped or after
    /// `reset()`. A controller that has stepped holds adaptive state (weights, estimates,
    /// filters) that is not serialisable: pickling it raises instead of silently resetting it;
    /// `copy.deepcopy` keeps that state in-process.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        if self.stepped {
            return Err(PyTypeError::new_err(
                "a Controller that has stepped cannot be pickled: its adaptive state (weights, \
                 estimates, filters) is not serialisable; pickle it before stepping or after \
                 reset(), or copy.deepcopy it in-process",
            ));
        }
        reduce_with::<Self>(py, scenario_state(&self.scenario)?)
    }

    /// One control period of `dt` [s]. `measurement`: (t, eta[6], nu[6]) or a dict with those
    /// keys; `reference`: (z_d[4], psi_d, n_d) or a dict (z_d may be a float or 1-4 floats;
    /// missing derivatives are 0). Returns (delta_s [rad], delta_r [rad], n [rpm]). Never
    /// raises on non-finite numbers: the last safe command is held and `health` says so.
    fn step(
        &mut self,
        measurement: &Bound<'_, PyAny>,
        reference: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<(f64, f64, f64)> {
        let m = self::measurement(measurement)?;
        let r = self::reference(reference)?;
        let (cmd, health) = self.c.step(&m, &r, dt, &mut self.diagnostics);
        self.health = health;
        self.stepped = true;
        Ok((cmd.delta_s, cmd.delta_r, cmd.n))
    }

    /// Back to the state right after construction.
    fn reset(&mut self) {
        self.c = self.template.clone();
        self.diagnostics.iter_mut().for_each(|d| *d = 0.0);
        self.health = Health::Ok;
        self.stepped = false;
    }

    /// The controller's kind.
    #[getter]
    fn kind(&self) -> &'static str {
        self.c.name()
    }

    /// Health of the last step: "ok", "held-bad-input", "held-bad-dt", "held-bad-output", ...
    #[getter]
    fn health(&self) -> String {
        health_name(self.health)
    }

    /// `copy.copy`: a controller in the same state (weights, estimates, filters, last
    /// command) that steps on independently.
    fn __copy__(&self) -> Self {
        self.clone()
    }

    /// `copy.deepcopy`: as `copy.copy` (a controller holds no Python objects).
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Health of the last step as the `health` column codes it (0 ok, 1, 2, 3, 4).
    #[getter]
    fn health_code(&self) -> u8 {
        // The codes are small integers; the column holds them as floats only because the
        // time series is one float array.
        self.health.code() as u8
    }

    /// Names of the diagnostics (the timeseries columns after `health`).
    #[getter]
    fn diagnostic_names(&self) -> Vec<&'static str> {
        self.c.diagnostic_names().to_vec()
    }

    /// Diagnostics of the last step, by name.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, v) in self.c.diagnostic_names().iter().zip(&self.diagnostics) {
            d.set_item(*n, *v)?;
        }
        Ok(d)
    }

    /// Diagnostics of the last step as a float64 array (order of `diagnostic_names`).
    #[getter]
    fn diagnostics_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.diagnostics)
    }

    fn __repr__(&self) -> String {
        format!("Controller({:?})", self.c.name())
    }
}

// ---------------------------------------------------------------------------------------------
// Vehicle

/// A vehicle's plant model for a user's own simulation loop: `derivative(state, inputs)`.
#[pyclass(module = "auvdive._auvdive", name = "Vehicle", frozen)]
#[derive(Debug)]
struct PyVehicle {
    scenario: Arc<Scenario>,
}

#[pymethods]
impl PyVehicle {
    /// `copy.copy`: the same immutable, validated object.
    fn __copy__(&self) -> Self {
        Self {
            scenario: Arc::clone(&self.scenario),
        }
    }

    /// `copy.deepcopy`: as `copy.copy` (it is immutable, so sharing is a deep copy).
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.__copy__()
    }

    #[new]
    #[pyo3(signature = (vehicle = "remus100", plant = "six-dof", environment = None, **options))]
    fn new(
        vehicle: &str,
        plant: &str,
        environment: Option<&Bound<'_, PyDict>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut t = match options {
            Some(o) => dict_to_table(o, "vehicle")?,
            None => toml::Table::new(),
        };
        let as_file = Path::new(vehicle).is_file();
        let key = if as_file { "file" } else { "builtin" };
        let value = if as_file {
            // Absolute, since the wrapped scenario resolves files against ".".
            std::path::absolute(vehicle)
                .map(|p| p.display().to_string())
                .unwrap_or_else(|_| vehicle.to_owned())
        } else {
            vehicle.to_owned()
        };
        t.insert(key.into(), toml::Value::String(value));
        t.insert("plant".into(), toml::Value::String(plant.into()));
        let env = environment
            .map(|e| dict_to_table(e, "environment"))
            .transpose()?;
        let text = wrap_sections("python-vehicle", None, Some(t), env)?;
        let s = from_text("<auvdive.Vehicle>", text).map_err(py_err)?;
        Ok(Self {
            scenario: Arc::new(s),
        })
    }

    /// Rebuild from what pickling stores.
    #[staticmethod]
    fn _from_state(state: ScenarioState) -> PyResult<Self> {
        Ok(Self {
            scenario: Arc::new(scenario_from_state(state)?),
        })
    }

    /// Pickles as its vehicle and options, written out in full.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce_with::<Self>(py, scenario_state(&self.scenario)?)
    }

    /// The vehicle's name.
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.vehicle.name
    }

    /// d/dt of state = [x, y, z, phi, theta, psi, u, v, w, p, q, r] (SI, rad) with the
    /// actuators at `inputs` = (delta_s [rad], delta_r [rad], n [rpm]) (their actual
    /// positions: rate limits and lags are the caller's), at time `t` [s]. Returns 12 floats
    /// [eta_dot, nu_dot].
    #[pyo3(signature = (state, inputs, t = 0.0))]
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        inputs: &Bound<'py, PyAny>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self::state(state)?;
        let (ds, dr, n): (f64, f64, f64) = inputs.extract().map_err(|_| {
            PyTypeError::new_err("inputs must be (delta_s [rad], delta_r [rad], n [rpm])")
        })?;
        let x = PlantState {
            actuators: Actuators {
                delta_s: ds,
                delta_r: dr,
                n,
            },
            ..x
        };
        let d = self
            .scenario
            .plant
            .derivative(t, &x, &self.scenario.environment);
        let v: Vec<f64> = d.eta_dot.iter().chain(d.nu_dot.iter()).copied().collect();
        Ok(PyArray1::from_vec(py, v))
    }

    /// Propeller thrust [N] at `state` with the actuators at `inputs`.
    fn thrust(&self, state: &Bound<'_, PyAny>, inputs: &Bound<'_, PyAny>) -> PyResult<f64> {
        let x = self::state(state)?;
        let (ds, dr, n): (f64, f64, f64) = inputs.extract()?;
        let x = PlantState {
            actuators: Actuators {
                delta_s: ds,
                delta_r: dr,
                n,
            },
            ..x
        };
        Ok(self.scenario.plant.thrust(&x))
    }

    /// Steady flight of the vehicle on its 6-DOF model (vertical plane), as `auvdive trim`:
    /// speed through water `speed` [m/s] (default the wrapped scenario's initial u), dive rate
    /// `dive_rate` (alias `depth_rate`) [m/s, positive down] (default 0) and buoyancy error
    /// `buoyancy_error` = B − W [N] (default the vehicle's). Returns a dict of the trim (theta
    /// [rad], w [m/s], delta_s [rad], n [rpm], thrust [N], residual, ...); raises InputError
    /// when no trim exists (e.g. beyond the fin limit), saying why.
    #[pyo3(signature = (speed = None, dive_rate = None, buoyancy_error = None, depth_rate = None))]
    fn trim<'py>(
        &self,
        py: Python<'py>,
        speed: Option<f64>,
        dive_rate: Option<f64>,
        buoyancy_error: Option<f64>,
        depth_rate: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let t = self.solve_trim(speed, dive_rate.or(depth_rate), buoyancy_error)?;
        let json = serde_json::to_string(&t).map_err(|e| PyValueError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The linearisation at a trim, as `auvdive linearize`: `trim` is a dict from
    /// [`Vehicle.trim`] (its speed, dive rate and buoyancy are used), or give `speed`,
    /// `dive_rate` and `buoyancy_error` as there. All 12 states and inputs (delta_s, delta_r,
    /// n), or with `longitudinal=True` the pitch/heave/depth model [w, q, z, theta] with input
    /// delta_s. Returns an `auvdive.LinearModel` (A, B, C = I, D = 0, names, eigenvalues;
    /// `.to_control()` makes a python-control StateSpace).
    #[pyo3(signature = (trim = None, longitudinal = false, speed = None, dive_rate = None, buoyancy_error = None))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        trim: Option<&Bound<'py, PyDict>>,
        longitudinal: bool,
        speed: Option<f64>,
        dive_rate: Option<f64>,
        buoyancy_error: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let from_trim = |key: &str| -> PyResult<Option<f64>> {
            match trim {
                Some(d) => d.get_item(key)?.map(|v| v.extract()).transpose(),
                None => Ok(None),
            }
        };
        let buoyancy = match trim {
            // The trim's total buoyancy error: the vehicle's own plus the delta it solved for.
            Some(_) => from_trim("buoyancy_delta")?
                .map(|d| d + self.scenario.file.vehicle.buoyancy_error_n),
            None => buoyancy_error,
        };
        let t = self.solve_trim(
            from_trim("speed")?.or(speed),
            from_trim("dive_rate")?.or(dive_rate),
            buoyancy,
        )?;
        let vehicle = self.scenario.plant.vehicle();
        let full = auvdive_sim::analysis::linearize::full(vehicle, &t);
        let model = if longitudinal {
            full.longitudinal()
        } else {
            full
        };
        // As `auvdive linearize` writes it to linearization.json, with the trim beside it.
        let report = auvdive_sim::analysis::linearize::ModelReport::from(&model);
        let raw = serde_json::json!({ "model": report, "trim": t });
        let raw = py
            .import("json")?
            .call_method1("loads", (raw.to_string(),))?;
        py.import("auvdive")?.getattr("LinearModel")?.call1((raw,))
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?})", self.scenario.vehicle.name)
    }
}

impl PyVehicle {
    fn solve_trim(
        &self,
        speed: Option<f64>,
        dive_rate: Option<f64>,
        buoyancy_error: Option<f64>,
    ) -> PyResult<auvdive_sim::analysis::trim::Trim> {
        let request = auvdive_sim::analysis::trim::TrimRequest {
            speed,
            dive_rate,
            buoyancy_error,
        };
        self.scenario
            .trim(&request)
            .map_err(|e| InputError::new_err(e.describe()))
    }
}

fn state(v: &Bound<'_, PyAny>) -> PyResult<PlantState> {
    let (s, _) = floats::<12>(v, 12, "state [eta[6], nu[6]]")?;
    Ok(PlantState {
        eta: Vector6::from_column_slice(&s[..6]),
        nu: Vector6::from_column_slice(&s[6..]),
        actuators: Actuators::default(),
    })
}

// ---------------------------------------------------------------------------------------------
// Sweeps

/// A directory under the system's temporary directory for a sweep's files.
fn temp_sweep_dir() -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    std::env::temp_dir().join(format!("auvdive-sweep-{}-{nanos}", std::process::id()))
}

/// A sweep's source (path, os.PathLike, TOML text or dict) and the directory its relative paths
/// resolve against (absolute, so a plan sent to another process resolves them the same).
fn sweep_source(obj: &Bound<'_, PyAny>) -> PyResult<(TomlSource, PathBuf)> {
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

fn sweep_plan(obj: &Bound<'_, PyAny>) -> PyResult<auvdive_sim::sweep::Plan> {
    let (src, dir) = sweep_source(obj)?;
    auvdive_sim::sweep::Plan::from_source(src, &dir).map_err(py_err)
}

/// Run a sweep file with the CLI's runner (rayon workers, without the GIL) into `out` (or a
/// temporary directory, removed afterwards). Returns a dict: `runs_csv` (the text of
/// runs.csv), `aggregate` (JSON text of the summary the CLI writes), `ran`, `wall_time_s`,
/// `threads`, `dir` (None when temporary).
#[pyfunction]
#[pyo3(signature = (sweep, threads = None, out = None, force = false, keep = "none"))]
fn sweep_raw<'py>(
    py: Python<'py>,
    sweep: &Bound<'py, PyAny>,
    threads: Option<usize>,
    out: Option<PathBuf>,
    force: bool,
    keep: &str,
) -> PyResult<Bound<'py, PyDict>> {
    use auvdive_sim::sweep::aggregate::aggregate;
    use auvdive_sim::sweep::runner::run_sweep;
    use auvdive_sim::sweep::store::{self, RUNS_CSV, Shard};
    use auvdive_sim::sweep::{Keep, RunConfig};
    let plan = sweep_plan(sweep)?;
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
    let temporary = out.is_none();
    if temporary && keep != Keep::None {
        return Err(PyValueError::new_err(
            "keep = \"failed\" or \"all\" needs out = DIR (time series are kept there)",
        ));
    }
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
        let agg = aggregate(&dir, &plan)?;
        let sens =
            auvdive_sim::sweep::sensitivity::sensitivity(&dir, &plan, agg.outcomes.completed)?;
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
    // The aggregate's fields at the top level, as in the CLI's summary.json.
    if let (Some(m), Ok(serde_json::Value::Object(a))) =
        (summary.as_object_mut(), serde_json::to_value(&agg))
    {
        m.extend(a);
        // As the CLI's summary.json: the sensitivity last.
        if let Ok(v) = serde_json::to_value(&sens) {
            m.insert("sensitivity".into(), v);
        }
    }
    let d = PyDict::new(py);
    d.set_item("runs_csv", runs)?;
    d.set_item("summary", summary.to_string())?;
    d.set_item("ran", stats.ran)?;
    d.set_item("wall_time_s", stats.wall_time_s)?;
    d.set_item("threads", threads)?;
    d.set_item("dir", out)?;
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// Lists

/// Built-in scenarios, vehicles and controllers: {"scenarios": [...], ...}.
#[pyfunction]
fn builtins<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let names = |l: &[(&'static str, &'static str)]| l.iter().map(|x| x.0).collect::<Vec<_>>();
    d.set_item("scenarios", names(auvdive_sim::scenario::BUILTIN_SCENARIOS))?;
    d.set_item("vehicles", names(auvdive_sim::vehicle::BUILTIN_VEHICLES))?;
    let kinds = auvdive_sim::controller::ControllerKind::ALL;
    d.set_item(
        "controllers",
        kinds.iter().map(|k| k.name()).collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// The native module.
#[pymodule]
fn _auvdive(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("AuvdiveError", py.get_type::<AuvdiveError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("IOError", py.get_type::<OutputError>())?;
    m.add_class::<PyScenario>()?;
    m.add_class::<PyController>()?;
    m.add_class::<PyVehicle>()?;
    m.add_class::<sweep_plan::PySweepPlan>()?;
    m.add_class::<sweep_plan::PySweepWriter>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(run_raw, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_raw, m)?)?;
    m.add_function(wrap_pyfunction!(dict_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(builtins, m)?)?;
    Ok(())
}
