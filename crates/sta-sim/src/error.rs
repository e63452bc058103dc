//! Typed errors of the simulators.

use thiserror::Error;

/// What can go wrong in a simulation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A setting out of its domain (rtol ≤ 0, NaN, …).
    #[error("invalid {name} = {}: {reason}", sta_core::number_text(*.value))]
    InvalidInput {
        /// Setting name as the CLI spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The deviation form was asked of a plant whose coordinates are not the design's (a
    /// design for one chain simulated on a chain of another number of links): it integrates the
    /// departure from the design's reference, coordinate by coordinate.
    #[error(
        "the deviation form (high accuracy) integrates the departure from the design's \
         reference, which has {reference} coordinates where the plant has {plant}: simulate \
         this plant in the direct form"
    )]
    ReferenceMismatch {
        /// Coordinates of the design's reference (its plant's links).
        reference: usize,
        /// Coordinates of the simulated plant.
        plant: usize,
    },
    /// A force on the cart was asked of a plant whose cart has no mass
    /// ([`Plant::cart_force_model`](sta_core::Plant::cart_force_model) is `None`).
    #[error("the plant has no cart with a mass: give the cart a mass to drive it by a force")]
    NoCartMass,
    /// The integrator gave up (too many steps, step-size underflow, stiffness).
    #[error("integration failed at t = {t:e} s: {reason}")]
    Integration {
        /// Time reached, s.
        t: f64,
        /// The integrator's message.
        reason: String,
    },
    /// A hoisting move (the rope's length a second input, `docs/theory.md` §11.1) asked of
    /// something the hoisting crane's simulator does not do.
    #[error("a hoisting move (--l-final) {what}")]
    Hoisting {
        /// What is not done, as a sentence's end.
        what: &'static str,
    },
    /// A 2-D crane move (the trolley in x and y, `docs/theory.md` §11.2) asked of something the
    /// 2-D crane's simulator does not do.
    #[error("a 2-D crane move {what}")]
    Crane2d {
        /// What is not done, as a sentence's end.
        what: &'static str,
    },
    /// The motion produced a non-finite acceleration or angle.
    #[error("non-finite state at t = {t:e} s")]
    NonFinite {
        /// Time, s.
        t: f64,
    },
}

impl SimError {
    /// Whether the error is in the input (a setting out of its domain, a formulation the
    /// motion and plant do not admit) rather than in the integration.
    pub fn is_input_error(&self) -> bool {
        self.verdict().is_input()
    }

    /// What the error says about the input: a bad setting or a formulation the plant does not
    /// admit is [`Verdict::Input`](sta_core::Verdict::Input); an integration that gave up is
    /// [`Verdict::Numerical`](sta_core::Verdict::Numerical).
    pub fn verdict(&self) -> sta_core::Verdict {
        match self {
            SimError::InvalidInput { .. }
            | SimError::ReferenceMismatch { .. }
            | SimError::NoCartMass
            | SimError::Hoisting { .. }
            | SimError::Crane2d { .. } => sta_core::Verdict::Input,
            SimError::Integration { .. } | SimError::NonFinite { .. } => {
                sta_core::Verdict::Numerical
            }
        }
    }
}
