//! The plant classes `Pendulum` and `Chain`, and the parsing of a call's plant: a plant object
//! or the keywords l, m, g, system, and the simulated plant of `plant_l`, `plant_m`, `plant_g`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_core::{Orientation, STANDARD_GRAVITY};
use sta_design::PlantSpec;

use crate::errors::{design_err, NoSolution};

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

/// A single pendulum on a cart: length `l` (m), gravity `g` (m/s², default 9.81), `system`
/// "inverted" (cart-pole, the default) or "hanging" (crane). Raises ValueError for a length or
/// gravity that is not positive and finite.
#[pyclass(frozen, module = "sta", name = "Pendulum")]
#[derive(Clone)]
pub(crate) struct PyPendulum {
    pub(crate) spec: PlantSpec,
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
pub(crate) struct PyChain {
    pub(crate) spec: PlantSpec,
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
pub(crate) fn plant_spec(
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

/// The simulated plant: the design's with `plant_l`, `plant_m`, `plant_g` applied.
pub(crate) fn true_plant(
    design: &PlantSpec,
    plant_l: Option<&Bound<'_, PyAny>>,
    plant_m: Option<&Bound<'_, PyAny>>,
    plant_g: Option<f64>,
) -> PyResult<PlantSpec> {
    let mut p = design.clone();
    let plant_m = plant_m.filter(|m| !m.is_none());
    if let Some(l) = plant_l.filter(|l| !l.is_none()) {
        p.l = lengths("plant_l", l)?;
        // a plant of another number of links (the designed cart motion driving another chain,
        // as `--plant-l` does) has 1 kg per link unless plant_m says otherwise
        if p.l.len() != design.l.len() && plant_m.is_none() {
            p.m = Vec::new();
        }
    }
    if let Some(m) = plant_m {
        p.m = masses("plant_m", Some(m))?;
    }
    if let Some(g) = plant_g {
        p.g = g;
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
