//! # sta-core: invariant-based inverse engineering of cart-pole moves
//!
//! The mathematics of `docs/theory.md` §1–§4 and §7 and nothing else: the [`Plant`] trait and
//! the plants it ships (the single pendulum [`Pendulum`], (T1.1)–(T1.3), and the N-link
//! [`Chain`], (T7.1)–(T7.8)), the move ([`Move`]), the [`Ansatz`] trait and the shipped
//! [`bases`], linear [`Condition`]s and the generic builder that solves them ([`LinearSystem`],
//! (T4.3)), objectives for spare freedom ([`Objective`], (T4.4)), and the designed motion
//! ([`Protocol`]) behind the [`CartMotion`] trait that the simulators consume.
//!
//! ```
//! use sta_core::{bases, CartMotion, LinearDesign, Move, Pendulum};
//!
//! // the paper's protocol for l = 10 m, d = 2 m, tf = 6 s
//! let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, bases::Polynomial::paper());
//! let protocol = design.solve()?;
//! // residuals at rounding level of the monomial rows (terms up to k(k−1)·c_k ≈ 10⁴)
//! assert!(protocol.report().max_relative_residual(1e-3) < 1e-8);
//! let x = protocol.cart(6.0);
//! assert!((x.position - 2.0).abs() < 1e-12);
//! # Ok::<(), sta_core::CoreError>(())
//! ```

#![warn(missing_docs)]

pub mod ansatz;
pub mod bases;
pub mod boundary;
pub mod brent;
pub mod builder;
pub mod chain;
pub mod channel;
pub mod chebyshev;
pub mod condition;
pub mod deadline;
pub mod design;
pub mod error;
mod evaluation;
pub mod hoist;
pub mod kinematics;
mod lanes;
pub mod motion;
pub mod movement;
pub mod objective;
pub mod pendulum;
pub mod plant;
pub mod protocol;
pub mod quadrature;
pub mod replan;
pub mod robust;
pub mod sampling;
pub mod text;
pub mod trig;
pub mod verdict;

pub use ansatz::Ansatz;
pub use boundary::{Boundary, EndState};
pub use builder::{LinearSystem, Reduction};
pub use chain::{Chain, ChainDynamics};
pub use channel::{Channel, MultiChannelMotion, SingleChannel};
pub use condition::{Condition, Functional, Weight};
pub use deadline::Deadline;
pub use design::{check_representable, move_conditions, LinearDesign};
pub use error::{header_number_text, number_text, CoreError};
pub use hoist::{HoistError, HoistMove, HoistPeaks, HoistProfile};
pub use kinematics::{CartQuantity, Kinematics};
pub use motion::{
    verify_end_conditions, verify_end_conditions_at_scales, AsCartMotion, CartFigures, CartMotion,
    CartState,
};
pub use movement::Move;
pub use objective::{AccelerationEnergy, Objective};
pub use pendulum::{Orientation, Pendulum, PendulumDynamics, STANDARD_GRAVITY};
pub use plant::{AsPlant, CartForceModel, FlatModel, Kernel, Mode, Plant, MAX_COORDINATES};
pub use protocol::{ConditionResidual, Protocol, Sample, SolveReport};
pub use replan::{Plan, Replanner};
pub use robust::robustness_conditions;
pub use sampling::{SampledMove, TimeGrid};
pub use text::figure_text;
pub use verdict::Verdict;
