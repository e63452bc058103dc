//! `sta._sta`: the native part of the `sta` Python package.
//!
//! Every computation goes through the library crates: the design through `sta_design::design`
//! (the one function from a description to a motion), the simulation through `sta_sim`, the
//! sweeps through `sta_sweep`, the closed loop through `sta_track`, and the JSON of every
//! result through `sta_design::report` and `sta_track`, the same builders as the command
//! line's, so the dictionaries returned here have the keys of
//! `sta design/simulate/sweep/optimal-tf/track --format json`. The GIL is released around every
//! computation, so threads (and Dask's threaded workers) run designs in parallel.

use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use serde_json::{json, Value};
use sta_core::{CartMotion, Orientation, STANDARD_GRAVITY};
use sta_design::report::{
    design_params, design_report, measured, simulation_params, simulation_report, track_params,
    with_params,
};
use sta_design::{DesignChoice, DesignError, DesignSpec, Designed, Designer, PlantSpec};
use sta_optim::{Limits, Objective};
use sta_sim::{Formulation, Method, SimError, SimSettings, Simulator};
use sta_track::{
    comparison_json, monte_carlo_json, per_run_columns, MonteCarlo, TrackError, TrackOptions,
};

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

/// Most samples of a trace (`simulate --trace-points`).
const MAX_TRACE_POINTS: usize = 1_000_000;
/// Most durations of a sweep and scan points of optimal_tf.
const MAX_POINTS: usize = 100_000;
/// Most scan points chosen automatically.
const MAX_AUTO_SCAN_POINTS: usize = 10_000;

// ---------------------------------------------------------------------------------------
// errors

fn design_err(e: DesignError) -> PyErr {
    if e.is_input_error() {
        PyValueError::new_err(e.to_string())
    } else {
        NoSolution::new_err(e.to_string())
    }
}

fn sim_err(e: SimError) -> PyErr {
    match e {
        SimError::InvalidSetting { .. } => PyValueError::new_err(e.to_string()),
        e => NoSolution::new_err(e.to_string()),
    }
}

fn track_err(e: TrackError) -> PyErr {
    match e {
        TrackError::InvalidSetting { .. }
        | TrackError::Dimension(_)
        | TrackError::Unsupported(_) => PyValueError::new_err(e.to_string()),
        TrackError::Core(c) if !c.is_numerical() => PyValueError::new_err(c.to_string()),
        e => NoSolution::new_err(e.to_string()),
    }
}

/// An error made without the GIL, turned into a Python exception after.
enum PyErrText {
    Sim(SimError),
    Design(DesignError),
}

/// The simulator for a design, as the command line's: the deviation formulation for an exact
/// design (its designed θ is what the plant should follow, so the deviation stays at rounding
/// level where θ itself would carry the integrator's e^{ω tf}-amplified error).
fn for_design(sim: Simulator, exact: bool) -> PyResult<Simulator> {
    if exact {
        Simulator::new((*sim.settings()).formulation(Formulation::Deviation)).map_err(sim_err)
    } else {
        Ok(sim)
    }
}

/// Whether the choice asks for an exact-model design (`exact`, `exact:BASIS`).
fn is_exact(choice: &DesignChoice) -> bool {
    choice
        .ansatz
        .as_deref()
        .is_some_and(sta_exact::is_exact_name)
}

fn count(name: &str, value: usize, min: usize, max: usize) -> PyResult<usize> {
    if value < min {
        return Err(PyValueError::new_err(format!(
            "invalid {name} = {value}: need at least {min}"
        )));
    }
    if value > max {
        return Err(PyValueError::new_err(format!(
            "invalid {name} = {value}: at most {max}"
        )));
    }
    Ok(value)
}

// ---------------------------------------------------------------------------------------
// conversions

/// A JSON value as Python objects (dicts, lists, floats, ints, str, None).
fn to_py(py: Python<'_>, v: &Value) -> PyResult<PyObject> {
    let s = serde_json::to_string(v).map_err(|e| NoSolution::new_err(e.to_string()))?;
    Ok(py.import("json")?.call_method1("loads", (s,))?.unbind())
}

fn system_of(s: &str) -> PyResult<Orientation> {
    s.parse::<Orientation>().map_err(|_| {
        PyValueError::new_err(format!("invalid system '{s}': 'inverted' or 'hanging'"))
    })
}

/// A length argument: a number (one link) or a sequence of numbers (a chain).
fn lengths(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(x) = v.extract::<f64>() {
        return Ok(vec![x]);
    }
    v.extract::<Vec<f64>>().map_err(|_| {
        PyValueError::new_err(format!(
            "invalid {name}: a number (m) or a sequence of numbers, one per link"
        ))
    })
}

fn masses(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    match v {
        None => Ok(Vec::new()),
        Some(v) if v.is_none() => Ok(Vec::new()),
        Some(v) => lengths(name, v),
    }
}

fn checked(spec: PlantSpec) -> PyResult<PlantSpec> {
    spec.build().map_err(design_err)?;
    Ok(spec)
}

// ---------------------------------------------------------------------------------------
// plants

