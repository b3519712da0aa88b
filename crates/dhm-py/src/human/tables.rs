//! The `[control]` and `[ik]` parameter tables of a `Human`: a Python dict or TOML text (the
//! core's builder merges them over the body file's), and back to a dict for pickling.

use super::items;
use crate::errors::{error, Kind};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString};

/// A Python value as a TOML value (str, int, float, bool, dict, list or tuple); `key` names it
/// in messages.
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| error(Kind::Data, format!("{key}: integer out of the 64-bit range")))?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = v.cast::<PyMapping>() {
        return Ok(toml::Value::Table(toml_table(key, d)?));
    }
    if let Some(items) = items(v)? {
        let arr = items.iter().enumerate().map(|(i, x)| toml_value(&format!("{key}[{i}]"), x)).collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(arr));
    }
    let ty = v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
    Err(error(Kind::Data, format!("{key}: unsupported value of type '{ty}' (expected str, int, float, bool, dict or list)")))
}

/// A Python mapping (a dict) as a TOML table; `prefix` names it in messages.
fn toml_table(prefix: &str, d: &Bound<'_, PyMapping>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for kv in d.items()?.iter() {
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = kv.extract()?;
        let k: String = k.extract().map_err(|_| error(Kind::Data, format!("{prefix}: keys must be str, got {k}")))?;
        let key = format!("{prefix}.{k}");
        t.insert(k, toml_value(&key, &v)?);
    }
    Ok(t)
}

/// `control=` / `ik=`: a dict, or TOML text with the table's keys (or a text with a single
/// `[name]` table).
pub(super) fn table_arg(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<toml::Table> {
    if let Ok(d) = obj.cast::<PyMapping>() {
        return toml_table(name, d);
    }
    let Ok(s) = obj.cast::<PyString>() else {
        return Err(error(Kind::Data, format!("{name}: expected a dict or a TOML text of the [{name}] table")));
    };
    let t: toml::Table = toml::from_str(&s.to_cow()?).map_err(|e| error(Kind::Data, format!("{name}: {e}")))?;
    match (t.len(), t.get(name)) {
        (1, Some(toml::Value::Table(inner))) => Ok(inner.clone()),
        _ => Ok(t),
    }
}

/// A TOML value as a Python object (the inverse of [`toml_value`]; a datetime as its text).
fn py_value<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => PyFloat::new(py, *x).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => PyList::new(py, a.iter().map(|x| py_value(py, x)).collect::<PyResult<Vec<_>>>()?)?.into_any(),
        toml::Value::Table(t) => py_dict(py, t)?.into_any(),
    })
}

pub(super) fn py_dict<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, py_value(py, v)?)?;
    }
    Ok(d)
}
