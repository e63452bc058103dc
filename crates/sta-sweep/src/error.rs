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
