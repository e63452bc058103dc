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
            f_max: None,
        },
        robust,
        insensitive: None,
        hoist: None,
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
    // simulator's own choice per motion otherwise (a linear design's angles directly; the
    // single pendulum's exact design in the deviation form; a shooting design's sampled angles
    // directly, with tolerances on the final state)
    let formulation = if high_accuracy {
        Formulation::Deviation
    } else {
        Formulation::Auto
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
