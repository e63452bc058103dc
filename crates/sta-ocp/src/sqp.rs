//! The SQP on one input grid (`docs/theory.md` (T12.24)–(T12.28)).
//!
//! Unknowns `z = (c, s_1, …, s_{M−1}, [T])`: the input's Hermite coefficients, the plant's
//! state at the inner knots (`s_0` and `s_M` are the boundary's) and, for least time, the
//! duration. Constraints: the defects `F_j(s_j, c, T) − s_{j+1} = 0`, the cart's start and end
//! (velocity, position, and the accelerations when they are fixed), and every limit. Each
//! iteration solves a QP with Clarabel: the objective's own Hessian (exact for `∫u² dt`; a
//! proximal term for least time, which vanishes at the solution) and, once that converges
//! slowly, the constraints' curvature interval by interval ([`curvature`], (T12.37)), the
//! constraints linearised, every limit an inequality row. A backtracking line search on the ℓ1 merit
//! `f + μ (Σ|defects| + |cart residuals|)` (μ above every equality multiplier) globalises it;
//! near the solution, feasibility steps (the same QP without the objective, scaled to the
//! defects so that Clarabel's relative tolerance does not floor them) drive the defects to
//! the integrations' round-off.
//!
//! Near a solution the QP with the full curvature is solved as its KKT system instead
//! ([`newton`], (T12.38)–(T12.39)) when its inertia shows the second-order condition.
//!
//! This file holds the iteration and its line search; [`objective`] the objective and the
//! cart's force linearised, [`curvature`] the Lagrangian's curvature, [`newton`] the Newton
//! step, [`qp`] the subproblem and its solve.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod curvature;
mod newton;
mod objective;
mod qp;

use sta_core::Deadline;

use crate::error::OcpError;
use crate::input::Grid;
use crate::segment::{Sensitivity, Shooter};

use curvature::Curvature;
pub(crate) use curvature::Multipliers;
use qp::{QpFailure, QpStep};

/// The cart's boundary and the limits, in the solver's terms (SI, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CartSpec {
    pub x_start: f64,
    pub v_start: f64,
    /// `Some(a)`: the start acceleration is fixed to `a`; `None`: free.
    pub a_start: Option<f64>,
    pub x_end: f64,
    pub v_end: f64,
    /// `Some(a)`: the end acceleration is fixed to `a`; `None`: free.
    pub a_end: Option<f64>,
    pub v_max: Option<f64>,
    pub a_max: Option<f64>,
    pub j_max: Option<f64>,
    pub x_min: Option<f64>,
    pub x_max: Option<f64>,
    pub theta_max: Option<f64>,
    /// `|F| ≤ f_max` at every knot, N (a plant with a cart mass).
    pub f_max: Option<f64>,
}

/// Settings of one SQP solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SqpSettings {
    pub max_iterations: usize,
    /// Largest defect accepted at convergence.
    pub tol_defect: f64,
    /// Relative step below which the objective is taken as stationary.
    pub tol_step: f64,
    pub deadline: Deadline,
    /// Whether `T` is an unknown (least time).
    pub free_time: bool,
    /// Smallest duration a least-time iterate may take, s.
    pub t_min: f64,
    /// `Some(ε)`: the objective is `∫F² dt + ε ∫u² dt` (`docs/theory.md` (T12.33)), the tiny
    /// `ε` (kg²) keeping the input's slopes, which the knots' forces do not see, determined.
    pub force_energy: Option<f64>,
    /// Whether the QP takes the constraints' curvature ([`curvature`]) once the objective's
    /// own Hessian converges slowly.
    pub curvature: bool,
    /// `Some(tol)`: an intermediate grid of the refinement, done once a full step changes the
    /// objective by less than `tol` relative with the defects below [`LOOSE_DEFECT`]; the grid
    /// that ends the refinement is then solved on to the full tolerances.
    pub loose: Option<f64>,
}

/// The largest defect an intermediate grid's objective is taken at (rad, rad/s): its effect
/// on the objective is of its order, far below the refinement's tolerance.
pub(crate) const LOOSE_DEFECT: f64 = 1e-8;

/// The relative step above which the constraints' curvature is taken again at the new
/// iterate; below it the last blocks are kept (they cost an integration per variable of each
/// interval, and an iterate that moves this little changes them by as little).
const CURVATURE_REFRESH: f64 = 1e-3;

/// The relative step below which (after a full step) the QP may take the Newton step with the
/// full curvature ([`newton`]).
const NEWTON_RANGE: f64 = 1e-2;

