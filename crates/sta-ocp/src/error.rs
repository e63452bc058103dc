//! Why an optimal-control problem has no answer (`docs/theory.md` §12.3).

use thiserror::Error;

/// The failures of [`crate::OptimalControl::solve`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OcpError {
    /// The problem is ill-posed (a bad value, a limit not taken): exit 2.
    #[error("{0}")]
    InvalidInput(String),
    /// The limits cannot be met by any cart motion of this duration, whatever the plant does
    /// (the cart's own conditions and limits, linear in the input, have no solution): exit 2.
    #[error("the limits cannot be met: {0}")]
    Infeasible(String),
    /// The SQP did not converge within its iteration budget (this proves nothing): exit 4.
    #[error(
        "the optimal control did not converge on {intervals} intervals in {iterations} \
         iterations (largest defect {max_defect:.3e}): {reason}"
    )]
    NotConverged {
        /// Input intervals of the grid that failed.
        intervals: usize,
        /// SQP iterations spent on it.
        iterations: usize,
        /// The largest matching defect reached (rad, rad/s, m, m/s).
        max_defect: f64,
        /// What stopped it.
        reason: String,
    },
    /// The wall-time budget ran out: exit 4.
    #[error(
        "the time budget of {seconds} s ran out after {iterations} SQP iterations (largest \
         defect {max_defect:.3e})"
    )]
    TimeBudget {
        /// The budget, s.
        seconds: f64,
        /// SQP iterations done.
        iterations: usize,
        /// The largest matching defect reached.
        max_defect: f64,
    },
}

impl OcpError {
    /// What kind of failure this is: bad input, limits certified infeasible (the cart's own
    /// rows, exact in the input, have no solution), no convergence, or the time budget.
    pub fn verdict(&self) -> sta_core::Verdict {
        use sta_core::Verdict;
        match self {
            OcpError::InvalidInput(_) => Verdict::Input,
            OcpError::Infeasible(_) => Verdict::Infeasible,
            OcpError::NotConverged { .. } => Verdict::NoSolution,
            OcpError::TimeBudget { .. } => Verdict::TimeBudget,
        }
    }

    /// The documented exit code: 2 for bad input or certified infeasible limits, 4 otherwise.
    pub fn exit_code(&self) -> i32 {
        self.verdict().exit_code()
    }
}
