//! The SQP iteration on the multiple-shooting problem (`docs/theory.md` (T8.4)–(T8.5)).
//!
//! Unknowns `w = (c, s_1, …, s_{S−1})`: the spline coefficients and the states at the inner
//! knots (`s_0 = 0`: the plant starts at rest; `s_S = 0`: it must end at rest). Constraints: the
//! segment defects `d_j = F_j(s_j, c) − s_{j+1} = 0`, `j = 0..S−1` (matching and, for the last
//! segment, the end at rest), and the cart conditions `L c = λ b`. Objective `f(c) = ∫ u² dt`.
//!
//! Each iteration solves the Gauss–Newton SQP subproblem (the Lagrangian's Hessian taken as the
//! objective's, `Q`, exact for the objective and blind to the constraints' curvature; a fixed
//! point is a KKT point of the NLP):
//!
//! ```text
//! min ½ Δcᵀ Q Δc + ∇fᵀ Δc   s.t.   d_j + A_j Δs_j + B_j Δc − Δs_{j+1} = 0,   L (c + Δc) = λ b
//! ```
//!
//! The KKT system of this subproblem is solved whole, states and multipliers included (a
//! dense LU of size `K + m(S−1) + 4 + mS`, each defect row scaled to unit size): eliminating
//! the states first (condensing) would multiply the segment Jacobians together and bring back
//! single shooting's `e^{ω_N tf}` conditioning on unstable plants. A backtracking line search on
//! the ℓ1 merit `f + μ Σ‖d_j‖₁` (μ above every multiplier) globalises it (T8.5); a trial whose
//! trajectory falls is rejected like one that raises the merit.

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};

use sta_core::Deadline;

use super::error::ShootingFailure;
use super::integrate::Stop;
use super::variational::Shooter;

/// Settings of one SQP solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SqpSettings {
    pub tol_defect: f64,
    pub tol_step: f64,
    pub max_iterations: usize,
    /// Defect below which slow least-energy steps give way to least-norm Newton steps.
    pub restore_defect: f64,
    /// Least-norm Newton steps from the start (feasibility first: the robust design, whose
    /// curved sensitivity conditions make the Gauss–Newton least-energy steps zigzag).
    pub least_norm: bool,
    /// The wall-time budget, checked before each iteration and each line-search trial.
    pub deadline: Deadline,
}

/// An iterate: spline coefficients and the knot states (`(S + 1)·m`, first and last zero).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Iterate {
    pub c: Vec<f64>,
    pub s: Vec<f64>,
}

/// A converged (or feasible) solve.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    pub iterate: Iterate,
    pub iterations: usize,
    pub max_defect: f64,
    /// Whether the optimality test passed too (otherwise only feasibility).
    pub optimal: bool,
    /// The last least-energy step, relative to the input's scale.
    pub optimality: f64,
    /// The defects `d_j`, `S·m`.
    pub defects: Vec<f64>,
}

fn stop_failure(stop: Stop) -> ShootingFailure {
    match stop {
        Stop::Predicate(time) => ShootingFailure::Fell { time },
        Stop::Failed(reason) => ShootingFailure::Integration(reason),
    }
}

