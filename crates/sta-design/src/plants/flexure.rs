//! The flexure kind: a cart carrying one lightly damped linear mode, the vibration a stage or a
//! printer head leaves after a move (`docs/theory.md` §7: a plant given by its flat model
//! (T7.4)–(T7.5)). `e'' + 2ζω e' + ω² e = −x0''` for the deflection `e` (m), with the flat
//! output `y = −ω² e` and `x0'' = y + (2ζ/ω) y' + y''/ω²`.
//!
//! This file is the whole of the kind: the plant, its parameters and its registration line in
//! `plants/mod.rs` (`docs/custom-plant.md` walks through it).

use std::sync::Arc;

use sta_core::{FlatModel, Mode, Plant};

use crate::error::DesignError;
use crate::plant::{Parameter, PlantKind, PlantSpec};

/// A lightly damped mode on the cart: natural frequency `omega` (rad/s), damping ratio `zeta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flexure {
    omega: f64,
    zeta: f64,
}

impl Flexure {
    /// The mode of natural frequency `omega > 0` (rad/s) and damping ratio `0 ≤ zeta < 1`.
    pub fn new(omega: f64, zeta: f64) -> Result<Self, DesignError> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(DesignError::Input(format!(
                "invalid omega = {omega:e}: must be a positive, finite number (rad/s)"
            )));
        }
        if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
            return Err(DesignError::Input(format!(
                "invalid zeta = {zeta:e}: must be at least 0 and below 1"
            )));
        }
        Ok(Self { omega, zeta })
    }
}

impl Plant for Flexure {
    fn name(&self) -> String {
        "flexure".into()
    }

    fn coordinates(&self) -> usize {
        1
    }

    fn flat(&self) -> FlatModel {
        let w = self.omega;
        FlatModel {
            accel: vec![1.0, 2.0 * self.zeta / w, 1.0 / (w * w)],
            coordinates: vec![vec![-1.0 / (w * w)]],
            modes: vec![Mode::Oscillatory {
                omega: w,
                zeta: self.zeta,
            }],
            output: "z",
        }
    }

    fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        // a linear plant is its own exact model
        self.linear_acceleration(q, qd, u, qdd)
    }

    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        let w = self.omega;
        qdd[0] = -u - 2.0 * self.zeta * w * qd[0] - w * w * q[0];
    }

    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        0.5 * qd[0] * qd[0] + 0.5 * self.omega * self.omega * q[0] * q[0]
    }

    fn excitation_range(&self) -> f64 {
        f64::INFINITY
    }

    fn describe(&self) -> String {
        format!("omega = {} rad/s, zeta = {}", self.omega, self.zeta)
    }
}

/// The flexure kind (`kind = "flexure"`): parameters `omega` (rad/s) and `zeta`.
#[derive(Debug, Clone, Copy, Default)]
pub struct FlexureKind;

const PARAMETERS: &[Parameter] = &[
    Parameter {
        name: "omega",
        unit: "rad/s",
        help: "the mode's natural frequency",
        per_link: false,
    },
    Parameter {
        name: "zeta",
        unit: "",
        help: "the mode's damping ratio, 0 <= zeta < 1 (default 0)",
        per_link: false,
    },
];

impl PlantKind for FlexureKind {
    fn name(&self) -> &'static str {
        "flexure"
    }

    fn summary(&self) -> &'static str {
        "a lightly damped mode on the cart (a stage's or printer head's vibration)"
    }

    fn parameters(&self) -> &'static [Parameter] {
        PARAMETERS
    }

    fn build(&self, spec: &PlantSpec) -> Result<Arc<dyn Plant>, DesignError> {
        let one = |name: &str, default: Option<f64>| match (spec.values_given(name), default) {
            (Some([v]), _) => Ok(*v),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(DesignError::Input(format!(
                "the flexure plant needs {name} (--set {name}=V)"
            ))),
            (Some(v), _) => Err(DesignError::Input(format!(
                "{} values of {name}: the flexure plant takes one",
                v.len()
            ))),
        };
        Ok(Arc::new(Flexure::new(
            one("omega", None)?,
            one("zeta", Some(0.0))?,
        )?))
    }

    fn default_ansatz(&self, _spec: &PlantSpec) -> String {
        // the flat model has degree 2, as the pendulum's: the same unique polynomial (T7.9)
        "poly7".into()
    }

    fn noun(&self, _spec: &PlantSpec) -> String {
        "flexure".into()
    }

    fn links(&self, _spec: &PlantSpec) -> usize {
        0
    }

    fn values(&self, spec: &PlantSpec, name: &str) -> Option<Vec<f64>> {
        match name {
            "omega" => Some(spec.stored("omega").to_vec()),
            "zeta" => Some(spec.values_given("zeta").map_or(vec![0.0], <[f64]>::to_vec)),
            _ => None,
        }
    }
}