/// An iterate.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Iterate {
    pub c: Vec<f64>,
    /// `(M + 1)·m` knot states, first and last the boundary's.
    pub s: Vec<f64>,
    pub t: f64,
}

/// A solved grid.
#[derive(Debug, Clone)]
pub(crate) struct Solved {
    pub iterate: Iterate,
    pub iterations: usize,
    pub max_defect: f64,
    /// The objective at `iterate`, from its last evaluation (no integration again).
    pub objective: f64,
    /// Whether the stationarity test passed (otherwise only feasibility was reached).
    #[allow(dead_code)]
    pub stationary: bool,
    /// The last optimality QP's multipliers: a refined grid's first curvature.
    pub multipliers: Option<Multipliers>,
}

/// The problem on one grid.
pub(crate) struct Sqp<'a> {
    pub shooter: Shooter<'a>,
    pub cart: CartSpec,
    pub settings: SqpSettings,
    /// The grid's rows `I_k` (the cart's velocity at the knots), [`Grid::integral_rows`].
    pub first: Vec<Vec<f64>>,
    /// The grid's rows `J_k` (the cart's position at the knots).
    pub second: Vec<Vec<f64>>,
    gram: Vec<(usize, usize, f64)>,
}

struct Eval {
    defects: Vec<f64>,
    /// The states at the intervals' [`INNER`] points (only when the force is needed).
    mids: Vec<f64>,
    /// `[x0'(tf) − v_end, x0(tf) − x_end, u(0) − a_start, u(1) − a_end]`.
    cart: [f64; 4],
    objective: f64,
}

