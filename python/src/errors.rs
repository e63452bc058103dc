//! The Python exception types of the package (`NoSolution`, `Fell`) and the conversions of the
//! library crates' errors into Python exceptions: ValueError for bad input, NoSolution for a
//! numerical failure or a search that found nothing.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sta_core::Verdict;
use sta_design::DesignError;
use sta_sim::SimError;
use sta_track::TrackError;

create_exception!(
    sta,
    NoSolution,
    PyRuntimeError,
    "No design or simulation result: a numerical failure, or a search that found no solution \
     (which proves nothing). The command line exits 4 for these. Limits proven infeasible, bad \
     values and bad names raise ValueError instead (exit 2)."
);
create_exception!(
    sta,
    Fell,
    PyRuntimeError,
    "The simulated pendulum or chain fell (some |theta_i| reached 90 deg; the command line \
     exits 3). Raised by simulate(..., raise_on_fall=True) and track(..., raise_on_fall=True) \
     (the tracked run) only; by default both return their result with 'fell': True. \
     Attributes: fell_at_s (s) and result (the dict that would have been returned)."
);

/// The Python exception of a library failure, by its verdict alone: ValueError when the
/// input is at fault (bad or provably infeasible), NoSolution when the computation is.
fn by_verdict(verdict: Verdict, text: String) -> PyErr {
    let text = crate::names::pythonic(&text);
    if verdict.is_input() {
        PyValueError::new_err(text)
    } else {
        NoSolution::new_err(text)
    }
}

pub(crate) fn design_err(e: DesignError) -> PyErr {
    by_verdict(e.verdict(), e.to_string())
}

pub(crate) fn sim_err(e: SimError) -> PyErr {
    by_verdict(e.verdict(), e.to_string())
}

pub(crate) fn track_err(e: TrackError) -> PyErr {
    by_verdict(e.verdict(), e.to_string())
}

/// An error made without the GIL, turned into a Python exception after.
pub(crate) enum PyErrText {
    Sim(SimError),
    Design(DesignError),
}

pub(crate) fn sweep_err(e: sta_sweep::SweepError) -> PyErr {
    by_verdict(e.verdict(), e.to_string())
}
