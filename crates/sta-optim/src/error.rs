//! Typed errors of the optimised designs.
//!
//! Nothing here panics on user input. Errors fall in two classes, which the command line maps
//! to two exit codes ([`OptimError::is_input_error`]):
//!
//! - the input cannot be designed as asked: a bad value ([`OptimError::InvalidInput`]), a
//!   limit set that provably cannot be met ([`OptimError::Infeasible`], backed by Clarabel's
//!   infeasibility certificate or by the unique design of a basis without freedom), a core
//!   input error ([`OptimError::Core`]);
//! - the computation failed, which proves nothing about the input: Clarabel stopped without a
//!   solution or a certificate ([`OptimError::NoSolution`]), a limit still broken on the
//!   check grid after every refinement ([`OptimError::LimitNotMet`]), a core numerical
//!   failure.
//!
//! Messages are sentences; numbers are written `{:e}`-style; Clarabel's status words stay in
//! the typed [`SolverFailure`], never in the text.

use std::fmt;

use serde::Serialize;
use thiserror::Error;

use crate::limit_kind::LimitKind;
use sta_core::{CoreError, Verdict};

/// What can go wrong while setting up or solving an optimised design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptimError {
    /// The linear design itself failed (bad ansatz, inconsistent conditions, or a basis without
    /// room for extra conditions: [`CoreError::NotEnoughFreedom`] names one with room).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A value out of its domain: a limit (`v_max ≤ 0`, `x_min ≥ x_max`, `theta_max ≥ 90°`,
    /// NaN, …), a setting, an objective name, two objectives for one design.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidInput {
        /// The name as the command line and JSON spell it (`v_max`, `grid_points`,
        /// `objective`, …).
        name: &'static str,
        /// The rejected value, as written in the message (numbers `{:e}`-style).
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The limits cannot all be met by any design in the ansatz: Clarabel returned a
    /// certificate of primal infeasibility, or the unique design of a basis without freedom
    /// breaks them.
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
    /// A residual bound over a parameter range (T7.12) cannot be met by any design in the
    /// ansatz, whatever the limits: Clarabel returned a certificate of primal infeasibility
    /// with the limits dropped, or a basis without freedom leaves more.
    #[error("the residual bound over the range cannot be met: {detail}")]
    ResidualInfeasible {
        /// A sentence for the user.
        detail: String,
    },
    /// A limit still fails on the fine check grid after the grid refinements and margin
    /// tightenings (a numerical failure: nothing is proved about the limit).
    #[error(
        "limit {limit} not met on the check grid after {refinements} refinements: \
         {} against {} at t = {} s",
        sta_core::figure_text(*.value),
        sta_core::number_text(*.bound),
        sta_core::figure_text(*.t)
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
    /// The optimiser found no solution and no certificate of infeasibility.
    #[error(
        "the optimiser found no solution, which proves nothing about the limits: {failure}{}",
        if detail.is_empty() { String::new() } else { format!(" ({detail})") }
    )]
    NoSolution {
        /// What went wrong, as a type.
        failure: SolverFailure,
        /// More on the case (empty when there is nothing to add).
        detail: String,
    },
}

impl OptimError {
    /// Whether the error says the input cannot be designed as asked (bad values, limits
    /// proven infeasible, a core input error) rather than that the computation failed.
    pub fn is_input_error(&self) -> bool {
        self.verdict().is_input()
    }

    /// What the error says about the input, as a solver status: a certificate of
    /// infeasibility is [`Verdict::Infeasible`]; a stop without solution or certificate, and a
    /// limit still broken after every refinement, are [`Verdict::NoSolution`].
    pub fn verdict(&self) -> Verdict {
        match self {
            OptimError::Core(e) => e.verdict(),
            OptimError::InvalidInput { .. } => Verdict::Input,
            OptimError::Infeasible { .. } | OptimError::ResidualInfeasible { .. } => {
                Verdict::Infeasible
            }
            OptimError::LimitNotMet { .. } | OptimError::NoSolution { .. } => Verdict::NoSolution,
        }
    }

    /// An [`OptimError::InvalidInput`] for a number.
    pub(crate) fn invalid(name: &'static str, value: f64, reason: impl Into<String>) -> Self {
        OptimError::InvalidInput {
            name,
            value: format!("{value:e}"),
            reason: reason.into(),
        }
    }
}

/// Why Clarabel returned no solution (its status, as a type with a sentence each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverFailure {
    /// The iteration limit was reached (`MaxIterations`, `MaxTime`).
    IterationLimit,
    /// The interior-point iteration lost accuracy (`NumericalError`, `InsufficientProgress`):
    /// typically a badly scaled problem, a basis with many coefficients under tight limits.
    LostAccuracy,
    /// Clarabel reported a reduced-accuracy solution (`AlmostSolved`) and the settings do not
    /// accept it.
    ReducedAccuracy,
    /// The problem is unbounded (`DualInfeasible`): the objective misses a free direction.
    Unbounded,
    /// The problem could not be set up (settings or dimensions refused).
    Setup,
    /// The solution has non-finite entries.
    NonFinite,
    /// Clarabel reported the rows infeasible, but its Farkas vector does not prove it on the
    /// rows (`certificate`): a numerical artefact, not a certificate.
    UnverifiedCertificate,
    /// Any other status without a solution.
    Other,
}

impl fmt::Display for SolverFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SolverFailure::IterationLimit => {
                "the interior-point method reached its iteration limit; raise max_iter or \
                 loosen the tolerance"
            }
            SolverFailure::LostAccuracy => {
                "the interior-point method lost accuracy on this badly scaled problem; try a \
                 basis with fewer coefficients (e.g. bernstein:16) or looser limits"
            }
            SolverFailure::ReducedAccuracy => {
                "the solver reached only reduced accuracy, and accept_almost_solved is off"
            }
            SolverFailure::Unbounded => {
                "the problem is unbounded (the objective does not see some free direction)"
            }
            SolverFailure::Setup => "the problem could not be set up",
            SolverFailure::NonFinite => "the solution has non-finite coefficients",
            SolverFailure::UnverifiedCertificate => {
                "the solver reported the limits infeasible, but its certificate does not hold on \
                 the constraint rows (a numerical artefact: a nearby basis or duration may design)"
            }
            SolverFailure::Other => "the solver stopped without a solution",
        })
    }
}

fn names(limits: &[LimitKind]) -> String {
    limits
        .iter()
        .map(|l| l.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_sentences_with_e_numbers() {
        let e = OptimError::invalid("theta_max", 1e308, "must be below 90");
        assert_eq!(e.to_string(), "invalid theta_max = 1e308: must be below 90");
        assert!(e.is_input_error());
        let e = OptimError::NoSolution {
            failure: SolverFailure::LostAccuracy,
            detail: String::new(),
        };
        let s = e.to_string();
        assert!(
            !s.contains("NumericalError") && s.contains("lost accuracy"),
            "{s}"
        );
        assert!(!e.is_input_error());
    }
}
