//! Damped Newton's method with continuation in `d`, and the spare-freedom optimisation
//! (`docs/theory.md` (T5.3)).
//!
//! Each Newton step solves the linearised conditions `J Δz = −r` (minimum-norm when the ansatz
//! leaves more free coordinates than conditions) and is damped, `λ = 1, ½, ¼, …`, until the
//! weighted residual decreases and |θ| stays inside the domain at the nodes. From θ = 0 the
//! first step solves exactly the linearised conditions, i.e. the linear design (T2.1)/(T2.5)/
//! (T2.6) (and (T4.8) when robust) in the same basis: that is the start. When Newton does not
//! converge at the full `d`, the continuation solves `d_1 < d_2 < … < d`, halving the step after
//! a failure and doubling it after a success, each from a secant predictor.
//!
//! With spare freedom the least acceleration energy `tf ∫ x0''² dτ` is found on the solution
//! set: Gauss–Newton steps in the tangent space of the conditions, each followed by a Newton
//! restoration onto the conditions.

use nalgebra::{DMatrix, DVector};
use sta_core::Deadline;

use crate::conditions::{Eval, Problem, DOMAIN};
use crate::error::Failure;

/// Tolerances and budgets of the iteration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerances {
    /// Per condition: residual at which it counts as met.
    pub tol: [f64; 4],
    /// Newton iterations per continuation step.
    pub max_iterations: usize,
    /// A roundoff-limited residual within `floor × tol` is accepted once Newton stops improving.
    pub floor: f64,
    /// The wall-time budget, checked before each Newton iteration.
    pub deadline: Deadline,
}

impl Tolerances {
    pub fn new(d: f64) -> Self {
        let s = d.abs().max(1.0);
        Self {
            tol: [1e-14 * s, 1e-14 * s, 1e-10, 1e-10],
            max_iterations: 40,
            floor: 1e4,
            deadline: Deadline::none(),
        }
    }

    fn relative(&self, r: &[f64]) -> f64 {
        r.iter()
            .zip(&self.tol)
            .map(|(v, t)| v.abs() / t)
            .fold(0.0, f64::max)
    }

    fn merit(&self, r: &[f64]) -> f64 {
        r.iter().zip(&self.tol).map(|(v, t)| (v / t).powi(2)).sum()
    }
}

/// The end of one Newton solve.
pub(crate) struct Solved {
    pub z: Vec<f64>,
    pub eval: Eval,
    pub iterations: usize,
}

/// The failure of one Newton solve, with the iterations it cost.
pub(crate) struct Failed {
    pub cause: Failure,
    pub iterations: usize,
}

fn failure_from_domain(v: f64) -> Failure {
    if v.is_finite() && v >= DOMAIN {
        Failure::AngleLimit {
            max_theta_deg: v.to_degrees(),
        }
    } else {
        Failure::Singular
    }
}

/// Minimum-norm solution of `J Δ = −r`; `None` when `J` is (numerically) rank deficient.
fn step(j: &DMatrix<f64>, r: &[f64]) -> Option<DVector<f64>> {
    let svd = sta_core::builder::bounded_svd(j.clone(), "Newton step").ok()?;
    let sv = &svd.singular_values;
    let smax = sv.iter().cloned().fold(0.0, f64::max);
    let smin = sv.iter().cloned().fold(f64::INFINITY, f64::min);
    if smax.is_nan() || smax <= 0.0 || smin < 1e-13 * smax {
        return None;
    }
    let rhs = -DVector::from_column_slice(r);
    svd.solve(&rhs, 0.0).ok()
}

/// A stop short of the tolerance: still a solution when the residual is at the round-off
/// floor, otherwise the failure `cause`.
fn settle(
    z: Vec<f64>,
    eval: Eval,
    iterations: usize,
    at_floor: bool,
    cause: Failure,
) -> Result<Solved, Failed> {
    if at_floor {
        Ok(Solved {
            z,
            eval,
            iterations,
        })
    } else {
        Err(Failed { cause, iterations })
    }
}

