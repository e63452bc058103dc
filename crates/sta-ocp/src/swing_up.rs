//! The swing-up from several starts (`docs/theory.md` §12.4, (T12.40)): a move that starts
//! beyond the fall angle has many local optima (the links can pump and turn over in several
//! ways), and which one the SQP lands in depends on where it starts. Each start is solved on
//! the first grid; the lowest objective is refined, and every start's outcome is reported.

use std::sync::Arc;

use serde::Serialize;
use sta_core::CartMotion;
use sta_optim::Limits;

use crate::error::OcpError;
use crate::motion::OptimalMotion;
use crate::problem::{OcpObjective, OcpSettings, OptimalControl};

/// Continuation steps (T12.36) of the direct start of a `∫u²` swing-up.
const CONTINUATION_STEPS: usize = 4;

/// The durations, as fractions of `tf`, the shorter-move start walks through (T12.40).
const SHORTER_MOVES: [f64; 3] = [0.9, 0.95, 1.0];

/// Where a swing-up's SQP starts (`docs/theory.md` (T12.40)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SwingUpStart {
    /// The problem itself from a zero input and the states joined linearly (for `∫u²` with
    /// the start-state continuation (T12.36) when that does not converge).
    Direct,
    /// A homotopy in the duration from a shorter move, `0.9 tf → 0.95 tf → tf`, each solved
    /// from the answer before, stretched to its duration (a shorter move is less unstable:
    /// its SQP converges in a few iterations); for `∫F²` the first from the `∫u²` optimum of
    /// `0.9 tf`, and the limits only on the last.
    ShorterMove,
    /// For `∫F²`: from the `∫u²` optimum of the same move (the one [`ShorterMove`] reaches),
    /// its input and angles a motion of the plant whose force is the inverse dynamics; the
    /// limits only after the unlimited `∫F²` optimum.
    ///
    /// [`ShorterMove`]: SwingUpStart::ShorterMove
    AccelerationOptimum,
}

impl SwingUpStart {
    /// The start's name in reports: `direct`, `shorter-move` or `acceleration-optimum`.
    pub fn name(self) -> &'static str {
        match self {
            SwingUpStart::Direct => "direct",
            SwingUpStart::ShorterMove => "shorter-move",
            SwingUpStart::AccelerationOptimum => "acceleration-optimum",
        }
    }

    /// The starts taken for `objective`, in order.
    pub fn for_objective(objective: OcpObjective) -> &'static [SwingUpStart] {
        match objective {
            OcpObjective::ForceEnergy => &[
                SwingUpStart::Direct,
                SwingUpStart::ShorterMove,
                SwingUpStart::AccelerationOptimum,
            ],
            _ => &[SwingUpStart::Direct, SwingUpStart::ShorterMove],
        }
    }
}

/// Where one start led, on the first grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StartOutcome {
    /// The start.
    pub start: SwingUpStart,
    /// The objective reached on the first grid (m²/s³ for `∫u²`, N² s for `∫F²`); `None`
    /// when the start did not converge.
    pub objective: Option<f64>,
    /// SQP iterations of all its stages (those of the failing stage not counted).
    pub iterations: usize,
    /// Why it did not converge.
    pub failure: Option<String>,
}

impl OptimalControl {
    /// Solves a swing-up from every start of [`SwingUpStart::for_objective`] on the first
    /// grid, refines the lowest (`docs/theory.md` (T12.40)) and reports every start in
    /// [`crate::OcpReport::starts`]. Bad input, certified infeasible limits and a spent time
    /// budget end it; a start that does not converge is reported and passed over. Least time
    /// is solved as by [`OptimalControl::solve_continued`].
    pub fn solve_swing_up(&self) -> Result<OptimalMotion, OcpError> {
        if self.objective == OcpObjective::MinimumTime {
            return self.solve_continued(CONTINUATION_STEPS);
        }
        self.check()?;
        let mut outcomes = Vec::new();
        let mut best: Option<OptimalMotion> = None;
        let mut failure = None;
        for &start in SwingUpStart::for_objective(self.objective) {
            match self.solve_from(start) {
                Ok(m) => {
                    outcomes.push(StartOutcome {
                        start,
                        objective: Some(m.report.objective),
                        iterations: m.report.iterations,
                        failure: None,
                    });
                    if best
                        .as_ref()
                        .is_none_or(|b| m.report.objective < b.report.objective)
                    {
                        best = Some(m);
                    }
                }
                Err(e @ OcpError::NotConverged { .. }) => {
                    outcomes.push(StartOutcome {
                        start,
                        objective: None,
                        iterations: 0,
                        failure: Some(e.to_string()),
                    });
                    failure = Some(e);
                }
                Err(e) => return Err(e),
            }
        }
        let Some(best) = best else {
            // every start failed: the last one's figures, and why each stopped
            let why: Vec<String> = outcomes
                .iter()
                .map(|o| format!("{}: {}", o.start.name(), o.failure.as_deref().unwrap_or("")))
                .collect();
            return Err(match failure.expect("a start was taken") {
                OcpError::NotConverged {
                    intervals,
                    iterations,
                    max_defect,
                    ..
                } => OcpError::NotConverged {
                    intervals,
                    iterations,
                    max_defect,
                    reason: format!("no start converged ({})", why.join("; ")),
                },
                e => e,
            });
        };
        // the first grid holds the winner exactly: its re-solve starts converged, then refines
        let mut refined = self.clone().warm_from(&best).solve_warm()?;
        refined.report.starts = outcomes;
        Ok(refined)
    }

