//! # sta-sim: the exact simulator every design is validated by
//!
//! `docs/theory.md` §3, §6 and §7: the exact equations of any [`Plant`](sta_core::Plant) — the
//! single pendulum (T1.1), the N-link chain (T7.1), a user's plant — driven by any
//! [`CartMotion`](sta_core::CartMotion), integrated with the crate's own DOP853 ([`dop853`],
//! default; generic over the state dimension and public, with dense output, for other crates'
//! systems) or with Dopri5 / DOP853 from `ode_solvers` at settable tolerances, directly in q or
//! in the deviation η = q − q_r (T6.1) for high accuracy (the default for exact-model designs);
//! the linear model (T1.2) / (T7.3); and the figures per coordinate: the fictitious angle Θ
//! (T3.2) / (T7.8), the excitation energy, the final state, max |θ_i| between steps, the fall,
//! and on request an estimate of Θ's integration error.

#![warn(missing_docs)]

pub mod crane2d;
pub mod dop853;
mod ends;
mod error;
mod fictitious;
mod force;
mod force_driven;
mod force_law;
mod hermite;
pub mod hoist;
mod models;
mod outcome;
mod run;
mod settings;
mod simulator;
mod tracker;

pub use crane2d::{crane2d_exact_end, simulate_crane2d, Crane2dOutcome, Crane2dTrace, SwingState};
pub use ends::EndStateError;
pub use error::SimError;
pub use fictitious::FictitiousAngle;
pub use force_driven::ForceDrivenOutcome;
pub use force_law::{DesignedForce, ForceLaw};
pub use hermite::Quintic;
pub use hoist::{simulate_hoist, HoistOutcome, HoistTrace};
pub use models::FALL_ANGLE;
pub use outcome::{ForceFigures, LinearOutcome, LinkOutcome, LinkTrace, Outcome, Stats, Trace};
pub use settings::{
    ErrorControl, FallRule, Formulation, Method, SimSettings, MAX_TOLERANCE, MIN_ATOL,
};
pub use simulator::Simulator;
