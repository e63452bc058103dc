//! `sta.sweep` and `sta.optimal_tf`: Θ against the duration, and the duration of least Θ, with
//! the designs and simulations run in parallel without the GIL.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_design::{DesignChoice, Designer, PlantSpec};
use sta_sim::Simulator;
use sta_sweep::report::{OptimalTfReport, SweepParams, SweepReport};

use crate::boundary::Ends;
use crate::convert::{count, to_py};
use crate::errors::{design_err, sim_err, sweep_err};
use crate::plants::{plant_spec, true_plant};
use crate::settings::{choice, simulator};

/// Most durations of a sweep and scan points of optimal_tf.
const MAX_POINTS: usize = 100_000;
/// Most scan points chosen automatically.
const MAX_AUTO_SCAN_POINTS: usize = 10_000;

/// What a sweep or search designs and simulates: the case (design model, simulated plant, d),
/// the checked designer and the simulator, both between the start and end states when given.
struct SweepSetup {
    case: sta_sweep::Case,
    truth_spec: PlantSpec,
    designer: Designer,
    sim: Simulator,
}

fn sweep_setup(
    model: PlantSpec,
    truth_spec: PlantSpec,
    (d, ends): (f64, &Ends),
    choice: DesignChoice,
    sim: Simulator,
) -> PyResult<SweepSetup> {
    let boundary = ends.boundary(d, model.links())?;
    let case = sta_sweep::Case::new(model.clone(), d)
        .and_then(|c| c.with_plant(truth_spec.clone()))
        .map_err(sweep_err)?;
    let mut designer = Designer::new(choice).map_err(design_err)?;
    // every duration's move starts and ends in the same states, and its run is judged by the
    // end state, as `sta sweep --start-…` does
    let sim = match &boundary {
        Some(b) => {
            designer = designer.with_ends(b.start.clone(), b.end.clone());
            sim.between(b).map_err(sim_err)?
        }
        None => sim,
    };
    // a choice no move could meet (a basis without room for robustness, an option the method
    // does not take) is an error once, not one failed point per duration
    designer.check_structure(&model).map_err(design_err)?;
    Ok(SweepSetup {
        case,
        truth_spec,
        designer,
        sim,
    })
}

/// ω of the plant's slowest mode, rad/s (sqrt(g/l) for a single pendulum).
fn slowest_omega(spec: &PlantSpec) -> PyResult<f64> {
    spec.build()
        .map_err(design_err)?
        .flat()
        .modes
        .first()
        .map(|m| m.omega())
        .ok_or_else(|| PyValueError::new_err("the plant has no mode"))
}

fn positive(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "invalid {name} = {v:e}: must be a positive finite number"
        )))
    }
}

/// Θ against the duration: the move by `d` designed and simulated at `points` evenly spaced
/// durations from `tf_min` to `tf_max` (s, ends included; in parallel); returns a dict.
///
/// Plant, design and integrator keywords as in sta.simulate (`plant_l`, `plant_g` for a
/// mismatched plant). Any plant (a chain too). The dict has the keys of
/// `sta sweep --format json`: "points" (a list of dicts "tf_s", "fictitious_angle_deg",
/// "theta_final_rad", "theta_dot_final_rad_s", "fell", "fell_at_s", "status" — "ok", "fell",
/// "out_of_range" or "failed: reason") and "params". A point that cannot be designed is
/// recorded in its status, not raised.
///
/// Every duration's move between two states takes the keywords of sta.design: `start_x` (m),
/// `start_v` (m/s), `start_a` (m/s²), `start_theta_deg`, `start_omega_deg_s` (one per link)
/// and `end_v` (m/s); each run starts at the start state and Θ is that of the end state's
/// deviation, as `sta sweep --start-…` gives.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d, tf_min,
    tf_max, points = 50, ansatz = None, objective = None, robust = false, v_max = None,
    a_max = None, j_max = None, x_min = None, x_max = None, theta_max = None, rtol = 1e-10,
    atol = 1e-12, method = "dop853", high_accuracy = false, plant_l = None, plant_g = None,
    start_x = None, start_v = None, start_a = None, start_theta_deg = None,
    start_omega_deg_s = None, end_v = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep(
    py: Python<'_>,
    plant: Option<&Bound<'_, PyAny>>,
    l: Option<&Bound<'_, PyAny>>,
    m: Option<&Bound<'_, PyAny>>,
    g: Option<f64>,
    system: Option<&str>,
    d: f64,
    tf_min: f64,
    tf_max: f64,
    points: usize,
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
    plant_g: Option<f64>,
    start_x: Option<f64>,
    start_v: Option<f64>,
    start_a: Option<f64>,
    start_theta_deg: Option<Vec<f64>>,
    start_omega_deg_s: Option<Vec<f64>>,
    end_v: Option<f64>,
) -> PyResult<PyObject> {
    let ends = Ends {
        start_x,
        start_v,
        start_a,
        start_theta_deg,
        start_omega_deg_s,
        end_v,
    };
    let spec = plant_spec(plant, l, m, g, system)?;
    let truth_spec = true_plant(&spec, plant_l, None, plant_g)?;
    let sim = simulator(rtol, atol, method, high_accuracy, false)?;
    count("points", points, 1, MAX_POINTS)?;
    positive("tf_min", tf_min)?;
    positive("tf_max", tf_max)?;
    let choice = choice(
        ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
    )?;
    let setup = sweep_setup(spec, truth_spec, (d, &ends), choice, sim)?;
    let tfs = sta_sweep::Grid::new("tf", tf_min, tf_max, points)
        .map_err(sweep_err)?
        .values();
    let pts = py
        .allow_threads(|| sta_sweep::sweep_tf(&setup.designer, &setup.case, &tfs, &setup.sim))
        .map_err(sweep_err)?;
    let model = &setup.case.model;
    let params = SweepParams::new(
        model,
        &setup.truth_spec,
        d,
        setup.designer.label(model),
        setup.sim.settings(),
    );
    to_py(py, &SweepReport::new(&pts, params, setup.sim.settings()))
}

