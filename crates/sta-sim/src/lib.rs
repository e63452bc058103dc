//! # sta-sim: the exact simulator every design is validated by
//!
//! `docs/theory.md` §3 and §6: the exact pendulum (T1.1) driven by any
//! [`CartMotion`](sta_core::CartMotion), integrated with the crate's own fixed-size DOP853
//! ([`dop853`], default) or with Dopri5 / DOP853 from `ode_solvers` at settable tolerances, directly in θ or in the deviation η = θ − θ_r (T6.1)
//! for high accuracy; the linear model (T1.2); and the figures: the fictitious angle Θ (T3.2),
//! the final state, max |θ| between steps, the fall.

#![warn(missing_docs)]

pub mod dop853;
mod error;
mod fictitious;
mod hermite;
mod settings;
mod simulator;

pub use error::SimError;
pub use fictitious::FictitiousAngle;
pub use hermite::Quintic;
pub use settings::{Formulation, Method, SimSettings, MAX_TOLERANCE};
pub use simulator::{LinearOutcome, Outcome, Simulator, Stats, Trace, FALL_ANGLE};
