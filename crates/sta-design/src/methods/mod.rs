//! The design methods, one file each, and the one list the [`Designer`](crate::Designer)
//! routes by: the exact inversion by Newton's method (`docs/theory.md` §5, (T5.1)–(T5.4)), the
//! exact design by multiple shooting (§8), the closed-form linear design ((T2.4)–(T2.6),
//! (T7.6)), the optimiser (§4) and the exact optimal control (§12.3).
//!
//! A method says which choices it takes (by name and options), refuses the options it cannot
//! honour when the designer is made, says whether it applies to a built plant, and designs a
//! move between two states. Adding one is a file here and a line in [`registry`].

mod closed_form;
mod hoist;
mod newton;
mod optimal;
mod optimiser;
mod shooting;

use std::sync::Arc;

use sta_core::{Boundary, Deadline, Move, Plant};
use sta_optim::{Limits, Objective};

use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::plant::PlantSpec;

pub use shooting::SHOOTING;

/// One way of making a design.
pub(crate) trait DesignMethod: Send + Sync {
    /// Whether the method makes designs of this choice (its ansatz name and whether it asks
    /// for the optimiser); the first method in [`registry`] that takes a choice and
    /// [applies](DesignMethod::applies) to the plant makes the design.
    fn takes(&self, choice: &DesignChoice) -> bool;

    /// Refuses, before any move, a choice the method takes but cannot honour (an option it
    /// does not have, a name it cannot parse).
    fn check(&self, _choice: &DesignChoice) -> Result<(), DesignError> {
        Ok(())
    }

    /// Whether a trial design (a short move at the plant's own time scale) is how a choice's
    /// structure is checked before a sweep ([`crate::Designer::check_structure`]). A method
    /// whose every design is a whole optimisation and refuses a bad choice by itself says no:
    /// its trial would cost as much as the work it precedes.
    fn checked_by_a_trial(&self) -> bool {
        true
    }

    /// Whether the method can design on this built plant (the Newton inversion needs a point
    /// pendulum); when it cannot, the next method that takes the choice does.
    fn applies(&self, _model: &dyn Plant) -> bool {
        true
    }

    /// The design of `job`.
    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError>;
}

/// Every method, in the order of routing. A method made here lives as long as its designer,
/// so that it may keep what it learns across the designer's moves (the closed form's unit
/// solutions).
pub(crate) fn registry() -> Vec<Box<dyn DesignMethod>> {
    vec![
        // first: a rope of changing length is no other method's crane
        Box::new(hoist::Hoist),
        Box::new(newton::Newton),
        Box::new(shooting::Shooting),
        Box::new(closed_form::ClosedForm::default()),
        Box::new(optimiser::Optimiser),
        Box::new(optimal::Optimal),
    ]
}

/// What a method designs: a move on a plant between two states, with the choice and the
/// designer's time budget.
pub(crate) struct DesignJob<'a> {
    /// How to design.
    pub choice: &'a DesignChoice,
    /// The plant's description (for messages and the residual check over a range).
    pub plant: &'a PlantSpec,
    /// The built plant.
    pub model: Arc<dyn Plant>,
    /// The move: `d` (m) in `tf` (s).
    pub mv: Move,
    /// The states the move starts from and ends in (`docs/theory.md` §12).
    pub boundary: &'a Boundary,
    /// The wall-time budget shared by the designer's designs.
    pub deadline: Deadline,
    /// The design's label for messages ([`Designer::label`](crate::Designer::label)).
    pub label: String,
}

/// Whether the choice names a basis for a linear design: not an exact design, not the optimal
/// control.
fn linear_family(choice: &DesignChoice) -> bool {
    !exact_family(choice) && !optimal::optimal_family(choice)
}

/// Whether `name` is one of the exact designs (Newton's `exact`, `exact:BASIS`, or
/// [`SHOOTING`]).
fn exact_family(choice: &DesignChoice) -> bool {
    choice
        .ansatz
        .as_deref()
        .is_some_and(|n| sta_exact::is_exact_name(n) || n == SHOOTING)
}

/// `design` with the limits the exact designs take, through its own setters in the order
/// θ-max (deg), a-max (m/s²), x-min (m), x-max (m).
fn with_exact_limits<D>(mut design: D, limits: &Limits, setters: [fn(D, f64) -> D; 4]) -> D {
    let values = [
        limits.theta_max_deg,
        limits.a_max,
        limits.x_min,
        limits.x_max,
    ];
    for (value, set) in values.into_iter().zip(setters) {
        if let Some(v) = value {
            design = set(design, v);
        }
    }
    design
}

/// The options of the exact designs: an angle limit, an acceleration limit, cart travel
/// limits and robustness; the others shape a linear design's spare freedom and are refused.
fn check_exact_options(choice: &DesignChoice) -> Result<(), DesignError> {
    let l = &choice.limits;
    if choice.objective == Some(Objective::PeakAcceleration)
        || l.v_max.is_some()
        || l.j_max.is_some()
    {
        return Err(DesignError::Input(
            "the exact design takes --robust, --theta-max, --a-max, --x-min and --x-max only"
                .into(),
        ));
    }
    if choice.insensitive.is_some() {
        return Err(DesignError::Input(
            "--insensitive bounds the residual of a linear design over a range: give an \
             optimised basis such as --ansatz bernstein:24 (the exact design takes --robust)"
                .into(),
        ));
    }
    Ok(())
}
