//! # sta-exact: inverse engineering on the exact cart-pole model
//!
//! `docs/theory.md` §5: choose the angle θ(τ) in an ansatz, read the cart acceleration off the
//! exact equation of motion (T5.1), and solve the two integral conditions that bring the cart
//! to rest at `d` (T5.2) by damped Newton with continuation in `d` (T5.3). The pendulum then
//! ends at rest on the *nonlinear* model by construction. The robust variant (T5.4) also makes
//! the final state insensitive to the length to first order, with the sensitivity from the
//! variational equation along the design.
//!
//! ```
//! use sta_core::{Move, Pendulum};
//! use sta_exact::ExactDesign;
//! use sta_sim::{Formulation, SimSettings, Simulator};
//!
//! let pendulum = Pendulum::new(10.0)?;
//! let protocol = ExactDesign::new(pendulum, Move::new(10.0, 6.0)?).solve()?;
//! let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)
//!     .formulation(Formulation::Deviation))?;
//! let out = sim.simulate(&protocol, &pendulum)?;
//! assert!(out.fictitious_angle_deg().unwrap() < 1e-6); // the paper's protocol: about 54°
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod cart_range;
mod conditions;
pub mod crane2d;
mod design;
mod error;
mod extremum;
pub mod hoist;
mod name;
mod newton;
mod protocol;
#[cfg(test)]
mod rk4;
pub mod shooting;
pub mod spectral;

pub use conditions::DOMAIN;
pub use design::{ExactDesign, DEFAULT_NODES, DEFAULT_ROBUST_NODES};
pub use error::{ExactError, Failure};
pub use hoist::HoistExactDesign;
pub use name::{design_name, is_exact_name, parse_name};
pub use protocol::{ExactProtocol, ExactReport, ExactSample};
