//! Hoisting during the move (`docs/theory.md` §11.1): the method a choice with a rope of
//! changing length goes to, whatever its ansatz, so that no other method designs it as a
//! constant-length crane. It designs through [`crate::hoist::design_hoist`], the one hoisting
//! entry point: the load path `d·a1(τ)` (T11.6), `d·a1 + y` with y in any basis at least
//! acceleration energy (T11.21)–(T11.23) or, under the trolley's limits or at least peak
//! acceleration, by the optimiser (T11.24)–(T11.26), or the exact-model counterpart of `d·a1`
//! (T11.13)–(T11.16), and refuses by name what is not built for a changing length.

use sta_core::{Orientation, Plant};
use sta_optim::Objective;

use super::{DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::hoist::{design_hoist, HoistDesignError, HoistPath};

/// The hoisting crane's method.
pub(crate) struct Hoist;

/// The options a hoisting move does not take, refused by name; the load path asked for.
fn path_of(choice: &DesignChoice) -> Result<HoistPath, DesignError> {
    let path = HoistPath::from_name(choice.ansatz.as_deref())?;
    let l = &choice.limits;
    let unique = "the load path d·a1 and the exact design are unique: a basis such as \
                  --ansatz bernstein:16 leaves freedom for it";
    let objective = match (choice.objective, &path) {
        (Some(Objective::ForceEnergy), _) => Some(
            "--objective force-energy (the hoisting crane has no cart mass; accel-energy and \
             peak-accel are the trolley's objectives)"
                .to_string(),
        ),
        (None, _) | (Some(_), HoistPath::Shaped(_)) => None,
        (Some(o), _) => Some(format!("--objective {o} ({unique})")),
    };
    let theta = format!("--theta-max ({unique})");
    let refusals = [
        (
            choice.robust,
            "--robust (insensitivity to the load's offset below the hook asks the end state \
             of the linear model's sensitivity along the time-varying rope, which is not \
             built; --plant-l simulates an offset)",
        ),
        (
            objective.is_some(),
            objective.as_deref().unwrap_or_default(),
        ),
        (
            l.f_max.is_some(),
            "--f-max (the hoisting crane has no cart mass)",
        ),
        (
            l.theta_max_deg.is_some() && !matches!(path, HoistPath::Shaped(_)),
            theta.as_str(),
        ),
        (choice.insensitive.is_some(), "--insensitive"),
    ];
    if let Some((_, what)) = refusals.iter().find(|(given, _)| *given) {
        return Err(HoistDesignError::Unsupported(format!("{what} is not available")).into());
    }
    Ok(path)
}

impl DesignMethod for Hoist {
    fn takes(&self, choice: &DesignChoice) -> bool {
        choice.hoist.is_some()
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        // refused here, not when the designer is made: a hoist to the plant's own length is
        // no hoisting (`DesignChoice::for_plant`), and then every option is today's
        let path = path_of(job.choice)?;
        if !job.boundary.is_rest_to_rest(&job.mv) {
            return Err(DesignError::from(HoistDesignError::Unsupported(
                "a hoisting move goes from rest at 0 to rest at d: no --start-* or --end-v".into(),
            )));
        }
        let unsupported =
            |what: &str| DesignError::from(HoistDesignError::Unsupported(what.into()));
        let plain = job.plant.kind == crate::plant::CHAIN
            && job.plant.parameter_names().all(|n| n == "l" || n == "m");
        if !plain {
            return Err(unsupported(
                "the crane is a point load on the rope: --l (and --m), no --plant",
            ));
        }
        if job.model.coordinates() != 1 {
            return Err(unsupported(
                "the crane is a single link: one --l, the rope's length at the start",
            ));
        }
        let pendulum = job
            .model
            .point_pendulum()
            .filter(|p| {
                p.orientation() == Orientation::Hanging && job.model.cart_force_model().is_none()
            })
            .ok_or_else(|| unsupported("the crane is the hanging one: give --system hanging"))?;
        let hoist = job
            .choice
            .hoist
            .as_ref()
            .ok_or_else(|| unsupported("no --l-final"))?;
        let spec = hoist.spec(pendulum.l(), job.mv.tf());
        Ok(Designed::new(design_hoist(
            job.mv,
            &spec,
            pendulum.g(),
            &path,
            job.choice.limits,
            job.choice.objective.unwrap_or_default(),
        )?))
    }
}
