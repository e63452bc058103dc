//! The Python exception types of the package (`NoSolution`, `Fell`) and the conversions of the
//! library crates' errors into Python exceptions: ValueError for bad input, NoSolution for a
//! numerical failure or a search that found nothing.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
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

pub(crate) fn design_err(e: DesignError) -> PyErr {
    if e.is_input_error() {
        PyValueError::new_err(e.to_string())
    } else {
        NoSolution::new_err(e.to_string())
    }
}

pub(crate) fn sim_err(e: SimError) -> PyErr {
    if e.is_input_error() {
        PyValueError::new_err(e.to_string())
    } else {
        NoSolution::new_err(e.to_string())
    }
}

pub(crate) fn track_err(e: TrackError) -> PyErr {
    match e {
        TrackError::InvalidInput { .. } | TrackError::Dimension(_) | TrackError::Unsupported(_) => {
            PyValueError::new_err(e.to_string())
        }
        TrackError::Core(c) if !c.is_numerical() => PyValueError::new_err(c.to_string()),
        e => NoSolution::new_err(e.to_string()),
    }
}

/// An error made without the GIL, turned into a Python exception after.
pub(crate) enum PyErrText {
    Sim(SimError),
    Design(DesignError),
}

pub(crate) fn sweep_err(e: sta_sweep::SweepError) -> PyErr {
    use sta_sweep::SweepError as S;
    match e {
        S::Sim(s) => sim_err(s),
        S::Core(c) if c.is_numerical() => NoSolution::new_err(c.to_string()),
        e => PyValueError::new_err(e.to_string()),
    }
}
