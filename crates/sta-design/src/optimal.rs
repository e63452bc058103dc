//! The exact optimal control as a design method (`docs/theory.md` §12.3): the names
//! `optimal` (the cart's end accelerations the boundary's, zero at rest) and `optimal:free`
//! (free end accelerations, the classic problem), the least `∫u² dt` of a move of given
//! duration or, through [`least_time`], the least duration; the linear design of the same
//! move is the first guess.

use std::sync::Arc;

use sta_core::{Boundary, CartMotion, ConditionResidual, Deadline, Move, Plant};
use sta_ocp::{EndAcceleration, OcpObjective, OcpSettings, OptimalControl, OptimalMotion};
use sta_optim::Objective;

use crate::choice::DesignChoice;
use crate::designed::{DesignKind, Designed};
use crate::designer::Designer;
use crate::error::DesignError;
use crate::plant::PlantSpec;
use crate::report::{BasisCoefficients, DesignFigures, MethodFigures};

/// The optimal design, the cart's end accelerations zero (or the boundary's).
pub const OPTIMAL: &str = "optimal";
/// The optimal design with free end accelerations.
pub const OPTIMAL_FREE: &str = "optimal:free";

/// SQP iterations per grid for a move that starts beyond the fall angle (Kelly's swing-up
/// takes about 360 on its first grid).
const SWING_UP_ITERATIONS: usize = 1500;

/// Continuation steps in the start state when the direct solve of a move between two states
/// does not converge (`sta_ocp::OptimalControl::solve_continued`).
const CONTINUATION_STEPS: usize = 4;

/// Whether `name` names the optimal design.
pub fn is_optimal_name(name: &str) -> bool {
    name == OPTIMAL || name == OPTIMAL_FREE
}

/// Refuses what the optimal design does not take (before any move is designed).
pub fn check_choice(choice: &DesignChoice) -> Result<(), DesignError> {
    if choice.robust || choice.insensitive.is_some() {
        return Err(DesignError::Input(
            "the optimal design takes no --robust or --insensitive (it is optimal on the nominal \
             plant)"
                .into(),
        ));
    }
    if matches!(choice.objective, Some(Objective::PeakAcceleration)) {
        return Err(DesignError::Input(
            "the optimal design minimises ∫u² dt (accel-energy), ∫F² dt (force-energy, with \
             --cart-mass) or tf with min-time"
                .into(),
        ));
    }
    Ok(())
}

/// Whether the move starts beyond the fall angle (a swing-up, `docs/theory.md` §12.4).
fn swing_up(plant: &PlantSpec, boundary: &Boundary) -> Result<bool, DesignError> {
    let model = plant.build()?;
    let start: Vec<f64> = (0..model.coordinates())
        .map(|i| boundary.start.theta(i))
        .collect();
    Ok(model.fallen(&start))
}

fn problem(
    choice: &DesignChoice,
    deadline: Deadline,
    plant: &PlantSpec,
    mv: Move,
    boundary: &Boundary,
) -> Result<OptimalControl, DesignError> {
    check_choice(choice)?;
    let model = plant.build()?;
    let end = if choice.ansatz.as_deref() == Some(OPTIMAL_FREE) {
        EndAcceleration::Free
    } else {
        EndAcceleration::Fixed
    };
    let objective = if choice.objective == Some(Objective::ForceEnergy) {
        OcpObjective::ForceEnergy
    } else {
        OcpObjective::AccelerationEnergy
    };
    let swing_up = swing_up(plant, boundary)?;
    let mut ocp = OptimalControl::new(model, mv)
        .objective(objective)
        .boundary(boundary.clone())
        .limits(choice.limits)
        .end_acceleration(end);
    if swing_up {
        // from beyond the fall angle (a swing-up, `docs/theory.md` §12.4) the first steps are
        // short: the swing is large and the Gauss–Newton model poor far from the answer
        ocp = ocp.settings(OcpSettings {
            max_iterations: SWING_UP_ITERATIONS,
            ..OcpSettings::default()
        });
    }
    let mut ocp = ocp.deadline(deadline);
    // the linear design of the same move starts the iteration (for a move from rest to rest;
    // any other boundary starts from a zero input)
    if boundary.is_rest_to_rest(&mv) {
        if let Ok(guess) = Designer::default_design().design(plant, mv) {
            let motion: Arc<dyn CartMotion> = Arc::from(guess.into_motion());
            ocp = ocp.guess(motion);
        }
    }
    Ok(ocp)
}

/// The optimal design of `mv` from `boundary.start` to `boundary.end`: least `∫u² dt`, or
/// least `∫F² dt` with the force-energy objective (a plant with a cart mass).
pub fn design(
    choice: &DesignChoice,
    deadline: Deadline,
    plant: &PlantSpec,
    mv: Move,
    boundary: &Boundary,
) -> Result<Designed, DesignError> {
    let ocp = problem(choice, deadline, plant, mv, boundary)?;
    let motion = if boundary.is_rest_to_rest(&mv) {
        ocp.solve()?
    } else if swing_up(plant, boundary)? {
        // many local optima: every start of `docs/theory.md` (T12.40), the lowest kept
        ocp.solve_swing_up()?
    } else {
        ocp.solve_continued(CONTINUATION_STEPS)?
    };
    Ok(Designed::new(motion))
}

/// The least-time optimal design of a rest-to-rest move of `d` under `choice`'s limits
/// (free final time, `docs/theory.md` (T12.31)); `tf_guess` (s) starts the iteration.
pub fn least_time(
    choice: &DesignChoice,
    deadline: Deadline,
    plant: &PlantSpec,
    d: f64,
    tf_guess: f64,
) -> Result<Designed, DesignError> {
    let mv = Move::new(d, tf_guess)?;
    let ocp = problem(choice, deadline, plant, mv, &Boundary::rest_to_rest(&mv))?
        .objective(OcpObjective::MinimumTime);
    Ok(Designed::new(ocp.solve()?))
}

impl DesignKind for OptimalMotion {
    fn motion(&self) -> &dyn CartMotion {
        self
    }

    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion> {
        self
    }

    fn figures(&self) -> DesignFigures {
        let r = self.report();
        let end = self.cart(r.tf);
        let conditions = vec![
            ConditionResidual {
                name: "x0(tf)".into(),
                target: end.position,
                residual: 0.0,
            },
            ConditionResidual {
                name: "max defect".into(),
                target: 0.0,
                residual: r.max_defect,
            },
        ];
        DesignFigures {
            coefficients: None,
            coefficients_of: "u",
            basis_coefficients: BasisCoefficients::Basis(self.coefficients().to_vec()),
            cart_coefficients: None,
            conditions,
            condition_number: None,
            objective: Some(r.objective_name.into()),
            objective_value: Some(r.objective),
            method: MethodFigures::Optimal { optimal: r.clone() },
        }
    }

    fn stored_coefficients(&self) -> Vec<f64> {
        self.coefficients().to_vec()
    }

    fn angle_bound(&self, deg: f64) -> f64 {
        deg.to_radians()
    }

    fn is_exact(&self) -> bool {
        true
    }
}