impl Eval {
    fn theta(&self) -> f64 {
        self.defects.iter().chain(&self.cart).map(|v| v.abs()).sum()
    }
    fn max_defect(&self) -> f64 {
        self.defects
            .iter()
            .chain(&self.cart)
            .fold(0.0, |a, v| a.max(v.abs()))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<'a> Sqp<'a> {
    pub fn new(shooter: Shooter<'a>, cart: CartSpec, settings: SqpSettings) -> Self {
        let (first, second) = shooter.grid.integral_rows();
        let gram = shooter.grid.gram_triplets();
        Self {
            shooter,
            cart,
            settings,
            first,
            second,
            gram,
        }
    }

    fn grid(&self) -> Grid {
        self.shooter.grid
    }

    fn m(&self) -> usize {
        self.shooter.model.dim()
    }

    /// Whether the forces at the knots and inner points enter (the objective or a limit).
    fn needs_force(&self) -> bool {
        self.settings.force_energy.is_some() || self.cart.f_max.is_some()
    }

    /// The row `r` of `v_s + T r·c`, the cart's velocity at inner sample `p` (interval
    fn evaluate(&self, w: &Iterate) -> Option<Eval> {
        let (m, g) = (self.m(), self.grid());
        let mm = g.intervals;
        let mut defects = vec![0.0; mm * m];
        let split = self.needs_force();
        let mut mids = Vec::new();
        for j in 0..mm {
            let start = &w.s[j * m..(j + 1) * m];
            let end = if split {
                let (end, inner) = self.shooter.end_and_inner(&w.c, w.t, j, start)?;
                mids.extend(inner.into_iter().flatten());
                end
            } else {
                self.shooter.end(&w.c, w.t, j, start, None)?
            };
            for i in 0..m {
                defects[j * m + i] = end[i] - w.s[(j + 1) * m + i];
            }
        }
        let cs = &self.cart;
        let velocity = cs.v_start + w.t * dot(&self.first[mm], &w.c) - cs.v_end;
        let position =
            cs.x_start + cs.v_start * w.t + w.t * w.t * dot(&self.second[mm], &w.c) - cs.x_end;
        let a_end = cs.a_end.map_or(0.0, |a| w.c[2 * mm] - a);
        Some(Eval {
            defects,
            cart: [
                velocity,
                position,
                cs.a_start.map_or(0.0, |a| w.c[0] - a),
                a_end,
            ],
            objective: self.objective(w, &mids)?,
            mids,
        })
    }

    /// points.
    fn sensitivities(&self, w: &Iterate) -> Option<(Vec<Sensitivity>, Vec<Sensitivity>)> {
        let m = self.m();
        let split = self.needs_force();
        let mut ends = Vec::with_capacity(self.grid().intervals);
        let mut mids = Vec::new();
        for j in 0..self.grid().intervals {
            let (end, mid) =
                self.shooter
                    .sensitivity(&w.c, w.t, j, &w.s[j * m..(j + 1) * m], split)?;
            ends.push(end);
            mids.extend(mid);
        }
        Some((ends, mids))
    }

    fn apply(&self, w: &Iterate, dz: &[f64], alpha: f64) -> Iterate {
        let (m, g) = (self.m(), self.grid());
        let k = g.coefficients();
        let mm = g.intervals;
        let mut out = w.clone();
        for a in 0..k {
            out.c[a] += alpha * dz[a];
        }
        for i in 0..m * (mm - 1) {
            out.s[m + i] += alpha * dz[k + i];
        }
        if self.settings.free_time {
            out.t += alpha * dz[k + m * (mm - 1)];
        }
        out
    }

    fn not_converged(&self, iterations: usize, e: &Eval, reason: &str) -> OcpError {
        OcpError::NotConverged {
            intervals: self.grid().intervals,
            iterations,
            max_defect: e.max_defect(),
            reason: reason.into(),
        }
    }

    /// Solves the grid's problem from `init`; `multipliers` (a coarser grid's, refined) give
    /// the constraints' curvature from the first iteration on.
    pub fn solve(
        &self,
        init: Iterate,
        multipliers: Option<Multipliers>,
    ) -> Result<Solved, OcpError> {
        let st = self.settings;
        let mut w = init;
        let mut e = self.evaluate(&w).ok_or_else(|| OcpError::NotConverged {
            intervals: self.grid().intervals,
            iterations: 0,
            max_defect: f64::INFINITY,
            reason: "the initial guess cannot be integrated".into(),
        })?;
        let mut mu = 1.0_f64;
        let mut stationary = false;
        let mut feasibility = false;
        let mut curvature = Curvature::new(self.grid(), self.m());
        // the last optimality step's multipliers, and whether it converged slowly
        let from_coarse = multipliers.is_some();
        let mut slow = from_coarse;
        let mut full_prev = false;
        let mut multipliers_prev = multipliers;
        let mut multipliers_last = None;
        let mut curved = false;
        let mut relative_prev = f64::INFINITY;
        let weighted = st.force_energy.is_some() && !st.free_time;
        for iteration in 1..=st.max_iterations {
            if st.deadline.expired() {
                return Err(OcpError::TimeBudget {
                    seconds: st.deadline.seconds().unwrap_or(0.0),
                    iterations: iteration - 1,
                    max_defect: e.max_defect(),
                });
            }
            let (sens, mid_sens) = self.sensitivities(&w).ok_or_else(|| {
                self.not_converged(iteration, &e, "a segment cannot be integrated")
            })?;
            let forces = if self.needs_force() {
                Some(self.force_rows(&w, &e.mids, &mid_sens).ok_or_else(|| {
                    self.not_converged(iteration, &e, "the cart's force cannot be evaluated")
                })?)
            } else {
                None
            };
            // the curvature costs an integration per variable of each interval: taken only
            // where the objective's own Hessian has shown a cut or a slowly shrinking step, and
            // kept while the steps are short
            let refresh = !curved || relative_prev > CURVATURE_REFRESH;
            if let (Some(prev), true) = (multipliers_prev.take(), slow && st.curvature && refresh) {
                curved = true;
                let kappa = Curvature::kappa(forces.as_deref(), &prev, self.grid(), w.t, weighted);
                if self
                    .exact_curvature(&mut curvature, &w, &prev, &kappa, (&sens, &mid_sens))
                    .is_none()
                {
                    curvature = Curvature::new(self.grid(), self.m());
                }
            }
            // Newton steps where the iterate is near a solution: a refined grid's start, or
            // after a full step that was short; farther out the convexified QP's steps globalise
            // better
            curvature.newton = from_coarse || (full_prev && relative_prev <= NEWTON_RANGE);
            let qp = self.step(
                &w,
                &e,
                &sens,
                forces.as_deref(),
                &curvature,
                feasibility,
                false,
            );
            let QpStep {
                dz,
                max_multiplier: multiplier,
                multipliers,
                ..
            } =
                match qp {
                    Ok(s) => s,
                    Err(QpFailure::Infeasible) => {
                        // the cart's own rows are exact (linear in the input for a given T): if they
                        // alone have no solution, no motion of this duration meets the limits
                        return Err(match self.step(&w, &e, &sens, None, &curvature, true, true) {
                            Err(QpFailure::Infeasible) if !st.free_time => OcpError::Infeasible(
                                "no cart motion of this duration meets the cart's limits and end \
                             conditions"
                                    .into(),
                            ),
                            _ => self.not_converged(
                                iteration,
                                &e,
                                "the linearised subproblem is infeasible (the angle limit or the \
                             plant's response)",
                            ),
                        });
                    }
                    Err(QpFailure::Failed(reason)) => {
                        return Err(self.not_converged(iteration, &e, &reason))
                    }
                };
            mu = mu.max(2.0 * multiplier);
            let k = self.grid().coefficients();
            let c_scale = w.c.iter().fold(1e-12_f64, |a, v| a.max(v.abs()));
            let relative = dz[..k].iter().fold(0.0_f64, |a, v| a.max(v.abs())) / c_scale
                + if st.free_time {
                    dz[dz.len() - 1].abs() / w.t
                } else {
                    0.0
                };
            // the merit's slope along the step
            let slope = if feasibility {
                0.0
            } else if st.free_time {
                dz[dz.len() - 1]
            } else if let (Some(eps), Some(forces)) = (st.force_energy, forces.as_deref()) {
                dot(&self.force_gradient(&w, forces, eps, dz.len()), &dz)
            } else {
                let mut grad = vec![0.0; k];
                for &(r, c, v) in &self.gram {
                    grad[r] += 2.0 * w.t * v * w.c[c];
                    if r != c {
                        grad[c] += 2.0 * w.t * v * w.c[r];
                    }
                }
                dot(&grad, &dz[..k])
            };
            let (theta0, theta_inf0) = (e.theta(), e.max_defect());
            let merit0 = e.objective + mu * theta0;
            let derivative = slope - mu * theta0;
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..30 {
                let trial = self.apply(&w, &dz, alpha);
                if let Some(et) = self.evaluate(&trial) {
                    let merit = et.objective + mu * et.theta();
                    let armijo = merit <= merit0 + 1e-4 * alpha * derivative.min(0.0);
                    let restoring = feasibility && et.max_defect() < theta_inf0;
                    let floor = theta_inf0 <= st.tol_defect && et.max_defect() <= st.tol_defect;
                    if armijo || restoring || floor {
                        accepted = Some((trial, et));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            let Some((trial, et)) = accepted else {
                if theta_inf0 <= st.tol_defect {
                    return Ok(Solved {
                        iterate: w,
                        iterations: iteration,
                        max_defect: theta_inf0,
                        objective: e.objective,
                        stationary,
                        multipliers: multipliers_last.clone().filter(|_| curved),
                    });
                }
                if !feasibility {
                    // the merit cannot decrease along the optimality step: restore feasibility
                    feasibility = true;
                    continue;
                }
                return Err(self.not_converged(iteration, &e, "the line search failed"));
            };
            if !(feasibility || st.free_time) {
                slow = slow || alpha < 1.0 || relative > 0.25 * relative_prev;
                relative_prev = relative;
                full_prev = alpha == 1.0;
                multipliers_last = Some(multipliers.clone());
                multipliers_prev = Some(multipliers);
            }
            let settled = st.loose.is_some_and(|tol| {
                !feasibility
                    && alpha == 1.0
                    && et.max_defect() <= LOOSE_DEFECT
                    && (et.objective - e.objective).abs() <= tol * et.objective.abs()
            });
            w = trial;
            e = et;
            if settled {
                return Ok(Solved {
                    iterate: w,
                    iterations: iteration,
                    max_defect: e.max_defect(),
                    objective: e.objective,
                    stationary: false,
                    multipliers: multipliers_last.filter(|_| curved),
                });
            }
            if !feasibility && alpha == 1.0 && relative <= st.tol_step {
                stationary = true;
                feasibility = true;
            }
            if stationary && e.max_defect() <= st.tol_defect {
                return Ok(Solved {
                    iterate: w,
                    iterations: iteration,
                    max_defect: e.max_defect(),
                    objective: e.objective,
                    stationary,
                    multipliers: multipliers_last.clone().filter(|_| curved),
                });
            }
        }
        if e.max_defect() <= st.tol_defect {
            return Ok(Solved {
                iterate: w,
                iterations: st.max_iterations,
                max_defect: e.max_defect(),
                objective: e.objective,
                stationary,
                multipliers: multipliers_last.clone().filter(|_| curved),
            });
        }
        Err(self.not_converged(st.max_iterations, &e, "the iteration budget is spent"))
    }
}
