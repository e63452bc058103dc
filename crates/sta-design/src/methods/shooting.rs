//! The exact design by multiple shooting (`docs/theory.md` §8): `exact` on every plant that is
//! not one point pendulum, and [`SHOOTING`] on any plant.

use sta_exact::shooting::ShootingDesign;

use super::{check_exact_options, exact_family, with_exact_limits, DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;

/// The name of the exact design by shooting, for a single pendulum as a second method beside
/// the inversion (for chains `exact` is shooting already).
pub const SHOOTING: &str = "exact-shooting";

/// The shooting design.
pub(crate) struct Shooting;

impl DesignMethod for Shooting {
    // every exact name routes here when the inversion does not apply, so that a basis named
    // for a plant that is shot is refused with the plant's noun
    fn takes(&self, choice: &DesignChoice) -> bool {
        exact_family(choice)
    }

    fn check(&self, choice: &DesignChoice) -> Result<(), DesignError> {
        check_exact_options(choice)
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        let name = job.choice.ansatz.as_deref().unwrap_or("exact");
        if name != "exact" && name != SHOOTING {
            return Err(DesignError::Input(format!(
                "'{name}': the exact design of this {} is by shooting, named 'exact' or \
                 '{SHOOTING}' (no basis is chosen for it)",
                job.plant.noun()
            )));
        }
        let l = &job.choice.limits;
        // robust: the final state also insensitive to a common length error (T8.7)
        // any other boundary: the first knot its start, the last defect from its end (T12.12)
        let d = ShootingDesign::shared(job.model.clone(), job.mv)
            .between(job.boundary.clone())
            .robust(job.choice.robust)
            .deadline(job.deadline);
        let d = with_exact_limits(
            d,
            l,
            [
                ShootingDesign::theta_max_deg,
                ShootingDesign::a_max,
                ShootingDesign::x_min,
                ShootingDesign::x_max,
            ],
        );
        Ok(Designed::shooting(d.solve()?))
    }
}