/// A single pendulum on a cart: length `l` (m), gravity `g` (m/s², default 9.81), `system`
/// "inverted" (cart-pole, the default) or "hanging" (crane). Raises ValueError for a length or
/// gravity that is not positive and finite.
#[pyclass(frozen, module = "sta", name = "Pendulum")]
#[derive(Clone)]
struct PyPendulum {
    spec: PlantSpec,
}

#[pymethods]
impl PyPendulum {
    #[new]
    #[pyo3(signature = (l, g = STANDARD_GRAVITY, system = "inverted"))]
    fn new(l: f64, g: f64, system: &str) -> PyResult<Self> {
        let spec = PlantSpec::pendulum(l)
            .with_gravity(g)
            .with_system(system_of(system)?);
        Ok(Self {
            spec: checked(spec)?,
        })
    }

    /// Length, m.
    #[getter]
    fn l(&self) -> f64 {
        self.spec.l[0]
    }
    /// Gravity, m/s².
    #[getter]
    fn g(&self) -> f64 {
        self.spec.g
    }
    /// "inverted" or "hanging".
    #[getter]
    fn system(&self) -> &'static str {
        self.spec.system.as_str()
    }
    /// Number of links (1).
    #[getter]
    fn links(&self) -> usize {
        1
    }
    /// Natural angular frequency sqrt(g/l), rad/s.
    #[getter]
    fn omega(&self) -> f64 {
        (self.spec.g / self.spec.l[0]).sqrt()
    }
    /// The plant's default ansatz (poly7, the paper's unique polynomial design).
    fn default_ansatz(&self) -> String {
        self.spec.default_ansatz()
    }
    fn __repr__(&self) -> String {
        format!(
            "Pendulum(l={}, g={}, system='{}')",
            self.spec.l[0],
            self.spec.g,
            self.spec.system.as_str()
        )
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .downcast::<PyPendulum>()
            .is_ok_and(|o| o.get().spec == self.spec)
    }
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(PyObject, PyObject)> {
        let py = slf.py();
        let s = &slf.get().spec;
        let cls = slf.get_type().into_any().unbind();
        let args = (s.l[0], s.g, s.system.as_str())
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((cls, args))
    }
}

/// A chain of `len(l)` links on a cart (a double pendulum, a crane's hook and load, …):
/// lengths `l` (m) and masses `m` (kg, one per link; default 1 kg each — only ratios matter),
/// cart outward; gravity `g`; `system` "inverted" or "hanging". One link is the single
/// pendulum. Raises ValueError for lengths or masses that are not positive and finite, or
/// counts that differ.
#[pyclass(frozen, module = "sta", name = "Chain")]
#[derive(Clone)]
struct PyChain {
    spec: PlantSpec,
}

#[pymethods]
impl PyChain {
    #[new]
    #[pyo3(signature = (l, m = None, g = STANDARD_GRAVITY, system = "inverted"))]
    fn new(l: Vec<f64>, m: Option<Vec<f64>>, g: f64, system: &str) -> PyResult<Self> {
        let spec = PlantSpec::chain(l, m.unwrap_or_default())
            .with_gravity(g)
            .with_system(system_of(system)?);
        Ok(Self {
            spec: checked(spec)?,
        })
    }

    /// Link lengths, m, cart outward.
    #[getter]
    fn l(&self) -> Vec<f64> {
        self.spec.l.clone()
    }
    /// Masses, kg, cart outward.
    #[getter]
    fn m(&self) -> Vec<f64> {
        self.spec.masses()
    }
    /// Gravity, m/s².
    #[getter]
    fn g(&self) -> f64 {
        self.spec.g
    }
    /// "inverted" or "hanging".
    #[getter]
    fn system(&self) -> &'static str {
        self.spec.system.as_str()
    }
    /// Number of links.
    #[getter]
    fn links(&self) -> usize {
        self.spec.links()
    }
    /// The plant's default ansatz: the unique polynomial design of degree 4N+3 (poly:11 for
    /// two links).
    fn default_ansatz(&self) -> String {
        self.spec.default_ansatz()
    }
    fn __repr__(&self) -> String {
        format!(
            "Chain(l={:?}, m={:?}, g={}, system='{}')",
            self.spec.l,
            self.spec.masses(),
            self.spec.g,
            self.spec.system.as_str()
        )
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .downcast::<PyChain>()
            .is_ok_and(|o| o.get().spec == self.spec)
    }
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(PyObject, PyObject)> {
        let py = slf.py();
        let s = &slf.get().spec;
        let cls = slf.get_type().into_any().unbind();
        let args = (s.l.clone(), s.masses(), s.g, s.system.as_str())
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((cls, args))
    }
}

