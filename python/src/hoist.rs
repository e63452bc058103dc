//! Hoisting during the move as keywords (`l_final`, `hoist_start`, `hoist_end`,
//! `hoist_v_max`, `hoist_a_max`, the command line's `--l-final …`, `docs/theory.md` §11.1):
//! the design choice's hoist, which the designer and the simulator then take as they do on
//! the command line.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_design::hoist::HoistChoice;

/// The hoist of the keywords: `None` without `l_final`; the profile's options without it are
/// a ValueError naming them.
pub(crate) fn hoist_choice(
    l_final: Option<f64>,
    start: Option<f64>,
    end: Option<f64>,
    v_max: Option<f64>,
    a_max: Option<f64>,
) -> PyResult<Option<HoistChoice>> {
    match l_final {
        Some(l_final) => Ok(Some(HoistChoice {
            l_final,
            start,
            end,
            v_max,
            a_max,
        })),
        None if [start, end, v_max, a_max].iter().any(Option::is_some) => {
            Err(PyValueError::new_err(
                "hoist_start, hoist_end, hoist_v_max and hoist_a_max need l_final (the rope's \
                 length at tf, m)",
            ))
        }
        None => Ok(None),
    }
}
