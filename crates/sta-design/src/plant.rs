//! The plant a design is made for, as a description (`docs/theory.md` §1, §7): lengths and
//! masses cart outward, gravity, orientation. One link is the single [`Pendulum`] (T1.1); more
//! are a [`Chain`] (T7.1).

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};
use sta_core::{Chain, Orientation, Pendulum, Plant, STANDARD_GRAVITY};

use crate::error::DesignError;

/// A pendulum or chain on a cart, described by its parameters (serialisable, so a design can
/// be saved and made again).
///
/// ```
/// use sta_design::PlantSpec;
/// let p = PlantSpec::chain(vec![1.0, 0.8], vec![]).hanging();
/// assert_eq!(p.build()?.coordinates(), 2);
/// assert_eq!(p.default_ansatz(), "poly:11");
/// assert!(PlantSpec::chain(vec![1.0, 0.8], vec![1.0]).build().is_err());
/// # Ok::<(), sta_design::DesignError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantSpec {
    /// Link lengths, cart outward, m.
    pub l: Vec<f64>,
    /// Masses, cart outward, kg; empty means 1 kg each (only ratios matter).
    #[serde(default)]
    pub m: Vec<f64>,
    /// Gravity, m/s².
    #[serde(default = "standard_gravity")]
    pub g: f64,
    /// Orientation.
    #[serde(default)]
    pub system: Orientation,
}

impl From<Pendulum> for PlantSpec {
    /// The description of a single pendulum (its length, gravity and orientation).
    fn from(p: Pendulum) -> Self {
        Self {
            l: vec![p.l()],
            m: Vec::new(),
            g: p.g(),
            system: p.orientation(),
        }
    }
}

fn standard_gravity() -> f64 {
    STANDARD_GRAVITY
}

impl PlantSpec {
    /// A single inverted pendulum of length `l` (m).
    pub fn pendulum(l: f64) -> Self {
        Self::chain(vec![l], Vec::new())
    }

    /// An inverted chain with `l[i]` (m) and `m[i]` (kg; empty for 1 kg each).
    pub fn chain(l: Vec<f64>, m: Vec<f64>) -> Self {
        Self {
            l,
            m,
            g: STANDARD_GRAVITY,
            system: Orientation::Inverted,
        }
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

    /// The same plant with every length multiplied by `k` (a common length scale).
    pub fn scaled(&self, k: f64) -> Self {
        Self {
            l: self.l.iter().map(|l| l * k).collect(),
            ..self.clone()
        }
    }

    /// Number of links.
    pub fn links(&self) -> usize {
        self.l.len()
    }

    /// The masses, 1 kg each when none are given.
    pub fn masses(&self) -> Vec<f64> {
        if self.m.is_empty() {
            vec![1.0; self.l.len()]
        } else {
            self.m.clone()
        }
    }

    /// The ansatz of the unique polynomial design (T7.9): `poly7` for one link, `poly:(4N+3)`
    /// for two and three links, `bernstein:(4N+3)` (the same polynomial in the Bernstein basis:
    /// monomials beyond degree 15 are too ill-conditioned) for four and more.
    pub fn default_ansatz(&self) -> String {
        let n = self.links().max(1);
        if n == 1 {
            "poly7".into()
        } else {
            sta_core::bases::unique_polynomial(4 * n + 3)
        }
    }

    /// The validated plant: a [`Pendulum`] for one link, a [`Chain`] for more.
    pub fn build(&self) -> Result<Arc<dyn Plant>, DesignError> {
        let masses = self.masses();
        if self.l.is_empty() {
            return Err(DesignError::Input(
                "a plant needs at least one length (--l)".into(),
            ));
        }
        if masses.len() != self.l.len() {
            return Err(DesignError::Input(format!(
                "{} lengths but {} masses: give one mass per link (--m)",
                self.l.len(),
                masses.len()
            )));
        }
        if self.l.len() == 1 {
            if !(masses[0].is_finite() && masses[0] > 0.0) {
                return Err(DesignError::Input(format!(
                    "invalid m = {:e}: must be a positive, finite number",
                    masses[0]
                )));
            }
            let p = Pendulum::new(self.l[0])?
                .with_gravity(self.g)?
                .with_orientation(self.system);
            return Ok(Arc::new(p));
        }
        let c = Chain::new(self.l.clone(), masses)?
            .with_gravity(self.g)?
            .with_orientation(self.system);
        Ok(Arc::new(c))
    }

    /// The plant as reports name it: `pendulum`, `double pendulum`, `triple pendulum`,
    /// `N-link chain`.
    pub fn noun(&self) -> String {
        match self.links() {
            1 => "pendulum".into(),
            2 => "double pendulum".into(),
            3 => "triple pendulum".into(),
            n => format!("{n}-link chain"),
        }
    }

    /// The plant's parameters as report entries, each key prefixed by `prefix` (`""` for the
    /// design's plant, `"plant_"` for a simulated one): `l` (m; a number for one link, a list
    /// for a chain), `m` (kg, chains only) and `g` (m/s²); `system` without a prefix only.
    pub fn parameters(&self, prefix: &str) -> Map<String, Value> {
        let mut m = Map::new();
        m.insert(format!("{prefix}l"), crate::report::per_link(&self.l));
        if self.links() > 1 {
            m.insert(format!("{prefix}m"), json!(self.masses()));
        }
        m.insert(format!("{prefix}g"), json!(self.g));
        if prefix.is_empty() {
            m.insert("system".into(), json!(self.system.as_str()));
        }
        m
    }

    /// The parameters as a table header gives them: `l = 1,0.8 m, m = 1,1 kg` (masses for
    /// chains only).
    pub fn parameters_text(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        };
        let mut s = format!("l = {} m", list(&self.l));
        if self.links() > 1 {
            s += &format!(", m = {} kg", list(&self.masses()));
        }
        s
    }
}
