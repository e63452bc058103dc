//! Exact-model design for any plant by multiple shooting (`docs/theory.md` §8, (T8.1)–(T8.8)).
//!
//! The inversion of §5 needs one angle per input; a chain has N. Here the cart's acceleration
//! is the unknown instead: the linear design's plus a C¹ spline correction that keeps the cart
//! conditions as linear equalities (T8.1), and the exact model is made to end at rest by
//! multiple shooting of the least-energy problem (T8.2), with the segment sensitivities from
//! the variational equations integrated by DOP853 (T8.3), a Gauss–Newton SQP on the condensed
//! KKT system (T8.4), an ℓ1-merit line search (T8.5) and continuation in `d` (T8.6). The robust
//! variant (T8.7) carries the sensitivity to a common length error as more state and makes it
//! vanish at `tf` too: the design then ends at rest on plants whose lengths are all slightly
//! off, to first order.
//!
//! ```
//! use sta_core::{Chain, Move, Orientation};
//! use sta_exact::shooting::{ShootingDesign, ShootingError};
//!
//! let crane = Chain::new(vec![5.0, 2.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
//! let p = ShootingDesign::new(crane.clone(), Move::new(8.0, 6.0)?).solve()?;
//! assert!(p.report().max_end_residual() < 1e-9);
//! // honest failure: this move needs about 33° on the short crane, above a 30° limit
//! let short = Chain::new(vec![0.5, 0.5], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
//! let err = ShootingDesign::new(short, Move::new(1.0, 1.5)?).theta_max_deg(30.0).solve();
//! assert!(matches!(err, Err(ShootingError::NoSolution { .. })));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod continuation;
mod design;
mod dynamics;
mod error;
mod integrate;
mod protocol;
mod robust;
mod segments;
mod settings;
mod sqp;
mod variational;

pub use continuation::Continuation;
pub use design::{ShootingDesign, MAX_UNKNOWNS};
pub use error::{ShootingError, ShootingFailure};
pub use protocol::{ShootingProtocol, ShootingReport, ShootingStatus, ShootingSummary};
pub use settings::ShootingSettings;
