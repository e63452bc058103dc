//! How a design ended: a [`DesignStatus`] (solved, infeasible, no solution found, numerical
//! failure, time budget run out) and the design when solved. As with an interior-point
//! solver's status, a well-posed problem that has no solution, or whose search found none, is
//! an outcome to report, not an error; [`DesignError`] is left for input that cannot be
//! designed as given.

use serde::Serialize;
use sta_core::Verdict;

use crate::designed::Designed;
use crate::error::DesignError;

/// How a design ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum DesignStatus {
    /// A design meets every condition and limit.
    Solved,
    /// The limits or conditions provably cannot be met (exit 2).
    Infeasible {
        /// The certificate's sentence: which limits, and why.
        certificate: String,
    },
    /// The search found no solution, which proves nothing (exit 4).
    NoSolution {
        /// Why it stopped.
        reason: String,
    },
    /// A numerical step failed (exit 4).
    Numerical {
        /// What failed.
        reason: String,
    },
    /// The wall-time budget ran out (exit 4).
    TimeBudget {
        /// How far it got.
        reason: String,
    },
}

impl DesignStatus {
    /// Whether a design was made.
    pub fn is_solved(&self) -> bool {
        matches!(self, DesignStatus::Solved)
    }

    /// The exit code of a front end that stops on this status (0 when solved).
    pub fn exit_code(&self) -> i32 {
        match self {
            DesignStatus::Solved => 0,
            DesignStatus::Infeasible { .. } => Verdict::Infeasible.exit_code(),
            DesignStatus::NoSolution { .. } => Verdict::NoSolution.exit_code(),
            DesignStatus::Numerical { .. } => Verdict::Numerical.exit_code(),
            DesignStatus::TimeBudget { .. } => Verdict::TimeBudget.exit_code(),
        }
    }

    /// The sentence for the user (empty when solved).
    pub fn text(&self) -> &str {
        match self {
            DesignStatus::Solved => "",
            DesignStatus::Infeasible { certificate: t }
            | DesignStatus::NoSolution { reason: t }
            | DesignStatus::Numerical { reason: t }
            | DesignStatus::TimeBudget { reason: t } => t,
        }
    }
}

/// The outcome of a design: its status, the design when solved, and the typed failure
/// otherwise (kept so that [`DesignOutcome::into_result`] gives back the error as the method
/// raised it).
#[derive(Debug)]
pub struct DesignOutcome {
    status: DesignStatus,
    design: Option<Designed>,
    failure: Option<DesignError>,
}

impl DesignOutcome {
    /// The outcome of a method's result: an input error stays an error, every other failure
    /// becomes the status its verdict names.
    pub(crate) fn from_result(result: Result<Designed, DesignError>) -> Result<Self, DesignError> {
        let e = match result {
            Ok(d) => {
                return Ok(Self {
                    status: DesignStatus::Solved,
                    design: Some(d),
                    failure: None,
                })
            }
            Err(e) => e,
        };
        let text = e.to_string();
        let status = match e.verdict() {
            Verdict::Input => return Err(e),
            Verdict::Infeasible => DesignStatus::Infeasible { certificate: text },
            Verdict::NoSolution => DesignStatus::NoSolution { reason: text },
            Verdict::Numerical | Verdict::Output => DesignStatus::Numerical { reason: text },
            Verdict::TimeBudget => DesignStatus::TimeBudget { reason: text },
        };
        Ok(Self {
            status,
            design: None,
            failure: Some(e),
        })
    }

    /// How the design ended.
    pub fn status(&self) -> &DesignStatus {
        &self.status
    }

    /// The design, when solved.
    pub fn design(&self) -> Option<&Designed> {
        self.design.as_ref()
    }

    /// The design when solved, the failure as an error otherwise.
    pub fn into_result(self) -> Result<Designed, DesignError> {
        match (self.design, self.failure) {
            (Some(d), _) => Ok(d),
            (None, Some(e)) => Err(e),
            (None, None) => Err(DesignError::Numerical(
                "the design ended without a design or a failure".into(),
            )),
        }
    }
}
