//! Conversions between Python and Rust shared by the bindings: numbers and sequences in,
//! numpy arrays and dicts out, Python dicts to and from TOML values (`Model.from_dict`,
//! `Model.to_dict`), the names of the analysis options, and the compute runner that releases
//! the GIL and times the Rust call.

use crate::error::{Failure, argument};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use rotordyn::{EigenSolver, SupportPolicy};
use std::borrow::Borrow;
use std::time::Instant;

/// The finite or not floats of any iterable of numbers (a list, a tuple, a numpy array).
pub(crate) fn floats(values: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    values.try_iter()?.map(|v| v?.extract::<f64>()).collect()
}

/// A numpy array of `values` (float64, complex128, bool), copied into numpy's memory (for
/// small arrays cheaper than handing over the Vec).
pub(crate) fn array<'py, T: numpy::Element>(
    py: Python<'py>,
    values: &[T],
) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_slice(py, values)
}

/// A numpy array of the values of an iterator.
pub(crate) fn array_of<'py, T: numpy::Element>(
    py: Python<'py>,
    values: impl IntoIterator<Item = T>,
) -> Bound<'py, PyArray1<T>> {
    array(py, &values.into_iter().collect::<Vec<_>>())
}

/// An int64 array of indices.
pub(crate) fn index_array<'py>(
    py: Python<'py>,
    values: impl IntoIterator<Item = impl Borrow<usize>>,
) -> Bound<'py, PyArray1<i64>> {
    // Indices of a model are far below 2^63.
    array_of(py, values.into_iter().map(|v| *v.borrow() as i64))
}

/// A 2-D array of `rows` (each of `columns` elements) in row-major order.
pub(crate) fn matrix<'py, T: numpy::Element>(
    py: Python<'py>,
    columns: usize,
    rows: impl IntoIterator<Item = impl IntoIterator<Item = T>>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let data: Vec<T> = rows.into_iter().flatten().collect();
    let n_rows = data.len().checked_div(columns).unwrap_or(0);
    array(py, &data).reshape([n_rows, columns])
}

/// NaN for `None`: the optional numbers of an array.
pub(crate) fn or_nan(value: Option<f64>) -> f64 {
    value.unwrap_or(f64::NAN)
}

/// A dict from `(key, value)` pairs.
pub(crate) fn dict<'py>(
    py: Python<'py>,
    items: impl IntoIterator<Item = (&'static str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, value) in items {
        d.set_item(key, value)?;
    }
    Ok(d)
}

/// `value` as a Python object (for [`dict`]'s items).
pub(crate) fn obj<'py, T>(py: Python<'py>, value: T) -> PyResult<Bound<'py, PyAny>>
where
    T: IntoPyObject<'py>,
{
    value.into_bound_py_any(py)
}

/// The support policy named as on the command line: `"exact"`, `"running-speed"`,
/// `"mode-frequency"`.
pub(crate) fn policy(name: &str) -> PyResult<SupportPolicy> {
    match name {
        "exact" => Ok(SupportPolicy::Exact),
        "running-speed" => Ok(SupportPolicy::RunningSpeed),
        "mode-frequency" => Ok(SupportPolicy::ModeFrequency),
        _ => Err(choice(
            "policy",
            name,
            &["exact", "running-speed", "mode-frequency"],
        )),
    }
}

/// The eigensolver named as on the command line: `"auto"`, `"dense"`, `"shift-invert"`.
pub(crate) fn solver(name: &str) -> PyResult<EigenSolver> {
    match name {
        "auto" => Ok(EigenSolver::Auto),
        "dense" => Ok(EigenSolver::Dense),
        "shift-invert" => Ok(EigenSolver::ShiftInvert),
        _ => Err(choice("solver", name, &["auto", "dense", "shift-invert"])),
    }
}

