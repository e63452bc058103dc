//! The plant classes `Pendulum`, `Chain` (with the rigid links, joint damping and cart of
//! `docs/theory.md` §10; `Rod` makes uniform rods) and `Plant` (any registered plant kind, made
//! by `plant("kind", name=value, …)`), and the parsing of a call's plant: a plant object or the
//! keywords l, m, g, system, and the simulated plant of `plant_l`, `plant_m`, `plant_g`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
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
        self.spec.stored("l")[0]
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
        (self.spec.g / self.spec.stored("l")[0]).sqrt()
    }
    /// The plant's default ansatz (poly7, the paper's unique polynomial design).
    fn default_ansatz(&self) -> String {
        self.spec.default_ansatz()
    }
    fn __repr__(&self) -> String {
        format!(
            "Pendulum(l={}, g={}, system='{}')",
            self.spec.stored("l")[0],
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
        let args = (s.stored("l")[0], s.g, s.system.as_str())
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((cls, args))
    }
}

/// A chain of `len(l)` links on a cart (a double pendulum, a crane's hook and load, …):
/// lengths `l` (m) and masses `m` (kg, one per link; default 1 kg each — only ratios matter
/// for point masses), cart outward; gravity `g`; `system` "inverted" or "hanging". One link is
/// the single pendulum. Rigid links (`docs/theory.md` §10): `com` (m, each link's centre of mass
/// from the joint nearer the cart; default its length) and `inertia` (kg m², about the centre
/// of mass; default 0); `damping` (N m s/rad at each joint); `cart_mass` (kg) and
/// `cart_friction` (N s/m) for a cart driven by a force. Raises ValueError for values that are
/// not valid, or counts that differ.
#[pyclass(frozen, module = "sta", name = "Chain")]
#[derive(Clone)]
pub(crate) struct PyChain {
    pub(crate) spec: PlantSpec,
}

#[pymethods]
impl PyChain {
    #[new]
    #[pyo3(signature = (
        l, m = None, g = STANDARD_GRAVITY, system = "inverted", com = None, inertia = None,
        damping = None, cart_mass = None, cart_friction = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        l: Vec<f64>,
        m: Option<Vec<f64>>,
        g: f64,
        system: &str,
        com: Option<Vec<f64>>,
        inertia: Option<Vec<f64>>,
        damping: Option<Vec<f64>>,
        cart_mass: Option<f64>,
        cart_friction: Option<f64>,
    ) -> PyResult<Self> {
        let spec = with_bodies(
            PlantSpec::chain(l, m.unwrap_or_default()),
            [
                ("com", com),
                ("inertia", inertia),
                ("damping", damping),
                ("cart_mass", cart_mass.map(|v| vec![v])),
                ("cart_friction", cart_friction.map(|v| vec![v])),
            ],
        )
        .with_gravity(g)
        .with_system(system_of(system)?);
        Ok(Self {
            spec: checked(spec)?,
        })
    }

    /// Centres of mass, m from the joint nearer the cart (None: point masses).
    #[getter]
    fn com(&self) -> Option<Vec<f64>> {
        self.spec.values_given("com").map(<[f64]>::to_vec)
    }
    /// Moments of inertia about the centres of mass, kg m² (None: point masses).
    #[getter]
    fn inertia(&self) -> Option<Vec<f64>> {
        self.spec.values_given("inertia").map(<[f64]>::to_vec)
    }
    /// Joint damping, N m s/rad (None: undamped).
    #[getter]
    fn damping(&self) -> Option<Vec<f64>> {
        self.spec.values_given("damping").map(<[f64]>::to_vec)
    }
    /// The cart's mass, kg (None: the cart follows any acceleration).
    #[getter]
    fn cart_mass(&self) -> Option<f64> {
        self.spec.values_given("cart_mass").map(|v| v[0])
    }
    /// Viscous friction on the cart, N s/m (None: none).
    #[getter]
    fn cart_friction(&self) -> Option<f64> {
        self.spec.values_given("cart_friction").map(|v| v[0])
    }

    /// Link lengths, m, cart outward.
    #[getter]
    fn l(&self) -> Vec<f64> {
        self.spec.stored("l").to_vec()
    }
    /// Masses, kg, cart outward.
    #[getter]
    fn m(&self) -> PyResult<Vec<f64>> {
        self.spec.values("m").map_err(design_err)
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
        let mut extra = String::new();
        for name in ["com", "inertia", "damping"] {
            if let Some(v) = self.spec.values_given(name) {
                extra += &format!(", {name}={v:?}");
            }
        }
        for name in ["cart_mass", "cart_friction"] {
            if let Some(v) = self.spec.values_given(name) {
                extra += &format!(", {name}={}", v[0]);
            }
        }
        format!(
            "Chain(l={:?}, m={:?}, g={}, system='{}'{extra})",
            self.spec.stored("l"),
            self.spec.values("m").unwrap_or_default(),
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
        let given = |n: &str| s.values_given(n).map(<[f64]>::to_vec);
        let args = (
            s.stored("l").to_vec(),
            s.values("m").map_err(design_err)?,
            s.g,
            s.system.as_str(),
            given("com"),
            given("inertia"),
            given("damping"),
            given("cart_mass").map(|v| v[0]),
            given("cart_friction").map(|v| v[0]),
        )
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((cls, args))
    }
}

/// `spec` with each of the §10 parameters given.
fn with_bodies<const N: usize>(
    spec: PlantSpec,
    values: [(&str, Option<Vec<f64>>); N],
) -> PlantSpec {
    values.into_iter().fold(spec, |s, (name, v)| match v {
        Some(v) => s.with_parameter(name, v),
        None => s,
    })
}

