//! # sta-track: closing the loop around a designed move
//!
//! A designed move is feedforward: exact on its model, helpless against the real plant's
//! errors (an inverted pendulum 5 % longer than designed for ends the paper's move at 9.4°).
//! This crate adds the feedback of `docs/theory.md` §9: the exact plant linearised along the
//! design's reference, a time-varying LQR from the Riccati differential equation (T9.3) with the
//! infinite-horizon solution at the target as terminal weight (the CARE by the matrix sign
//! function, (T9.5)), and the time-invariant LQR that holds the target after `tf`. Around it:
//! the [`Controller`] trait and a closed-loop simulator of the exact plant with realistic errors
//! ([`Trial`]: sampling, delay, saturation, sensor noise, initial errors, a push; any true
//! [`sta_core::Plant`]), the figures of a run ([`TrackReport`]), the comparison with the open
//! loop and the classical LQR ([`Tracking`], [`Comparison`]), and a reproducible parallel
//! Monte Carlo ([`MonteCarlo`]).
//!
//! ```
//! use std::sync::Arc;
//! use sta_core::{bases, LinearDesign, Move, Pendulum};
//! use sta_track::{Tracking, Trial, TvlqrSettings};
//! // the paper's move; the true pole is 5 % longer than designed for
//! let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, bases::from_name("poly7")?).solve()?;
//! let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default())?;
//! let c = tracking.compare(&Pendulum::new(10.5)?, &Trial::default().rate_hz(100.0))?;
//! let (open, tracked) = (c.open_loop.fictitious_angle_deg.unwrap(), c.tracked.fictitious_angle_deg.unwrap());
//! assert!(open > 9.0 && tracked < open / 20.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod builder;
pub mod care;
pub mod controller;
pub mod document;
pub mod error;
pub mod gains;
mod hoist;
pub mod model;
mod monitor;
pub mod montecarlo;
pub mod observer;
mod ode;
pub mod options;
pub mod replan;
pub mod report;
pub mod retarget;
pub mod sim;
mod trial;
pub mod tvlqr;

pub use builder::{RunBuilder, RunPlan};
pub use care::{solve_care, CareSolution};
pub use controller::{AsController, Controller, Lqr, OpenLoop};
pub use document::{RunReport, StudyReport, TrackedParams};
pub use error::TrackError;
pub use gains::{gain_columns, gain_row};
pub use model::{linearise, PlantScales, Weights};
pub use montecarlo::{
    ControllerStats, Draw, FigureQuantiles, MonteCarlo, MonteCarloParams, MonteCarloReport,
    PerController, Quantiles, Uncertainty, MAX_L_ERROR_STD, MAX_TOTAL_CONTROL_STEPS,
};
pub use observer::{Kalman, Measure, Observed, ObserverSettings};
pub use options::{
    default_settle, per_run_columns, Column, TrackOptions, TrackParams, DEFAULT_SETTLE_PERIODS,
    MAX_RUNS,
};
pub use replan::{handover_time, Replan};
pub use report::{
    fictitious_angle_deg, Comparison, ExactModelTheta, Input, Runs, TrackReport, Tracking,
};
pub use retarget::{Retarget, Retargeted, Switched};
pub use sim::{
    simulate, simulate_force_driven, Drive, Push, Run, RunSample, Trial, MAX_CONTROL_STEPS,
    MAX_SETTLE_PERIODS,
};
pub use tvlqr::{Tvlqr, TvlqrSettings};
