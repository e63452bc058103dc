//! The optimised linear design (`docs/theory.md` §4): an objective for the spare freedom,
//! limits on the cart and the angles, robustness, and a residual bound over a parameter
//! range checked on the exact model (T7.12)–(T7.13).

use sta_core::bases;
use sta_optim::DesignRequest;

use super::{linear_family, DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::insensitive::{check_exact, InsensitivitySpec};
use crate::plant::PlantSpec;

/// The optimiser.
pub(crate) struct Optimiser;

impl DesignMethod for Optimiser {
    fn takes(&self, choice: &DesignChoice) -> bool {
        linear_family(choice) && choice.optimised()
    }

    fn check(&self, choice: &DesignChoice) -> Result<(), DesignError> {
        if let Some(name) = &choice.ansatz {
            bases::from_name(name)?;
        }
        Ok(())
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        let choice = job.choice;
        let mut req =
            DesignRequest::shared(job.model.clone(), job.mv, choice.ansatz_for(job.plant))
                .with_limits(choice.limits)
                .with_robust(choice.robust);
        if !job.boundary.is_rest_to_rest(&job.mv) {
            // the boundary's values are the right-hand sides of the move's rows (T12.13)
            req = req.with_boundary(job.boundary.clone());
        }
        if let Some(o) = choice.objective {
            req = req.with_objective(o);
        }
        let sol = match &choice.insensitive {
            Some(spec) => insensitive_solve(&req, spec, job.plant)?,
            None => req.solve()?,
        };
        Ok(Designed::linear(sol.protocol, Some(sol.report)))
    }
}

/// Designs again with a tightened linear bound at most this many times when the exact model
/// exceeds the asked one (T7.13).
const TIGHTENINGS: usize = 4;

/// The design of `req` under the residual bound `spec` over its range, checked on the exact
/// model at every sample: while the exact model's largest residual exceeds the asked bound,
/// the linear bound is tightened by their ratio (with 2 % to spare) and the design made again
/// (T7.13); what is still exceeded after [`TIGHTENINGS`] rounds, or when a tighter bound
/// cannot be met, is a warning in the report.
fn insensitive_solve(
    req: &DesignRequest,
    spec: &InsensitivitySpec,
    plant: &PlantSpec,
) -> Result<sta_optim::Solution, DesignError> {
    let asked = spec.residual_max_deg;
    let tf = req.movement.tf();
    let mut bound = asked;
    let mut best: Option<sta_optim::Solution> = None;
    for round in 0..=TIGHTENINGS {
        let attempt = req
            .clone()
            .with_insensitivity(Some(spec.build(plant, tf, bound)?))
            .solve();
        let mut sol = match (attempt, best.take()) {
            (Ok(s), _) => s,
            (Err(e), None) => return Err(e.into()),
            // a tighter bound cannot be met: the last design stands, with its warning
            (Err(_), Some(prev)) => {
                best = Some(prev);
                break;
            }
        };
        let range = sol.report.range.as_mut().ok_or_else(|| {
            DesignError::Numerical("the optimiser returned no residual report".into())
        })?;
        check_exact(range, &sol.protocol, spec, plant)?;
        range.residual_max_deg = asked;
        range.linear_bound_deg = bound;
        let exact = range.exact_max_deg.unwrap_or(f64::INFINITY);
        best = Some(sol);
        if exact <= asked || !exact.is_finite() || round == TIGHTENINGS {
            break;
        }
        bound *= 0.98 * asked / exact;
    }
    let mut sol = best.ok_or_else(|| DesignError::Numerical("no design was made".into()))?;
    if let Some(r) = &sol.report.range {
        if r.exact_met() != Some(true) {
            let worst = match r.exact_max_deg {
                Some(v) if v.is_finite() => format!("{v:.4}°"),
                _ => "more than the measure's range (or a fall)".into(),
            };
            sol.report.warnings.push(format!(
                "the exact model leaves {worst} at {} ratio {} over {}, above the asked {asked}° \
                 (the linear model, bounded by {:.4}°, is only an approximation here): a longer \
                 move, a smaller range, or feedback (sta track) holds it",
                spec.parameter,
                r.exact_worst_ratio
                    .map_or("-".into(), |x| format!("{x:.4}")),
                spec.describe(),
                r.linear_bound_deg,
            ));
        }
    }
    Ok(sol)
}
