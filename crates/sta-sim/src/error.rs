//! Typed errors of the simulators.

use thiserror::Error;

/// What can go wrong in a simulation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A setting out of its domain (rtol ≤ 0, NaN, …).
    #[error("invalid {name} = {value:e}: {reason}")]
    InvalidInput {
        /// Setting name as the CLI spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The integrator gave up (too many steps, step-size underflow, stiffness).
    #[error("integration failed at t = {t:e} s: {reason}")]
    Integration {
        /// Time reached, s.
        t: f64,
        /// The integrator's message.
        reason: String,
    },
    /// The motion produced a non-finite acceleration or angle.
    #[error("non-finite state at t = {t:e} s")]
    NonFinite {
        /// Time, s.
        t: f64,
    },
}