/// A chain of uniform rods (`docs/theory.md` §10): lengths `l` (m) and masses `m` (kg, default
/// 1 each), each link's centre of mass at half its length and its moment of inertia m l²/12;
/// `damping`, `cart_mass`, `cart_friction` as for `Chain`. Returns a `Chain`.
#[pyfunction(name = "Rod")]
#[pyo3(signature = (
    l, m = None, g = STANDARD_GRAVITY, system = "inverted", damping = None, cart_mass = None,
    cart_friction = None
))]
pub(crate) fn rod(
    l: &Bound<'_, PyAny>,
    m: Option<&Bound<'_, PyAny>>,
    g: f64,
    system: &str,
    damping: Option<Vec<f64>>,
    cart_mass: Option<f64>,
    cart_friction: Option<f64>,
) -> PyResult<PyChain> {
    let spec = with_bodies(
        PlantSpec::chain(lengths("l", l)?, masses("m", m)?).with_rods(),
        [
            ("damping", damping),
            ("cart_mass", cart_mass.map(|v| vec![v])),
            ("cart_friction", cart_friction.map(|v| vec![v])),
        ],
    )
    .with_gravity(g)
    .with_system(system_of(system)?);
    Ok(PyChain {
        spec: checked(spec)?,
    })
}

/// A plant of any registered kind (`sta.plant_kinds()` lists them): made by
/// `sta.plant("flexure", omega=125.0, zeta=0.02)`; usable wherever a plant is taken.
#[pyclass(frozen, module = "sta", name = "Plant")]
#[derive(Clone)]
pub(crate) struct PyPlant {
    pub(crate) spec: PlantSpec,
}

#[pymethods]
impl PyPlant {
    /// The kind's name.
    #[getter]
    fn kind(&self) -> String {
        self.spec.kind.clone()
    }
    /// The parameters given, by name (each a list of values).
    #[getter]
    fn params(&self) -> std::collections::BTreeMap<String, Vec<f64>> {
        self.spec
            .parameter_names()
            .map(|n| (n.to_string(), self.spec.stored(n).to_vec()))
            .collect()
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
    /// Number of links (0 for a plant without links).
    #[getter]
    fn links(&self) -> usize {
        self.spec.links()
    }
    /// The plant's default ansatz.
    fn default_ansatz(&self) -> String {
        self.spec.default_ansatz()
    }
    fn __repr__(&self) -> String {
        let params: Vec<String> = self
            .spec
            .parameter_names()
            .map(|n| format!("{n}={:?}", self.spec.stored(n)))
            .collect();
        format!("plant('{}', {})", self.spec.kind, params.join(", "))
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .downcast::<PyPlant>()
            .is_ok_and(|o| o.get().spec == self.spec)
    }
}

/// A plant of the registered kind `kind` with its parameters as keywords (a number or a list of
/// numbers each), gravity `g` and `system`: `sta.plant("chain", l=[1.0], com=[0.5])`,
/// `sta.plant("flexure", omega=125.0)`. Raises ValueError for an unknown kind or parameter.
#[pyfunction(name = "plant")]
#[pyo3(signature = (kind, g = STANDARD_GRAVITY, system = "inverted", **params))]
pub(crate) fn plant(
    kind: &str,
    g: f64,
    system: &str,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyPlant> {
    sta_design::plant_kind(kind).map_err(design_err)?;
    let mut spec = if kind == sta_design::CHAIN {
        PlantSpec::chain(Vec::new(), Vec::new())
    } else {
        PlantSpec::of_kind(kind)
    };
    if let Some(params) = params {
        for (name, value) in params.iter() {
            let name: String = name.extract()?;
            spec = spec.with_parameter(&name, lengths(&name, &value)?);
        }
    }
    let spec = spec.with_gravity(g).with_system(system_of(system)?);
    Ok(PyPlant {
        spec: checked(spec)?,
    })
}

/// A registered kind as Python lists it: name, summary, parameters (name, unit, help).
type KindRow = (String, String, Vec<(String, String, String)>);

/// The registered plant kinds: for each, its name, a summary and its parameters
/// (name, unit, help).
#[pyfunction]
pub(crate) fn plant_kinds() -> Vec<KindRow> {
    sta_design::plant_kinds()
        .iter()
        .map(|k| {
            (
                k.name().to_string(),
                k.summary().to_string(),
                k.parameters()
                    .iter()
                    .map(|p| (p.name.to_string(), p.unit.to_string(), p.help.to_string()))
                    .collect(),
            )
        })
        .collect()
}

/// The plant of a call: a Pendulum, Chain or Plant object, or the keywords l, m, g, system.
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
        if let Ok(p) = p.downcast::<PyPlant>() {
            return Ok(p.get().spec.clone());
        }
        return Err(PyValueError::new_err(format!(
            "invalid plant: a sta.Pendulum, sta.Chain or sta.plant(…), not {}",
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
        let l = lengths("plant_l", l)?;
        // a plant of another number of links (the designed cart motion driving another chain,
        // as `--plant-l` does) has 1 kg per link unless plant_m says otherwise, and the
        // design's other per-link values no longer apply
        if l.len() != design.stored("l").len() {
            for name in ["m", "com", "inertia", "damping"] {
                p = p.without_parameter(name);
            }
            if design.parameter_names().any(|n| n == "m") {
                p = p.with_parameter("m", Vec::new());
            }
        }
        p = p.with_parameter("l", l);
    }
    if let Some(m) = plant_m {
        p = p.with_parameter("m", masses("plant_m", Some(m))?);
    }
    if let Some(g) = plant_g {
        p = p.with_gravity(g);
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
