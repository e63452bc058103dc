//! The plant a design is made for, as a description (`docs/theory.md` §1, §7, §10): a plant
//! *kind* (a [`PlantKind`], named and found in one registry as `bases::from_name` finds an
//! ansatz) and the values of its parameters, with gravity and orientation. The built-in kind
//! is the chain (`chain`: one link is the single [`sta_core::Pendulum`] of (T1.1), more a
//! [`sta_core::Chain`] of (T7.1), rigid links, joint damping and a cart with mass of §10).
//!
//! Front ends never read a plant's parameters by their meaning: they ask the kind (build the
//! plant, its default ansatz, a parameter scaled, report entries, what to draw), so a new kind
//! is one file under `plants/` and one line in [`plants::KINDS`](crate::plants).

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};
use sta_core::{Orientation, Pendulum, Plant, STANDARD_GRAVITY};

use crate::error::DesignError;

/// A parameter of a plant kind, as the command line, Python and the reports name it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// Its name (`l`, `cart_mass`): the key in a [`PlantSpec`], in reports and in
    /// `--param NAME=…`.
    pub name: &'static str,
    /// Its SI unit (`m`, `kg m^2`).
    pub unit: &'static str,
    /// One line of help.
    pub help: &'static str,
    /// Whether it has one value per link (a list) or a single value.
    pub per_link: bool,
}

/// One link as `sta animate` draws it (lengths in m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkDrawing {
    /// The distance from the joint nearer the cart to the next joint (or the bob), m.
    pub length: f64,
    /// A rigid bar's centre of mass from that joint (m), marked on the bar; `None` for a
    /// point mass at the end of a massless rod (drawn as a bob).
    pub centre_of_mass: Option<f64>,
}

/// What `sta animate` draws of a plant: its links, cart outward, and the orientation's sign
/// (σ = +1 inverted, −1 hanging, T7.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Drawing {
    /// The links, cart outward; the plant's coordinates are their angles, rad.
    pub links: Vec<LinkDrawing>,
    /// σ: +1 inverted, −1 hanging.
    pub sigma: f64,
}

/// A kind of plant: how a [`PlantSpec`] of this kind is validated, built and described.
/// Implementations are registered by one line in `plants/mod.rs`.
pub trait PlantKind: Send + Sync + fmt::Debug {
    /// The kind's name (`chain`, `flexure`), as `--plant KIND` and `sta.plant("KIND", …)` give it.
    fn name(&self) -> &'static str;

    /// One line saying what it is, for `--help` and errors.
    fn summary(&self) -> &'static str;

    /// The parameters it takes.
    fn parameters(&self) -> &'static [Parameter];

    /// The validated plant. `spec.kind` is this kind's name and every parameter given is one of
    /// [`parameters`](PlantKind::parameters) (checked by [`PlantSpec::build`]).
    fn build(&self, spec: &PlantSpec) -> Result<Arc<dyn Plant>, DesignError>;

    /// The ansatz of the kind's default design (the unique polynomial of its flat model, T7.9).
    fn default_ansatz(&self, spec: &PlantSpec) -> String;

    /// The plant as report headers name it (`pendulum`, `double pendulum`).
    fn noun(&self, spec: &PlantSpec) -> String;

    /// The number of links (bodies on joints) of the plant, 0 for a plant without links.
    fn links(&self, spec: &PlantSpec) -> usize;

    /// The full values of parameter `name`, defaults filled in (`m` of a chain given no masses
    /// is 1 kg each): what a relative perturbation of it multiplies. `None` for an unknown name.
    fn values(&self, spec: &PlantSpec, name: &str) -> Option<Vec<f64>>;

    /// The same plant with every length multiplied by `k` (a common length scale: `--l-scale`,
    /// the length sensitivity rows, a map's length axis). Default: a typed error.
    fn scaled(&self, spec: &PlantSpec, k: f64) -> Result<PlantSpec, DesignError> {
        let _ = k;
        Err(DesignError::Input(format!(
            "the {} plant has no length to scale",
            spec.kind
        )))
    }

