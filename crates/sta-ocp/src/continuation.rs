//! Continuation for the problems a direct solve does not reach (`docs/theory.md` §12.4): a
//! swing-up starts so far from its end that the SQP, started from a zero input, may run out of
//! iterations. The same problem is then solved from a sequence of start states that walk from
//! near the end state to the asked one, each started from the previous answer.

use crate::error::OcpError;
use crate::motion::OptimalMotion;
use crate::problem::OptimalControl;

impl OptimalControl {
    /// Solves the problem directly; when that does not converge (not for bad input, certified
    /// infeasible limits or a spent time budget), by continuation: without the limits (whose
    /// rows, linearised far from the answer, can leave the first subproblem with no solution;
    /// least time keeps them), the start's link angles and rates blended from the end state's to the asked
    /// ones in `steps ≥ 1` equal steps, each on the first grid alone and started from the
    /// previous answer; then the problem itself, with its grid refinement, from the last.
    pub fn solve_continued(&self, steps: usize) -> Result<OptimalMotion, OcpError> {
        match self.solve() {
            Err(OcpError::NotConverged { .. }) if steps >= 1 => self.continuation(steps),
            other => other,
        }
    }

    fn continuation(&self, steps: usize) -> Result<OptimalMotion, OcpError> {
        let (start, end) = (&self.boundary.start, &self.boundary.end);
        let n = self.plant.coordinates();
        let blend = |s: f64, a: f64, b: f64| b + s * (a - b);
        let mut guess: Option<OptimalMotion> = None;
        let relaxed = match self.objective {
            // the least time needs its limits: it has no answer without them
            crate::OcpObjective::MinimumTime => self.clone(),
            _ => self.clone().limits(sta_optim::Limits::none()),
        };
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let mut b = self.boundary.clone();
            b.start.theta = (0..n)
                .map(|i| blend(s, start.theta(i), end.theta(i)))
                .collect();
            b.start.omega = (0..n)
                .map(|i| blend(s, start.omega(i), end.omega(i)))
                .collect();
            let mut step = relaxed.clone().boundary(b).settings(crate::OcpSettings {
                max_intervals: self.settings.intervals,
                ..self.settings
            });
            if let Some(g) = guess.take() {
                step = step.warm_from(&g);
            }
            guess = Some(step.solve_warm()?);
        }
        let mut last = self.clone();
        if let Some(g) = guess {
            last = last.warm_from(&g);
        }
        last.solve_warm()
    }
}
