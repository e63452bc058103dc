//! # sta-optim: optimised invariant-based designs
//!
//! Spends the freedom an ansatz has beyond its conditions on an objective, under limits,
//! with Clarabel (`docs/theory.md` (T4.4)–(T4.8)):
//!
//! - [`Objective::AccelerationEnergy`]: least `∫x0''² dt`, a QP (T4.4) — the default;
//! - [`Objective::PeakAcceleration`]: least peak |x0''| on a dense grid, an LP in epigraph
//!   form (T4.5);
//! - [`Limits`]: `v_max`, `a_max`, `j_max`, `x_min`/`x_max`, `theta_max`, any combination
//!   (T4.6), with the inverted pendulum's undershoot identities (T4.7) as the classic
//!   infeasible case;
//! - robustness to a wrong length (T4.8) through [`OptimisedDesign::robust`].
//!
//! The true peaks are measured on a check grid at least ten times finer than the constraint
//! grid and reported; a limit that cannot be met is an [`OptimError::Infeasible`] that names
//! it, never a design that quietly breaks it.
//!
//! ```
//! use sta_core::{Move, Pendulum};
//! use sta_optim::{DesignRequest, Limits, Objective, OptimError};
//!
//! let (p, m) = (Pendulum::new(10.0)?, Move::new(2.0, 6.0)?);
//! let sol = DesignRequest::new(p, m, "bernstein:20")
//!     .with_objective(Objective::PeakAcceleration)
//!     .solve()?;
//! println!("peak |x0''| = {:.4} m/s²", sol.report.peaks.peak_acceleration);
//!
//! // the inverted pendulum's cart must back up: a track starting at 0 is infeasible
//! let err = DesignRequest::new(p, m, "bernstein:20")
//!     .with_limits(Limits::none().with_x_min(0.0))
//!     .solve()
//!     .unwrap_err();
//! assert!(matches!(err, OptimError::Infeasible { .. }));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod cutting;
pub mod design;
mod diagnose;
pub mod error;
mod exchange;
pub mod limits;
pub mod measure;
pub mod objective;
mod problem;
pub mod report;
pub mod request;
pub mod sensitivity;
pub mod settings;
mod solver;

pub use design::OptimisedDesign;
pub use error::{OptimError, SolverFailure};
pub use limits::{LimitKind, Limits};
pub use measure::Peaks;
pub use objective::Objective;
pub use report::{OptimReport, Solution, SolverSummary};
pub use request::DesignRequest;
pub use sensitivity::{linear_excitation_deg, linear_final_state};
pub use settings::{OptimSettings, OptimSettingsBuilder};
pub use sta_core::chebyshev::Chebyshev;
