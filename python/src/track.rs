//! `sta.track`: the designed move under realistic errors, open loop against feedforward with
//! LQR feedback, in one run or a seeded Monte Carlo, with per-run figures as numpy arrays.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sta_core::CartMotion;
use sta_design::report::track_params;
use sta_design::Designed;
use sta_track::{
    per_run_columns, Column, Draw, Input, RunReport, StudyReport, TrackError, TrackOptions,
    TrackedParams,
};

use crate::convert::to_py;
use crate::errors::{design_err, track_err, Fell};
use crate::plants::{plant_spec, true_plant};
use crate::protocol::{given_or_designed, PyProtocol};
use crate::settings::choice;

/// A design's motion shared with a Protocol, for the controllers that keep it.
struct SharedMotion(Arc<Designed>);

impl CartMotion for SharedMotion {
    fn duration(&self) -> f64 {
        self.0.motion().duration()
    }
    fn cart(&self, t: f64) -> sta_core::CartState {
        self.0.motion().cart(t)
    }
    fn acceleration(&self, t: f64) -> f64 {
        self.0.motion().acceleration(t)
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.0.motion().reference(t, out)
    }
    fn reference_is_exact(&self) -> bool {
        self.0.motion().reference_is_exact()
    }
    fn reference_is_sampled(&self) -> bool {
        self.0.motion().reference_is_sampled()
    }
    fn plant(&self) -> &dyn sta_core::Plant {
        self.0.motion().plant()
    }
    fn rope(&self) -> Option<&sta_core::HoistProfile> {
        self.0.motion().rope()
    }
    fn label(&self) -> String {
        self.0.motion().label()
    }
}

/// The report of `sta.track`: one run or a Monte Carlo study, rendered as the dict of its
/// fields.
#[derive(serde::Serialize)]
#[serde(untagged)]
enum Tracked<P> {
    Run(Box<RunReport<P>>),
    Study(Box<StudyReport<P>>),
}

/// An angle per link: a number (one link) or a sequence of numbers.
fn per_link_deg(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    if let Ok(x) = v.extract::<f64>() {
        return Ok(Some(vec![x]));
    }
    v.extract::<Vec<f64>>().map(Some).map_err(|_| {
        PyValueError::new_err(format!(
            "invalid {name}: a number (deg) or a sequence of numbers, one per link"
        ))
    })
}

/// Each run's drawn errors as numpy arrays, the columns of `sta track --per-run`: "run",
/// "seed" (of the run's own stream), "length_factor" (every length of the true plant times
/// it) and "theta0_deg" of shape (runs, links), the initial angles (the trial's plus the
/// drawn error).
fn draws_dict<'py>(py: Python<'py>, draws: &[Draw]) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let links = draws.first().map_or(0, |d| d.theta0.len());
    let run: Vec<u64> = draws.iter().map(|d| d.index as u64).collect();
    let seed: Vec<u64> = draws.iter().map(|d| d.seed).collect();
    let factor: Vec<f64> = draws.iter().map(|d| d.length_factor).collect();
    let theta0: Vec<f64> = draws
        .iter()
        .flat_map(|d| d.theta0.iter().map(|t| t.to_degrees()))
        .collect();
    let theta0 = numpy::ndarray::Array2::from_shape_vec((draws.len(), links), theta0)
        .map_err(|e| crate::errors::NoSolution::new_err(e.to_string()))?;
    out.set_item("run", PyArray1::from_vec(py, run))?;
    out.set_item("seed", PyArray1::from_vec(py, seed))?;
    out.set_item("length_factor", PyArray1::from_vec(py, factor))?;
    out.set_item("theta0_deg", numpy::IntoPyArray::into_pyarray(theta0, py))?;
    Ok(out)
}

/// Per-run figures as numpy arrays: `fell` as a bool array, every other figure as float64
/// with NaN where it is undefined (null in JSON).
fn columns_dict<'py>(
    py: Python<'py>,
    columns: Vec<(&'static str, Vec<(&'static str, Column)>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (controller, figures) in columns {
        let d = PyDict::new(py);
        for (name, column) in figures {
            match column {
                Column::Bool(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
                Column::Number(v) => d.set_item(name, PyArray1::from_vec(py, v))?,
            }
        }
        out.set_item(controller, d)?;
    }
    Ok(out)
}

