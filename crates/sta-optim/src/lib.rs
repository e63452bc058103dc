//! # sta-optim: optimised invariant-based designs, for any plant
//!
//! Spends the freedom an ansatz has beyond its conditions on an objective, under limits,
//! with Clarabel (`docs/theory.md` (T4.4)–(T4.8), for any [`Plant`](sta_core::Plant) through
//! its flat form (T7.4)–(T7.7)):
//!
//! - [`Objective::AccelerationEnergy`]: least `∫x0''² dt`, a QP (T4.4) — the default; any other
//!   quadratic [`sta_core::Objective`] set on the [`LinearDesign`](sta_core::LinearDesign) is
//!   honoured the same way;
//! - [`Objective::PeakAcceleration`]: least peak |x0''|, an LP in epigraph form (T4.5) on a
//!   grid refined where the bound is active until the true peak is within
//!   [`OptimSettings::peak_tolerance`] (1e-5) of the LP's value;
//! - [`Limits`]: `v_max`, `a_max`, `j_max`, `x_min`/`x_max`, and `theta_max` on every link
//!   (T4.6), any combination, with the undershoot identities (T4.7) of any plant with an
//!   unstable mode as the classic infeasible case;
//! - robustness to a wrong model (T4.8), (T7.7) through [`OptimisedDesign::robust`]: a pair of
//!   conditions per mode;
//! - a residual bound over a range of a mismatched parameter (T7.10)–(T7.12) through
//!   [`OptimisedDesign::insensitive`]: a second-order cone per sampled true plant
//!   ([`Insensitivity`]);
//! - any motion affine in its coefficients with rows of its own ([`AffineMap`], the hoisting
//!   crane's trolley (T11.22)) through [`AffineDesign`]: the same objectives and limits by the
//!   same machinery.
//!
//! The true peaks are measured on the finished motion on a check grid at least ten times finer
//! than the constraint grid and reported; a limit that cannot be met is an
//! [`OptimError::Infeasible`] that names it, never a design that quietly breaks it.
//!
//! The crate is laid out by concern: [`design`] drives a solve; `problem` assembles the free
//! coordinates and inequality rows, `cutting` solves one problem by cutting planes, `solver`
//! calls Clarabel, `refine` runs the exchange rounds, `exchange` checks the finished motion and
//! refines, `diagnose` proves and names infeasible limits; [`affine`] drives a solve for an
//! [`AffineMap`]; [`report`] and [`measure`] say what came out.
//!
//! ```
//! use sta_core::{Chain, Move, Orientation, Pendulum};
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
//!
//! // and so must an inverted double pendulum's (T4.7 holds for every unstable mode)
//! let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?;
//! let err = DesignRequest::new(chain.clone(), Move::new(0.05, 2.0)?, "bernstein:24")
//!     .with_limits(Limits::none().with_x_min(0.0))
//!     .solve()
//!     .unwrap_err();
//! assert!(err.is_input_error());
//! // a hanging one, least peak acceleration with every link within 8°
//! let crane = chain.with_orientation(Orientation::Hanging);
//! let sol = DesignRequest::new(crane, Move::new(1.0, 4.0)?, "bernstein:24")
//!     .with_objective(Objective::PeakAcceleration)
//!     .with_limits(Limits::none().with_theta_max_deg(8.0))
//!     .solve()?;
//! assert!(sol.report.peaks.peak_coordinates.iter().all(|q| *q <= 8f64.to_radians().sin()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod affine;
mod certificate;
mod cutting;
pub mod design;
mod diagnose;
pub mod error;
mod exchange;
pub mod force;
pub mod insensitivity;
pub mod limit_kind;
pub mod limits;
pub mod measure;
pub mod objective;
mod problem;
mod refine;
pub mod report;
pub mod request;
pub mod sensitivity;
pub mod settings;
mod solver;

pub use affine::{AffineDesign, AffineMap, AffineSolution};
pub use design::OptimisedDesign;
pub use error::{OptimError, SolverFailure};
pub use force::ForceEnergy;
pub use insensitivity::{ExactResidual, Insensitivity, RangeReport, RangeSample, SampleResidual};
pub use limit_kind::LimitKind;
pub use limits::Limits;
pub use measure::Peaks;
pub use objective::Objective;
pub use report::{OptimReport, Solution, SolverSummary};
pub use request::DesignRequest;
pub use sensitivity::{
    linear_excitation_deg, linear_excitation_energy, linear_final_state, linear_final_state_of,
};
pub use settings::{OptimSettings, OptimSettingsBuilder};
pub use sta_core::chebyshev::Chebyshev;
