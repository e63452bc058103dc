//! The objectives that spend spare freedom (`docs/theory.md` (T4.4)–(T4.5)), by name.
//!
//! Any other quadratic objective (an [`sta_core::Objective`]) is set on the
//! [`LinearDesign`](sta_core::LinearDesign) with `with_objective`, and the optimiser honours it.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::OptimError;

/// What the coefficients left free by the conditions are chosen to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Objective {
    /// Least acceleration energy `∫₀^tf x0''² dt` (T4.4): a QP. The default.
    #[default]
    #[serde(rename = "accel-energy")]
    AccelerationEnergy,
    /// Least peak `|x0''|` on the grid (T4.5): an LP in epigraph form.
    #[serde(rename = "peak-accel")]
    PeakAcceleration,
    /// Least force energy `∫₀^tf F² dt` on the linear force model (T10.25): a QP; needs a
    /// plant whose cart has a mass.
    #[serde(rename = "force-energy")]
    ForceEnergy,
}

impl Objective {
    /// The name the CLI and JSON use: `accel-energy`, `peak-accel`, `force-energy`.
    pub fn as_str(self) -> &'static str {
        match self {
            Objective::AccelerationEnergy => "accel-energy",
            Objective::PeakAcceleration => "peak-accel",
            Objective::ForceEnergy => "force-energy",
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Objective {
    type Err = OptimError;

    /// ```
    /// use sta_optim::Objective;
    /// assert_eq!("peak-accel".parse::<Objective>()?, Objective::PeakAcceleration);
    /// assert!("fastest".parse::<Objective>().is_err());
    /// # Ok::<(), sta_optim::OptimError>(())
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "accel-energy" => Ok(Objective::AccelerationEnergy),
            "peak-accel" => Ok(Objective::PeakAcceleration),
            "force-energy" => Ok(Objective::ForceEnergy),
            _ => Err(OptimError::InvalidInput {
                name: "objective",
                value: format!("'{s}'"),
                reason: "use 'accel-energy', 'peak-accel' or 'force-energy'".into(),
            }),
        }
    }
}