/// The designed move under realistic errors, run three ways — open loop, feedforward +
/// time-varying LQR ("tracked"), and the time-invariant LQR alone — on the exact true plant;
/// one run, or a seeded Monte Carlo over drawn errors (`runs`). Returns a dict. As
/// `sta track` (`docs/tracking.md`).
///
/// The move is a sta.Protocol given first, or designed here from the keywords of sta.design
/// (the limits `v_max`, `a_max`, … are the design's). The drive: `drive_a_max` (m/s², the
/// command is clipped to it) and `drive_v_max` (m/s, it does not accelerate beyond it); what
/// the controllers command, `input`: "acceleration" (the default) or "force" (N, on a cart with
/// a mass: a plant with `cart_mass`), with `drive_f_max` (N, the force is clipped to it). The
/// true plant is the design's, or `plant_l`, `plant_m`, `plant_g`. Feedback: `settle` (s held
/// by the LQR after tf; None: two periods of the slowest mode), `q_cart`, `q_angle`, `r`
/// (weights on the plant's own scales, 1). Errors:
/// `theta0_deg` (initial angle per link), `noise_deg` (on the measured angles), `seed`,
/// `rate` (controller rate, Hz, zero-order hold; continuous when None, 1000 Hz when noise or a
/// delay is asked for), `delay_ms`, `push_at` (s) with `push_rad_s` (a kick on the last link).
/// Monte Carlo: `runs` (1 to 1000000), `l_error_std` (relative, a common length error, below
/// 0.5), `theta0_std_deg`, `success_deg` (1); a run succeeds when it does not fall, Θ settled
/// is below `success_deg` and the cart stays within the design's `x_min`/`x_max`.
/// `measure`: "full" (the whole state, the default) or "angle" (the cart's position and speed
/// and the angles; a Kalman filter estimates the rates, its noise from `noise_deg`): the dict
/// then also has "observed", the tracker on the filter's estimate (`docs/theory.md` §14.4).
///
/// The dict has the keys of `sta track --format json`. One run: "open_loop", "tracked",
/// "lqr_only" (each "fictitious_angle_deg" at tf, "fictitious_angle_settled_deg", "fell",
/// "fell_at_s", "cart_final_error_m", "peak_acceleration_m_s2",
/// "peak_applied_acceleration_m_s2", "peak_speed_m_s", "cart_min_m", "cart_max_m",
/// "max_abs_theta_deg", "saturated_fraction"; None where undefined), "exact_model_theta_deg"
/// (the design alone on the exact model of its plant and of the true plant) and "params". A
/// Monte Carlo: "runs", "seed", "uncertainty", "success_deg", "x_min", "x_max",
/// "success_rate", "fell_rate", "off_track_rate", "saturated_rate", "quantiles" (p50/p95/worst
/// of every figure per controller) and "params", and also "per_run":
/// per controller, every figure as a numpy array of one value per run (NaN where undefined;
/// "fell" a bool array), and "draws", each run's drawn errors ("run", "seed",
/// "length_factor", "theta0_deg" of shape (runs, links)).
///
/// A move between two states (`docs/theory.md` §12.1) takes the keywords of sta.design,
/// `start_x` (m), `start_v` (m/s), `start_a` (m/s²), `start_theta_deg` and
/// `start_omega_deg_s` (one per link), as `sta track --start-…`: every run starts at the start
/// state (the angles then instead of `theta0_deg`), as does a Protocol designed between two
/// states. `end_v` is refused: after tf the tracker holds the cart at d.
///
/// A fall is reported ("fell": True), not raised; with `raise_on_fall=True` (one run only) a
/// fall of the tracked run raises sta.Fell (attributes fell_at_s and result). ValueError for
/// bad input, NoSolution when the design, the Riccati equation or an integration fails.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d = None,
    tf = None, ansatz = None, objective = None, robust = false, v_max = None, a_max = None,
    j_max = None, x_min = None, x_max = None, theta_max = None, plant_l = None, plant_m = None,
    plant_g = None, settle = None, q_cart = 1.0, q_angle = 1.0, r = 1.0, theta0_deg = None,
    noise_deg = 0.0, seed = 0, rate = None, delay_ms = 0.0, push_at = None, push_rad_s = None,
    drive_a_max = None, drive_v_max = None, input = "acceleration", drive_f_max = None, runs = None, l_error_std = 0.0, theta0_std_deg = 0.0, success_deg = 1.0,
    raise_on_fall = false, measure = "full", start_x = None, start_v = None, start_a = None,
    start_theta_deg = None, start_omega_deg_s = None, end_v = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn track(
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
    plant_l: Option<&Bound<'_, PyAny>>,
    plant_m: Option<&Bound<'_, PyAny>>,
    plant_g: Option<f64>,
    settle: Option<f64>,
    q_cart: f64,
    q_angle: f64,
    r: f64,
    theta0_deg: Option<&Bound<'_, PyAny>>,
    noise_deg: f64,
    seed: u64,
    rate: Option<f64>,
    delay_ms: f64,
    push_at: Option<f64>,
    push_rad_s: Option<f64>,
    drive_a_max: Option<f64>,
    drive_v_max: Option<f64>,
    input: &str,
    drive_f_max: Option<f64>,
    runs: Option<usize>,
    l_error_std: f64,
    theta0_std_deg: f64,
    success_deg: f64,
    raise_on_fall: bool,
    measure: &str,
    start_x: Option<f64>,
    start_v: Option<f64>,
    start_a: Option<f64>,
    start_theta_deg: Option<Vec<f64>>,
    start_omega_deg_s: Option<Vec<f64>>,
    end_v: Option<f64>,
) -> PyResult<PyObject> {
    if runs.is_some() && raise_on_fall {
        return Err(PyValueError::new_err(
            "raise_on_fall is for one run: a Monte Carlo reports its falls in fell_rate",
        ));
    }
    let input = match input {
        "acceleration" => Input::Acceleration,
        "force" => Input::Force,
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid input = '{other}': 'acceleration' (the cart follows x0'') or 'force' \
                 (F on a cart with a mass)"
            )))
        }
    };
    let measure = match measure {
        "full" => sta_track::Measure::Full,
        "angle" => sta_track::Measure::Angle,
        other => {
            return Err(PyValueError::new_err(format!(
                "invalid measure = '{other}': 'full' (the whole state) or 'angle' (the cart \
                 and the angles, the rates estimated by a Kalman filter)"
            )))
        }
    };
    let theta0_deg = per_link_deg("theta0_deg", theta0_deg)?;
    let theta0_given = theta0_deg.is_some();
    let builder = TrackOptions::builder()
        .measure(measure)
        .settle(settle)
        .q_cart(q_cart)
        .q_angle(q_angle)
        .r(r)
        .theta0_deg(theta0_deg)
        .noise_deg(noise_deg)
        .seed(seed)
        .rate(rate)
        .delay_ms(delay_ms)
        .push_at(push_at)
        .push_rad_s(push_rad_s)
        .drive_a_max(drive_a_max)
        .drive_v_max(drive_v_max)
        .input(input)
        .drive_f_max(drive_f_max)
        .runs(runs)
        .l_error_std(l_error_std)
        .theta0_std_deg(theta0_std_deg)
        .success_deg(success_deg);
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
        "track",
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
    let true_spec = true_plant(&protocol.spec.plant, plant_l, plant_m, plant_g)?;
    let truth = true_spec.build().map_err(design_err)?;
    let design_plant = protocol.spec.plant.build().map_err(design_err)?;
    let limits = protocol.spec.choice.limits;
    // a move designed between two states is tracked from its start state, as `sta track
    // --start-…` and `--load` of its design file do; its start angles also size the
    // observer's first uncertainty
    let boundary = protocol.spec.boundary.as_ref();
    let start_theta = boundary.map_or(&[][..], |b| &b.start.theta[..]);
    let builder = if start_theta.is_empty() {
        builder
    } else if theta0_given {
        return Err(PyValueError::new_err(
            "give the initial angles once: start_theta_deg= (or a Protocol designed from a \
             swinging start) or theta0_deg=",
        ));
    } else {
        builder.theta0_deg(Some(start_theta.iter().map(|r| r.to_degrees()).collect()))
    };
    let plan = builder
        .track(limits.x_min, limits.x_max)
        .build()
        .map_err(track_err)?;
    let options = plan.options;
    let params = TrackedParams::new(
        track_params(&protocol.spec, &true_spec),
        options.params(&*design_plant),
    );
    let motion: Arc<dyn CartMotion> = Arc::new(SharedMotion(protocol.designed.clone()));
    let trial = match boundary {
        Some(b) => options
            .trial(&*design_plant)
            .starting_at(b)
            .map_err(track_err)?,
        None => options.trial(&*design_plant),
    };
    let run = py.allow_threads(|| -> Result<_, TrackError> {
        let tracking = options.tracking(motion)?;
        match plan.monte_carlo {
            None => {
                let c = tracking.compare(&*truth, &trial)?;
                let exact = tracking.exact_model_theta(&*design_plant, &*truth)?;
                let fell_at = c
                    .tracked
                    .fell
                    .then(|| c.tracked.fell_at_s.unwrap_or(f64::NAN));
                let report = RunReport {
                    comparison: c,
                    exact_model_theta_deg: exact,
                    params,
                };
                Ok((Tracked::Run(Box::new(report)), None, fell_at))
            }
            Some(mc) => {
                let all = mc.comparisons(&tracking, &*truth, &trial, &|_, _| {})?;
                let links = truth.coordinates();
                let draws: Vec<Draw> = (0..all.len()).map(|i| mc.drawn(links, &trial, i)).collect();
                let report = StudyReport {
                    summary: mc.summarise(&all),
                    params: params.with_monte_carlo(mc.params()),
                };
                Ok((
                    Tracked::Study(Box::new(report)),
                    Some((per_run_columns(&all), draws)),
                    None,
                ))
            }
        }
    });
    let (report, columns, fell_at) = run.map_err(track_err)?;
    let result = to_py(py, &report)?;
    if let Some((columns, draws)) = columns {
        let dict = result.bind(py).downcast::<PyDict>()?.clone();
        let per_run = columns_dict(py, columns)?;
        per_run.set_item("draws", draws_dict(py, &draws)?)?;
        dict.set_item("per_run", per_run)?;
    }
    if let (Some(t), true) = (fell_at, raise_on_fall) {
        let err = Fell::new_err(format!(
            "the tracked plant fell at t = {t:e} s (|theta| reached 90 deg)"
        ));
        let value = err.value(py);
        value.setattr("fell_at_s", t)?;
        value.setattr("result", result)?;
        return Err(err);
    }
    Ok(result)
}
