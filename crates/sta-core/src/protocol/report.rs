//! How a design's coefficients were found: the residual of every condition (§4.3 of
//! `docs/theory.md`), the rank and conditioning of the reduced system, and the objective.

use serde::Serialize;

/// The residual of one condition at the solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionResidual {
    /// Condition name.
    pub name: String,
    /// Its target value.
    pub target: f64,
    /// `ℓ(α) − target`.
    pub residual: f64,
}

/// How the coefficients were found: residuals, rank, conditioning, objective.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct SolveReport {
    /// Every condition with its residual, in the order given.
    pub conditions: Vec<ConditionResidual>,
    /// `σ_max/σ_min` of the independent, row-scaled conditions.
    pub condition_number: f64,
    /// Number of independent conditions.
    pub rank: usize,
    /// Number of coefficients of the ansatz.
    pub coefficients: usize,
    /// Conditions the ansatz meets by itself (their rows vanish).
    pub identically_met: Vec<String>,
    /// Conditions implied by earlier ones.
    pub redundant: Vec<String>,
    /// Objective that fixed the spare freedom, if there was any.
    pub objective: Option<String>,
    /// Its value at the solution.
    pub objective_value: Option<f64>,
}

impl SolveReport {
    /// The report of coefficients `c` found for `system` (reduced as `reduction`), with the
    /// objective that fixed the spare freedom and its value, if any.
    pub fn new(
        system: &crate::builder::LinearSystem,
        reduction: &crate::builder::Reduction,
        c: &nalgebra::DVector<f64>,
        objective: Option<(String, f64)>,
    ) -> Self {
        let res = system.residuals(c);
        let names = system.names();
        let named = |rows: &[usize]| rows.iter().map(|&i| names[i].clone()).collect();
        Self {
            conditions: names
                .iter()
                .enumerate()
                .map(|(i, name)| ConditionResidual {
                    name: name.clone(),
                    target: system.rhs()[i],
                    residual: res[i],
                })
                .collect(),
            condition_number: reduction.condition_number,
            rank: reduction.rank(),
            coefficients: c.len(),
            identically_met: named(&reduction.identically_met),
            redundant: named(&reduction.redundant),
            objective: objective.as_ref().map(|o| o.0.clone()),
            objective_value: objective.map(|o| o.1),
        }
    }

    /// Largest |residual| relative to `max(|target|, scale)`.
    pub fn max_relative_residual(&self, scale: f64) -> f64 {
        self.conditions
            .iter()
            .map(|c| c.residual.abs() / c.target.abs().max(scale))
            .fold(0.0, f64::max)
    }
}
