//! Hoisting during the move (`docs/theory.md` §11.1): the method a choice with a rope of
//! changing length goes to, whatever its ansatz, so that no other method designs it as a
//! constant-length crane. It designs through [`crate::hoist::design_hoist`], the one hoisting
//! entry point: the load path `d·a1(τ)` (T11.6) or its exact-model counterpart
//! (T11.13)–(T11.16), and refuses by name what has no meaning with a changing length yet.

use sta_core::{Orientation, Plant};

use super::{DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::hoist::{design_hoist, HoistDesignError, TrolleyLimits};

/// The hoisting crane's method.
pub(crate) struct Hoist;

/// Whether the ansatz asks for the exact design; `None` for one the hoisting move does not take.
fn exact_asked(choice: &DesignChoice) -> Option<bool> {
    match choice.ansatz.as_deref() {
        None | Some("poly7") => Some(false),
        Some("exact") => Some(true),
        Some(_) => None,
    }
}

/// The options a hoisting move does not take, refused by name.
fn refuse_options(choice: &DesignChoice) -> Result<(), DesignError> {
    let l = &choice.limits;
    let refusals = [
        (
            choice.robust,
            "--robust (the load path d·a1 is the one design of the ten rest conditions, with \
             no freedom left to spend on a length offset of the load below the hook; --plant-l \
             simulates one)",
        ),
        (
            choice.objective.is_some(),
            "--objective (the design is unique)",
        ),
        (l.f_max.is_some(), "--f-max"),
        (l.theta_max_deg.is_some(), "--theta-max"),
        (choice.insensitive.is_some(), "--insensitive"),
    ];
    if let Some((_, what)) = refusals.iter().find(|(given, _)| *given) {
        return Err(HoistDesignError::Unsupported(format!("{what} is not available")).into());
    }
    if exact_asked(choice).is_none() {
        return Err(HoistDesignError::Unsupported(format!(
            "--ansatz {} is not available: the load path d·a1 (the default) or exact (other \
             ansatzes on the hoisting crane's time-varying flat model are not built)",
            choice.ansatz.as_deref().unwrap_or_default()
        ))
        .into());
    }
    Ok(())
}

impl DesignMethod for Hoist {
    fn takes(&self, choice: &DesignChoice) -> bool {
        choice.hoist.is_some()
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        // refused here, not when the designer is made: a hoist to the plant's own length is
        // no hoisting (`DesignChoice::for_plant`), and then every option is today's
        refuse_options(job.choice)?;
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
        let l = &job.choice.limits;
        let limits = TrolleyLimits {
            v_max: l.v_max,
            a_max: l.a_max,
            j_max: l.j_max,
            x_min: l.x_min,
            x_max: l.x_max,
        };
        let exact = exact_asked(job.choice).unwrap_or(false);
        Ok(Designed::new(design_hoist(
            job.mv,
            &spec,
            pendulum.g(),
            exact,
            limits,
        )?))
    }
}
