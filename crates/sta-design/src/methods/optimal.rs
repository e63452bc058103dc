//! The exact optimal control (`docs/theory.md` §12.3) as a method of the registry: the names
//! `optimal` and `optimal:free`, on any plant and between any two states.

use super::{DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::optimal;

/// The optimal design.
pub(crate) struct Optimal;

impl DesignMethod for Optimal {
    fn takes(&self, choice: &DesignChoice) -> bool {
        optimal_family(choice)
    }

    fn check(&self, choice: &DesignChoice) -> Result<(), DesignError> {
        optimal::check_choice(choice)
    }

    fn checked_by_a_trial(&self) -> bool {
        // a trial is a whole optimal-control solve (with zero end accelerations, grids to 800);
        // `check` and each solve's own refusals cover the choice
        false
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        optimal::design(job.choice, job.deadline, job.plant, job.mv, job.boundary)
    }
}

/// Whether the choice names the optimal design.
pub(super) fn optimal_family(choice: &DesignChoice) -> bool {
    choice
        .ansatz
        .as_deref()
        .is_some_and(optimal::is_optimal_name)
}