/// The plant of a call: a Pendulum or Chain object, or the keywords l, m, g, system.
fn plant_spec(
    plant: Option<&Bound<'_, PyAny>>,
    l: Option<&Bound<'_, PyAny>>,
    m: Option<&Bound<'_, PyAny>>,
    g: Option<f64>,
    system: Option<&str>,
) -> PyResult<PlantSpec> {
    if let Some(p) = plant.filter(|p| !p.is_none()) {
        if l.is_some() || m.is_some() || g.is_some() || system.is_some() {
            return Err(PyValueError::new_err(
                "give a plant object or the keywords l, m, g, system, not both",
            ));
        }
        if let Ok(p) = p.downcast::<PyPendulum>() {
            return Ok(p.get().spec.clone());
        }
        if let Ok(p) = p.downcast::<PyChain>() {
            return Ok(p.get().spec.clone());
        }
        return Err(PyValueError::new_err(format!(
            "invalid plant: a sta.Pendulum or sta.Chain, not {}",
            p.get_type().name()?
        )));
    }
    let Some(l) = l.filter(|l| !l.is_none()) else {
        return Err(PyValueError::new_err(
            "a plant needs a length: give l= (m; a list for a chain) or a sta.Pendulum / sta.Chain",
        ));
    };
    let spec = PlantSpec::chain(lengths("l", l)?, masses("m", m)?)
        .with_gravity(g.unwrap_or(STANDARD_GRAVITY))
        .with_system(system_of(system.unwrap_or("inverted"))?);
    checked(spec)
}

// ---------------------------------------------------------------------------------------
// design choice and simulator

/// The design choice of the keywords (the CLI's names).
#[allow(clippy::too_many_arguments)]
fn choice(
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

fn simulator(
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

/// The simulated plant: the design's with `plant_l`, `plant_m`, `plant_g` applied.
fn true_plant(
    design: &PlantSpec,
    plant_l: Option<&Bound<'_, PyAny>>,
    plant_m: Option<&Bound<'_, PyAny>>,
    plant_g: Option<f64>,
) -> PyResult<PlantSpec> {
    let mut p = design.clone();
    if let Some(l) = plant_l.filter(|l| !l.is_none()) {
        p.l = lengths("plant_l", l)?;
    }
    if let Some(m) = plant_m.filter(|m| !m.is_none()) {
        p.m = masses("plant_m", Some(m))?;
    }
    if let Some(g) = plant_g {
        p.g = g;
    }
    if p.l.len() != design.l.len() {
        return Err(PyValueError::new_err(format!(
            "invalid plant_l: {} lengths for a design of {} links",
            p.l.len(),
            design.l.len()
        )));
    }
    p.build().map_err(|e| {
        let msg = e
            .to_string()
            .replace("invalid l ", "invalid plant_l ")
            .replace("invalid g ", "invalid plant_g ")
            .replace("invalid m ", "invalid plant_m ");
        if e.is_input_error() {
            PyValueError::new_err(msg)
        } else {
            NoSolution::new_err(msg)
        }
    })?;
    Ok(p)
}

// ---------------------------------------------------------------------------------------
// the protocol

/// A designed move: the cart trajectory x0(t) on [0, duration] and the angles the design
/// predicts, made by sta.design(...). Sample it with .sample(t); describe it with .report
/// (the keys of `sta design --format json`) or .to_json(). Picklable (it is designed again
/// from its description, which is deterministic), so it can be sent to Dask workers.
#[pyclass(frozen, module = "sta", name = "Protocol")]
struct PyProtocol {
    designed: Arc<Designed>,
    spec: DesignSpec,
}

impl PyProtocol {
    fn make(py: Python<'_>, spec: DesignSpec) -> PyResult<Self> {
        let designed = py
            .allow_threads(|| sta_design::design(&spec))
            .map_err(design_err)?;
        Ok(Self {
            designed: Arc::new(designed),
            spec,
        })
    }

    fn report_value(&self) -> Result<Value, DesignError> {
        let figures = measured(self.designed.motion())?;
        Ok(design_report(
            &self.designed,
            &figures,
            design_params(&self.spec),
        ))
    }
}

#[pymethods]
impl PyProtocol {
    /// Duration tf, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.designed.motion().duration()
    }
    /// Displacement d, m.
    #[getter]
    fn d(&self) -> f64 {
        self.spec.d
    }
    /// The design's label: the ansatz name, "(robust)" when robust.
    #[getter]
    fn label(&self) -> String {
        let name = self.designed.name();
        if self.spec.choice.robust && !name.contains("robust") {
            format!("{name} (robust)")
        } else {
            name
        }
    }
    /// Number of links (angles) of the design plant.
    #[getter]
    fn links(&self) -> usize {
        self.designed.motion().plant().coordinates()
    }
    /// Whether it is an exact-model design (ansatz "exact" or "exact:BASIS").
    #[getter]
    fn is_exact(&self) -> bool {
        self.designed.is_exact()
    }
    /// The design plant (a sta.Pendulum or sta.Chain).
    #[getter]
    fn plant(&self, py: Python<'_>) -> PyResult<PyObject> {
        let spec = self.spec.plant.clone();
        if spec.links() == 1 {
            Ok(Py::new(py, PyPendulum { spec })?.into_any())
        } else {
            Ok(Py::new(py, PyChain { spec })?.into_any())
        }
    }
    /// The design description (plant, d, tf, choice) as a dict; sta.Protocol.from_spec(...)
    /// designs it again.
    #[getter]
    fn spec(&self, py: Python<'_>) -> PyResult<PyObject> {
        to_py(py, &serde_json::to_value(&self.spec).unwrap_or(Value::Null))
    }
    /// The design's report as a dict: the keys of `sta design --format json` (coefficients,
    /// conditions, condition_number, the optimiser's report, the cart figures
    /// peak_velocity_m_s, peak_acceleration_m_s2, peak_jerk_m_s3, cart_min_m, cart_max_m,
    /// cart_final_m, and params).
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<PyObject> {
        let v = py
            .allow_threads(|| self.report_value())
            .map_err(design_err)?;
        to_py(py, &v)
    }
    /// The report (see .report) as a JSON string.
    #[pyo3(signature = (indent = None))]
    fn to_json(&self, py: Python<'_>, indent: Option<usize>) -> PyResult<String> {
        let v = py
            .allow_threads(|| self.report_value())
            .map_err(design_err)?;
        let s = match indent {
            None => serde_json::to_string(&v),
            Some(_) => serde_json::to_string_pretty(&v),
        };
        s.map_err(|e| NoSolution::new_err(e.to_string()))
    }
    /// The protocol of a design description (a dict as returned by .spec).
    #[staticmethod]
    fn from_spec(py: Python<'_>, spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        let s: String = py
            .import("json")?
            .call_method1("dumps", (spec,))?
            .extract()?;
        let spec: DesignSpec = serde_json::from_str(&s)
            .map_err(|e| PyValueError::new_err(format!("invalid design description: {e}")))?;
        Self::make(py, spec)
    }

    /// Samples the move at the times `t` (s; any 1-D array-like, converted to float64).
    ///
    /// Returns a dict of numpy arrays: "t" (a copy of t), "x" (cart position, m), "v" (m/s),
    /// "a" (m/s²), "jerk" (m/s³), each of shape (len(t),), and "angles" of shape
    /// (len(t), links): the angles the design predicts (rad; the linear model's for a linear
    /// design, the exact model's for an exact one), link 1 at the cart first. Outside
    /// [0, duration] the cart is at rest at its end. Evaluated in Rust in parallel, without
    /// the GIL: about a microsecond a sample for a linear design; an exact design integrates
    /// the cart's position at each instant (about 0.1 ms a sample).
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ts: Vec<f64> = t.as_array().iter().copied().collect();
        let motion = self.designed.motion();
        let k = motion.plant().coordinates();
        let (x, v, a, j, angles) = py.allow_threads(|| sample_motion(motion, &ts, k));
        let out = PyDict::new(py);
        let n = ts.len();
        let angles = Array2::from_shape_vec((n, k), angles)
            .map_err(|e| NoSolution::new_err(e.to_string()))?;
        out.set_item("t", PyArray1::from_vec(py, ts))?;
        out.set_item("x", PyArray1::from_vec(py, x))?;
        out.set_item("v", PyArray1::from_vec(py, v))?;
        out.set_item("a", PyArray1::from_vec(py, a))?;
        out.set_item("jerk", PyArray1::from_vec(py, j))?;
        out.set_item("angles", angles.into_pyarray(py))?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "Protocol(label='{}', d={}, tf={}, links={})",
            self.label(),
            self.spec.d,
            self.spec.tf,
            self.links()
        )
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(PyObject, PyObject)> {
        let py = slf.py();
        let spec = serde_json::to_string(&slf.get().spec)
            .map_err(|e| NoSolution::new_err(e.to_string()))?;
        let f = py
            .import("sta._sta")?
            .getattr("_protocol_from_json")?
            .unbind();
        let args = PyTuple::new(py, [spec])?.into_any().unbind();
        Ok((f, args))
    }
}