/// An unknown name `given` for the option `what`, with the `choices`.
pub(crate) fn choice(what: &str, given: &str, choices: &[&str]) -> PyErr {
    argument(format!(
        "{what}: unknown value {given:?} (expected one of {})",
        choices
            .iter()
            .map(|c| format!("{c:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// The result of a Rust computation and its wall-clock time.
pub(crate) struct Timed<T> {
    /// The result.
    pub(crate) value: T,
    /// Wall-clock time of the computation in Rust \[s\].
    pub(crate) seconds: f64,
}

/// Runs `f` with the GIL released (other Python threads run meanwhile) and times it with
/// [`Instant`]; an error of the crate becomes a `RotordynError`.
pub(crate) fn compute<T, F>(py: Python<'_>, f: F) -> PyResult<Timed<T>>
where
    T: Send,
    F: FnOnce() -> rotordyn::Result<T> + Send,
{
    let (result, seconds) = py.detach(|| {
        let started = Instant::now();
        let result = f();
        (result, started.elapsed().as_secs_f64())
    });
    Ok(Timed {
        value: result.map_err(Failure::from)?,
        seconds,
    })
}

// --- Python objects <-> TOML values -----------------------------------------------------------

/// A Python dict (str keys) as a TOML table: values `None` are left out (TOML has no null);
/// `path` names the place in errors (`shaft[0].length`).
pub(crate) fn toml_table(
    value: &Bound<'_, PyAny>,
    path: &str,
) -> PyResult<toml::map::Map<String, toml::Value>> {
    let table = value.cast::<PyDict>().map_err(|_| {
        argument(format!(
            "{}: expected a dict, got {}",
            shown(path),
            type_name(value)
        ))
    })?;
    let mut map = toml::map::Map::new();
    for (key, item) in table.iter() {
        let Ok(key) = key.extract::<String>() else {
            return Err(argument(format!(
                "{}: keys must be strings, got {}",
                shown(path),
                type_name(&key)
            )));
        };
        if item.is_none() {
            continue;
        }
        let at = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        map.insert(key, toml_value(&item, &at)?);
    }
    Ok(map)
}

/// A Python value as a TOML value: bool, int, float, str, dict, and any other iterable (list,
/// tuple, numpy array) as an array.
fn toml_value(value: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| {
                argument(format!(
                    "{path}: the integer {value} does not fit in 64 bits"
                ))
            });
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if value.is_instance_of::<PyDict>() {
        return toml_table(value, path).map(toml::Value::Table);
    }
    // numpy scalars (np.float64 is a float already; np.int64, np.float32 are not).
    if value.hasattr("dtype")? && value.getattr("ndim")?.extract::<usize>()? == 0 {
        return toml_value(&value.call_method0("item")?, path);
    }
    match value.try_iter() {
        Ok(items) => items
            .enumerate()
            .map(|(i, item)| toml_value(&item?, &format!("{path}[{i}]")))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array),
        Err(_) => Err(argument(format!(
            "{path}: cannot write a value of type {} in a model (expected a bool, int, float, \
             str, dict or list)",
            type_name(value)
        ))),
    }
}

/// A TOML value as a Python value: tables as dicts, arrays as lists.
pub(crate) fn python_value<'py>(
    py: Python<'py>,
    value: &toml::Value,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_bound_py_any(py)?,
        toml::Value::Float(f) => f.into_bound_py_any(py)?,
        toml::Value::Boolean(b) => b.into_bound_py_any(py)?,
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(items) => PyList::new(
            py,
            items
                .iter()
                .map(|v| python_value(py, v))
                .collect::<PyResult<Vec<_>>>()?,
        )?
        .into_any(),
        toml::Value::Table(table) => {
            let d = PyDict::new(py);
            for (k, v) in table {
                d.set_item(k, python_value(py, v)?)?;
            }
            d.into_any()
        }
    })
}

/// The place `path` in a message: `the model` at the top.
fn shown(path: &str) -> &str {
    if path.is_empty() { "the model" } else { path }
}

/// The Python type name of `value`.
fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "value".into())
}

/// Node indices of the argument `what` (an iterable of ints), none negative; the crate checks
/// them against the model.
pub(crate) fn nodes(values: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<usize>> {
    values.try_iter()?.map(|v| node(&v?, what)).collect()
}

/// A node index of the argument `what`: an int >= 0.
fn node(value: &Bound<'_, PyAny>, what: &str) -> PyResult<usize> {
    let index: i64 = value.extract()?;
    usize::try_from(index).map_err(|_| {
        argument(format!(
            "{what}: node {index} is out of range (node indices count from 0)"
        ))
    })
}

/// `(node, angle_deg)` pairs (tuples or lists): a probe's node and its axis in degrees from +x
/// toward +y.
pub(crate) fn probes(values: &Bound<'_, PyAny>) -> PyResult<Vec<(usize, f64)>> {
    values
        .try_iter()?
        .map(|item| {
            let item = item?;
            let pair: Vec<Bound<'_, PyAny>> = item.try_iter()?.collect::<PyResult<_>>()?;
            let [node_index, angle] = &pair[..] else {
                return Err(argument(format!(
                    "probes: expected (node, angle_deg) pairs, got {} items",
                    pair.len()
                )));
            };
            Ok((node(node_index, "probes")?, angle.extract()?))
        })
        .collect()
}
