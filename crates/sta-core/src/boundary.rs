//! The states a move starts from and ends in (`docs/theory.md` §12): the cart's position,
//! velocity and acceleration and each link's angle and rate at t = 0 and at t = tf. The
//! paper's moves are rest to rest; a start that already swings, a cart already moving or an
//! arrival at cruising speed are other boundaries of the same design problem.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::condition::{derivative_name, Condition, Weight};
use crate::error::{finite, CoreError};
use crate::movement::Move;
use crate::plant::Plant;

/// The state of the cart and of the links at one end of a move (SI: m, m/s, m/s², rad,
/// rad/s). Angles are the links' absolute angles from the vertical, as in the simulator; an
/// empty list means every link at zero.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EndState {
    /// Cart position, m.
    #[serde(default)]
    pub x: f64,
    /// Cart velocity, m/s.
    #[serde(default)]
    pub v: f64,
    /// Cart acceleration, m/s².
    #[serde(default)]
    pub a: f64,
    /// Each link's angle from the vertical, rad (empty: all zero).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub theta: Vec<f64>,
    /// Each link's angular rate, rad/s (empty: all zero).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub omega: Vec<f64>,
}

impl EndState {
    /// At rest at position `x` (m), every link hanging or standing still at zero angle.
    pub fn rest(x: f64) -> Self {
        Self {
            x,
            ..Self::default()
        }
    }

    /// Link `i`'s angle, rad (zero when not given).
    pub fn theta(&self, i: usize) -> f64 {
        self.theta.get(i).copied().unwrap_or(0.0)
    }

    /// Link `i`'s angular rate, rad/s (zero when not given).
    pub fn omega(&self, i: usize) -> f64 {
        self.omega.get(i).copied().unwrap_or(0.0)
    }

    /// Whether the cart is still (v = a = 0) and every link at zero angle and rate.
    pub fn is_rest(&self) -> bool {
        self.v == 0.0
            && self.a == 0.0
            && self.theta.iter().all(|&t| t == 0.0)
            && self.omega.iter().all(|&w| w == 0.0)
    }

    /// Checks every value is finite and the lists have no more entries than `links`.
    pub fn validate(&self, links: usize) -> Result<(), CoreError> {
        finite("x", self.x)?;
        finite("v", self.v)?;
        finite("a", self.a)?;
        for (name, list) in [("theta", &self.theta), ("omega", &self.omega)] {
            for &value in list {
                finite(name, value)?;
            }
            if list.len() > links {
                return Err(CoreError::InvalidInput {
                    name,
                    value: list.len() as f64,
                    reason: "has more entries than the plant has links",
                });
            }
        }
        Ok(())
    }
}

/// Where a move starts and where it ends. The cart starts at `start.x` and ends at `end.x`;
/// a [`Move`] of `d` in `tf` is the rest-to-rest boundary from 0 to `d`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// The state at t = 0.
    #[serde(default)]
    pub start: EndState,
    /// The state at t = tf.
    #[serde(default)]
    pub end: EndState,
}

impl Boundary {
    /// Rest at 0 to rest at `mv.d()`: the paper's move.
    pub fn rest_to_rest(mv: &Move) -> Self {
        Self {
            start: EndState::rest(0.0),
            end: EndState::rest(mv.d()),
        }
    }

    /// Whether this is the rest-to-rest boundary of `mv` (a start at rest at 0, an end at rest
    /// at `d`): every design handles it.
    pub fn is_rest_to_rest(&self, mv: &Move) -> bool {
        self.start.x == 0.0 && self.end.x == mv.d() && self.start.is_rest() && self.end.is_rest()
    }

    /// The cart's displacement `end.x − start.x`, m.
    pub fn displacement(&self) -> f64 {
        self.end.x - self.start.x
    }

    /// Checks both states for a plant of `links` links.
    pub fn validate(&self, links: usize) -> Result<(), CoreError> {
        self.start.validate(links)?;
        self.end.validate(links)
    }
}

impl Boundary {
    /// The conditions of a design of `plant` over `tf` from `start` to `end` (`docs/theory.md`
    /// (T12.1)–(T12.5)): the same functionals as a rest-to-rest move's (T7.6) with other
    /// targets. Each end state fixes the flat output's derivatives `y^(j)`, `j = 0..=deg P`,
    /// at its end through the linear map (T12.2) (the angles enter as the coordinates
    /// themselves, q = θ); the cart's velocity and position at tf are the integrals (T12.4),
    /// (T12.5), whose boundary terms are known once the ends are. So the conditions' matrix is
    /// the rest-to-rest one and the boundary is in the right-hand side only.
    pub fn conditions(
        &self,
        plant: &(impl Plant + ?Sized),
        tf: f64,
    ) -> Result<Vec<Condition>, CoreError> {
        let flat = plant.flat();
        let a = &flat.accel;
        let y0 = end_values(plant, &self.start)?;
        let y1 = end_values(plant, &self.end)?;
        let mut c = Vec::new();
        for (tau, y) in [(0.0, &y0), (1.0, &y1)] {
            for (j, &value) in y.iter().enumerate() {
                c.push(Condition::point(
                    format!("{}({})", derivative_name(flat.output, j), tau as u8),
                    tau,
                    j,
                    value * tf.powi(j as i32),
                ));
            }
        }
        let [velocity, position] = integral_targets(
            a,
            &y0,
            &y1,
            [self.start.x, self.start.v],
            [self.end.x, self.end.v],
            tf,
        );
        c.push(Condition::integral(
            "cart_velocity(tf)",
            Weight::One,
            0,
            velocity,
        ));
        c.push(Condition::integral(
            "cart_position(tf)",
            Weight::OneMinusTau,
            0,
            position,
        ));
        Ok(c)
    }
}