type Samples = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Cart state and predicted angles at every `ts`, in parallel chunks.
fn sample_motion(motion: &dyn CartMotion, ts: &[f64], k: usize) -> Samples {
    const CHUNK: usize = 8192;
    let n = ts.len();
    let (mut x, mut v, mut a, mut j) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut angles = vec![0.0; n * k];
    x.par_chunks_mut(CHUNK)
        .zip(v.par_chunks_mut(CHUNK))
        .zip(a.par_chunks_mut(CHUNK))
        .zip(j.par_chunks_mut(CHUNK))
        .zip(angles.par_chunks_mut(CHUNK * k.max(1)))
        .enumerate()
        .for_each(|(c, ((((xc, vc), ac), jc), qc))| {
            let mut buf = vec![[0.0; 3]; k];
            for i in 0..xc.len() {
                let t = ts[c * CHUNK + i];
                let s = motion.cart(t);
                xc[i] = s.position;
                vc[i] = s.velocity;
                ac[i] = s.acceleration;
                jc[i] = s.jerk;
                if k > 0 {
                    motion.reference(t, &mut buf);
                    for q in 0..k {
                        qc[i * k + q] = buf[q][0];
                    }
                }
            }
        });
    (x, v, a, j, angles)
}

/// Unpickles a Protocol (its design description as JSON).
#[pyfunction]
fn _protocol_from_json(py: Python<'_>, spec: &str) -> PyResult<PyProtocol> {
    let spec: DesignSpec = serde_json::from_str(spec)
        .map_err(|e| PyValueError::new_err(format!("invalid design description: {e}")))?;
    PyProtocol::make(py, spec)
}

