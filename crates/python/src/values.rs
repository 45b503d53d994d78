//! Python values as TOML: dicts, lists and scalars, checked for depth and type.

use crate::prelude::*;

/// Deepest nesting of dicts and lists a Python value may have: far more than any scenario
/// (which nests 4 deep), and the bound that turns a list or dict that contains itself into an
/// error instead of a stack overflow.
pub(crate) const MAX_NESTING: usize = 64;

/// A Python value at nesting `depth` as TOML (`key` names it in errors). `None` is "absent"
/// (only valid in a dict).
pub(crate) fn to_toml_at(
    v: &Bound<'_, PyAny>,
    key: &str,
    depth: usize,
) -> PyResult<Option<toml::Value>> {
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

pub(crate) fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    dict_to_table_at(d, prefix, 0)
}

/// [`dict_to_table`] at nesting `depth` (see [`MAX_NESTING`]).
pub(crate) fn dict_to_table_at(
    d: &Bound<'_, PyDict>,
    prefix: &str,
    depth: usize,
) -> PyResult<toml::Table> {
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

pub(crate) fn table_text(t: &toml::Table) -> PyResult<String> {
    toml::to_string(t).map_err(|e| PyValueError::new_err(format!("cannot write TOML: {e}")))
}

/// `dict` as TOML text.
#[pyfunction]
pub(crate) fn dict_to_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    table_text(&dict_to_table(d, "")?)
}
