//! `sta._sta`: the native part of the `sta` Python package.
//!
//! Every computation goes through the library crates: the design through `sta_design::design`
//! (the one function from a description to a motion), the simulation through `sta_sim`, the
//! sweeps through `sta_sweep`, the closed loop through `sta_track`, and the JSON of every
//! result through `sta_design::report` and `sta_track`, the same builders as the command
//! line's, so the dictionaries returned here have the keys of
//! `sta design/simulate/sweep/optimal-tf/track --format json`. The GIL is released around every
//! computation, so threads (and Dask's threaded workers) run designs in parallel.

mod boundary;
mod cli;
mod convert;
mod errors;
mod hoist;
mod identify;
mod names;
mod plants;
mod protocol;
mod replan;
mod settings;
mod simulate;
mod sweep;
mod track;

use pyo3::prelude::*;
use sta_core::STANDARD_GRAVITY;

use crate::errors::{Fell, NoSolution};
use crate::plants::{PyChain, PyPendulum, PyPlant};
use crate::protocol::PyProtocol;

/// The native module of the `sta` package.
#[pymodule]
fn _sta(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyPendulum>()?;
    m.add_class::<PyChain>()?;
    m.add_class::<PyPlant>()?;
    m.add_function(wrap_pyfunction!(plants::rod, m)?)?;
    m.add_function(wrap_pyfunction!(plants::plant, m)?)?;
    m.add_function(wrap_pyfunction!(plants::plant_kinds, m)?)?;
    m.add_class::<PyProtocol>()?;
    m.add_class::<replan::PyReplanner>()?;
    m.add_class::<replan::PyPlan>()?;
    m.add_function(wrap_pyfunction!(protocol::design, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::optimal_tf, m)?)?;
    m.add_function(wrap_pyfunction!(track::track, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(protocol::_protocol_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(cli::_invoke, m)?)?;
    m.add_function(wrap_pyfunction!(cli::_design_file, m)?)?;
    m.add_function(wrap_pyfunction!(cli::_cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(names::_pythonic, m)?)?;
    m.add("NoSolution", py.get_type::<NoSolution>())?;
    m.add("Fell", py.get_type::<Fell>())?;
    m.add("STANDARD_GRAVITY", STANDARD_GRAVITY)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
