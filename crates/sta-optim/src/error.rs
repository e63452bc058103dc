//! Typed errors of the optimised designs.
//!
//! Nothing here panics on user input: bad limits and settings, infeasible limit sets, solver
//! failures and designs without freedom all come back as an [`OptimError`].

use thiserror::Error;

use crate::limits::LimitKind;
use sta_core::CoreError;

/// What can go wrong while setting up or solving an optimised design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptimError {
    /// The linear design itself failed (bad ansatz, inconsistent conditions, or a basis without
    /// room for extra conditions: [`CoreError::NotEnoughFreedom`] names one with room).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A limit is out of its domain (`v_max ≤ 0`, `x_min ≥ x_max`, `theta_max ≥ 90°`, NaN, …).
    #[error("invalid limit {name} = {value:e}: {reason}")]
    InvalidLimit {
        /// Limit name as the CLI spells it (`v_max`, `x_min`, …).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A setting is out of its domain.
    #[error("invalid setting {name} = {value:e}: {reason}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An objective name that is not `accel-energy` or `peak-accel`.
    #[error("unknown objective '{0}': use 'accel-energy' or 'peak-accel'")]
    UnknownObjective(String),
    /// The limits cannot all be met by any design in the ansatz (Clarabel reported the problem
    /// primal infeasible, or the unique design breaks them).
    #[error("infeasible limits: {}: {detail}", names(limits))]
    Infeasible {
        /// The limits responsible: each infeasible on its own when `alone`, otherwise a set
        /// whose every member must be relaxed or dropped for the rest to be feasible.
        limits: Vec<LimitKind>,
        /// Whether each listed limit is infeasible on its own.
        alone: bool,
        /// A sentence for the user.
        detail: String,
    },
    /// A limit still fails on the fine check grid after the grid refinements.
    #[error(
        "limit {limit} not met on the check grid after {refinements} refinements: \
         {value:.6e} against {bound:.6e} at t = {t:.4} s"
    )]
    LimitNotMet {
        /// The limit that fails.
        limit: LimitKind,
        /// The worst value found.
        value: f64,
        /// The bound.
        bound: f64,
        /// Where, s.
        t: f64,
        /// Refinement rounds done.
        refinements: usize,
    },
    /// Clarabel stopped without a solution or an infeasibility certificate.
    #[error("the optimiser found no solution, which proves nothing about the limits (solver status {status}): {detail}")]
    Solver {
        /// Clarabel's status, e.g. `MaxIterations`.
        status: String,
        /// What it means here.
        detail: String,
    },
}

fn names(limits: &[LimitKind]) -> String {
    limits
        .iter()
        .map(|l| l.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
