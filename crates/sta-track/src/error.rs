//! The crate's error type: every failure is typed, nothing panics and no NaN is reported.

use sta_core::CoreError;

/// What can go wrong when tracking a move.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// A setting is out of its domain.
    #[error(
        "invalid {name} = {}: {reason}",
        sta_core::number_text(*.value)
    )]
    InvalidInput {
        /// The setting's name (as in the builder).
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// Matrices of inconsistent sizes, or a plant with a different number of coordinates.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// The algebraic Riccati equation has no stabilising solution (the sign iteration met an
    /// eigenvalue on the imaginary axis, or did not converge).
    #[error("the algebraic Riccati equation has no stabilising solution: {0}")]
    NoStabilisingSolution(String),
    /// The computed Riccati solution does not satisfy its equation to the required accuracy.
    #[error("the Riccati solution's relative residual {residual:e} exceeds {limit:e}")]
    RiccatiResidual {
        /// Relative residual `‖AᵀS + SA − SBR⁻¹BᵀS + Q‖ / (‖Q‖ + 2‖A‖‖S‖ + ‖BR⁻¹Bᵀ‖‖S‖²)`.
        residual: f64,
        /// The accepted limit.
        limit: f64,
    },
    /// An integration stopped early (step budget, step-size underflow, a non-finite state).
    #[error("integration failed ({what}): {reason}")]
    Integration {
        /// What was being integrated.
        what: &'static str,
        /// The integrator's reason.
        reason: String,
    },
    /// The plant cannot provide what a setting needs (a length error on a plant without
    /// lengths).
    #[error("the plant does not support {0}")]
    Unsupported(&'static str),
    /// A force input (`--input force`) on a plant whose cart has no mass
    /// ([`Plant::cart_force_model`](sta_core::Plant::cart_force_model) is `None`).
    #[error("the plant has no cart with a mass: give the cart a mass (--cart-mass) to drive it by a force")]
    NoCartMass,
    /// A design the re-planner cannot take ([`crate::Replan`], `docs/theory.md` §12.2).
    #[error("the re-planner cannot take this design: {0}")]
    NotReplannable(&'static str),
    /// A run the hoisting crane does not take (`docs/theory.md` §11.1): the controllers that
    /// model the crane at a constant length.
    #[error("with hoisting (--l-final), {0}")]
    Hoisting(&'static str),
    /// An error of the core crate (building a plant or a design).
    #[error(transparent)]
    Core(#[from] CoreError),
}

impl TrackError {
    /// What the error says about the input: a bad setting, mismatched sizes or a plant that
    /// cannot do what is asked are [`Verdict::Input`](sta_core::Verdict::Input); a Riccati
    /// equation without a usable solution and a failed integration are
    /// [`Verdict::Numerical`](sta_core::Verdict::Numerical).
    pub fn verdict(&self) -> sta_core::Verdict {
        match self {
            TrackError::InvalidInput { .. }
            | TrackError::Dimension(_)
            | TrackError::Unsupported(_)
            | TrackError::NoCartMass
            | TrackError::NotReplannable(_)
            | TrackError::Hoisting(_) => sta_core::Verdict::Input,
            TrackError::NoStabilisingSolution(_)
            | TrackError::RiccatiResidual { .. }
            | TrackError::Integration { .. } => sta_core::Verdict::Numerical,
            TrackError::Core(e) => e.verdict(),
        }
    }
}

/// `value` if it is finite and positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, TrackError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TrackError::InvalidInput {
            name,
            value,
            reason: "must be finite and positive",
        })
    }
}

/// `value` if it is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, TrackError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TrackError::InvalidInput {
            name,
            value,
            reason: "must be finite and not negative",
        })
    }
}