/// The duration of least Θ for the move by `d`: a scan of `scan_points` durations over
/// [`tf_min`, `tf_max`] (default ω tf from 1 to 25; 4 points per unit of ω tf), every local
/// minimum refined to `xtol` s by Brent's method; returns a dict.
///
/// Plant, design and integrator keywords as in sta.simulate; any plant (ω is the slowest mode's). The dict has the keys of `sta optimal-tf --format json`:
/// "tf_opt_s",
/// "omega_tf_opt", "fictitious_angle_deg" (None when every duration falls or is out of range),
/// "tf_opt_at_range_end", "local_minima" (dicts "tf_s", "omega_tf", "fictitious_angle_deg"),
/// "simulations", "params". The start and end keywords of sta.sweep (`start_x`, …, `end_v`)
/// give every duration's move the same two states.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d,
    tf_min = None, tf_max = None, scan_points = None, xtol = 1e-6,
    ansatz = None, objective = None, robust = false, v_max = None, a_max = None, j_max = None,
    x_min = None, x_max = None, theta_max = None, rtol = 1e-10, atol = 1e-12,
    method = "dop853", high_accuracy = false, plant_l = None, plant_g = None,
    start_x = None, start_v = None, start_a = None, start_theta_deg = None,
    start_omega_deg_s = None, end_v = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn optimal_tf(
    py: Python<'_>,
    plant: Option<&Bound<'_, PyAny>>,
    l: Option<&Bound<'_, PyAny>>,
    m: Option<&Bound<'_, PyAny>>,
    g: Option<f64>,
    system: Option<&str>,
    d: f64,
    tf_min: Option<f64>,
    tf_max: Option<f64>,
    scan_points: Option<usize>,
    xtol: f64,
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
    plant_g: Option<f64>,
    start_x: Option<f64>,
    start_v: Option<f64>,
    start_a: Option<f64>,
    start_theta_deg: Option<Vec<f64>>,
    start_omega_deg_s: Option<Vec<f64>>,
    end_v: Option<f64>,
) -> PyResult<PyObject> {
    let ends = Ends {
        start_x,
        start_v,
        start_a,
        start_theta_deg,
        start_omega_deg_s,
        end_v,
    };
    let spec = plant_spec(plant, l, m, g, system)?;
    let truth_spec = true_plant(&spec, plant_l, None, plant_g)?;
    let sim = simulator(rtol, atol, method, high_accuracy, false)?;
    let omega = slowest_omega(&spec)?;
    let tf_min = positive("tf_min", tf_min.unwrap_or(1.0 / omega))?;
    let tf_max = positive("tf_max", tf_max.unwrap_or(25.0 / omega))?;
    if tf_min >= tf_max {
        return Err(PyValueError::new_err(format!(
            "invalid range tf = {tf_min}:{tf_max}: need tf_min < tf_max"
        )));
    }
    let points = match scan_points {
        Some(n) => count("scan_points", n, 2, MAX_POINTS)?,
        None => {
            ((tf_max - tf_min) * omega * 4.0)
                .ceil()
                .clamp(2.0, MAX_AUTO_SCAN_POINTS as f64 - 1.0) as usize
                + 1
        }
    };
    let choice = choice(
        ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
    )?;
    let setup = sweep_setup(spec, truth_spec, (d, &ends), choice, sim)?;
    let search = sta_sweep::TfSearch::new(tf_min, tf_max, points, xtol).map_err(sweep_err)?;
    let r = py
        .allow_threads(|| sta_sweep::optimal_tf(&setup.designer, &setup.case, &search, &setup.sim))
        .map_err(sweep_err)?;
    let model = &setup.case.model;
    let params = SweepParams::new(
        model,
        &setup.truth_spec,
        d,
        setup.designer.label(model),
        setup.sim.settings(),
    );
    to_py(py, &OptimalTfReport::new(&r, omega, &search, params))
}
