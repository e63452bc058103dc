//! The command line inside the package: `_invoke` runs `sta ARGS…` in this process through
//! `sta_cli::embed` (standard output and notes returned, failures as the package's
//! exceptions), `_design_file` writes a Protocol's design file for `--load`, and `_cli_main` is
//! the `sta` console script's program. The pure-Python functions `sta.min_time`, `sta.export`,
//! `sta.map`, `sta.plot` and `sta.animate` (`sta/_commands.py`) call `_invoke` with the keywords
//! as options, so their figures are the command line's.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use sta_cli::embed::Failure;

use crate::errors::{Fell, NoSolution};
use crate::names::pythonic;
use crate::protocol::PyProtocol;

/// The Python exception of a failed command: ValueError (exit 2), Fell with `fell_at_s` and
/// `output` (exit 3), NoSolution (exit 4); the message in the keywords' words.
fn failure(py: Python<'_>, f: Failure) -> PyErr {
    let text = pythonic(&f.message);
    match f.exit_code {
        2 => PyValueError::new_err(text),
        3 => {
            let e = Fell::new_err(text);
            let value = e.value(py);
            let _ = value.setattr("fell_at_s", f.fell_at_s);
            let _ = value.setattr("output", PyBytes::new(py, &f.stdout));
            e
        }
        _ => NoSolution::new_err(text),
    }
}

/// Runs `sta ARGS…` (no program name) in this process, without the GIL; returns (standard
/// output as bytes, the notes as a list of lines).
#[pyfunction]
pub(crate) fn _invoke(py: Python<'_>, args: Vec<String>) -> PyResult<(Py<PyBytes>, Vec<String>)> {
    match py.allow_threads(|| sta_cli::embed::invoke(args)) {
        Ok(c) => Ok((PyBytes::new(py, &c.stdout).unbind(), c.notes)),
        Err(f) => Err(failure(py, f)),
    }
}

/// The text of the design file of `protocol` (what `sta design --save` writes).
#[pyfunction]
pub(crate) fn _design_file(py: Python<'_>, protocol: &Bound<'_, PyProtocol>) -> PyResult<String> {
    let spec = protocol.get().spec.clone();
    py.allow_threads(|| sta_cli::embed::design_file_text(&spec))
        .map_err(|f| failure(py, f))
}

/// The `sta` program on `argv` (the program's name first); returns its exit code.
#[pyfunction]
pub(crate) fn _cli_main(py: Python<'_>, argv: Vec<String>) -> u8 {
    py.allow_threads(|| sta_cli::main_from(argv))
}
