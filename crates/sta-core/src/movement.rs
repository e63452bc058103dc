//! The move to make: a displacement `d` of the cart in a time `tf`.

use serde::{Deserialize, Serialize};

use crate::error::{finite, positive, CoreError};

/// A rest-to-rest displacement of the cart by `d` metres in `tf` seconds.
///
/// `d` may be negative (a move to the left) or zero; `tf` must be positive.
///
/// ```
/// use sta_core::Move;
/// let m = Move::new(2.0, 6.0)?;
/// assert_eq!((m.d(), m.tf()), (2.0, 6.0));
/// assert!(Move::new(2.0, 0.0).is_err());
/// assert!(Move::new(f64::NAN, 1.0).is_err());
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Move {
    d: f64,
    tf: f64,
}

impl Move {
    /// A move of `d` metres in `tf` seconds.
    pub fn new(d: f64, tf: f64) -> Result<Self, CoreError> {
        Ok(Self {
            d: finite("d", d)?,
            tf: positive("tf", tf)?,
        })
    }

    /// Displacement `d`, m.
    pub fn d(&self) -> f64 {
        self.d
    }

    /// Duration `tf`, s.
    pub fn tf(&self) -> f64 {
        self.tf
    }

    /// The same move over another distance (used by continuation in `d`).
    pub fn with_distance(self, d: f64) -> Result<Self, CoreError> {
        Ok(Self {
            d: finite("d", d)?,
            ..self
        })
    }
}
