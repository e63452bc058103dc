//! The exact inversion of a point pendulum's angle equation by Newton's method with
//! continuation in `d` (`docs/theory.md` §5, (T5.1)–(T5.4)): `exact` and `exact:BASIS` on a
//! plant that is one point pendulum.

use sta_core::Plant;
use sta_exact::ExactDesign;

use super::{
    check_exact_options, exact_family, with_exact_limits, DesignJob, DesignMethod, SHOOTING,
};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;

/// The Newton inversion.
pub(crate) struct Newton;

impl DesignMethod for Newton {
    fn takes(&self, choice: &DesignChoice) -> bool {
        exact_family(choice) && choice.ansatz.as_deref() != Some(SHOOTING)
    }

    fn check(&self, choice: &DesignChoice) -> Result<(), DesignError> {
        sta_exact::parse_name(choice.ansatz.as_deref().unwrap_or("exact"))?;
        check_exact_options(choice)
    }

    // the inversion of (T5.1) is one point pendulum's: the plant must say it is one (a rod
    // is not, and is shot instead)
    fn applies(&self, model: &dyn Plant) -> bool {
        model.point_pendulum().is_some()
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        if !job.boundary.is_rest_to_rest(&job.mv) {
            return Err(DesignError::Input(format!(
                "the {} design (the one-link exact inversion) moves from rest at 0 to rest at \
                 d only: for another start or end state use the shooting design (--ansatz \
                 {SHOOTING})",
                job.label
            )));
        }
        let pendulum = job.model.point_pendulum().ok_or_else(|| {
            DesignError::Input(format!(
                "the exact inversion is of one point pendulum, not of this {}",
                job.plant.noun()
            ))
        })?;
        let name = job.choice.ansatz.as_deref().unwrap_or("exact");
        let l = &job.choice.limits;
        let d = ExactDesign::from_name(name, pendulum, job.mv)?
            .robust(job.choice.robust)
            .deadline(job.deadline);
        let d = with_exact_limits(
            d,
            l,
            [
                ExactDesign::theta_max_deg,
                ExactDesign::a_max,
                ExactDesign::x_min,
                ExactDesign::x_max,
            ],
        );
        Ok(Designed::exact(d.solve()?))
    }
}
