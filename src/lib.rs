//! # sta: shortcuts to adiabaticity for cart-pole moves
//!
//! Design a feedforward move of a cart carrying a pendulum — inverted (cart-pole) or hanging
//! (overhead crane) — so that it starts and ends balanced, by invariant-based inverse
//! engineering, then validate it on the exact nonlinear model. This crate re-exports the
//! workspace:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`core`] | `sta-core` | plants (pendulum, chains) and the `Plant` trait, ansatz trait and bases, conditions, the generic builder, protocols |
//! | [`design`] | `sta-design` | one function from a design description to a motion |
//! | [`sim`] | `sta-sim` | exact and linear simulators, the fictitious angle |
//! | [`optim`] | `sta-optim` | optimised designs with Clarabel: peak acceleration, limits |
//! | [`exact`] | `sta-exact` | exact-model designs (rest to rest on the nonlinear model) |
//! | [`sweep`] | `sta-sweep` | sweeps over tf, optimal tf, d–l maps |
//! | [`plot`] | `sta-plot` | figures (SVG and PNG) |
//! | [`track`] | `sta-track` | closed loop: feedforward + time-varying LQR under realistic errors |
//! | [`ocp`] | `sta-ocp` | exact optimal control: least ∫u² or least tf on the exact model |
//! | [`codegen`] | `sta-codegen` | a move as C99 or IEC 61131-3 Structured Text |
//! | [`identify`] | `sta-identify` | the plant fitted from a measured swing |
//!
//! The maths is in `docs/theory.md`.
//!
//! ```
//! use sta::core::{bases::Polynomial, LinearDesign, Move, Pendulum};
//! use sta::sim::{SimSettings, Simulator};
//!
//! let pendulum = Pendulum::new(10.0)?; // l = 10 m, g = 9.81 m/s², inverted
//! let protocol = LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
//! let outcome = Simulator::new(SimSettings::default().rtol(1e-12))?.simulate(&protocol, &pendulum)?;
//! let theta = outcome.fictitious_angle_deg().expect("in range");
//! assert!((theta - 0.381_099).abs() < 1e-5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub use sta_codegen as codegen;
pub use sta_core as core;
pub use sta_design as design;
pub use sta_exact as exact;
pub use sta_identify as identify;
pub use sta_ocp as ocp;
pub use sta_optim as optim;
pub use sta_plot as plot;
pub use sta_sim as sim;
pub use sta_sweep as sweep;
pub use sta_track as track;

pub use sta_core::{
    Ansatz, CartMotion, Chain, Condition, LinearDesign, Move, Orientation, Pendulum, Plant,
    Protocol,
};
pub use sta_sim::{SimSettings, Simulator};

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
