//! Typed errors of the exact design by shooting (`docs/theory.md` §8, (T8.6)).
//!
//! "No solution" means *none found*: the SQP iteration (T8.4) with continuation in `d` (T8.6)
//! did not reach a trajectory that ends at rest within the limits. Every such error carries the
//! largest displacement that was solved and why the last attempt failed; none claims that no
//! solution exists.

use sta_core::CoreError;
use thiserror::Error;

/// Why the last attempt of the shooting iteration failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ShootingFailure {
    /// The iteration stopped before the matching and end conditions (T8.2) were met.
    NotConverging {
        /// Newton/SQP iterations spent.
        iterations: usize,
        /// The largest defect (rad or rad/s) when it stopped.
        max_defect: f64,
    },
    /// The line search found no acceptable step along the SQP direction (T8.5).
    LineSearch {
        /// The largest defect (rad or rad/s) at the last accepted iterate.
        max_defect: f64,
    },
    /// Every trial trajectory fell (a link reached 90° from its rest position).
    Fell {
        /// When the last trial fell, s.
        time: f64,
    },
    /// The linearised problem (T8.4) is singular (not enough freedom in the input, or a fold).
    Singular,
    /// A solution was found but it breaks a limit (`theta_max`, `a_max`, `x_min`, `x_max`).
    Limit {
        /// The limit's name as the CLI spells it.
        name: &'static str,
        /// The limit (degrees for `theta_max`, SI otherwise).
        limit: f64,
        /// The design's value in the same unit.
        value: f64,
    },
    /// The integrator gave up (step-size underflow, step budget).
    Integration(String),
    /// The continuation spent its budget of attempts before reaching the full move.
    ContinuationBudget {
        /// Attempts made.
        attempts: usize,
    },
    /// The wall-time budget ran out (`ShootingSettings::deadline`).
    TimeBudget {
        /// The budget, s.
        seconds: f64,
        /// SQP iterations of the solve it stopped.
        iterations: usize,
        /// The largest defect (rad or rad/s) it had reached.
        max_defect: f64,
    },
}

impl std::fmt::Display for ShootingFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShootingFailure::NotConverging {
                iterations,
                max_defect,
            } => write!(
                f,
                "the SQP iteration did not converge in {iterations} iteration(s) (largest defect {max_defect:.2e})"
            ),
            ShootingFailure::LineSearch { max_defect } => write!(
                f,
                "the line search found no acceptable step (largest defect {max_defect:.2e})"
            ),
            ShootingFailure::Fell { time } => {
                write!(f, "every trial trajectory fell (last at t = {time:.4} s)")
            }
            ShootingFailure::Singular => {
                write!(f, "the linearised shooting problem is singular")
            }
            ShootingFailure::Limit { name, limit, value } => write!(
                f,
                "the solution needs {name} = {}, beyond the limit {}",
                sta_core::number_text(*value),
                sta_core::number_text(*limit)
            ),
            ShootingFailure::Integration(reason) => write!(f, "the integrator failed: {reason}"),
            ShootingFailure::ContinuationBudget { attempts } => write!(
                f,
                "the continuation in d spent its {attempts} attempts before the full move"
            ),
            ShootingFailure::TimeBudget {
                seconds,
                iterations,
                max_defect,
            } => write!(
                f,
                "the time budget of {} s ran out after {iterations} SQP iteration(s) (largest \
                 defect {max_defect:.2e})",
                sta_core::number_text(*seconds)
            ),
        }
    }
}

/// What can go wrong in an exact design by shooting.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShootingError {
    /// Invalid input to the core types (plant, move, basis name) or a failed linear design.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A design option out of its domain (`segments = 0`, `theta_max <= 0`, NaN limits, ...).
    #[error("invalid {name} = {}: {reason}", sta_core::number_text(*.value))]
    InvalidInput {
        /// Option name as the CLI spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The move needs more shooting segments than the SQP's dense KKT system can hold in
    /// memory and time (`docs/theory.md` §8: `S = ⌈ω_N tf / 2⌉` segments, each adding `2m + 2`
    /// unknowns for a state of dimension `m`).
    #[error(
        "the shooting grid of this move needs {segments} segments (omega_N tf = {}), above \
         the bound of {limit} for this plant ({} unknowns in the SQP); a linear design (bernstein:N) \
         has no such bound",
        sta_core::number_text(*.omega_tf),
        super::design::MAX_UNKNOWNS
    )]
    TooManySegments {
        /// Segments the grid needs.
        segments: usize,
        /// The most this plant's SQP may use.
        limit: usize,
        /// `ω_N tf` of the fastest mode.
        omega_tf: f64,
    },
    /// No solution found: the iteration with continuation in `d` did not reach a trajectory
    /// that ends at rest within the limits.
    #[error(
        "no exact solution found for d = {} m: continuation reached d = {} m after \
         {continuation_steps} step(s); last attempt: {cause}",
        sta_core::number_text(*.d_target),
        sta_core::number_text(*.d_reached)
    )]
    NoSolution {
        /// The displacement asked for, m.
        d_target: f64,
        /// The largest displacement solved within the limits, m (0 when none).
        d_reached: f64,
        /// Successful continuation steps.
        continuation_steps: usize,
        /// Why the last attempt failed.
        cause: ShootingFailure,
    },
}

impl ShootingError {
    /// What the error says about the input: a bad option and a grid too large for the SQP are
    /// [`Verdict::Input`](sta_core::Verdict::Input); no trajectory found is [`Verdict::NoSolution`](sta_core::Verdict::NoSolution)
    /// ([`Verdict::TimeBudget`](sta_core::Verdict::TimeBudget) when the budget stopped it).
    pub fn verdict(&self) -> sta_core::Verdict {
        use sta_core::Verdict;
        match self {
            ShootingError::Core(e) => e.verdict(),
            ShootingError::InvalidInput { .. } | ShootingError::TooManySegments { .. } => {
                Verdict::Input
            }
            ShootingError::NoSolution {
                cause: ShootingFailure::TimeBudget { .. },
                ..
            } => Verdict::TimeBudget,
            ShootingError::NoSolution { .. } => Verdict::NoSolution,
        }
    }

    /// The largest displacement solved, when the error is [`ShootingError::NoSolution`].
    pub fn d_reached(&self) -> Option<f64> {
        match self {
            ShootingError::NoSolution { d_reached, .. } => Some(*d_reached),
            _ => None,
        }
    }
}
