//! Continuation in `d` (`docs/theory.md` (T8.6)): when the SQP iteration does not converge on
//! the full move from the linear design, solve a sequence of shorter moves `λ d`, `0 < λ ≤ 1`,
//! each started from a secant prediction through the last two solutions (`λ = 0` is the rest
//! solution `c = 0`, `s = 0`), lengthening the step after each success and halving it after a
//! failure. It stops with the largest `λ d` solved when the step becomes too small, when the
//! budget is spent or when a solution breaks a limit.

use super::error::ShootingFailure;
use super::sqp::{solve, Iterate, Outcome, SqpSettings};
use super::variational::Shooter;

/// How continuation in `d` is used.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Continuation {
    /// Solve the full move first; continue in `d` only if that fails (default).
    #[default]
    Auto,
    /// Never continue: one attempt on the full move.
    Off,
    /// Always continue, from `d/steps` in (at least) `steps` equal steps.
    Steps(usize),
}

/// Smallest continuation step, as a fraction of `d`.
const MIN_STEP: f64 = 1.0 / 512.0;

/// The end of a continuation run.
pub(crate) struct Path {
    /// The solution at `λ = 1`, if reached.
    pub solution: Option<Outcome>,
    /// The largest λ solved (within the limits).
    pub lambda_reached: f64,
    /// Successful steps.
    pub steps: usize,
    /// SQP iterations spent on successful steps.
    pub iterations: usize,
    /// Why the last attempt failed (when `solution` is `None`).
    pub cause: Option<ShootingFailure>,
}

/// Runs the continuation from rest; `initial` is the first step (fraction of `d`), `start(λ)`
/// gives the starting iterate from the linear design for the first step, and `accept(λ,
/// outcome)` checks the limits on each solution (an `Err` stops the run).
pub(crate) fn continuation(
    shooter: &Shooter<'_>,
    settings: &SqpSettings,
    initial: f64,
    growth: f64,
    max_steps: usize,
    start: &dyn Fn(f64) -> Iterate,
    accept: &mut dyn FnMut(f64, &Outcome) -> Result<(), ShootingFailure>,
) -> Path {
    let mut history: Vec<(f64, Iterate)> = Vec::new();
    let mut lambda_prev = 0.0;
    let mut delta = initial.clamp(MIN_STEP, 1.0);
    let mut steps = 0;
    let mut iterations = 0;
    let mut attempts = 0;
    let mut cause = None;
    while attempts < max_steps {
        attempts += 1;
        let lambda = (lambda_prev + delta).min(1.0);
        let init = match history.as_slice() {
            [] => start(lambda),
            [.., (l0, w0), (l1, w1)] => {
                let r = (lambda - l1) / (l1 - l0);
                Iterate {
                    c: w1
                        .c
                        .iter()
                        .zip(&w0.c)
                        .map(|(a, b)| a + r * (a - b))
                        .collect(),
                    s: w1
                        .s
                        .iter()
                        .zip(&w0.s)
                        .map(|(a, b)| a + r * (a - b))
                        .collect(),
                }
            }
            [(l1, w1)] => {
                let r = lambda / l1;
                Iterate {
                    c: w1.c.iter().map(|a| a * r).collect(),
                    s: w1.s.iter().map(|a| a * r).collect(),
                }
            }
        };
        match solve(shooter, lambda, init, settings) {
            Ok(out) => {
                if let Err(e) = accept(lambda, &out) {
                    cause = Some(e);
                    break;
                }
                steps += 1;
                iterations += out.iterations;
                if lambda >= 1.0 {
                    return Path {
                        solution: Some(out),
                        lambda_reached: 1.0,
                        steps,
                        iterations,
                        cause: None,
                    };
                }
                history.push((lambda, out.iterate));
                if history.len() > 2 {
                    history.remove(0);
                }
                lambda_prev = lambda;
                delta *= growth;
            }
            Err(e @ ShootingFailure::TimeBudget { .. }) => {
                // no shorter step can be solved in no time
                cause = Some(e);
                break;
            }
            Err(e) => {
                cause = Some(e);
                delta *= 0.5;
                if delta < MIN_STEP {
                    break;
                }
            }
        }
    }
    Path {
        solution: None,
        lambda_reached: lambda_prev,
        steps,
        iterations,
        cause: cause.or(Some(ShootingFailure::ContinuationBudget { attempts })),
    }
}
