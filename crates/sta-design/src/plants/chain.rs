//! The chain kind (`docs/theory.md` §1, §7, §10): pendulums and chains of links on a cart, cart
//! outward. Point masses on massless rods by default — one link is the [`Pendulum`] of (T1.1),
//! more a [`Chain`] of (T7.1) — and, with the parameters of §10, rigid links (centre of mass,
//! moment of inertia), viscous joint damping and a cart with mass and friction, built as a
//! [`Chain`] of any number of links.

use std::sync::Arc;

use serde_json::{json, Map, Value};
use sta_core::{Chain, Pendulum, Plant};

use crate::error::DesignError;
use crate::plant::{list_text, Drawing, LinkDrawing, Parameter, PlantKind, PlantSpec};

/// Pendulums and chains (`kind = "chain"`, the default kind).
#[derive(Debug, Clone, Copy, Default)]
pub struct ChainKind;

const PARAMETERS: &[Parameter] = &[
    Parameter {
        name: "l",
        unit: "m",
        help: "link lengths, cart outward (joint to joint, or to a point mass)",
        per_link: true,
    },
    Parameter {
        name: "m",
        unit: "kg",
        help: "link masses, cart outward (default 1 each)",
        per_link: true,
    },
    Parameter {
        name: "com",
        unit: "m",
        help: "centre of mass of each link from the joint nearer the cart (default its length)",
        per_link: true,
    },
    Parameter {
        name: "inertia",
        unit: "kg m^2",
        help: "moment of inertia of each link about its centre of mass (default 0)",
        per_link: true,
    },
    Parameter {
        name: "damping",
        unit: "N m s/rad",
        help: "viscous damping at each joint (default 0)",
        per_link: true,
    },
    Parameter {
        name: "cart_mass",
        unit: "kg",
        help: "the cart's mass: the force that realises the move is reported",
        per_link: false,
    },
    Parameter {
        name: "cart_friction",
        unit: "N s/m",
        help: "viscous friction on the cart (default 0)",
        per_link: false,
    },
];

/// The parameters that make a chain more than point masses on a cart that follows any
/// acceleration.
const BODY: [&str; 5] = ["com", "inertia", "damping", "cart_mass", "cart_friction"];

impl PlantSpec {
    /// The same chain with uniform rods for links (`docs/theory.md` §10): each link's centre of
    /// mass at half its length and its moment of inertia `m l² / 12` (kg m²).
    pub fn with_rods(self) -> Self {
        let l = self.stored("l").to_vec();
        let m = ChainKind.values(&self, "m").unwrap_or_default();
        let com = l.iter().map(|l| l / 2.0).collect();
        let inertia = l.iter().zip(&m).map(|(l, m)| m * l * l / 12.0).collect();
        self.with_parameter("com", com)
            .with_parameter("inertia", inertia)
    }
}

/// Whether `spec` has any of the rigid-body, damping or cart parameters.
fn has_bodies(spec: &PlantSpec) -> bool {
    BODY.iter().any(|n| spec.values_given(n).is_some())
}

fn count(spec: &PlantSpec, name: &str, want: usize, option: &str) -> Result<(), DesignError> {
    match spec.values_given(name) {
        Some(v) if v.len() != want => Err(DesignError::Input(format!(
            "{want} link{} but {} values of {name}: give {} (--{option})",
            if want == 1 { "" } else { "s" },
            v.len(),
            if want == 1 {
                "one".to_string()
            } else {
                format!("one per link, {want}")
            }
        ))),
        _ => Ok(()),
    }
}

