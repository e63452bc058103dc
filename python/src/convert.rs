//! Small helpers shared by the functions: a JSON result as Python objects, and the check of a
//! count argument against its bounds.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::NoSolution;

/// A report (any `Serialize` value: the library's typed reports, a JSON value) as Python
/// objects (dicts, lists, floats, ints, str, None): the one rendering of a report as a dict.
pub(crate) fn to_py(py: Python<'_>, v: &impl serde::Serialize) -> PyResult<PyObject> {
    let s = serde_json::to_string(v).map_err(|e| NoSolution::new_err(e.to_string()))?;
    Ok(py.import("json")?.call_method1("loads", (s,))?.unbind())
}

pub(crate) fn count(name: &str, value: usize, min: usize, max: usize) -> PyResult<usize> {
    if value < min {
        return Err(PyValueError::new_err(format!(
            "invalid {name} = {value}: need at least {min}"
        )));
    }
    if value > max {
        return Err(PyValueError::new_err(format!(
            "invalid {name} = {value}: at most {max}"
        )));
    }
    Ok(value)
}
