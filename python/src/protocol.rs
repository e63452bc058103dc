//! The `Protocol` class (a designed move), its sampling in parallel without the GIL, its
//! unpickling, and `sta.design`, which makes one.

use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rayon::prelude::*;
use sta_core::CartMotion;
use sta_design::report::{checked_design_report, DesignReport};
use sta_design::{DesignError, DesignSpec, Designed, DEFAULT_THETA_FINAL_MAX_DEG};

use crate::convert::to_py;
use crate::errors::{design_err, NoSolution};
use crate::plants::{plant_spec, PyChain, PyPendulum};
use crate::settings::choice;

/// A designed move: the cart trajectory x0(t) on [0, duration] and the angles the design
/// predicts, made by sta.design(...). Sample it with .sample(t); describe it with .report
/// (the keys of `sta design --format json`) or .to_json(). Picklable (it is designed again
/// from its description, which is deterministic), so it can be sent to Dask workers.
#[pyclass(frozen, module = "sta", name = "Protocol")]
pub(crate) struct PyProtocol {
    pub(crate) designed: Arc<Designed>,
    pub(crate) spec: DesignSpec,
}

impl PyProtocol {
    pub(crate) fn make(py: Python<'_>, spec: DesignSpec) -> PyResult<Self> {
        let designed = py
            .allow_threads(|| sta_design::design(&spec))
            .map_err(design_err)?;
        Ok(Self {
            designed: Arc::new(designed),
            spec,
        })
    }

    fn report_value(&self) -> Result<DesignReport, DesignError> {
        checked_design_report(&self.designed, &self.spec, DEFAULT_THETA_FINAL_MAX_DEG)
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
    /// The design plant (a sta.Pendulum, sta.Chain or sta.Plant of another kind).
    #[getter]
    fn plant(&self, py: Python<'_>) -> PyResult<PyObject> {
        let spec = self.spec.plant.clone();
        let point_masses = spec.parameter_names().all(|n| n == "l" || n == "m");
        if spec.kind != sta_design::CHAIN {
            Ok(Py::new(py, crate::plants::PyPlant { spec })?.into_any())
        } else if spec.links() == 1 && point_masses {
            Ok(Py::new(py, PyPendulum { spec })?.into_any())
        } else {
            Ok(Py::new(py, PyChain { spec })?.into_any())
        }
    }
    /// The design description (plant, d, tf, choice) as a dict; sta.Protocol.from_spec(...)
    /// designs it again.
    #[getter]
    fn spec(&self, py: Python<'_>) -> PyResult<PyObject> {
        to_py(py, &self.spec)
    }
    /// The design's report as a dict: the keys of `sta design --format json`, from the same
    /// report (coefficients, conditions, condition_number, the optimiser's report, the cart
    /// figures peak_velocity_m_s, peak_acceleration_m_s2, peak_jerk_m_s3, cart_min_m,
    /// cart_max_m, cart_final_m, label, links, exact_check — Θ on the exact model against
    /// the default tolerance of 1 deg — and params).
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

    /// Samples the move at the times `t` (s; a number, or any 1-D array-like: a list, a numpy
    /// array, converted to float64).
    ///
    /// For a number, returns the values at that instant: a dict of floats "t", "x", "v", "a",
    /// "jerk" and "angles" as a numpy array of one angle per link. Otherwise:
    /// Returns a dict of numpy arrays: "t" (a copy of t), "x" (cart position, m), "v" (m/s),
    /// "a" (m/s²), "jerk" (m/s³), each of shape (len(t),), and "angles" of shape
    /// (len(t), links): the angles the design predicts (rad; the linear model's for a linear
    /// design, the exact model's for an exact one), link 1 at the cart first. Outside
    /// [0, duration] the cart is at rest at its end. Evaluated in Rust in parallel, without
    /// the GIL: about a microsecond a sample for a linear design; an exact design integrates
    /// the cart's position at each instant (about 0.1 ms a sample).
    fn sample<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        // a number (a float, an int, a numpy scalar or 0-d array) has no length: a 0-d array
        // has a `__len__` that raises
        if t.len().is_err() {
            let at: f64 = t.extract().map_err(|_| {
                PyValueError::new_err(
                    "invalid t: a time in s, or a 1-D array-like of times (a list, a numpy array)",
                )
            })?;
            let motion = self.designed.motion();
            let k = motion.plant().coordinates();
            let (x, v, a, j, angles) = sample_motion(motion, &[at], k);
            let out = PyDict::new(py);
            out.set_item("t", at)?;
            out.set_item("x", x[0])?;
            out.set_item("v", v[0])?;
            out.set_item("a", a[0])?;
            out.set_item("jerk", j[0])?;
            out.set_item("angles", PyArray1::from_vec(py, angles))?;
            return Ok(out);
        }
        let t: PyArrayLike1<'py, f64, AllowTypeChange> = t.extract().map_err(|_| {
            PyValueError::new_err(
                "invalid t: a time in s, or a 1-D array-like of times (a list, a numpy array)",
            )
        })?;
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

