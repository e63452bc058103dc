//! `sta.simulate`: a move simulated on the exact nonlinear model and the linear one, with its
//! report as a dict and, on request, a trace as numpy arrays.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sta_core::CartMotion;
use sta_design::report::{
    design_params, measured, simulation_params, simulation_report, with_params,
};
use sta_sim::Formulation;

use crate::convert::{count, to_py};
use crate::errors::{design_err, sim_err, Fell, NoSolution, PyErrText};
use crate::plants::{plant_spec, true_plant};
use crate::protocol::{given_or_designed, PyProtocol};
use crate::settings::{choice, simulator};

/// Most samples of a trace (`simulate --trace-points`).
const MAX_TRACE_POINTS: usize = 1_000_000;

/// Simulates a move on the exact nonlinear model (and the linear one); returns a dict.
///
/// The move is a sta.Protocol given first, or designed here from the keywords of
/// sta.design (plant, `d`, `tf`, `ansatz`, `objective`, `robust`, limits). The simulated
/// plant is the design's, or another one: `plant_l` (m; a list for a chain, of any number of
/// links: a plant of another number has 1 kg per link unless `plant_m` is given), `plant_m`,
/// `plant_g`. Integrator: `rtol` (1e-10), `atol` (1e-12), `method` ("dop853", "dopri5",
/// "dop853-ode-solvers"), `high_accuracy` (integrate the deviation from the designed angles;
/// always so for the single pendulum's exact design, as the command line does; a shooting
/// design, the exact design of a chain, is integrated directly with its tolerances on the final
/// state), `error_estimate` (a second run
/// at rtol/100 gives "theta_error_estimate_deg", None otherwise; the command line always
/// estimates it, at twice the cost).
///
/// The dict has the keys of `sta simulate --format json`: "fictitious_angle_deg" (Θ, None if
/// the plant fell or the excitation is out of range), "theta_final_rad",
/// "theta_dot_final_rad_s" (link 1), "max_abs_theta_deg" (every link), "fell", "fell_at_s",
/// "excitation_energy_j_per_kg", "links" (per link: "theta_final_rad", "theta_dot_final_rad_s",
/// "max_abs_theta_deg"), "linear", "integrator", the cart figures ("peak_velocity_m_s",
/// "peak_acceleration_m_s2", "peak_jerk_m_s3", "cart_min_m", "cart_max_m", "cart_final_m",
/// "cart_final_velocity_m_s"), "conditions" and "params". With `trace_points=N` it also has
/// "trace": numpy arrays "t", "x", "v", "a" (N,) and "theta", "theta_dot", "theta_linear"
/// (N, links), cut at a fall.
///
/// A move designed here between two states takes the keywords of sta.design: `start_x` (m),
/// `start_v` (m/s), `start_a` (m/s²), `start_theta_deg`, `start_omega_deg_s` (one per link)
/// and `end_v` (m/s); the run starts at the start state and reports "end_state_error".
///
/// A fall is reported as "fell": True; with `raise_on_fall=True` it raises sta.Fell instead
/// (attributes fell_at_s and result). ValueError for bad input, NoSolution when the design or
/// the integration fails.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d = None,
    tf = None, ansatz = None, objective = None, robust = false, v_max = None, a_max = None,
    j_max = None, x_min = None, x_max = None, theta_max = None, rtol = 1e-10, atol = 1e-12,
    method = "dop853", high_accuracy = false, plant_l = None, plant_m = None, plant_g = None,
    error_estimate = false, trace_points = None, raise_on_fall = false,
    start_x = None, start_v = None, start_a = None, start_theta_deg = None,
    start_omega_deg_s = None, end_v = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate(
    py: Python<'_>,
    plant: Option<&Bound<'_, PyAny>>,
    l: Option<&Bound<'_, PyAny>>,
    m: Option<&Bound<'_, PyAny>>,
    g: Option<f64>,
    system: Option<&str>,
    d: Option<f64>,
    tf: Option<f64>,
    ansatz: Option<String>,
    objective: Option<&str>,
    robust: bool,
    v_max: Option<f64>,
    a_max: Option<f64>,
    j_max: Option<f64>,
    x_min: Option<f64>,
    x_max: Option<f64>,
    theta_max: Option<f64>,
    rtol: f64,
    atol: f64,
    method: &str,
    high_accuracy: bool,
    plant_l: Option<&Bound<'_, PyAny>>,
    plant_m: Option<&Bound<'_, PyAny>>,
    plant_g: Option<f64>,
    error_estimate: bool,
    trace_points: Option<usize>,
    raise_on_fall: bool,
    start_x: Option<f64>,
    start_v: Option<f64>,
    start_a: Option<f64>,
    start_theta_deg: Option<Vec<f64>>,
    start_omega_deg_s: Option<Vec<f64>>,
    end_v: Option<f64>,
) -> PyResult<PyObject> {
    let sim = simulator(rtol, atol, method, high_accuracy, error_estimate)?;
    if let Some(n) = trace_points {
        count("trace_points", n, 2, MAX_TRACE_POINTS)?;
    }
    // a Protocol designed before, or a description to design now
    let given = plant.and_then(|p| p.downcast::<PyProtocol>().ok());
    let mut owned = None;
    let keywords = [
        l.is_some(),
        m.is_some(),
        g.is_some(),
        system.is_some(),
        d.is_some(),
    ]
    .into_iter()
    .chain([tf.is_some(), ansatz.is_some(), objective.is_some(), robust])
    .chain([
        v_max.is_some(),
        a_max.is_some(),
        j_max.is_some(),
        x_min.is_some(),
    ])
    .chain([x_max.is_some(), theta_max.is_some()])
    .any(|b| b);
    let protocol = given_or_designed(
        py,
        given,
        &mut owned,
        keywords,
        "",
        "simulate",
        (d, tf),
        &crate::boundary::Ends {
            start_x,
            start_v,
            start_a,
            start_theta_deg,
            start_omega_deg_s,
            end_v,
        },
        || {
            Ok((
                plant_spec(plant, l, m, g, system)?,
                choice(
                    ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
                )?,
            ))
        },
    )?;
    // a Protocol designed between two states starts there and is judged by its end state
    let sim = match &protocol.spec.boundary {
        Some(b) => sim.between(b).map_err(sim_err)?,
        None => sim,
    };
    let true_spec = true_plant(&protocol.spec.plant, plant_l, plant_m, plant_g)?;
    let truth = true_spec.build().map_err(design_err)?;
    let deviation = sim.formulation(protocol.designed.motion(), &*truth) == Formulation::Deviation;
    let run = py.allow_threads(|| -> Result<_, PyErrText> {
        let motion = protocol.designed.motion();
        let (outcome, linear, trace) = match trace_points {
            Some(n) => {
                let (o, l, t) = sim.trace(motion, &*truth, n).map_err(PyErrText::Sim)?;
                (o, l, Some(t))
            }
            None => (
                sim.simulate(motion, &*truth).map_err(PyErrText::Sim)?,
                sim.simulate_linear(motion, &*truth)
                    .map_err(PyErrText::Sim)?,
                None,
            ),
        };
        let figures = measured(motion).map_err(PyErrText::Design)?;
        let extra = simulation_params(sim.settings(), &true_spec, high_accuracy, deviation);
        let params = with_params(design_params(&protocol.spec), extra);
        let report = simulation_report(
            &outcome,
            &linear,
            &figures,
            &*truth,
            Some(&protocol.designed),
            params,
        );
        Ok((outcome.fell_at, report, trace))
    });
    let (fell_at, report, trace) = run.map_err(|e| match e {
        PyErrText::Sim(e) => sim_err(e),
        PyErrText::Design(e) => design_err(e),
    })?;
    let result = to_py(py, &report)?;
    if let Some(trace) = trace {
        let dict = result.bind(py).downcast::<PyDict>()?.clone();
        dict.set_item("trace", trace_dict(py, protocol.designed.motion(), trace)?)?;
    }
    if let (Some(t), true) = (fell_at, raise_on_fall) {
        let err = Fell::new_err(format!(
            "the plant fell at t = {t:e} s (|theta| reached 90 deg): the fictitious angle is undefined"
        ));
        let value = err.value(py);
        value.setattr("fell_at_s", t)?;
        value.setattr("result", result)?;
        return Err(err);
    }
    Ok(result)
}

