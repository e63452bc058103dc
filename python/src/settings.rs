//! The design choice (ansatz, objective, robustness, limits) and the simulator (integrator,
//! tolerances, formulation) made from a call's keywords, with the command line's names.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_design::DesignChoice;
use sta_optim::{Limits, Objective};
use sta_sim::{Formulation, Method, SimSettings, Simulator};

use crate::errors::sim_err;

/// The design choice of the keywords (the CLI's names).
#[allow(clippy::too_many_arguments)]
pub(crate) fn choice(
    ansatz: Option<String>,
    objective: Option<&str>,
    robust: bool,
    v_max: Option<f64>,
    a_max: Option<f64>,
    j_max: Option<f64>,
    x_min: Option<f64>,
    x_max: Option<f64>,
    theta_max: Option<f64>,
) -> PyResult<DesignChoice> {
    let objective = objective
        .map(|o| {
            o.parse::<Objective>()
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })
        .transpose()?;
    Ok(DesignChoice {
        ansatz,
        objective,
        limits: Limits {
            v_max,
            a_max,
            j_max,
            x_min,
            x_max,
            theta_max_deg: theta_max,
        },
        robust,
    })
}

pub(crate) fn simulator(
    rtol: f64,
    atol: f64,
    method: &str,
    high_accuracy: bool,
    error_estimate: bool,
) -> PyResult<Simulator> {
    let method = method.parse::<Method>().map_err(PyValueError::new_err)?;
    // as the command line: the deviation from the designed angles for high accuracy, the
    // angles themselves otherwise
    let formulation = if high_accuracy {
        Formulation::Deviation
    } else {
        Formulation::Direct
    };
    Simulator::new(
        SimSettings::default()
            .method(method)
            .rtol(rtol)
            .atol(atol)
            .formulation(formulation)
            .error_estimate(error_estimate),
    )
    .map_err(sim_err)
}

/// The simulator for a design, as the command line's: for an exact design the simulator's
/// own choice per motion (the deviation from a designed angle given by a formula; a shooting
/// design's sampled angles directly, with tolerances on the final state).
pub(crate) fn for_design(sim: Simulator, exact: bool) -> PyResult<Simulator> {
    if exact && sim.settings().formulation != Formulation::Deviation {
        Simulator::new((*sim.settings()).formulation(Formulation::Auto)).map_err(sim_err)
    } else {
        Ok(sim)
    }
}

/// Whether the choice asks for an exact-model design (`exact`, `exact:BASIS`).
pub(crate) fn is_exact(choice: &DesignChoice) -> bool {
    choice
        .ansatz
        .as_deref()
        .is_some_and(sta_exact::is_exact_name)
}