// ---------------------------------------------------------------------------------------
// design and simulate

/// Designs a move of the cart by `d` metres in `tf` seconds; returns a Protocol.
///
/// The plant is a sta.Pendulum / sta.Chain given first, or the keywords `l` (m; a list for a
/// chain, cart outward), `m` (kg per link, default 1 each), `g` (m/s², default 9.81) and
/// `system` ("inverted", the default, or "hanging"). The design choice has the command line's
/// names: `ansatz` ("poly7", "poly:N", "fourier:N", "bernstein:N", "exact", "exact:BASIS";
/// default the plant's unique polynomial design, poly7 for one link), `objective`
/// ("accel-energy" or "peak-accel"), `robust` (first-order insensitive to a common length
/// error), and the limits `v_max` (m/s), `a_max` (m/s²), `j_max` (m/s³), `x_min`, `x_max` (m),
/// `theta_max` (deg, every link). An objective, a limit or `robust` runs the optimiser.
///
/// Raises ValueError for bad values or names and for limits proven infeasible, NoSolution when
/// the design fails numerically or finds no solution (e.g. an exact design that does not
/// converge).
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d, tf,
    ansatz = None, objective = None, robust = false, v_max = None, a_max = None, j_max = None,
    x_min = None, x_max = None, theta_max = None))]
#[allow(clippy::too_many_arguments)]
fn design(
    py: Python<'_>,
    plant: Option<&Bound<'_, PyAny>>,
    l: Option<&Bound<'_, PyAny>>,
    m: Option<&Bound<'_, PyAny>>,
    g: Option<f64>,
    system: Option<&str>,
    d: f64,
    tf: f64,
    ansatz: Option<String>,
    objective: Option<&str>,
    robust: bool,
    v_max: Option<f64>,
    a_max: Option<f64>,
    j_max: Option<f64>,
    x_min: Option<f64>,
    x_max: Option<f64>,
    theta_max: Option<f64>,
) -> PyResult<PyProtocol> {
    let plant = plant_spec(plant, l, m, g, system)?;
    let choice = choice(
        ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
    )?;
    PyProtocol::make(py, DesignSpec::new(plant, d, tf).with_choice(choice))
}

/// Simulates a move on the exact nonlinear model (and the linear one); returns a dict.
///
/// The move is a sta.Protocol given first, or designed here from the keywords of
/// sta.design (plant, `d`, `tf`, `ansatz`, `objective`, `robust`, limits). The simulated
/// plant is the design's, or another one: `plant_l` (m; a list for a chain), `plant_m`,
/// `plant_g`. Integrator: `rtol` (1e-10), `atol` (1e-12), `method` ("dop853", "dopri5",
/// "dop853-ode-solvers"), `high_accuracy` (integrate the deviation from the designed angles;
/// always so for an exact design, as the command line does), `error_estimate` (a second run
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
/// A fall is reported as "fell": True; with `raise_on_fall=True` it raises sta.Fell instead
/// (attributes fell_at_s and result). ValueError for bad input, NoSolution when the design or
/// the integration fails.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d = None,
    tf = None, ansatz = None, objective = None, robust = false, v_max = None, a_max = None,
    j_max = None, x_min = None, x_max = None, theta_max = None, rtol = 1e-10, atol = 1e-12,
    method = "dop853", high_accuracy = false, plant_l = None, plant_m = None, plant_g = None,
    error_estimate = false, trace_points = None, raise_on_fall = false))]