/// The protocol `simulate` or `track` works on: `given` (a Protocol passed in place of the
/// plant), which then takes no design keyword (`keywords`: whether any was given, the start
/// and end states `ends` too; `refusal` completes the error), or one designed now from `d`,
/// `tf`, `ends` and the `design` closure's plant and choice, kept in `owned`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn given_or_designed<'a>(
    py: Python<'_>,
    given: Option<&'a Bound<'_, PyProtocol>>,
    owned: &'a mut Option<PyProtocol>,
    keywords: bool,
    refusal: &str,
    command: &str,
    (d, tf): (Option<f64>, Option<f64>),
    ends: &crate::boundary::Ends,
    design: impl FnOnce() -> PyResult<(sta_design::PlantSpec, sta_design::DesignChoice)>,
) -> PyResult<&'a PyProtocol> {
    if let Some(p) = given {
        if keywords || ends.given() {
            return Err(PyValueError::new_err(format!(
                "a Protocol is already designed: give no design keywords (l, d, tf, ansatz, limits, …) with it{refusal}"
            )));
        }
        return Ok(p.get());
    }
    let (Some(d), Some(tf)) = (d, tf) else {
        return Err(PyValueError::new_err(format!(
            "{command} needs d= and tf= (or a sta.Protocol from sta.design)"
        )));
    };
    let (spec, choice) = design()?;
    let boundary = ends.boundary(d, spec.links())?;
    let spec = DesignSpec::new(spec, d, tf).with_choice(choice);
    Ok(owned.insert(PyProtocol::make(
        py,
        match boundary {
            Some(b) => spec.with_boundary(b),
            None => spec,
        },
    )?))
}

/// Unpickles a Protocol (its design description as JSON).
#[pyfunction]
pub(crate) fn _protocol_from_json(py: Python<'_>, spec: &str) -> PyResult<PyProtocol> {
    let spec: DesignSpec = serde_json::from_str(spec)
        .map_err(|e| PyValueError::new_err(format!("invalid design description: {e}")))?;
    PyProtocol::make(py, spec)
}

/// Designs a move of the cart by `d` metres in `tf` seconds; returns a Protocol.
///
/// The plant is a sta.Pendulum / sta.Chain given first, or the keywords `l` (m; a list for a
/// chain, cart outward), `m` (kg per link, default 1 each), `g` (m/s², default 9.81) and
/// `system` ("inverted", the default, or "hanging"). The design choice has the command line's
/// names: `ansatz` ("poly7", "poly:N", "fourier:N", "bernstein:N", "exact", "exact:BASIS";
/// default the plant's unique polynomial design, poly7 for one link), `objective`
/// ("accel-energy" or "peak-accel"), `robust` (first-order insensitive to a common length
/// error), and the limits `v_max` (m/s), `a_max` (m/s²), `j_max` (m/s³), `x_min`, `x_max` (m),
/// `theta_max` (deg, every link). `insensitive` ("PARAM=LO:HI", e.g. "l=-10%:+10%": PARAM l,
/// lK, g or mK) with `residual_max` (deg) bounds the residual Θ of the linear model at sampled
/// parameter values (`range_samples` of them, default 11 to 41) and checks it on the exact
/// model (the report's `optimiser.range`). An objective, a limit, `robust` or `insensitive`
/// runs the optimiser.
///
/// A move between two states (`docs/theory.md` §12.1): `start_x` (m), `start_v` (m/s),
/// `start_a` (m/s²), `start_theta_deg` and `start_omega_deg_s` (degrees and degrees/s, a list
/// with one value per link, cart outward) and `end_v` (arrive at d cruising at this velocity,
/// m/s); the default is rest at 0 to rest at d. The Protocol keeps them: `sta.simulate` of it
/// starts at the start state and reports `end_state_error`. Linear, optimised (acceleration,
/// jerk and angle limits) and shooting (`ansatz="exact-shooting"`) designs take them.
///
/// Raises ValueError for bad values or names and for limits proven infeasible, NoSolution when
/// the design fails numerically or finds no solution (e.g. an exact design that does not
/// converge).
#[pyfunction]
#[pyo3(signature = (plant = None, *, l = None, m = None, g = None, system = None, d, tf,
    ansatz = None, objective = None, robust = false, v_max = None, a_max = None, j_max = None,
    x_min = None, x_max = None, theta_max = None, insensitive = None, residual_max = None,
    range_samples = None, l_final = None, hoist_start = None, hoist_end = None,
    hoist_v_max = None, hoist_a_max = None, start_x = None, start_v = None, start_a = None,
    start_theta_deg = None, start_omega_deg_s = None, end_v = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn design(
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
    insensitive: Option<&str>,
    residual_max: Option<f64>,
    range_samples: Option<usize>,
    l_final: Option<f64>,
    hoist_start: Option<f64>,
    hoist_end: Option<f64>,
    hoist_v_max: Option<f64>,
    hoist_a_max: Option<f64>,
    start_x: Option<f64>,
    start_v: Option<f64>,
    start_a: Option<f64>,
    start_theta_deg: Option<Vec<f64>>,
    start_omega_deg_s: Option<Vec<f64>>,
    end_v: Option<f64>,
) -> PyResult<PyProtocol> {
    let plant = plant_spec(plant, l, m, g, system)?;
    let boundary = crate::boundary::Ends {
        start_x,
        start_v,
        start_a,
        start_theta_deg,
        start_omega_deg_s,
        end_v,
    }
    .boundary(d, plant.links())?;
    let mut choice = choice(
        ansatz, objective, robust, v_max, a_max, j_max, x_min, x_max, theta_max,
    )?;
    choice.insensitive = match (insensitive, residual_max) {
        (Some(text), Some(v)) => Some(
            sta_design::InsensitivitySpec::parse(text, v, range_samples)
                .map_err(crate::errors::design_err)?,
        ),
        (None, None) if range_samples.is_none() => None,
        _ => {
            return Err(PyValueError::new_err(
                "insensitive and residual_max are given together (range_samples with them)",
            ))
        }
    };
    choice.hoist =
        crate::hoist::hoist_choice(l_final, hoist_start, hoist_end, hoist_v_max, hoist_a_max)?;
    let spec = DesignSpec::new(plant, d, tf).with_choice(choice);
    PyProtocol::make(
        py,
        match boundary {
            Some(b) => spec.with_boundary(b),
            None => spec,
        },
    )
}
