//! Exact optimal control of a cart-pole move (`docs/theory.md` §12.3, (T12.20)–(T12.30)).
//!
//! The designs of the other crates optimise within an ansatz (a polynomial basis, a coarse
//! correction spline) and treat limits by a search over `tf`. This crate solves the optimal
//! control problem itself on the exact model of any [`sta_core::Plant`]: minimise `∫ u² dt`
//! (`u` the cart's acceleration), `∫ F² dt` (`F` the force on a cart with a mass) or `tf`, from any start state to any end state
//! ([`sta_core::Boundary`]), every limit of [`sta_optim::Limits`] a constraint, by direct
//! multiple shooting with a C¹ cubic input on `M ≥ 50` intervals, an SQP whose subproblems are
//! Clarabel QPs, and the grid doubled until the objective settles.
//!
//! ```
//! use std::sync::Arc;
//! use sta_core::{Chain, Move, Orientation, CartMotion};
//! use sta_ocp::OptimalControl;
//! let crane = Arc::new(Chain::new(vec![2.0, 1.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging));
//! let m = OptimalControl::new(crane, Move::new(1.0, 4.0)?).solve()?;
//! assert!((m.cart(4.0).position - 1.0).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod check;
mod continuation;
mod error;
mod force;
mod input;
mod motion;
mod problem;
mod segment;
mod sqp;
mod swing_up;

pub use error::OcpError;
pub use motion::{OcpReport, OcpStatus, OptimalMotion, Refinement};
pub use problem::{EndAcceleration, OcpObjective, OcpSettings, OptimalControl};
pub use swing_up::{StartOutcome, SwingUpStart};
