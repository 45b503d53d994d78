//! `auvdive.Controller`: one of auvdive's controllers stepped from Python.

use crate::prelude::*;

/// Up to `N` floats (at least `min`) from a list, tuple, float64 array or other sequence;
/// returns them and their count. Lists, tuples and float64 arrays take a fast path that
/// creates no Python exception on the way (failed `extract`s do, and cost microseconds).
pub(crate) fn floats<const N: usize>(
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
pub(crate) fn vec6(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vector6<f64>> {
    Ok(Vector6::from(floats::<6>(v, 6, what)?.0))
}

pub(crate) fn measurement(m: &Bound<'_, PyAny>) -> PyResult<Measurement> {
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

pub(crate) fn z_d(v: &Bound<'_, PyAny>) -> PyResult<[f64; 4]> {
    if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() {
        return Ok([v.extract()?, 0.0, 0.0, 0.0]);
    }
    Ok(floats::<4>(v, 1, "reference z_d")?.0)
}

pub(crate) fn reference(r: &Bound<'_, PyAny>) -> PyResult<Reference> {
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
pub(crate) fn health_name(h: Health) -> String {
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
pub(crate) fn wrap_sections(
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
pub(crate) struct PyController {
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
    pub(crate) fn of_scenario(scenario: Arc<Scenario>) -> Self {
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
        py: Python<'_>,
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
        crate::scenario::warn_notes(py, &s.notes)?;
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