    /// The plant's parameters as report entries, each key prefixed by `prefix`. Default: every
    /// parameter given, a list for per-link parameters.
    fn report_entries(&self, spec: &PlantSpec, prefix: &str) -> Map<String, Value> {
        let mut m = Map::new();
        for p in self.parameters() {
            if let Some(v) = spec.values_given(p.name) {
                let value = if p.per_link { json!(v) } else { json!(v[0]) };
                m.insert(format!("{prefix}{}", p.name), value);
            }
        }
        m
    }

    /// The parameters as a table header gives them (`l = (1, 0.8) m`). Default: every parameter
    /// given, with its unit.
    fn parameters_text(&self, spec: &PlantSpec) -> String {
        self.parameters()
            .iter()
            .filter_map(|p| {
                spec.values_given(p.name).map(|v| {
                    format!("{} = {} {}", p.name, list_text(v), p.unit)
                        .trim_end()
                        .to_string()
                })
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// What `sta animate` draws; `None` when the plant has no links to draw (the command then
    /// says so in one line).
    fn drawing(&self, spec: &PlantSpec) -> Option<Drawing> {
        let _ = spec;
        None
    }
}

/// `(1, 0.8)`: a list of numbers as headers and pictures give it, each to six significant
/// digits ([`sta_core::header_number_text`]: a derived inertia reads `0.166667`); one number
/// alone, `1`. The brackets and the space keep a list from reading as one decimal number
/// ("8,3" as 8.3) in a font whose comma looks like a point.
pub fn list_text(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| sta_core::header_number_text(x)).collect();
    match items.as_slice() {
        [one] => one.clone(),
        _ => format!("({})", items.join(", ")),
    }
}

/// The registered plant kind named `name`; an unknown name is an input error naming the
/// registered ones.
pub fn plant_kind(name: &str) -> Result<&'static dyn PlantKind, DesignError> {
    crate::plants::KINDS
        .iter()
        .copied()
        .find(|k| k.name() == name)
        .ok_or_else(|| {
            DesignError::Input(format!(
                "unknown plant kind '{name}' (registered: {})",
                plant_kinds()
                    .iter()
                    .map(|k| k.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}

/// Every registered plant kind, in registration order.
pub fn plant_kinds() -> &'static [&'static dyn PlantKind] {
    crate::plants::KINDS
}

/// The name of the built-in kind (`chain`: pendulums and chains).
pub const CHAIN: &str = "chain";

fn chain_kind() -> String {
    CHAIN.into()
}

fn is_chain(kind: &str) -> bool {
    kind == CHAIN
}

fn standard_gravity() -> f64 {
    STANDARD_GRAVITY
}

/// A plant of a registered [`PlantKind`] described by its parameters (serialisable, so a
/// design can be saved and made again). The parameters are stored by name, each a list
/// (serialised as keys of the description itself: a chain is `{"l": […], "m": […], "g": …,
/// "system": …}` as before kinds existed, and `kind` appears for other kinds only).
///
/// ```
/// use sta_design::PlantSpec;
/// let p = PlantSpec::chain(vec![1.0, 0.8], vec![]).hanging();
/// assert_eq!(p.build()?.coordinates(), 2);
/// assert_eq!(p.default_ansatz(), "poly:11");
/// assert!(PlantSpec::chain(vec![1.0, 0.8], vec![1.0]).build().is_err());
/// assert!(PlantSpec::pendulum(1.0).with_parameter("wobble", vec![1.0]).build().is_err());
/// # Ok::<(), sta_design::DesignError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantSpec {
    /// The kind's registered name ([`CHAIN`] by default).
    #[serde(default = "chain_kind", skip_serializing_if = "is_chain")]
    pub kind: String,
    /// Gravity, m/s².
    #[serde(default = "standard_gravity")]
    pub g: f64,
    /// Orientation.
    #[serde(default)]
    pub system: Orientation,
    #[serde(flatten)]
    values: BTreeMap<String, Vec<f64>>,
}

impl From<Pendulum> for PlantSpec {
    /// The description of a single pendulum (its length, gravity and orientation).
    fn from(p: Pendulum) -> Self {
        Self::pendulum(p.l())
            .with_gravity(p.g())
            .with_system(p.orientation())
    }
}

impl PlantSpec {
    /// A plant of kind `kind` with no parameters yet (set them with
    /// [`with_parameter`](Self::with_parameter)), inverted, under standard gravity.
    pub fn of_kind(kind: &str) -> Self {
        Self {
            kind: kind.into(),
            g: STANDARD_GRAVITY,
            system: Orientation::Inverted,
            values: BTreeMap::new(),
        }
    }

    /// A single inverted pendulum of length `l` (m).
    pub fn pendulum(l: f64) -> Self {
        Self::chain(vec![l], Vec::new())
    }

    /// An inverted chain with `l[i]` (m) and `m[i]` (kg; empty for 1 kg each).
    pub fn chain(l: Vec<f64>, m: Vec<f64>) -> Self {
        Self::of_kind(CHAIN)
            .with_parameter("l", l)
            .with_parameter("m", m)
    }

    /// The same plant hanging (a crane).
    pub fn hanging(self) -> Self {
        self.with_system(Orientation::Hanging)
    }

    /// The same plant about another equilibrium.
    pub fn with_system(self, system: Orientation) -> Self {
        Self { system, ..self }
    }

    /// The same plant under gravity `g` (m/s²).
    pub fn with_gravity(self, g: f64) -> Self {
        Self { g, ..self }
    }

    /// The same plant with parameter `name` set to `values` (checked by
    /// [`build`](Self::build)).
    pub fn with_parameter(mut self, name: &str, values: Vec<f64>) -> Self {
        self.values.insert(name.into(), values);
        self
    }

    /// The same plant without parameter `name` (its default applies).
    pub fn without_parameter(mut self, name: &str) -> Self {
        self.values.remove(name);
        self
    }

    /// The values given for parameter `name`, if any (an empty list counts as not given: the
    /// default applies).
    pub fn values_given(&self, name: &str) -> Option<&[f64]> {
        self.values
            .get(name)
            .map(Vec::as_slice)
            .filter(|v| !v.is_empty())
    }

    /// The values stored for parameter `name`, as stored (empty when not given): what a design
    /// file digests.
    pub fn stored(&self, name: &str) -> &[f64] {
        self.values.get(name).map(Vec::as_slice).unwrap_or(&[])
    }

    /// The names of the parameters stored, sorted.
    pub fn parameter_names(&self) -> impl Iterator<Item = &str> {
        self.values.keys().map(String::as_str)
    }

    /// The plant's kind.
    pub fn plant_kind(&self) -> Result<&'static dyn PlantKind, DesignError> {
        plant_kind(&self.kind)
    }

    /// The full values of parameter `name` (defaults filled in by the kind).
    pub fn values(&self, name: &str) -> Result<Vec<f64>, DesignError> {
        let kind = self.plant_kind()?;
        kind.values(self, name).ok_or_else(|| {
            DesignError::Input(format!(
                "invalid parameter '{name}': the {} plant has {}",
                self.kind,
                parameter_list(kind)
            ))
        })
    }

    /// The same plant with every length multiplied by `k` (a common length scale); an input
    /// error for a kind without lengths.
    pub fn scaled(&self, k: f64) -> Result<Self, DesignError> {
        self.plant_kind()?.scaled(self, k)
    }

    /// The same plant with parameter `name` (or `g`) multiplied by `ratio`: every value, or
    /// only link `link`'s (0-based) for a per-link parameter.
    pub fn perturbed(
        &self,
        name: &str,
        link: Option<usize>,
        ratio: f64,
    ) -> Result<Self, DesignError> {
        if name == "g" {
            return Ok(self.clone().with_gravity(self.g * ratio));
        }
        let mut v = self.values(name)?;
        match link {
            Some(i) if i < v.len() => v[i] *= ratio,
            Some(i) => {
                return Err(DesignError::Input(format!(
                    "invalid parameter '{name}{}': the plant has {} link{}",
                    i + 1,
                    v.len(),
                    if v.len() == 1 { "" } else { "s" }
                )))
            }
            None => v.iter_mut().for_each(|x| *x *= ratio),
        }
        Ok(self.clone().with_parameter(name, v))
    }

    /// Number of links (0 for a plant without links, or of an unknown kind).
    pub fn links(&self) -> usize {
        self.plant_kind().map(|k| k.links(self)).unwrap_or(0)
    }

    /// The ansatz of the kind's default design: for a chain, `poly7` for one link,
    /// `poly:(4N+3)` for two and three links, `bernstein:(4N+3)` for four and more (T7.9).
    pub fn default_ansatz(&self) -> String {
        self.plant_kind()
            .map(|k| k.default_ansatz(self))
            .unwrap_or_else(|_| "poly7".into())
    }

    /// The validated plant, built by its kind: every parameter given must be one of the
    /// kind's.
    pub fn build(&self) -> Result<Arc<dyn Plant>, DesignError> {
        let kind = self.plant_kind()?;
        for name in self.values.keys() {
            if !kind.parameters().iter().any(|p| p.name == name) {
                return Err(DesignError::Input(format!(
                    "invalid parameter '{name}': the {} plant has {}",
                    self.kind,
                    parameter_list(kind)
                )));
            }
        }
        kind.build(self)
    }

    /// The plant as reports name it: for a chain `pendulum`, `double pendulum`, `triple
    /// pendulum`, `N-link chain`.
    pub fn noun(&self) -> String {
        self.plant_kind()
            .map(|k| k.noun(self))
            .unwrap_or_else(|_| self.kind.clone())
    }

    /// The plant's parameters as report entries, each key prefixed by `prefix` (`""` for the
    /// design's plant, `"plant_"` for a simulated one): the kind's entries (for a chain `l`, m;
    /// a number for one link, a list for a chain; `m` kg, chains and rigid links only; and the
    /// rigid-body, damping and cart parameters given), `g` (m/s²); `kind` for a kind other than
    /// the chain and `system` without a prefix only.
    pub fn parameters(&self, prefix: &str) -> Map<String, Value> {
        let mut m = match self.plant_kind() {
            Ok(k) => k.report_entries(self, prefix),
            Err(_) => Map::new(),
        };
        m.insert(format!("{prefix}g"), json!(self.g));
        if prefix.is_empty() {
            if !is_chain(&self.kind) {
                m.insert("kind".into(), json!(self.kind));
            }
            m.insert("system".into(), json!(self.system.as_str()));
        }
        m
    }

    /// The parameters as a table header gives them: `l = (1, 0.8) m, m = (1, 1) kg` (masses for
    /// chains only).
    pub fn parameters_text(&self) -> String {
        self.plant_kind()
            .map(|k| k.parameters_text(self))
            .unwrap_or_default()
    }

    /// What `sta animate` draws, or a typed error for a kind without links to draw.
    pub fn drawing(&self) -> Result<Drawing, DesignError> {
        self.plant_kind()?.drawing(self).ok_or_else(|| {
            DesignError::Input(format!(
                "the {} plant has no links to draw (sta animate draws pendulums and chains)",
                self.kind
            ))
        })
    }
}

/// `l (m), m (kg), …`: a kind's parameters for messages.
fn parameter_list(kind: &dyn PlantKind) -> String {
    kind.parameters()
        .iter()
        .map(|p| match p.unit {
            "" => p.name.to_string(),
            unit => format!("{} ({unit})", p.name),
        })
        .collect::<Vec<_>>()
        .join(", ")
}