/// The targets of the cart's velocity and position conditions, `∫₀¹ y dτ` and
/// `∫₀¹ (1 − τ) y dτ`, of a move over `tf` (s) from the cart's `[x, v]` at the start to `[x, v]`
/// at the end (m, m/s), with `y0`, `y1` the flat output's derivatives at the ends (T12.2) and
/// `accel` the flat operator's `a_j` (`docs/theory.md` (T12.4)–(T12.5)).
pub(crate) fn integral_targets(
    accel: &[f64],
    y0: &[f64],
    y1: &[f64],
    start: [f64; 2],
    end: [f64; 2],
    tf: f64,
) -> [f64; 2] {
    let a = accel;
    let degree = a.len() - 1;
    // (T12.4): v(tf) − v(0) = a_0 ∫y dt + Σ_{j≥1} a_j [y^(j−1)]₀^tf
    let ends: f64 = (1..=degree).map(|j| a[j] * (y1[j - 1] - y0[j - 1])).sum();
    let velocity = (end[1] - start[1] - ends) / (a[0] * tf);
    // (T12.5): by parts, ∫(tf − t) y^(j) dt = −tf y^(j−1)(0) + [y^(j−2)]₀^tf for j ≥ 2 and
    // −tf y(0) + ∫y dt for j = 1
    let mut rest = 0.0;
    if degree >= 1 {
        rest += a[1] * (-tf * y0[0] + tf * velocity);
    }
    for j in 2..=degree {
        rest += a[j] * (-tf * y0[j - 1] + y1[j - 2] - y0[j - 2]);
    }
    let position = (end[0] - start[0] - start[1] * tf - rest) / (a[0] * tf * tf);
    [velocity, position]
}

/// The flat output's time derivatives `y^(j)`, `j = 0..=deg P`, at a state of the linear
/// model (T12.2): `x0'' = Σ a_j y^(j)`, `q_i = Σ c_ij y^(j)`, `q_i' = Σ c_ij y^(j+1)`.
pub(crate) fn end_values(
    plant: &(impl Plant + ?Sized),
    state: &EndState,
) -> Result<Vec<f64>, CoreError> {
    let flat = plant.flat();
    let n = flat.degree() + 1;
    if state.a == 0.0 && state.theta.iter().chain(&state.omega).all(|&v| v == 0.0) {
        return Ok(vec![0.0; n]);
    }
    let rows = 1 + 2 * flat.coordinates.len();
    // a coordinate whose rate needs y^(deg P + 1) is not fixed by the end values
    let representable = flat
        .coordinates
        .iter()
        .all(|row| row.iter().skip(n.saturating_sub(1)).all(|&c| c == 0.0));
    let mut m = DMatrix::zeros(rows, n);
    let mut b = DVector::zeros(rows);
    for (j, &a) in flat.accel.iter().enumerate() {
        m[(0, j)] = a;
    }
    b[0] = state.a;
    for (i, row) in flat.coordinates.iter().enumerate() {
        for (j, &c) in row.iter().enumerate() {
            if j < n {
                m[(1 + 2 * i, j)] = c;
            }
            if j + 1 < n {
                m[(2 + 2 * i, j + 1)] = c;
            }
        }
        b[1 + 2 * i] = state.theta(i);
        b[2 + 2 * i] = state.omega(i);
    }
    let solved = (rows == n && representable)
        .then(|| m.lu().solve(&b))
        .flatten()
        .filter(|y| y.iter().all(|v| v.is_finite()));
    solved
        .map(|y| y.iter().copied().collect())
        .ok_or(CoreError::InvalidInput {
            name: "start or end state",
            value: rows as f64,
            reason: "this plant's linear model cannot start or end away from rest (its state does \
                 not fix the flat output's derivatives)",
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_move_is_rest_to_rest_and_a_swing_is_not() {
        let mv = Move::new(2.0, 6.0).unwrap();
        let b = Boundary::rest_to_rest(&mv);
        assert!(b.is_rest_to_rest(&mv));
        assert_eq!(b.displacement(), 2.0);
        let mut swinging = b.clone();
        swinging.start.theta = vec![0.1];
        assert!(!swinging.is_rest_to_rest(&mv));
        assert_eq!(swinging.start.theta(0), 0.1);
        assert_eq!(swinging.start.theta(1), 0.0);
        assert!(swinging.validate(1).is_ok());
        assert!(swinging.validate(0).is_err());
        let mut bad = b;
        bad.end.v = f64::NAN;
        assert!(bad.validate(1).is_err());
    }
}