impl PlantKind for ChainKind {
    fn name(&self) -> &'static str {
        crate::plant::CHAIN
    }

    fn summary(&self) -> &'static str {
        "a pendulum or chain on a cart (point masses, or rigid links with damping and a cart mass)"
    }

    fn parameters(&self) -> &'static [Parameter] {
        PARAMETERS
    }

    fn build(&self, spec: &PlantSpec) -> Result<Arc<dyn Plant>, DesignError> {
        let l = spec.stored("l").to_vec();
        if l.is_empty() {
            return Err(DesignError::Input(
                "a plant needs at least one length (--l)".into(),
            ));
        }
        let n = l.len();
        let masses = self.values(spec, "m").unwrap_or_default();
        if masses.len() != n {
            return Err(DesignError::Input(format!(
                "{} lengths but {} masses: give one mass per link (--m)",
                n,
                masses.len()
            )));
        }
        for (name, option) in [
            ("com", "com"),
            ("inertia", "inertia"),
            ("damping", "damping"),
        ] {
            count(spec, name, n, option)?;
        }
        count(spec, "cart_mass", 1, "cart-mass")?;
        count(spec, "cart_friction", 1, "cart-friction")?;
        if n == 1 && !has_bodies(spec) {
            // a point mass on a massless rod stays the closed-form pendulum: its figures are
            // those of T1.1 exactly
            if !(masses[0].is_finite() && masses[0] > 0.0) {
                return Err(DesignError::Input(format!(
                    "invalid m = {}: must be a positive, finite number",
                    sta_core::number_text(masses[0])
                )));
            }
            let p = Pendulum::new(l[0])?
                .with_gravity(spec.g)?
                .with_orientation(spec.system);
            return Ok(Arc::new(p));
        }
        let mut c = Chain::new(l, masses)?;
        if spec.values_given("com").is_some() || spec.values_given("inertia").is_some() {
            let com = self.values(spec, "com").unwrap_or_default();
            let inertia = self.values(spec, "inertia").unwrap_or_default();
            c = c.with_bodies(com, inertia)?;
        }
        if spec.values_given("damping").is_some() {
            c = c.with_damping(self.values(spec, "damping").unwrap_or_default())?;
        }
        if spec.values_given("cart_mass").is_some() || spec.values_given("cart_friction").is_some()
        {
            let mass = self.values(spec, "cart_mass").unwrap_or_default()[0];
            let friction = self.values(spec, "cart_friction").unwrap_or_default()[0];
            c = c.with_cart(mass, friction)?;
        }
        let c = c.with_gravity(spec.g)?.with_orientation(spec.system);
        Ok(Arc::new(c))
    }

    fn default_ansatz(&self, spec: &PlantSpec) -> String {
        let n = self.links(spec).max(1);
        if n == 1 {
            "poly7".into()
        } else {
            sta_core::bases::unique_polynomial(4 * n + 3)
        }
    }

    fn noun(&self, spec: &PlantSpec) -> String {
        match self.links(spec) {
            1 => "pendulum".into(),
            2 => "double pendulum".into(),
            3 => "triple pendulum".into(),
            n => format!("{n}-link chain"),
        }
    }

    fn links(&self, spec: &PlantSpec) -> usize {
        spec.stored("l").len()
    }

    fn values(&self, spec: &PlantSpec, name: &str) -> Option<Vec<f64>> {
        let n = self.links(spec);
        let given = spec.values_given(name).map(<[f64]>::to_vec);
        Some(match name {
            "l" => spec.stored("l").to_vec(),
            "m" => given.unwrap_or_else(|| vec![1.0; n]),
            "com" => given.unwrap_or_else(|| spec.stored("l").to_vec()),
            "inertia" | "damping" => given.unwrap_or_else(|| vec![0.0; n]),
            "cart_mass" | "cart_friction" => given.unwrap_or_else(|| vec![0.0]),
            _ => return None,
        })
    }

    fn scaled(&self, spec: &PlantSpec, k: f64) -> Result<PlantSpec, DesignError> {
        // a geometrically similar plant: lengths and centres by k, moments of inertia by k²
        let mut p = spec.clone();
        for (name, power) in [("l", 1), ("com", 1), ("inertia", 2)] {
            if let Some(v) = spec.values_given(name) {
                let f = k.powi(power);
                p = p.with_parameter(name, v.iter().map(|x| x * f).collect());
            }
        }
        Ok(p)
    }

    fn report_entries(&self, spec: &PlantSpec, prefix: &str) -> Map<String, Value> {
        let mut m = Map::new();
        m.insert(
            format!("{prefix}l"),
            crate::report::per_link(spec.stored("l")),
        );
        if self.links(spec) > 1 || has_bodies(spec) {
            m.insert(
                format!("{prefix}m"),
                json!(self.values(spec, "m").unwrap_or_default()),
            );
        }
        for name in BODY {
            if let Some(v) = spec.values_given(name) {
                let value = match name {
                    "cart_mass" | "cart_friction" => json!(v[0]),
                    _ => json!(v),
                };
                m.insert(format!("{prefix}{name}"), value);
            }
        }
        m
    }

    fn parameters_text(&self, spec: &PlantSpec) -> String {
        let mut s = format!("l = {} m", list_text(spec.stored("l")));
        if self.links(spec) > 1 || has_bodies(spec) {
            s += &format!(
                ", m = {} kg",
                list_text(&self.values(spec, "m").unwrap_or_default())
            );
        }
        for p in PARAMETERS.iter().filter(|p| BODY.contains(&p.name)) {
            if let Some(v) = spec.values_given(p.name) {
                s += &format!(", {} = {} {}", p.name, list_text(v), p.unit);
            }
        }
        s
    }

    fn drawing(&self, spec: &PlantSpec) -> Option<Drawing> {
        let rigid = spec.values_given("com").is_some() || spec.values_given("inertia").is_some();
        let com = self.values(spec, "com").unwrap_or_default();
        Some(Drawing {
            links: spec
                .stored("l")
                .iter()
                .zip(&com)
                .map(|(&length, &c)| LinkDrawing {
                    length,
                    centre_of_mass: rigid.then_some(c),
                })
                .collect(),
            sigma: spec.system.sigma(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rods_have_their_centre_at_half_length_and_j_of_a_uniform_rod() {
        let p = PlantSpec::chain(vec![1.0, 0.6], vec![3.0, 2.0]).with_rods();
        assert_eq!(p.values("com").unwrap(), vec![0.5, 0.3]);
        let j = p.values("inertia").unwrap();
        assert!((j[0] - 0.25).abs() < 1e-15 && (j[1] - 2.0 * 0.36 / 12.0).abs() < 1e-15);
        // no masses given: 1 kg each
        let q = PlantSpec::pendulum(2.0).with_rods();
        assert_eq!(q.values("inertia").unwrap(), vec![4.0 / 12.0]);
    }

    #[test]
    fn a_point_mass_chain_reports_as_before_and_bodies_add_their_entries() {
        let p = PlantSpec::pendulum(10.0);
        let m = p.parameters("");
        assert_eq!(m.keys().collect::<Vec<_>>(), ["g", "l", "system"]);
        assert_eq!(p.parameters_text(), "l = 10 m");
        let c = PlantSpec::chain(vec![1.0, 0.8], vec![])
            .with_parameter("damping", vec![0.1, 0.2])
            .with_parameter("cart_mass", vec![2.0]);
        let m = c.parameters("plant_");
        assert_eq!(m["plant_m"], json!([1.0, 1.0]));
        assert_eq!(m["plant_damping"], json!([0.1, 0.2]));
        assert_eq!(m["plant_cart_mass"], json!(2.0));
        assert_eq!(
            c.parameters_text(),
            "l = (1, 0.8) m, m = (1, 1) kg, damping = (0.1, 0.2) N m s/rad, cart_mass = 2 kg"
        );
    }

    #[test]
    fn a_common_length_scale_keeps_the_bodies_similar_and_perturbations_name_their_link() {
        let p = PlantSpec::chain(vec![1.0, 0.5], vec![1.0, 2.0]).with_rods();
        let s = p.scaled(2.0).unwrap();
        assert_eq!(s.values("l").unwrap(), vec![2.0, 1.0]);
        assert_eq!(s.values("com").unwrap(), vec![1.0, 0.5]);
        let (j, js) = (p.values("inertia").unwrap(), s.values("inertia").unwrap());
        assert!((js[1] - 4.0 * j[1]).abs() < 1e-15);
        let q = p.perturbed("com", Some(1), 1.1).unwrap();
        assert_eq!(q.values("com").unwrap(), vec![0.5, 0.25 * 1.1]);
        assert!(p.perturbed("com", Some(2), 1.1).is_err());
        assert!(p.perturbed("wobble", None, 1.1).is_err());
        assert_eq!(p.perturbed("g", None, 2.0).unwrap().g, 2.0 * p.g);
    }

    #[test]
    fn a_chain_description_serialises_as_before_kinds_and_reads_back() {
        let p = PlantSpec::chain(vec![1.0, 0.8], vec![]).hanging();
        let v = serde_json::to_value(&p).unwrap();
        assert_eq!(
            v,
            json!({"l": [1.0, 0.8], "m": [], "g": sta_core::STANDARD_GRAVITY, "system": "hanging"})
        );
        let back: PlantSpec = serde_json::from_value(v).unwrap();
        assert_eq!(back, p);
        let rod = PlantSpec::pendulum(1.0).with_rods();
        let back: PlantSpec = serde_json::from_value(serde_json::to_value(&rod).unwrap()).unwrap();
        assert_eq!(back, rod);
        // an old description without m reads as 1 kg each
        let old: PlantSpec = serde_json::from_value(json!({"l": [2.0]})).unwrap();
        assert_eq!(old.values("m").unwrap(), vec![1.0]);
        assert!(old.build().is_ok());
    }

    #[test]
    fn a_point_mass_link_stays_the_closed_form_pendulum() {
        let p = PlantSpec::pendulum(2.0).build().unwrap();
        assert_eq!(p.point_pendulum().map(|q| q.l()), Some(2.0));
        assert!(p.kernel().is_some());
    }

    #[test]
    fn drawings_are_bars_for_rigid_links_and_bobs_for_point_masses() {
        let d = PlantSpec::chain(vec![1.0, 0.8], vec![]).drawing().unwrap();
        assert!(d.links.iter().all(|k| k.centre_of_mass.is_none()));
        let r = PlantSpec::chain(vec![1.0, 0.8], vec![])
            .with_rods()
            .hanging();
        let d = r.drawing().unwrap();
        assert_eq!(d.links[1].centre_of_mass, Some(0.4));
        assert_eq!(d.sigma, -1.0);
        assert!(PlantSpec::of_kind("flexure")
            .with_parameter("omega", vec![1.0])
            .drawing()
            .is_err());
    }
}
