//! The design choice shared by every command (`--ansatz`, …) and the design it produces.

use clap::Args;
use serde_json::{json, Value};
use sta_core::{bases, CartMotion, LinearDesign, Move, Pendulum, Protocol};

use crate::error::CliError;

/// Which design to make.
#[derive(Debug, Clone, Args)]
pub struct DesignChoice {
    /// Ansatz for α: poly7 (the paper's), poly:N (odd N >= 7).
    #[arg(long, default_value = "poly7")]
    pub ansatz: String,
}

/// A design, whatever method made it.
pub enum Designed {
    /// A linear invariant-based design.
    Linear(Protocol),
}

impl Designed {
    /// The cart motion to simulate.
    pub fn motion(&self) -> &dyn CartMotion {
        match self {
            Designed::Linear(p) => p,
        }
    }

    /// The design's name (ansatz).
    pub fn name(&self) -> String {
        self.motion().label()
    }

    /// The JSON keys of `sta design` that describe the coefficients and conditions.
    pub fn json(&self) -> Value {
        match self {
            Designed::Linear(p) => {
                let r = p.report();
                json!({
                    "coefficients": p.alpha_monomials(),
                    "basis_coefficients": p.coefficients(),
                    "cart_coefficients": p.cart_monomials(),
                    "conditions": r.conditions.iter().map(|c| json!({"name": c.name, "target": c.target, "residual": c.residual})).collect::<Vec<_>>(),
                    "condition_number": r.condition_number,
                    "rank": r.rank,
                    "identically_met": r.identically_met,
                    "redundant": r.redundant,
                    "objective": r.objective,
                    "objective_value": r.objective_value,
                })
            }
        }
    }
}

impl DesignChoice {
    /// Solves the chosen design of `mv` on `pendulum`.
    pub fn design(&self, pendulum: Pendulum, mv: Move) -> Result<Designed, CliError> {
        let ansatz = bases::from_name(&self.ansatz)?;
        Ok(Designed::Linear(
            LinearDesign::new(pendulum, mv, ansatz).solve()?,
        ))
    }

    /// The `params` entries of the choice.
    pub fn params(&self) -> Value {
        json!({ "ansatz": self.ansatz })
    }
}
