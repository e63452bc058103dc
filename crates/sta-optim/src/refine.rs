//! The exchange loop of an optimised design (`docs/theory.md` (T4.5)–(T4.6)): solve by cutting
//! planes, check the finished motion on the fine grid, refine the constraint grid, until the
//! check grid finds nothing more to add — shared by the plant's designs ([`crate::design`])
//! and those of an affine map ([`crate::affine`]), so that both meet their limits the same way.

use nalgebra::DVector;

use crate::diagnose::diagnose;
use crate::error::{OptimError, SolverFailure};
use crate::exchange::{peak_exchange, LimitCheck};
use crate::limits::Limits;
use crate::measure::Samples;
use crate::problem::{Goal, Problem, Refinement};
use crate::report::SolverSummary;
use crate::settings::OptimSettings;
use crate::solver::Outcome;

/// Rounds, after the exchange rounds are spent, in which a limit still broken on the check
/// grid is tightened by its measured overshoot.
const TIGHTENINGS: usize = 6;

/// The parts of a report the solve collects on its way.
#[derive(Default)]
pub(crate) struct Parts {
    pub objective: Option<(String, f64)>,
    pub solver: Option<SolverSummary>,
    pub grid_peak: Option<f64>,
    pub extra_points: usize,
    pub warnings: Vec<String>,
    pub range: Option<crate::insensitivity::RangeReport>,
}

/// The exchange loop: solve, check on the finished motion, refine the grid (and, when the
/// rounds are spent, tighten a limit still broken by its measured overshoot), until the
/// check grid finds nothing more to add. Returns the coefficients and their samples.
pub(crate) fn refine(
    limits: &Limits,
    settings: &OptimSettings,
    problem: &Problem<'_>,
    check: &LimitCheck<'_>,
    sample: &dyn Fn(&[f64]) -> Samples,
    goal: Goal,
    report: &mut Parts,
) -> Result<(DVector<f64>, Samples), OptimError> {
    let mut extra = Refinement::default();
    let (mut solves, mut lp_solves, mut tightenings) = (0, 0, 0);
    loop {
        solves += 1;
        let outcome = match problem.solve(limits, Some(goal), &extra) {
            // a failure proves nothing; the feasibility problem alone (no objective) is
            // easier, and may still find the certificate
            Err(e @ OptimError::NoSolution { .. }) => {
                match problem.solve(limits, None, &extra) {
                    Ok(Outcome::Infeasible) => Outcome::Infeasible,
                    // a design that meets every limit, its objective not minimised: the
                    // quadratic objective's rows of many magnitudes (a jerk limit on a
                    // chain) can stall the interior-point method where the limits alone
                    // do not, and a feasible design is what a least-time search asks
                    Ok(Outcome::Solved(s)) if goal == Goal::Quadratic => {
                        let w = format!(
                            "the objective could not be minimised ({e}); the design meets \
                             every limit but is not the least-{} one",
                            "energy"
                        );
                        if !report.warnings.contains(&w) {
                            report.warnings.push(w);
                        }
                        Outcome::Solved(s)
                    }
                    _ => return Err(e),
                }
            }
            other => other?,
        };
        let out = match outcome {
            Outcome::Solved(s) => s,
            Outcome::Infeasible => {
                // the residual bound alone may be what cannot be met: the limits are
                // named only when it can
                if !problem.cones.is_empty()
                    && matches!(
                        problem.solve(&Limits::none(), None, &extra)?,
                        Outcome::Infeasible
                    )
                {
                    return Err(OptimError::ResidualInfeasible {
                        detail: format!(
                            "no design in '{}' meets it at tf = {} s (a longer move, a \
                             larger basis, a narrower range or a larger bound may)",
                            problem.ansatz.name(),
                            sta_core::figure_text(problem.tf)
                        ),
                    });
                }
                return Err(diagnose(problem, limits, &extra)?);
            }
        };
        lp_solves += out.lp_solves;
        if out.almost {
            if !settings.accept_almost_solved {
                return Err(OptimError::NoSolution {
                    failure: SolverFailure::ReducedAccuracy,
                    detail: String::new(),
                });
            }
            let w = "the solver reached only reduced accuracy".to_string();
            if !report.warnings.contains(&w) {
                report.warnings.push(w);
            }
        }
        let c = problem.red.project(&problem.coefficients(&out.y));
        let samples = sample(c.as_slice());
        let mut added = check.exchange(problem, &samples, &mut extra);
        let mut peak_open = false;
        if let Some(lp) = out.peak {
            let more = peak_exchange(&samples, lp, settings.peak_tolerance, &mut extra);
            peak_open = more > 0;
            added += more;
        }
        let more = if added == 0 {
            false
        } else if solves <= settings.refinements {
            true
        } else if tightenings < TIGHTENINGS && !check.broken(&samples).is_empty() {
            tightenings += 1;
            check.tighten(problem, &samples, &mut extra)
        } else {
            false
        };
        if !more {
            if peak_open {
                report.warnings.push(format!(
                    "the true peak |x0''| {} m/s² is more than {} above the grid LP's \
                     {} m/s² after {solves} solves",
                    sta_core::figure_text(samples.peaks().peak_acceleration),
                    sta_core::number_text(settings.peak_tolerance),
                    sta_core::figure_text(out.peak.unwrap_or(0.0)),
                ));
            }
            report.grid_peak = out.peak;
            report.extra_points = extra.len();
            report.solver = Some(SolverSummary {
                status: format!("{:?}", out.status),
                iterations: out.iterations,
                solves,
                lp_solves,
                rows: out.rows,
                variables: out.variables,
            });
            return Ok((c, samples));
        }
    }
}

/// What a finished design must pass however it was found: finite coefficients, and every
/// limit met on the check grid. `tf` (s) turns the worst violation's τ into its instant;
/// `report` says how many solves the refinement took.
pub(crate) fn accept(
    c: &DVector<f64>,
    samples: &Samples,
    check: &LimitCheck<'_>,
    tf: f64,
    report: &Parts,
) -> Result<(), OptimError> {
    if c.iter().any(|v| !v.is_finite()) {
        return Err(OptimError::NoSolution {
            failure: SolverFailure::NonFinite,
            detail: String::new(),
        });
    }
    if let Some(v) = check.worst_violation(samples) {
        return Err(OptimError::LimitNotMet {
            limit: v.kind,
            value: v.value,
            bound: v.bound,
            t: v.tau * tf,
            refinements: report.solver.as_ref().map_or(0, |s| s.solves),
        });
    }
    Ok(())
}
