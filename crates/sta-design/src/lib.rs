//! # sta-design: one function from a design description to a motion
//!
//! Every front end (the `sta` command line, sweeps and maps, the examples, the Python
//! package) turns a description of a design — a plant ([`PlantSpec`]), a move, and a
//! [`DesignChoice`] (ansatz name, objective, limits, robust) — into a cart motion through this
//! crate alone. It routes the description to the method that can make it: the closed-form
//! linear design of `docs/theory.md` §2 and §7 (T7.6) in the core, the optimiser of §4 when an
//! objective, a limit or robustness is asked for, the exact-model design of §5 for `exact`
//! names. So there is one place where names are parsed, one where the route is chosen, and
//! one typed report of the result ([`report::DesignReport`], [`report::SimulationReport`]).
//!
//! ```
//! use sta_core::CartMotion;
//! use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
//!
//! // the paper's Fig. 3 move, and a crane's hook and load moved 2 m in 3 s
//! let paper = design(&DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0))?;
//! assert!((paper.motion().cart(6.0).position - 2.0).abs() < 1e-12);
//! let crane = PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]).hanging();
//! let d = design(&DesignSpec::new(crane, 2.0, 3.0).with_choice(DesignChoice::named("bernstein:24").robust()))?;
//! assert_eq!(d.motion().plant().coordinates(), 2);
//! # Ok::<(), sta_design::DesignError>(())
//! ```

#![warn(missing_docs)]

mod choice;
pub mod crane2d;
mod designed;
mod designer;
mod error;
pub mod exact_check;
pub mod hoist;
pub mod insensitive;
mod kinds;
mod methods;
pub mod optimal;
mod outcome;
mod plant;
pub mod plants;
pub mod report;

pub use choice::{DesignChoice, DesignSpec};
pub use designed::{DesignKind, Designed};
pub use designer::{design, Designer};
pub use error::DesignError;
pub use exact_check::{ExactCheck, DEFAULT_THETA_FINAL_MAX_DEG};
pub use insensitive::InsensitivitySpec;
pub use kinds::LinearDesigned;
pub use methods::SHOOTING;
pub use outcome::{DesignOutcome, DesignStatus};
pub use plant::{
    list_text, plant_kind, plant_kinds, Drawing, LinkDrawing, Parameter, PlantKind, PlantSpec,
    CHAIN,
};