/// A trace as numpy arrays: t, x, v, a (cart), theta, theta_dot, theta_linear of shape
/// (samples, links).
fn trace_dict<'py>(
    py: Python<'py>,
    motion: &dyn CartMotion,
    trace: sta_sim::Trace,
) -> PyResult<Bound<'py, PyDict>> {
    let n = trace.t.len();
    let k = trace.links.len();
    let matrix = |f: &dyn Fn(&sta_sim::LinkTrace) -> &Vec<f64>| -> PyResult<Array2<f64>> {
        let mut v = vec![f64::NAN; n * k];
        for (q, link) in trace.links.iter().enumerate() {
            for (i, x) in f(link).iter().take(n).enumerate() {
                v[i * k + q] = *x;
            }
        }
        Array2::from_shape_vec((n, k), v).map_err(|e| NoSolution::new_err(e.to_string()))
    };
    let theta = matrix(&|l| &l.theta)?;
    let theta_dot = matrix(&|l| &l.theta_dot)?;
    let theta_linear = matrix(&|l| &l.theta_linear)?;
    let (mut x, mut v, mut a) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for &t in &trace.t {
        let c = motion.cart(t);
        x.push(c.position);
        v.push(c.velocity);
        a.push(c.acceleration);
    }
    let out = PyDict::new(py);
    out.set_item("t", PyArray1::from_vec(py, trace.t))?;
    out.set_item("x", PyArray1::from_vec(py, x))?;
    out.set_item("v", PyArray1::from_vec(py, v))?;
    out.set_item("a", PyArray1::from_vec(py, a))?;
    out.set_item("theta", theta.into_pyarray(py))?;
    out.set_item("theta_dot", theta_dot.into_pyarray(py))?;
    out.set_item("theta_linear", theta_linear.into_pyarray(py))?;
    Ok(out)
}
