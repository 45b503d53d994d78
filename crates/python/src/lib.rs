//! Python bindings of auvdive: the native module `auvdive._auvdive` behind the Python package
//! `auvdive` (see `docs/python.md`). Everything here wraps `auvdive-sim` and `auvdive-core`:
//! scenarios are parsed and validated by the same code as the CLI's, runs go through the same
//! executor, recorder and metrics, so the arrays equal `timeseries.csv` and errors carry the
//! CLI's messages. Runs release the GIL.

mod controller;
mod scenario;
mod sweep;
mod sweep_plan;
mod values;
mod vehicle;

/// What every module of the bindings uses: the external types and the crate's own items.
mod prelude {
    pub(crate) use crate::controller::*;
    pub(crate) use crate::scenario::*;
    pub(crate) use crate::sweep::*;
    pub(crate) use crate::values::*;
    pub(crate) use crate::vehicle::*;
    pub(crate) use crate::{InputError, py_err};
    pub(crate) use auvdive_core::controllers::{Health, Measurement, Reference};
    pub(crate) use auvdive_core::nalgebra::Vector6;
    pub(crate) use auvdive_core::state::{Actuators, PlantState};
    pub(crate) use auvdive_core::vehicles::Plant;
    pub(crate) use auvdive_sim::controller::AnyController;
    pub(crate) use auvdive_sim::scenario::Scenario;
    pub(crate) use auvdive_sim::toml_input::TomlSource;
    pub(crate) use numpy::{PyArray1, PyArrayMethods};
    pub(crate) use pyo3::exceptions::{PyTypeError, PyValueError};
    pub(crate) use pyo3::prelude::*;
    pub(crate) use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
    pub(crate) use std::path::{Path, PathBuf};
    pub(crate) use std::sync::Arc;
}

pub(crate) use prelude::*;
use pyo3::create_exception;
use pyo3::exceptions::PyException;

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
pub(crate) fn py_err(e: auvdive_sim::Error) -> PyErr {
    match e.kind() {
        auvdive_sim::ErrorKind::Output => OutputError::new_err(e.to_string()),
        auvdive_sim::ErrorKind::Input => InputError::new_err(e.to_string()),
    }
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