/// Damped Newton's method on the conditions of `problem` at displacement `d` from `z0`.
pub(crate) fn newton(
    problem: &Problem,
    z0: &[f64],
    d: f64,
    tol: &Tolerances,
) -> Result<Solved, Failed> {
    let mut z = z0.to_vec();
    let mut iterations = 0;
    let mut e = problem.eval(&z, d, true).map_err(|v| Failed {
        cause: failure_from_domain(v),
        iterations,
    })?;
    loop {
        let rel = tol.relative(&e.r);
        if rel <= 1.0 {
            return Ok(Solved {
                z,
                eval: e,
                iterations,
            });
        }
        let at_floor = rel <= tol.floor;
        if tol.deadline.expired() {
            return Err(Failed {
                cause: Failure::TimeBudget {
                    seconds: tol.deadline.seconds().unwrap_or(0.0),
                    iterations,
                    relative_residual: rel,
                },
                iterations,
            });
        }
        if iterations >= tol.max_iterations {
            return settle(
                z,
                e,
                iterations,
                at_floor,
                Failure::NotConverging {
                    relative_residual: rel,
                },
            );
        }
        iterations += 1;
        let jac = e.jac.as_ref().expect("Jacobian asked");
        let Some(dz) = step(jac, &e.r) else {
            return settle(z, e, iterations, at_floor, Failure::Singular);
        };
        let merit = tol.merit(&e.r);
        let mut lambda = 1.0;
        let mut last_domain = None;
        let mut accepted = None;
        // without the robust conditions the Jacobian is a few products per node beside the
        // node's sin_cos, so each trial carries it and an accepted step is not evaluated
        // again; the robust one costs a solve per coordinate and is taken once accepted
        let with_jacobian = !problem.robust;
        for _ in 0..30 {
            let zt: Vec<f64> = z
                .iter()
                .zip(dz.iter())
                .map(|(a, b)| a + lambda * b)
                .collect();
            match problem.eval(&zt, d, with_jacobian) {
                Ok(et) if tol.merit(&et.r) < (1.0 - 1e-4 * lambda) * merit => {
                    accepted = Some((zt, et));
                    break;
                }
                Ok(_) => {}
                Err(v) => last_domain = Some(v),
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((zt, et)) => {
                z = zt;
                e = if et.jac.is_some() {
                    et
                } else {
                    problem.eval(&z, d, true).map_err(|v| Failed {
                        cause: failure_from_domain(v),
                        iterations,
                    })?
                };
            }
            None => {
                let cause = match last_domain {
                    Some(v) => failure_from_domain(v),
                    None => Failure::NotConverging {
                        relative_residual: rel,
                    },
                };
                return settle(z, e, iterations, at_floor, cause);
            }
        }
    }
}

/// The outcome of a continuation.
pub(crate) struct Continued {
    pub solved: Solved,
    pub iterations: usize,
    pub steps: usize,
    pub failed_steps: usize,
}

/// The failure of a continuation: how far it got.
pub(crate) struct Stalled {
    pub d_reached: f64,
    pub steps: usize,
    pub cause: Failure,
}

/// Continuation in `d` from θ = 0 (the exact solution at `d = 0`) to `d`, accepting a step
/// only when `accept` agrees (e.g. |θ| within `theta_max`).
pub(crate) fn continuation(
    problem: &Problem,
    d: f64,
    tol: &Tolerances,
    accept: &dyn Fn(&Solved) -> Result<(), Failure>,
) -> Result<Continued, Stalled> {
    const MIN_STEP: f64 = 1.0 / 4096.0;
    const MAX_ATTEMPTS: usize = 400;
    let zero = vec![0.0; problem.m];
    // (fraction of d, z) of the last two solutions
    let mut history: Vec<(f64, Vec<f64>)> = vec![(0.0, zero)];
    let (mut reached, mut h) = (0.0f64, 1.0f64);
    let (mut steps, mut failed_steps, mut iterations) = (0, 0, 0);
    let mut cause = Failure::NotConverging {
        relative_residual: f64::INFINITY,
    };
    for _ in 0..MAX_ATTEMPTS {
        let f = (reached + h).min(1.0);
        let pred: Vec<f64> = match history.len() {
            0 | 1 => history[0].1.clone(),
            n => {
                let (f1, z1) = &history[n - 1];
                let (f0, z0) = &history[n - 2];
                let s = (f - f1) / (f1 - f0);
                z1.iter().zip(z0).map(|(a, b)| a + s * (a - b)).collect()
            }
        };
        let tried = newton(problem, &pred, f * d, tol);
        let result = match tried {
            Ok(s) => {
                iterations += s.iterations;
                accept(&s).map(|_| s)
            }
            Err(e) => {
                iterations += e.iterations;
                Err(e.cause)
            }
        };
        match result {
            Ok(s) => {
                steps += 1;
                reached = f;
                history.push((f, s.z.clone()));
                if history.len() > 2 {
                    history.remove(0);
                }
                if reached >= 1.0 {
                    return Ok(Continued {
                        solved: s,
                        iterations,
                        steps,
                        failed_steps,
                    });
                }
                h = (2.0 * h).min(1.0 - reached);
            }
            Err(c @ Failure::TimeBudget { .. }) => {
                cause = c;
                break;
            }
            Err(c) => {
                failed_steps += 1;
                cause = c;
                h *= 0.5;
                if h < MIN_STEP {
                    break;
                }
            }
        }
    }
    Err(Stalled {
        d_reached: reached * d,
        steps,
        cause,
    })
}

/// Least acceleration energy on the solution set, from a solution `start` at `d`: Gauss–Newton
/// steps in the tangent space of the conditions, each restored onto them by Newton.
pub(crate) fn least_energy(
    problem: &Problem,
    start: Solved,
    d: f64,
    tol: &Tolerances,
) -> (Solved, usize, f64) {
    let energy = |e: &Eval| -> f64 {
        problem.tf
            * e.accel
                .iter()
                .zip(&problem.t.w)
                .map(|(a, w)| w * a * a)
                .sum::<f64>()
    };
    let (m, k) = (problem.m, problem.equations());
    let mut cur = start;
    let mut iterations = 0;
    let mut value = energy(&cur.eval);
    for _ in 0..50 {
        if tol.deadline.expired() {
            // the last point is on the solution set: a less optimal, still valid design
            break;
        }
        let e = &cur.eval;
        let (Some(jac), false) = (e.jac.as_ref(), e.daccel.is_empty()) else {
            break;
        };
        // Gauss–Newton model of the energy: gradient g and Hessian H in z
        let mut h = DMatrix::zeros(m, m);
        let mut g = DVector::zeros(m);
        for i in 0..problem.nodes() {
            let wi = 2.0 * problem.tf * problem.t.w[i];
            let row = &e.daccel[i * m..i * m + m];
            for a in 0..m {
                g[a] += wi * e.accel[i] * row[a];
                for b in 0..m {
                    h[(a, b)] += wi * row[a] * row[b];
                }
            }
        }
        // tangent step: [H Jᵀ; J 0] [Δ; μ] = [−g; 0]
        let n = m + k;
        let mut kkt = DMatrix::zeros(n, n);
        kkt.view_mut((0, 0), (m, m)).copy_from(&h);
        kkt.view_mut((0, m), (m, k)).copy_from(&jac.transpose());
        kkt.view_mut((m, 0), (k, m)).copy_from(jac);
        let mut rhs = DVector::zeros(n);
        rhs.rows_mut(0, m).copy_from(&(-&g));
        let Some(sol) = kkt.lu().solve(&rhs) else {
            break;
        };
        let dz = sol.rows(0, m).into_owned();
        let znorm = cur.z.iter().map(|v| v * v).sum::<f64>().sqrt();
        if dz.norm() <= 1e-10 * znorm.max(1e-300) {
            break;
        }
        let mut lambda = 1.0;
        let mut improved = None;
        for _ in 0..20 {
            let zt: Vec<f64> = cur
                .z
                .iter()
                .zip(dz.iter())
                .map(|(a, b)| a + lambda * b)
                .collect();
            if let Ok(s) = newton(problem, &zt, d, tol) {
                let v = energy(&s.eval);
                iterations += s.iterations;
                if v < value {
                    improved = Some((s, v));
                    break;
                }
            }
            lambda *= 0.5;
        }
        match improved {
            Some((s, v)) => {
                let rel = (value - v) / value.max(1e-300);
                cur = s;
                value = v;
                if rel < 1e-13 {
                    break;
                }
            }
            None => break,
        }
    }
    (cur, iterations, value)
}
