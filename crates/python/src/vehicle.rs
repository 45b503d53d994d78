//! `auvdive.Vehicle`: a plant model for a user's own loop, its trim and linearisation.

use crate::prelude::*;

/// A vehicle's plant model for a user's own simulation loop: `derivative(state, inputs)`.
#[pyclass(module = "auvdive._auvdive", name = "Vehicle", frozen)]
#[derive(Debug)]
pub(crate) struct PyVehicle {
    pub(crate) scenario: Arc<Scenario>,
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

pub(crate) fn state(v: &Bound<'_, PyAny>) -> PyResult<PlantState> {
    let (s, _) = floats::<12>(v, 12, "state [eta[6], nu[6]]")?;
    Ok(PlantState {
        eta: Vector6::from_column_slice(&s[..6]),
        nu: Vector6::from_column_slice(&s[6..]),
        actuators: Actuators::default(),
    })
}
