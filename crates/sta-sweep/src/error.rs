//! Typed errors of the sweeps: bad ranges and parameters are rejected before any simulation,
//! with a message that names the offending input.

use thiserror::Error;

/// What can go wrong in a sweep, a search for the optimal tf or a map.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    /// A range `A:B:N` that cannot be sampled (A > B, N = 0, non-finite, …).
    #[error("invalid range {name} = {spec}: {reason}")]
    InvalidRange {
        /// Which range (`tf`, `d`, `l`, `omega_tf`).
        name: String,
        /// The range as given.
        spec: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A scalar parameter out of its domain.
    #[error("invalid {name} = {}: {reason}", sta_core::number_text(*.value))]
    InvalidInput {
        /// Parameter name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The model or move could not be built.
    #[error(transparent)]
    Core(#[from] sta_core::CoreError),
    /// The plant description is invalid (a list of the wrong length, a non-positive value).
    #[error("{0}")]
    Plant(String),
    /// The simulator settings are invalid.
    #[error(transparent)]
    Sim(#[from] sta_sim::SimError),
    /// The design's wall-time budget ran out before every design and simulation was made: an
    /// unfinished search or map answers nothing.
    #[error(
        "the time budget of {} s ran out after {done} of {total} design(s) and simulation(s) \
         (raise it with --max-seconds)",
        sta_core::number_text(*.seconds)
    )]
    TimeBudget {
        /// The budget, s.
        seconds: f64,
        /// Designs and simulations made.
        done: usize,
        /// Designs and simulations asked for.
        total: usize,
    },
}

impl SweepError {
    /// What the error says about the input: a bad range, value or plant is
    /// [`Verdict::Input`](sta_core::Verdict::Input); a budget that ran out is
    /// [`Verdict::TimeBudget`](sta_core::Verdict::TimeBudget).
    pub fn verdict(&self) -> sta_core::Verdict {
        match self {
            SweepError::InvalidRange { .. }
            | SweepError::InvalidInput { .. }
            | SweepError::Plant(_) => sta_core::Verdict::Input,
            SweepError::Core(e) => e.verdict(),
            SweepError::Sim(e) => e.verdict(),
            SweepError::TimeBudget { .. } => sta_core::Verdict::TimeBudget,
        }
    }
}

impl crate::min_time::MinTimeError {
    /// No solution within `tf_max` (s): the least time found, `tf` (s), is beyond it (a search
    /// that proves nothing about longer moves, exit 4).
    pub fn beyond_tf_max(tf_max: f64, tf: f64) -> Self {
        crate::min_time::MinTimeError::NoSolution {
            tf_max,
            last_reason: format!("the least time is {} s", sta_core::figure_text(tf)),
            advice: String::new(),
        }
    }

    /// The same error with the caller's addition to a search that found no solution (`; the
    /// least Θ reached was …`); any other error unchanged.
    pub fn with_advice(self, advice: impl FnOnce() -> String) -> Self {
        match self {
            crate::min_time::MinTimeError::NoSolution {
                tf_max,
                last_reason,
                ..
            } => crate::min_time::MinTimeError::NoSolution {
                tf_max,
                last_reason,
                advice: advice(),
            },
            other => other,
        }
    }

    /// What the error says about the input: a bad setting, and a design already feasible at
    /// the shortest duration the search may try, are [`Verdict::Input`](sta_core::Verdict::Input);
    /// a search that found no bracket is [`Verdict::NoSolution`](sta_core::Verdict::NoSolution).
    pub fn verdict(&self) -> sta_core::Verdict {
        use crate::min_time::MinTimeError as M;
        match self {
            M::InvalidInput { .. } | M::FeasibleAtFloor { .. } => sta_core::Verdict::Input,
            M::NoSolution { .. } | M::FeasibleAtLowerEnd { .. } | M::Exhausted(_) => {
                sta_core::Verdict::NoSolution
            }
        }
    }
}