#[allow(clippy::too_many_arguments)]
fn simulate(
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
) -> PyResult<PyObject> {
    let sim = simulator(rtol, atol, method, high_accuracy, error_estimate)?;
    if let Some(n) = trace_points {
        count("trace_points", n, 2, MAX_TRACE_POINTS)?;
    }
    // a Protocol designed before, or a description to design now
    let given = plant.and_then(|p| p.downcast::<PyProtocol>().ok());
    let owned;
    let protocol: &PyProtocol = match given {
        Some(p) => {
            let design_keys = [l.is_some(), m.is_some(), g.is_some(), system.is_some()]
                .into_iter()
                .chain([
                    d.is_some(),
                    tf.is_some(),
                    ansatz.is_some(),
                    objective.is_some(),
                ])
                .chain([robust, v_max.is_some(), a_max.is_some(), j_max.is_some()])
                .chain([x_min.is_some(), x_max.is_some(), theta_max.is_some()]);
            if design_keys.into_iter().any(|b| b) {
                return Err(PyValueError::new_err(
                    "a Protocol is already designed: give no design keywords (l, d, tf, ansatz, limits, …) with it",
                ));
            }
            p.get()
        }
        None => {
            let (Some(d), Some(tf)) = (d, tf) else {
                return Err(PyValueError::new_err(
                    "simulate needs d= and tf= (or a sta.Protocol from sta.design)",
                ));
            };
            let spec = plant_spec(plant, l, m, g, system)?;
            let choice = choice(
                ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
            )?;
            owned = PyProtocol::make(py, DesignSpec::new(spec, d, tf).with_choice(choice))?;
            &owned
        }
    };
    let true_spec = true_plant(&protocol.spec.plant, plant_l, plant_m, plant_g)?;
    let truth = true_spec.build().map_err(design_err)?;
    let sim = for_design(sim, protocol.designed.is_exact())?;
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

// ---------------------------------------------------------------------------------------
// tracking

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
    fn plant(&self) -> &dyn sta_core::Plant {
        self.0.motion().plant()
    }
    fn label(&self) -> String {
        self.0.motion().label()
    }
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

/// Per-run figures as numpy arrays: a column of booleans as a bool array, any other as float64
/// with NaN where the figure is undefined (null in JSON).
fn columns_dict<'py>(
    py: Python<'py>,
    columns: serde_json::Map<String, Value>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (controller, figures) in columns {
        let Value::Object(figures) = figures else {
            continue;
        };
        let d = PyDict::new(py);
        for (name, column) in figures {
            let Value::Array(values) = column else {
                continue;
            };
            if values.iter().all(Value::is_boolean) {
                let v: Vec<bool> = values.iter().map(|x| x.as_bool() == Some(true)).collect();
                d.set_item(name, PyArray1::from_vec(py, v))?;
            } else {
                let v: Vec<f64> = values
                    .iter()
                    .map(|x| x.as_f64().unwrap_or(f64::NAN))
                    .collect();
                d.set_item(name, PyArray1::from_vec(py, v))?;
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
/// The move is a sta.Protocol given first, or designed here from the keywords of sta.design.
/// Here `a_max` (m/s²) is the saturation of the commanded acceleration |x0''|, a property of
/// the drive: a move designed from keywords is designed without that limit. The true plant is
/// the design's, or `plant_l`, `plant_m`, `plant_g`. Feedback: `settle` (s held by the LQR
/// after tf, 2), `q_cart`, `q_angle`, `r` (weights on the plant's own scales, 1). Errors:
/// `theta0_deg` (initial angle per link), `noise_deg` (on the measured angles), `seed`,
/// `rate` (controller rate, Hz, zero-order hold; continuous when None, 1000 Hz when noise or a
/// delay is asked for), `delay_ms`, `push_at` (s) with `push_rad_s` (a kick on the last link).
/// Monte Carlo: `runs` (1 to 1000000), `l_error_std` (relative, a common length error),
/// `theta0_std_deg`, `success_deg` (1).
///
/// The dict has the keys of `sta track --format json`. One run: "open_loop", "tracked",
/// "lqr_only" (each "fictitious_angle_deg" at tf, "fictitious_angle_settled_deg", "fell",
/// "fell_at_s", "cart_final_error_m", "peak_acceleration_m_s2", "cart_min_m", "cart_max_m",
/// "max_abs_theta_deg", "saturated_fraction"; None where undefined) and "params". A Monte
/// Carlo: "runs", "seed", "uncertainty", "success_deg", "success_rate", "fell_rate",
/// "quantiles" (p50/p95/max of every figure per controller) and "params", and also "per_run":
/// per controller, every figure as a numpy array of one value per run (NaN where undefined;
/// "fell" a bool array).
///
/// A fall is reported ("fell": True), not raised; with `raise_on_fall=True` (one run only) a
/// fall of the tracked run raises sta.Fell (attributes fell_at_s and result). ValueError for
/// bad input, NoSolution when the design, the Riccati equation or an integration fails.
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d = None,
    tf = None, ansatz = None, objective = None, robust = false, v_max = None, a_max = None,
    j_max = None, x_min = None, x_max = None, theta_max = None, plant_l = None, plant_m = None,
    plant_g = None, settle = 2.0, q_cart = 1.0, q_angle = 1.0, r = 1.0, theta0_deg = None,
    noise_deg = 0.0, seed = 0, rate = None, delay_ms = 0.0, push_at = None, push_rad_s = None,
    runs = None, l_error_std = 0.0, theta0_std_deg = 0.0, success_deg = 1.0,
    raise_on_fall = false))]
#[allow(clippy::too_many_arguments)]
fn track(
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
    settle: f64,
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
    runs: Option<usize>,
    l_error_std: f64,
    theta0_std_deg: f64,
    success_deg: f64,
    raise_on_fall: bool,
) -> PyResult<PyObject> {
    let push = match (push_at, push_rad_s) {
        (Some(at), Some(w)) => Some((at, w)),
        (None, None) => None,
        _ => {
            return Err(PyValueError::new_err(
                "push_at and push_rad_s go together: give both or neither",
            ))
        }
    };
    if let Some(n) = runs {
        count("runs", n, 1, sta_track::MAX_RUNS)?;
        if raise_on_fall {
            return Err(PyValueError::new_err(
                "raise_on_fall is for one run: a Monte Carlo reports its falls in fell_rate",
            ));
        }
    }
    let options = TrackOptions {
        settle,
        q_cart,
        q_angle,
        r,
        theta0_deg: per_link_deg("theta0_deg", theta0_deg)?,
        noise_deg,
        seed,
        rate,
        delay_ms,
        push,
    };
    // a Protocol designed before, or a description to design now (without the saturation)
    let given = plant.and_then(|p| p.downcast::<PyProtocol>().ok());
    let owned;
    let protocol: &PyProtocol = match given {
        Some(p) => {
            let design_keys = [l.is_some(), m.is_some(), g.is_some(), system.is_some()]
                .into_iter()
                .chain([
                    d.is_some(),
                    tf.is_some(),
                    ansatz.is_some(),
                    objective.is_some(),
                ])
                .chain([robust, v_max.is_some(), j_max.is_some()])
                .chain([x_min.is_some(), x_max.is_some(), theta_max.is_some()]);
            if design_keys.into_iter().any(|b| b) {
                return Err(PyValueError::new_err(
                    "a Protocol is already designed: give no design keywords (l, d, tf, ansatz, limits, …) with it; a_max is the command's saturation",
                ));
            }
            p.get()
        }
        None => {
            let (Some(d), Some(tf)) = (d, tf) else {
                return Err(PyValueError::new_err(
                    "track needs d= and tf= (or a sta.Protocol from sta.design)",
                ));
            };
            let spec = plant_spec(plant, l, m, g, system)?;
            let choice = choice(
                ansatz, objective, robust, v_max, None, j_max, x_min, x_max, theta_max,
            )?;
            owned = PyProtocol::make(py, DesignSpec::new(spec, d, tf).with_choice(choice))?;
            &owned
        }
    };
    let true_spec = true_plant(&protocol.spec.plant, plant_l, plant_m, plant_g)?;
    let truth = true_spec.build().map_err(design_err)?;
    let params = track_params(&protocol.spec, &true_spec);
    let motion: Arc<dyn CartMotion> = Arc::new(SharedMotion(protocol.designed.clone()));
    let trial = options.trial(a_max);
    let run = py.allow_threads(|| -> Result<_, TrackError> {
        let tracking = options.tracking(motion)?;
        match runs {
            None => {
                let c = tracking.compare(&*truth, &trial)?;
                let fell_at = c
                    .tracked
                    .fell
                    .then(|| c.tracked.fell_at_s.unwrap_or(f64::NAN));
                Ok((comparison_json(&c, params), None, fell_at))
            }
            Some(n) => {
                let mc = MonteCarlo::default()
                    .runs(n)
                    .seed(seed)
                    .l_error_std(l_error_std)
                    .theta0_std_deg(theta0_std_deg)
                    .success_deg(success_deg);
                let all = mc.comparisons(&tracking, &*truth, &trial, &|_, _| {})?;
                let report = monte_carlo_json(&mc.summarise(&all), params);
                Ok((report, Some(per_run_columns(&all)), None))
            }
        }
    });
    let (report, columns, fell_at) = run.map_err(track_err)?;
    let result = to_py(py, &report)?;
    if let Some(columns) = columns {
        let dict = result.bind(py).downcast::<PyDict>()?.clone();
        dict.set_item("per_run", columns_dict(py, columns)?)?;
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

// ---------------------------------------------------------------------------------------
// sweeps

/// What a sweep or search designs and simulates: the case (design model, simulated plant, d)
/// and the checked designer.
struct SweepSetup {
    case: sta_sweep::Case,
    truth_spec: PlantSpec,
    designer: Designer,
}

fn sweep_setup(
    model: PlantSpec,
    truth_spec: PlantSpec,
    d: f64,
    choice: DesignChoice,
) -> PyResult<SweepSetup> {
    let case = sta_sweep::Case::new(model.clone(), d)
        .and_then(|c| c.with_plant(truth_spec.clone()))
        .map_err(sweep_err)?;
    let designer = Designer::new(choice).map_err(design_err)?;
    // a choice no move could meet (a basis without room for robustness, an option the method
    // does not take) is an error once, not one failed point per duration
    designer.check_structure(&model).map_err(design_err)?;
    Ok(SweepSetup {
        case,
        truth_spec,
        designer,
    })
}

fn sweep_err(e: sta_sweep::SweepError) -> PyErr {
    use sta_sweep::SweepError as S;
    match e {
        S::Sim(s) => sim_err(s),
        S::Core(c) if c.is_numerical() => NoSolution::new_err(c.to_string()),
        e => PyValueError::new_err(e.to_string()),
    }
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

fn plant_params(p: &PlantSpec) -> (Value, Value) {
    if p.l.len() == 1 {
        (json!(p.l[0]), json!(p.g))
    } else {
        (json!(p.l), json!(p.g))
    }
}

fn opt(v: Option<f64>) -> Value {
    v.map_or(Value::Null, sta_design::report::finite_or_null)
}

fn status_str(p: &sta_sweep::SweepPoint) -> String {
    match &p.status {
        sta_sweep::Status::Ok => "ok".into(),
        sta_sweep::Status::Fell => "fell".into(),
        sta_sweep::Status::OutOfRange => "out_of_range".into(),
        sta_sweep::Status::Failed(r) => format!("failed: {r}"),
    }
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
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d, tf_min,
    tf_max, points = 50, ansatz = None, objective = None, robust = false, v_max = None,
    a_max = None, j_max = None, x_min = None, x_max = None, theta_max = None, rtol = 1e-10,
    atol = 1e-12, method = "dop853", high_accuracy = false, plant_l = None, plant_g = None))]
#[allow(clippy::too_many_arguments)]
fn sweep(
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
) -> PyResult<PyObject> {
    let spec = plant_spec(plant, l, m, g, system)?;
    let truth_spec = true_plant(&spec, plant_l, None, plant_g)?;
    let sim = simulator(rtol, atol, method, high_accuracy, false)?;
    count("points", points, 1, MAX_POINTS)?;
    positive("tf_min", tf_min)?;
    positive("tf_max", tf_max)?;
    let choice = choice(
        ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
    )?;
    let sim = for_design(sim, is_exact(&choice))?;
    let setup = sweep_setup(spec, truth_spec, d, choice)?;
    let tfs = sta_sweep::Grid::new("tf", tf_min, tf_max, points)
        .map_err(sweep_err)?
        .values();
    let pts = py
        .allow_threads(|| sta_sweep::sweep_tf(&setup.designer, &setup.case, &tfs, &sim))
        .map_err(sweep_err)?;
    let s = sim.settings();
    let model = &setup.case.model;
    let (l, g) = plant_params(model);
    let (pl, pg) = plant_params(&setup.truth_spec);
    let v = json!({
        "points": pts.iter().map(|p| json!({
            "tf_s": p.tf,
            "fictitious_angle_deg": opt(p.fictitious_angle_deg),
            "theta_final_rad": opt(p.theta_final),
            "theta_dot_final_rad_s": opt(p.theta_dot_final),
            "fell": p.fell(),
            "fell_at_s": opt(p.fell_at),
            "status": status_str(p),
        })).collect::<Vec<_>>(),
        "params": {
            "l": l, "g": g, "system": model.system.as_str(),
            "d": d, "ansatz": setup.designer.label(model), "plant_l": pl, "plant_g": pg,
            "method": s.method.as_str(), "rtol": s.rtol, "atol": s.atol,
        },
    });
    to_py(py, &v)
}

/// The duration of least Θ for the move by `d`: a scan of `scan_points` durations over
/// [`tf_min`, `tf_max`] (default ω tf from 1 to 25; 4 points per unit of ω tf), every local
/// minimum refined to `xtol` s by Brent's method; returns a dict.
///
/// Plant, design and integrator keywords as in sta.simulate; any plant (ω is the slowest mode's). The dict has the keys of `sta optimal-tf --format json`:
/// "tf_opt_s",
/// "omega_tf_opt", "fictitious_angle_deg" (None when every duration falls or is out of range),
/// "local_minima" (dicts "tf_s", "omega_tf", "fictitious_angle_deg"), "simulations", "params".
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d,
    tf_min = None, tf_max = None, scan_points = None, xtol = 1e-6,
    ansatz = None, objective = None, robust = false, v_max = None, a_max = None, j_max = None,
    x_min = None, x_max = None, theta_max = None, rtol = 1e-10, atol = 1e-12,
    method = "dop853", high_accuracy = false, plant_l = None, plant_g = None))]
