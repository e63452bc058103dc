//! The cutting-plane solve of one problem (`docs/theory.md` (T4.5)–(T4.6)).
//!
//! A problem has two inequalities per grid point and bounded quantity (about 1000 rows for
//! the least-peak LP on the default grid). It is solved from a working set: every
//! [`COARSE_STRIDE`]-th grid point first, then the rows the solution breaks join, until it
//! breaks none. Each reduced problem is a relaxation of the full one, so a solution that meets
//! every row is the full problem's optimum (to solver tolerance); Clarabel sees about 150 rows
//! instead of 1000.

use clarabel::solver::SolverStatus;

use crate::error::OptimError;
use crate::limits::Limits;
use crate::problem::{Goal, Problem, Refinement, Rows};
use crate::solver::{Outcome, Solved};

/// The cutting-plane start: every `COARSE_STRIDE`-th constraint-grid point, and the last.
pub(crate) const COARSE_STRIDE: usize = 8;
/// Cutting-plane rounds after which the full problem is solved instead.
const COARSE_ROUNDS: usize = 40;
/// A limit row whose norm is below this fraction of its family's largest is left out of the
/// cutting-plane start.
const SMALL_ROW: f64 = 0.1;

impl Problem<'_> {
    /// Solves one problem: `goal` (`None`: feasibility only) under `limits`.
    ///
    /// With `coarse_start` (the default) this is a cutting-plane method: the problem is first
    /// solved on a subset of its rows — every [`COARSE_STRIDE`]-th constraint-grid point, the
    /// last, every extra point, and the working set the previous exchange round ended with —
    /// then the rows the solution breaks (beyond the solver tolerance; the worst of each run
    /// of neighbouring grid points, and every broken extra point) join, and it is solved
    /// again, until no row of the constraint grid is broken. Each reduced problem is a
    /// relaxation of the full one (the same objective under a subset of its constraints), so
    /// its optimum is never worse; a solution of it that meets every row is feasible for the
    /// full problem and hence optimal for it too: the method returns the full problem's
    /// optimum, to solver tolerance. A reduced problem that is infeasible proves the full
    /// one infeasible.
    pub(crate) fn solve(
        &self,
        limits: &Limits,
        goal: Option<Goal>,
        extra: &Refinement,
    ) -> Result<Outcome, OptimError> {
        let objective = self.objective(goal);
        let nv = objective.nv;
        let (rows, a_ref) = self.inequalities(limits, objective.peak, extra);
        let m = rows.len();
        if m == 0 && self.cones.is_empty() {
            // nothing to bound (feasibility of no limits): trivially feasible
            return Ok(Outcome::Solved(Solved {
                y: vec![0.0; nv],
                almost: false,
                status: SolverStatus::Solved,
                iterations: 0,
                peak: None,
                rows: 0,
                variables: nv,
                lp_solves: 0,
            }));
        }
        let mut active = vec![!self.settings.coarse_start; m];
        for &(first, grid, extras) in &rows.families {
            // a limit row far smaller than its family's largest (a position or velocity
            // near the fixed ends) can hardly be active, and as a near-zero row with a wide
            // slack it doubles Clarabel's iterations (the track-limit case took 25 instead
            // of 13): it starts outside and joins only if broken
            let norm = |j: usize| rows.row(first + j).iter().map(|v| v * v).sum::<f64>();
            let big = (0..grid).map(norm).fold(0.0f64, f64::max);
            for j in (0..grid).step_by(COARSE_STRIDE).chain([grid - 1]) {
                if rows.with_s[first + j] || norm(j) >= SMALL_ROW * SMALL_ROW * big {
                    active[first + j] = true;
                }
            }
            active[first + grid..first + grid + extras].fill(true);
        }
        if goal.is_some() {
            for &(f, j) in self.warm.borrow().iter() {
                if let Some(&(first, grid, extras)) = rows.families.get(f) {
                    if j < grid + extras {
                        active[first + j] = true;
                    }
                }
            }
        }
        let tol = self.settings.tolerance;
        let mut lp_solves = 0;
        let mut round = 0;
        loop {
            round += 1;
            if round > COARSE_ROUNDS {
                active.fill(true);
            }
            let subset: Vec<usize> = (0..m).filter(|&i| active[i]).collect();
            let (outcome, solves) = self.solve_rows(&rows, &subset, &objective, a_ref)?;
            lp_solves += solves;
            let mut out = match outcome {
                Outcome::Solved(s) => s,
                // a relaxation of the full problem is infeasible: so is the full problem
                Outcome::Infeasible => return Ok(Outcome::Infeasible),
            };
            let broken = if subset.len() == m {
                Vec::new()
            } else {
                broken_rows(&rows, &active, &out.y, tol)
            };
            if broken.is_empty() {
                if goal.is_some() {
                    let mut warm = self.warm.borrow_mut();
                    warm.clear();
                    for (f, &(first, grid, extras)) in rows.families.iter().enumerate() {
                        for j in 0..grid + extras {
                            if active[first + j] {
                                warm.push((f, j));
                            }
                        }
                    }
                }
                out.lp_solves = lp_solves;
                return Ok(Outcome::Solved(out));
            }
            for i in broken {
                active[i] = true;
            }
        }
    }
}

/// The rows outside the working set `active` that `y` breaks by more than `tol` (relative to
/// the row's right-hand side): every broken extra point, and of each run of neighbouring
/// broken grid points the worst (the local maxima of the excess) with its two neighbours.
fn broken_rows(rows: &Rows, active: &[bool], y: &[f64], tol: f64) -> Vec<usize> {
    let mut out = Vec::new();
    for &(first, grid, extras) in &rows.families {
        let excess = |j: usize| {
            let i = first + j;
            let e = rows.excess(i, y);
            if !active[i] && e > tol * (1.0 + rows.h[i].abs()) {
                e
            } else {
                f64::NEG_INFINITY
            }
        };
        let mut prev = f64::NEG_INFINITY;
        let mut here = if grid > 0 {
            excess(0)
        } else {
            f64::NEG_INFINITY
        };
        for j in 0..grid {
            let next = if j + 1 < grid {
                excess(j + 1)
            } else {
                f64::NEG_INFINITY
            };
            if here > f64::NEG_INFINITY && here >= prev && here >= next {
                // with its neighbours: the peak between grid points is pinned in one round
                out.push(first + j);
                if j > 0 && !active[first + j - 1] {
                    out.push(first + j - 1);
                }
                if j + 1 < grid && !active[first + j + 1] {
                    out.push(first + j + 1);
                }
            }
            (prev, here) = (here, next);
        }
        for j in grid..grid + extras {
            if excess(j) > f64::NEG_INFINITY {
                out.push(first + j);
            }
        }
    }
    out
}
