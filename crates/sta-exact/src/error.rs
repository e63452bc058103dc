//! Typed errors of the exact-model design (`docs/theory.md` (T5.3)–(T5.4)).
//!
//! "No solution" always means *none found within the limits*: with unbounded acceleration
//! almost any move has some exact solution with |θ| close to 90°, so every error says which
//! limit stopped the search and how far the continuation in `d` got.

use sta_core::{CoreError, Verdict};
use thiserror::Error;

/// Why the last attempt of a continuation step failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// Every damped Newton step would take |θ| to the domain bound (T5.1 needs |θ| < π/2).
    AngleLimit {
        /// The largest |θ| of the rejected trial point, degrees.
        max_theta_deg: f64,
    },
    /// A solution was found but it needs a larger angle than `theta_max`.
    ThetaMax {
        /// The limit, degrees.
        limit_deg: f64,
        /// The angle the solution needs, degrees.
        needed_deg: f64,
    },
    /// Newton's method stopped decreasing the residual (a fold of the solution branch, or no
    /// solution near the start).
    NotConverging {
        /// Largest residual, relative to its tolerance, when it stopped.
        relative_residual: f64,
    },
    /// The Jacobian of the conditions is singular (a fold or a degenerate ansatz).
    Singular,
    /// The wall-time budget ran out.
    TimeBudget {
        /// The budget, s.
        seconds: f64,
        /// Newton iterations of the solve it stopped.
        iterations: usize,
        /// Largest residual, relative to its tolerance, it had reached.
        relative_residual: f64,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            // two decimals for an angle of degrees, exponent form for one of 1e200 degrees
            Failure::AngleLimit { max_theta_deg } if max_theta_deg.abs() < 1e6 => write!(
                f,
                "the angle would reach {max_theta_deg:.2} deg (the exact inversion needs |theta| < 90 deg)"
            ),
            Failure::AngleLimit { max_theta_deg } => write!(
                f,
                "the angle would reach {max_theta_deg:.2e} deg (the exact inversion needs |theta| < 90 deg)"
            ),
            Failure::ThetaMax {
                limit_deg,
                needed_deg,
            } => write!(
                f,
                "the solution needs |theta| = {needed_deg:.3} deg, above theta_max = {limit_deg} deg"
            ),
            Failure::NotConverging { relative_residual } => write!(
                f,
                "Newton's method stalled with residual {relative_residual:.2e} times its tolerance"
            ),
            Failure::Singular => write!(f, "the Jacobian of the conditions is singular"),
            Failure::TimeBudget {
                seconds,
                iterations,
                relative_residual,
            } => write!(
                f,
                "the time budget of {} s ran out after {iterations} Newton iteration(s) \
                 (residual {relative_residual:.2e} times its tolerance)",
                sta_core::number_text(*seconds)
            ),
        }
    }
}

/// What can go wrong in an exact-model design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExactError {
    /// Invalid input to the core types (length, move, ansatz name).
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A design option out of its domain (`theta_max <= 0`, NaN limits, ...).
    #[error("invalid {name} = {}: {reason}", sta_core::number_text(*.value))]
    InvalidInput {
        /// Option name as the CLI spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A design name that is not `exact` or `exact:BASIS`.
    #[error("invalid design name '{name}': {reason}")]
    InvalidName {
        /// The name given.
        name: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The ansatz leaves fewer free coefficients than there are nonlinear conditions.
    #[error(
        "the ansatz '{ansatz}' leaves {free} free coefficient(s) after the end conditions, but the \
         {what} needs {needed}; use e.g. {suggestion}"
    )]
    NotEnoughFreedom {
        /// Ansatz name.
        ansatz: String,
        /// Free coefficients after the linear conditions.
        free: usize,
        /// Nonlinear conditions to meet.
        needed: usize,
        /// Which design (`exact design`, `robust exact design`).
        what: &'static str,
        /// A basis that has room.
        suggestion: &'static str,
    },
    /// Newton's method with continuation in `d` found no solution within the limits.
    #[error(
        "no exact solution found for d = {} m: continuation reached d = {} m after \
         {continuation_steps} step(s); last attempt: {cause}",
        sta_core::number_text(*.d_target),
        sta_core::number_text(*.d_reached)
    )]
    NoSolution {
        /// The displacement asked for, m.
        d_target: f64,
        /// The largest displacement solved (within the limits), m.
        d_reached: f64,
        /// Successful continuation steps.
        continuation_steps: usize,
        /// Why the last attempt failed.
        cause: Failure,
    },
    /// The solution violates a cart limit (`a_max`, `x_min`, `x_max`).
    #[error("the exact design violates {name}: {} against the limit {}", sta_core::figure_text(*.value), sta_core::number_text(*.limit))]
    LimitNotMet {
        /// The limit's name.
        name: &'static str,
        /// The limit.
        limit: f64,
        /// The design's value.
        value: f64,
    },
    /// A numerical step failed unexpectedly (non-finite values).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl ExactError {
    /// What the error says about the input: bad values, names and a basis without room are
    /// [`Verdict::Input`]; a continuation that found no solution within the limits is
    /// [`Verdict::NoSolution`] ([`Verdict::TimeBudget`] when the budget stopped it).
    pub fn verdict(&self) -> Verdict {
        match self {
            ExactError::Core(e) => e.verdict(),
            ExactError::InvalidInput { .. }
            | ExactError::InvalidName { .. }
            | ExactError::NotEnoughFreedom { .. } => Verdict::Input,
            ExactError::NoSolution {
                cause: Failure::TimeBudget { .. },
                ..
            } => Verdict::TimeBudget,
            ExactError::NoSolution { .. } | ExactError::LimitNotMet { .. } => Verdict::NoSolution,
            ExactError::Numerical(_) => Verdict::Numerical,
        }
    }

    /// The largest displacement solved, when the error is [`ExactError::NoSolution`].
    pub fn d_reached(&self) -> Option<f64> {
        match self {
            ExactError::NoSolution { d_reached, .. } => Some(*d_reached),
            _ => None,
        }
    }
}
