//! The registered plant kinds (`docs/theory.md` §7, §10): one file per kind, one line each in
//! `KINDS`. Everything the front ends do with a plant goes through its
//! [`PlantKind`], so a kind registered here works in every command and in
//! Python without another edit (`docs/custom-plant.md`).

mod chain;
mod flexure;

pub use chain::ChainKind;
pub use flexure::{Flexure, FlexureKind};

use crate::plant::PlantKind;

/// Every plant kind the front ends know, by name. The first is the default.
pub(crate) static KINDS: &[&dyn PlantKind] = &[&ChainKind, &FlexureKind];
