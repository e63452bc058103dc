//! The states a move starts from and ends in (`docs/theory.md` §12): the cart's position,
//! velocity and acceleration and each link's angle and rate at t = 0 and at t = tf. The
//! paper's moves are rest to rest; a start that already swings, a cart already moving or an
//! arrival at cruising speed are other boundaries of the same design problem.

use serde::{Deserialize, Serialize};

use crate::error::{finite, CoreError};
use crate::movement::Move;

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