    /// `guess` as the first guess and, when it solved the same objective, its multipliers
    /// as the first curvature's (`docs/theory.md` (T12.41)): a continuation's next step or the
    /// winner's refinement then takes Newton steps from its first iteration.
    pub(crate) fn warm_from(self, guess: &OptimalMotion) -> Self {
        // least time keeps its proximal Hessian: no curvature to start
        let same = guess.report.objective_name == self.objective.name()
            && self.objective != OcpObjective::MinimumTime;
        let warm = guess.multipliers.clone().filter(|_| same);
        let mut ocp = self.guess(Arc::new(guess.clone()) as Arc<dyn CartMotion>);
        ocp.warm = warm;
        ocp
    }

    /// Solves the problem, warm started as [`OptimalControl::warm_from`] set it; when that does
    /// not converge (the guess's curvature can leave a far start's first QP without an
    /// answer), again without the multipliers, the failed attempt's iterations counted.
    pub(crate) fn solve_warm(&self) -> Result<OptimalMotion, OcpError> {
        match self.solve() {
            Err(OcpError::NotConverged { iterations, .. }) if self.warm.is_some() => {
                let mut cold = self.clone();
                cold.warm = None;
                let mut m = cold.solve()?;
                m.report.iterations += iterations;
                Ok(m)
            }
            other => other,
        }
    }

    /// Solves the swing-up from `start` on the first grid alone (`docs/theory.md` (T12.40)).
    pub fn solve_from(&self, start: SwingUpStart) -> Result<OptimalMotion, OcpError> {
        let first = self.clone().settings(OcpSettings {
            max_intervals: self.settings.intervals,
            ..self.settings
        });
        let force = self.objective == OcpObjective::ForceEnergy;
        let unlimited = first.clone().limits(Limits::none());
        let acceleration = unlimited
            .clone()
            .objective(OcpObjective::AccelerationEnergy);
        let iterations = std::cell::Cell::new(0);
        let stage = |ocp: OptimalControl, guess: Option<&OptimalMotion>| {
            let ocp = match guess {
                Some(g) => ocp.warm_from(g),
                None => ocp,
            };
            let m = ocp.solve_warm()?;
            iterations.set(iterations.get() + m.report.iterations);
            Ok::<_, OcpError>(m)
        };
        let mut m = match start {
            SwingUpStart::Direct if force => stage(first, None)?,
            SwingUpStart::Direct => {
                let m = first.solve_continued(CONTINUATION_STEPS)?;
                iterations.set(m.report.iterations);
                m
            }
            SwingUpStart::ShorterMove => {
                let shorter = |ocp: &OptimalControl, s: f64| ocp.clone().duration(s * self.tf);
                let mut m = stage(shorter(&acceleration, SHORTER_MOVES[0]), None)?;
                // ∫u² walks to the duration itself; ∫F² walks from the ∫u² optimum again
                let walk = if force {
                    &SHORTER_MOVES[..]
                } else {
                    &SHORTER_MOVES[1..SHORTER_MOVES.len() - 1]
                };
                for &s in walk {
                    m = stage(shorter(&unlimited, s), Some(&m))?;
                }
                stage(first, Some(&m))?
            }
            SwingUpStart::AccelerationOptimum => {
                let kinematic = self.clone().objective(OcpObjective::AccelerationEnergy);
                let m = kinematic
                    .limits(Limits::none())
                    .solve_from(SwingUpStart::ShorterMove)?;
                iterations.set(m.report.iterations);
                let m = stage(unlimited, Some(&m))?;
                stage(first, Some(&m))?
            }
        };
        m.report.iterations = iterations.get();
        Ok(m)
    }
}