/// The defects of `w` (`S·m`), or why they could not be evaluated.
pub(crate) fn defects(
    shooter: &Shooter<'_>,
    lambda: f64,
    w: &Iterate,
) -> Result<Vec<f64>, ShootingFailure> {
    let m = shooter.dynamics.dim();
    let segs = shooter.grid.segments;
    let mut d = vec![0.0; segs * m];
    let mut end = vec![0.0; m];
    for j in 0..segs {
        shooter
            .end(lambda, &w.c, j, &w.s[j * m..(j + 1) * m], &mut end, None)
            .map_err(stop_failure)?;
        for i in 0..m {
            d[j * m + i] = end[i] - w.s[(j + 1) * m + i];
        }
    }
    Ok(d)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn sum_abs(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

/// The SQP step: `Δc`, `Δs` (same layout as `s`) and the largest multiplier.
struct Step {
    dc: Vec<f64>,
    ds: Vec<f64>,
    multiplier: f64,
}

fn step(
    shooter: &Shooter<'_>,
    lambda: f64,
    w: &Iterate,
    d: &[f64],
    restore: bool,
) -> Result<Step, ShootingFailure> {
    let grid = shooter.grid;
    let m = shooter.dynamics.dim();
    let segs = grid.segments;
    let k = grid.coefficients();
    let mut a_blocks = vec![0.0; segs * m * m];
    let mut b_blocks = vec![0.0; segs * m * 4];
    let mut end = vec![0.0; m];
    for j in 0..segs {
        shooter
            .sensitivities(
                lambda,
                &w.c,
                j,
                &w.s[j * m..(j + 1) * m],
                &mut end,
                &mut a_blocks[j * m * m..(j + 1) * m * m],
                &mut b_blocks[j * m * 4..(j + 1) * m * 4],
            )
            .map_err(stop_failure)?;
    }
    // The KKT system in (Δc, Δs_1..Δs_{S−1}; ν, λ_0..λ_{S−1}), defect rows scaled to unit size.
    let rows_l = grid.rows.len();
    let nx = k + m * (segs - 1);
    let n = nx + rows_l + m * segs;
    let mut kkt = DMatrix::<f64>::zeros(n, n);
    let mut rhs = DVector::<f64>::zeros(n);
    let mut grad = vec![0.0; k];
    grid.gradient(lambda, &w.c, &mut grad);
    for a in 0..k {
        for b in a.saturating_sub(3)..(a + 4).min(k) {
            kkt[(a, b)] = grid.hessian(a, b);
        }
        rhs[a] = if restore { 0.0 } else { -grad[a] };
    }
    let put = |kkt: &mut DMatrix<f64>, row: usize, col: usize, v: f64| {
        kkt[(row, col)] = v;
        kkt[(col, row)] = v;
    };
    for (r, row) in grid.rows.iter().enumerate() {
        let mut lc = -lambda * grid.target[r];
        for a in 0..k {
            put(&mut kkt, nx + r, a, row[a]);
            lc += row[a] * w.c[a];
        }
        rhs[nx + r] = -lc;
    }
    let state = |j: usize| k + (j - 1) * m; // column of Δs_j, j = 1..S−1
    let mut scales = vec![1.0; segs * m];
    for j in 0..segs {
        let aj = &a_blocks[j * m * m..(j + 1) * m * m];
        let bj = &b_blocks[j * m * 4..(j + 1) * m * 4];
        for i in 0..m {
            let mut size = 1.0_f64;
            if j > 0 {
                size = size.max(max_abs(&aj[i * m..(i + 1) * m]));
            }
            size = size.max(max_abs(&bj[i * 4..(i + 1) * 4]));
            let sc = 1.0 / size;
            scales[j * m + i] = sc;
            let row = nx + rows_l + j * m + i;
            for b in 0..4 {
                put(&mut kkt, row, 2 * j + b, sc * bj[i * 4 + b]);
            }
            if j > 0 {
                for l in 0..m {
                    put(&mut kkt, row, state(j) + l, sc * aj[i * m + l]);
                }
            }
            if j + 1 < segs {
                put(&mut kkt, row, state(j + 1) + i, -sc);
            }
            rhs[row] = -sc * d[j * m + i];
        }
    }
    let sol = kkt.lu().solve(&rhs).ok_or(ShootingFailure::Singular)?;
    if sol.iter().any(|v| !v.is_finite()) {
        return Err(ShootingFailure::Singular);
    }
    let dc: Vec<f64> = sol.as_slice()[..k].to_vec();
    let mut ds = vec![0.0; (segs + 1) * m];
    ds[m..segs * m].copy_from_slice(&sol.as_slice()[k..nx]);
    let multiplier = (0..segs * m)
        .map(|r| (sol[nx + rows_l + r] * scales[r]).abs())
        .fold(0.0, f64::max);
    Ok(Step { dc, ds, multiplier })
}

/// Least-norm Newton steps taken after convergence while each divides the largest defect by
/// ten or more (at most this many).
const POLISH_STEPS: usize = 3;

/// Drives the defects of a converged iterate to their floor (the residual integrations'
/// accuracy) with full least-norm Newton steps, kept only while they shrink.
///
/// The defects meet `tol_defect` already, but a defect `d_j` left at a matching knot reaches
/// the end of the exact motion from rest multiplied by `Φ(t_f, t_{j+1})`, about
/// `e^{ω_N (t_f − t_{j+1})}` on an inverted chain (1e5 for the inverted double pendulum of
/// `l = (1, 1)` m in 2 s): a converged 1e-12 there is a 1e-9 end state, one or two more
/// quadratically convergent steps bring it to the round-off of the integrations.
fn polish(
    shooter: &Shooter<'_>,
    lambda: f64,
    mut w: Iterate,
    mut d: Vec<f64>,
) -> (Iterate, Vec<f64>, usize) {
    let mut extra = 0;
    for _ in 0..POLISH_STEPS {
        let before = max_abs(&d);
        if before == 0.0 {
            break;
        }
        let Ok(st) = step(shooter, lambda, &w, &d, true) else {
            break;
        };
        let trial = Iterate {
            c: w.c.iter().zip(&st.dc).map(|(c, x)| c + x).collect(),
            s: w.s.iter().zip(&st.ds).map(|(s, x)| s + x).collect(),
        };
        let Ok(dt) = defects(shooter, lambda, &trial) else {
            break;
        };
        let after = max_abs(&dt);
        if after >= before {
            break;
        }
        w = trial;
        d = dt;
        extra += 1;
        if after > 0.1 * before {
            break;
        }
    }
    (w, d, extra)
}

/// Solves the shooting NLP from `init` at continuation parameter `lambda`.
pub(crate) fn solve(
    shooter: &Shooter<'_>,
    lambda: f64,
    init: Iterate,
    settings: &SqpSettings,
) -> Result<Outcome, ShootingFailure> {
    let grid = shooter.grid;
    let u_scale = (grid.energy_lin / grid.tf).sqrt() * lambda.abs();
    let mut w = init;
    let mut d = defects(shooter, lambda, &w)?;
    let mut mu = 1.0_f64;
    let mut grad = vec![0.0; grid.coefficients()];
    // the last least-energy (SQP) step, relative to the input's scale
    let mut optimality = f64::INFINITY;
    let mut restore = settings.least_norm;
    let out_of_time = |iterations: usize, d: &[f64]| ShootingFailure::TimeBudget {
        seconds: settings.deadline.seconds().unwrap_or(0.0),
        iterations,
        max_defect: max_abs(d),
    };
    for iteration in 1..=settings.max_iterations {
        if settings.deadline.expired() {
            return Err(out_of_time(iteration - 1, &d));
        }
        let st = step(shooter, lambda, &w, &d, restore)?;
        mu = mu.max(2.0 * st.multiplier);
        grid.gradient(lambda, &w.c, &mut grad);
        let slope: f64 = grad.iter().zip(&st.dc).map(|(g, x)| g * x).sum();
        let (f0, theta0, theta_inf0) = (grid.objective(lambda, &w.c), sum_abs(&d), max_abs(&d));
        let merit0 = f0 + mu * theta0;
        let derivative = slope - mu * theta0;
        let mut alpha = 1.0;
        let mut accepted = None;
        let mut last_fall = None;
        for _ in 0..40 {
            if settings.deadline.expired() {
                return Err(out_of_time(iteration, &d));
            }
            let trial = Iterate {
                c: w.c.iter().zip(&st.dc).map(|(c, x)| c + alpha * x).collect(),
                s: w.s.iter().zip(&st.ds).map(|(s, x)| s + alpha * x).collect(),
            };
            match defects(shooter, lambda, &trial) {
                Ok(dt) => {
                    let f = grid.objective(lambda, &trial.c);
                    let theta = sum_abs(&dt);
                    let armijo = f + mu * theta <= merit0 + 1e-4 * alpha * derivative.min(0.0);
                    // strong progress on feasibility is taken even where the merit rises a
                    // little (second-order effects of curved constraints)
                    let feasible =
                        max_abs(&dt) <= 0.5 * theta_inf0 && f <= f0 + 0.1 * f0.abs().max(1e-12);
                    // at the round-off floor of the defects the merit cannot decrease any more
                    let floor =
                        theta_inf0 <= settings.tol_defect && max_abs(&dt) <= settings.tol_defect;
                    if armijo || feasible || floor {
                        accepted = Some((trial, dt));
                        break;
                    }
                }
                Err(ShootingFailure::Fell { time }) => last_fall = Some(time),
                Err(_) => {}
            }
            alpha *= 0.5;
        }
        let Some((trial, dt)) = accepted else {
            if theta_inf0 <= settings.tol_defect {
                return Ok(Outcome {
                    iterate: w,
                    iterations: iteration,
                    max_defect: theta_inf0,
                    optimal: false,
                    optimality,
                    defects: d,
                });
            }
            return Err(match last_fall {
                Some(time) => ShootingFailure::Fell { time },
                None => ShootingFailure::LineSearch {
                    max_defect: theta_inf0,
                },
            });
        };
        let step_size = alpha * max_abs(&st.dc);
        let scale = u_scale.max(max_abs(&w.c)).max(f64::MIN_POSITIVE);
        if !restore {
            let relative = step_size / scale;
            // GN-SQP converges linearly where the constraints are curved: once the motion
            // is nearly at rest and the least-energy steps shrink slowly, finish with
            // least-norm Newton steps (quadratic convergence to the nearby feasible point).
            if alpha == 1.0
                && max_abs(&dt) <= settings.restore_defect
                && relative > 0.1 * optimality
                && relative > settings.tol_step
            {
                restore = true;
            }
            optimality = relative;
        }
        w = trial;
        d = dt;
        let max_defect = max_abs(&d);
        if max_defect <= settings.tol_defect && (restore || optimality <= settings.tol_step) {
            let (w, d, extra) = polish(shooter, lambda, w, d);
            return Ok(Outcome {
                iterate: w,
                iterations: iteration + extra,
                max_defect: max_abs(&d),
                optimal: optimality <= settings.tol_step,
                optimality,
                defects: d,
            });
        }
    }
    let max_defect = max_abs(&d);
    if max_defect <= settings.tol_defect {
        return Ok(Outcome {
            iterate: w,
            iterations: settings.max_iterations,
            max_defect,
            optimal: false,
            optimality,
            defects: d,
        });
    }
    Err(ShootingFailure::NotConverging {
        iterations: settings.max_iterations,
        max_defect,
    })
}
