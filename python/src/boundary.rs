//! The start and end states of a move as Python keywords (`start_x`, `start_v`, `start_a`,
//! `start_theta_deg`, `start_omega_deg_s`, `end_v`; degrees as on the command line,
//! `docs/theory.md` §12.1).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_core::{Boundary, EndState};

/// The keywords' values, each `None` when not given.
pub(crate) struct Ends {
    /// The cart's start position, m.
    pub start_x: Option<f64>,
    /// The cart's start velocity, m/s.
    pub start_v: Option<f64>,
    /// The cart's start acceleration, m/s².
    pub start_a: Option<f64>,
    /// Each link's start angle, degrees, cart outward.
    pub start_theta_deg: Option<Vec<f64>>,
    /// Each link's start rate, degrees/s.
    pub start_omega_deg_s: Option<Vec<f64>>,
    /// The arrival velocity at d, m/s.
    pub end_v: Option<f64>,
}

impl Ends {
    /// Whether any of the keywords was given.
    pub(crate) fn given(&self) -> bool {
        [self.start_x, self.start_v, self.start_a, self.end_v]
            .iter()
            .any(Option::is_some)
            || self.start_theta_deg.is_some()
            || self.start_omega_deg_s.is_some()
    }

    /// The boundary of a move to `d` (m) on a plant of `links` links, or `None` when no
    /// keyword was given; ValueError naming the keyword for a non-finite value or a list
    /// whose length is not the number of links.
    pub(crate) fn boundary(&self, d: f64, links: usize) -> PyResult<Option<Boundary>> {
        if !self.given() {
            return Ok(None);
        }
        let value = |name: &str, v: Option<f64>| -> PyResult<f64> {
            let v = v.unwrap_or(0.0);
            if v.is_finite() {
                Ok(v)
            } else {
                Err(PyValueError::new_err(format!(
                    "invalid {name} = {v}: must be finite"
                )))
            }
        };
        let list = |name: &str, v: &Option<Vec<f64>>| -> PyResult<Vec<f64>> {
            let Some(v) = v else { return Ok(Vec::new()) };
            if v.len() != links {
                return Err(PyValueError::new_err(format!(
                    "{name} has {} values: give one per link ({links})",
                    v.len()
                )));
            }
            v.iter()
                .map(|&x| value(name, Some(x)).map(f64::to_radians))
                .collect()
        };
        Ok(Some(Boundary {
            start: EndState {
                x: value("start_x", self.start_x)?,
                v: value("start_v", self.start_v)?,
                a: value("start_a", self.start_a)?,
                theta: list("start_theta_deg", &self.start_theta_deg)?,
                omega: list("start_omega_deg_s", &self.start_omega_deg_s)?,
            },
            end: EndState {
                v: value("end_v", self.end_v)?,
                ..EndState::rest(d)
            },
        }))
    }
}