#[allow(clippy::too_many_arguments)]
fn optimal_tf(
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
) -> PyResult<PyObject> {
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
    let sim = for_design(sim, is_exact(&choice))?;
    let setup = sweep_setup(spec, truth_spec, d, choice)?;
    let search = sta_sweep::TfSearch::new(tf_min, tf_max, points, xtol).map_err(sweep_err)?;
    let r = py
        .allow_threads(|| sta_sweep::optimal_tf(&setup.designer, &setup.case, &search, &sim))
        .map_err(sweep_err)?;
    let s = sim.settings();
    let minima: Vec<Value> = r
        .local_minima
        .iter()
        .map(|m| json!({"tf_s": m.tf, "omega_tf": m.tf * omega, "fictitious_angle_deg": opt(m.theta)}))
        .collect();
    let model = &setup.case.model;
    let (l, g) = plant_params(model);
    let (pl, pg) = plant_params(&setup.truth_spec);
    let v = json!({
        "tf_opt_s": opt(r.tf_opt),
        "omega_tf_opt": opt(r.tf_opt.map(|t| t * omega)),
        "fictitious_angle_deg": opt(r.theta),
        "local_minima": minima,
        "simulations": r.evaluations,
        "params": {
            "l": l, "g": g, "system": model.system.as_str(),
            "d": d, "ansatz": setup.designer.label(model), "tf_min_s": tf_min, "tf_max_s": tf_max,
            "scan_points": points, "xtol_s": xtol, "plant_l": pl,
            "plant_g": pg, "rtol": s.rtol, "atol": s.atol,
        },
    });
    to_py(py, &v)
}

/// The native module of the `sta` package.
#[pymodule]
fn _sta(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyPendulum>()?;
    m.add_class::<PyChain>()?;
    m.add_class::<PyProtocol>()?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(optimal_tf, m)?)?;
    m.add_function(wrap_pyfunction!(track, m)?)?;
    m.add_function(wrap_pyfunction!(_protocol_from_json, m)?)?;
    m.add("NoSolution", py.get_type::<NoSolution>())?;
    m.add("Fell", py.get_type::<Fell>())?;
    m.add("STANDARD_GRAVITY", STANDARD_GRAVITY)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
