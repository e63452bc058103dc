//! `sta.identify`: the plant fitted to a measured free swing (`sta_identify`, `docs/theory.md`
//! §14.1), the same report as `sta identify` as a dict, with the identified plant's description
//! (the dict `sta identify --save-plant` writes under "plant") for one link.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_identify::{identify as fit, IdentifyError, IdentifySettings, Measured, PlantFile, Trace};

use crate::convert::to_py;
use crate::errors::NoSolution;

fn err(e: IdentifyError) -> PyErr {
    match e {
        IdentifyError::NoFit(_) => NoSolution::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// Fit a measured free swing: give the instants `t` (s) and either the angle `theta` (rad;
/// a list of arrays, upper link first, for `links=2`) or the load's position `x_load` (m).
/// Returns the report (modes with 95 % intervals, `length_m`, `damping_n_m_s_rad`, …) and,
/// for one link, `plant_file`: the plant description the command line's `--plant-file` reads.
#[pyfunction]
#[pyo3(signature = (t, theta=None, x_load=None, links=1, m=None, g=sta_core::STANDARD_GRAVITY))]
pub fn identify(
    py: Python<'_>,
    t: Vec<f64>,
    theta: Option<Vec<Vec<f64>>>,
    x_load: Option<Vec<f64>>,
    links: usize,
    m: Option<Vec<f64>>,
    g: f64,
) -> PyResult<PyObject> {
    let (measured, signals) = match (theta, x_load) {
        (Some(th), None) => (Measured::Angle, th),
        (None, Some(x)) => (Measured::LoadPosition, vec![x]),
        _ => {
            return Err(PyValueError::new_err(
                "give theta (rad) or x_load (m), one of them",
            ))
        }
    };
    if signals.iter().any(|s| s.len() != t.len()) {
        return Err(PyValueError::new_err(
            "every signal must have as many samples as t",
        ));
    }
    if t.len() < 20
        || t.windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        || t.iter().any(|v| !v.is_finite())
    {
        return Err(PyValueError::new_err(
            "t must have at least 20 finite, increasing instants (s)",
        ));
    }
    let trace = Trace {
        t,
        measured,
        signals,
        cart_x: None,
    };
    let settings = IdentifySettings {
        g,
        links,
        masses: m.unwrap_or_default(),
    };
    let found = fit(&trace, &settings).map_err(err)?;
    #[derive(serde::Serialize)]
    struct Out {
        #[serde(flatten)]
        report: sta_identify::IdentifyReport,
        plant_file: Option<PlantFile>,
    }
    let out = Out {
        plant_file: found
            .plant
            .map(|p| PlantFile::new(p, Some(found.report.clone()))),
        report: found.report,
    };
    to_py(py, &out)
}
