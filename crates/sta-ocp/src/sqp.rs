//! The SQP on one input grid (`docs/theory.md` (T12.24)–(T12.28)).
//!
//! Unknowns `z = (c, s_1, …, s_{M−1}, [T])`: the input's Hermite coefficients, the plant's
//! state at the inner knots (`s_0` and `s_M` are the boundary's) and, for least time, the
//! duration. Constraints: the defects `F_j(s_j, c, T) − s_{j+1} = 0`, the cart's start and end
//! (velocity, position, and the accelerations when they are fixed), and every limit. Each
//! iteration solves a QP with Clarabel: the objective's own Hessian (exact for `∫u² dt`; a
//! proximal term for least time, which vanishes at the solution), the constraints linearised,
//! every limit an inequality row. A backtracking line search on the ℓ1 merit
//! `f + μ (Σ|defects| + |cart residuals|)` (μ above every equality multiplier) globalises it;
//! near the solution, feasibility steps (the same QP without the objective, scaled to the
//! defects so that Clarabel's relative tolerance does not floor them) drive the defects to
//! the integrations' round-off.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use sta_core::Deadline;

use crate::error::OcpError;
use crate::force::knot_force;
use crate::input::Grid;
use crate::segment::{Sensitivity, Shooter, INNER};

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
}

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

/// The force at one knot, linearised in the unknowns `z`.
struct ForceRow {
    value: f64,
    /// `∂F_k/∂z` as `(column, value)`, one entry per column.
    row: Vec<(usize, f64)>,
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

/// Why a QP gave no step.
enum QpFailure {
    Infeasible,
    Failed(String),
}

/// The weight of force sample `k` on `mm` intervals of width `h` by Simpson's 3/8 rule
/// (T12.33): the knots `0..=mm` first, then each interval's [`INNER`] points in turn.
fn simpson(k: usize, mm: usize, h: f64) -> f64 {
    if k > mm {
        3.0 * h / 8.0
    } else if k == 0 || k == mm {
        h / 8.0
    } else {
        2.0 * h / 8.0
    }
}

/// `∫_0^a H(s) ds` for the Hermite basis: the input's integral to local `a` of an interval.
fn partial_int1(a: f64) -> [f64; 4] {
    let (a2, a3, a4) = (a * a, a * a * a, a * a * a * a);
    [
        a4 / 2.0 - a3 + a,
        a4 / 4.0 - 2.0 * a3 / 3.0 + a2 / 2.0,
        -a4 / 2.0 + a3,
        a4 / 4.0 - a3 / 3.0,
    ]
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
    /// `p / INNER.len()`).
    fn inner_row(&self, p: usize) -> Vec<f64> {
        let j = p / INNER.len();
        let mut row = self.first[j].clone();
        let (h, part) = (self.grid().h(), partial_int1(INNER[p % INNER.len()]));
        for b in 0..4 {
            row[2 * j + b] += h * part[b];
        }
        row
    }

    /// `r·c` for the row `r` of [`Sqp::inner_row`], without building the dense row: the
    /// objective is evaluated at every line-search trial, and the rows are `O(M)` long.
    fn inner_dot(&self, p: usize, c: &[f64]) -> f64 {
        let j = p / INNER.len();
        let (h, part) = (self.grid().h(), partial_int1(INNER[p % INNER.len()]));
        dot(&self.first[j], c) + h * dot(&part, &c[2 * j..2 * j + 4])
    }

    /// `f`: `∫u² dt = T ∫u² dτ`, `T` for least time, or `∫F² dt` by Simpson's 3/8 rule on the
    /// knots and inner points (T12.33); `None` when a force cannot be evaluated.
    fn objective(&self, w: &Iterate, mids: &[f64]) -> Option<f64> {
        if self.settings.free_time {
            return Some(w.t);
        }
        let energy = w.t * self.grid().energy(&w.c);
        let Some(eps) = self.settings.force_energy else {
            return Some(energy);
        };
        let (m, mm, h) = (self.m(), self.grid().intervals, self.grid().h());
        let mut sum = 0.0;
        let q = INNER.len();
        for k in 0..=(q + 1) * mm {
            let (x, u, integral) = if k <= mm {
                (
                    &w.s[k * m..(k + 1) * m],
                    w.c[2 * k],
                    dot(&self.first[k], &w.c),
                )
            } else {
                let p = k - mm - 1;
                let x = &mids[p * m..(p + 1) * m];
                let u = self.grid().input(&w.c, p / q, INNER[p % q]);
                (x, u, self.inner_dot(p, &w.c))
            };
            let v = self.cart.v_start + w.t * integral;
            let f = crate::force::force(self.shooter.model.plant, x, u, v)?;
            sum += simpson(k, mm, h) * f * f;
        }
        Some(w.t * sum + eps * energy)
    }

    /// The forces at the knots and then at the inner points (whose states are `mids`, with
    /// their sensitivities `sens`) linearised in `z`.
    fn force_rows(&self, w: &Iterate, mids: &[f64], sens: &[Sensitivity]) -> Option<Vec<ForceRow>> {
        let (m, g) = (self.m(), self.grid());
        let (mm, k) = (g.intervals, g.coefficients());
        let col_t = k + m * (mm - 1);
        let col_s = |knot: usize, i: usize| k + (knot - 1) * m + i;
        let q = INNER.len();
        (0..=(q + 1) * mm)
            .map(|kn| {
                let mut row = std::collections::BTreeMap::new();
                let (f, ik) = if kn <= mm {
                    let ik = self.first[kn].clone();
                    let v = self.cart.v_start + w.t * dot(&ik, &w.c);
                    let x = &w.s[kn * m..(kn + 1) * m];
                    let f = knot_force(self.shooter.model.plant, x, w.c[2 * kn], v)?;
                    if kn > 0 && kn < mm {
                        for i in 0..m {
                            *row.entry(col_s(kn, i)).or_insert(0.0) += f.state[i];
                        }
                    }
                    *row.entry(2 * kn).or_insert(0.0) += f.input;
                    (f, ik)
                } else {
                    // the inner point's state through the partial interval's sensitivities
                    let p = kn - mm - 1;
                    let (j, at) = (p / q, INNER[p % q]);
                    let ik = self.inner_row(p);
                    let v = self.cart.v_start + w.t * dot(&ik, &w.c);
                    let x = &mids[p * m..(p + 1) * m];
                    let u = g.input(&w.c, j, at);
                    let f = knot_force(self.shooter.model.plant, x, u, v)?;
                    let sj = &sens[p];
                    for l in 0..m {
                        let d: f64 = (0..m).map(|i| f.state[i] * sj.a[i * m + l]).sum();
                        if j > 0 {
                            *row.entry(col_s(j, l)).or_insert(0.0) += d;
                        }
                    }
                    let hb = crate::input::hermite(at);
                    for b in 0..4 {
                        let d: f64 = (0..m).map(|i| f.state[i] * sj.b[i * 4 + b]).sum();
                        *row.entry(2 * j + b).or_insert(0.0) += d + f.input * hb[b];
                    }
                    if self.settings.free_time {
                        let d: f64 = (0..m).map(|i| f.state[i] * sj.t[i]).sum();
                        *row.entry(col_t).or_insert(0.0) += d;
                    }
                    (f, ik)
                };
                let ik = &ik;
                if f.velocity != 0.0 {
                    for (a, &r) in ik.iter().enumerate().filter(|(_, r)| **r != 0.0) {
                        *row.entry(a).or_insert(0.0) += f.velocity * w.t * r;
                    }
                    if self.settings.free_time {
                        *row.entry(col_t).or_insert(0.0) += f.velocity * dot(ik, &w.c);
                    }
                }
                Some(ForceRow {
                    value: f.value,
                    row: row.into_iter().filter(|(_, v)| *v != 0.0).collect(),
                })
            })
            .collect()
    }

    /// The gradient of `∫F² dt + ε ∫u² dt` in `z` (length `nv`) for a fixed duration.
    fn force_gradient(&self, w: &Iterate, forces: &[ForceRow], eps: f64, nv: usize) -> Vec<f64> {
        let (mm, h) = (self.grid().intervals, self.grid().h());
        let mut grad = vec![0.0; nv];
        for (kn, f) in forces.iter().enumerate() {
            let weight = 2.0 * w.t * simpson(kn, mm, h) * f.value;
            for &(c, v) in &f.row {
                grad[c] += weight * v;
            }
        }
        for &(r, c, v) in &self.gram {
            grad[r] += 2.0 * eps * w.t * v * w.c[c];
            if r != c {
                grad[c] += 2.0 * eps * w.t * v * w.c[r];
            }
        }
        grad
    }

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

    /// The QP step. `feasibility`: no objective, everything scaled by `scale`.
    fn step(
        &self,
        w: &Iterate,
        e: &Eval,
        sens: &[Sensitivity],
        forces: Option<&[ForceRow]>,
        feasibility: bool,
        cart_only: bool,
    ) -> Result<(Vec<f64>, f64), QpFailure> {
        let (m, g) = (self.m(), self.grid());
        let mm = g.intervals;
        let k = g.coefficients();
        let free = self.settings.free_time;
        let n_s = m * (mm - 1);
        let col_t = k + n_s;
        let nv = k + n_s + usize::from(free);
        let col_s = |knot: usize, i: usize| k + (knot - 1) * m + i;
        let scale = if feasibility {
            e.max_defect().max(1e-300)
        } else {
            1.0
        };
        let t = w.t;
        // objective
        let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        let mut q = vec![0.0; nv];
        let a_ref = self
            .cart
            .a_max
            .unwrap_or_else(|| (g.energy(&w.c)).sqrt().max(1e-3));
        let force_energy = self.settings.force_energy.filter(|_| !free);
        let weight = if free {
            0.01 / (a_ref * a_ref)
        } else {
            force_energy.unwrap_or(1.0)
        };
        for &(r, c, v) in &self.gram {
            pr.push(r);
            pc.push(c);
            pv.push(2.0 * t * weight * v);
        }
        if let (Some(eps), Some(forces)) = (force_energy, forces) {
            // Gauss–Newton: 2T Σ ω_k J_kᵀ J_k, the upper triangle
            let (mm, h) = (g.intervals, g.h());
            let mut hess = std::collections::BTreeMap::new();
            for (kn, f) in forces.iter().enumerate() {
                let wk = 2.0 * t * simpson(kn, mm, h);
                for &(a, va) in &f.row {
                    for &(b, vb) in &f.row {
                        if a <= b {
                            *hess.entry((a, b)).or_insert(0.0) += wk * va * vb;
                        }
                    }
                }
            }
            for ((r, c), v) in hess {
                pr.push(r);
                pc.push(c);
                pv.push(v);
            }
            if !feasibility {
                q = self.force_gradient(w, forces, eps, nv);
            }
        } else if free {
            pr.push(col_t);
            pc.push(col_t);
            pv.push(1.0 / t);
            if !feasibility {
                q[col_t] = 1.0;
            }
        } else if !feasibility && force_energy.is_none() {
            for &(r, c, v) in &self.gram {
                q[r] += 2.0 * t * v * w.c[c];
                if r != c {
                    q[c] += 2.0 * t * v * w.c[r];
                }
            }
        }
        // a tiny ridge on the states keeps the KKT matrix regular where the input fixes them
        for i in 0..n_s {
            pr.push(k + i);
            pc.push(k + i);
            pv.push(1e-12);
        }
        let p = CscMatrix::new_from_triplets(nv, nv, pr, pc, pv);
        let (mut ar, mut ac, mut av, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut row = 0;
        let mut put = |r: usize, c: usize, v: f64| {
            if v != 0.0 {
                ar.push(r);
                ac.push(c);
                av.push(v);
            }
        };
        // equalities: defects
        if !cart_only {
            for j in 0..mm {
                let sj = &sens[j];
                for i in 0..m {
                    if j > 0 {
                        for l in 0..m {
                            put(row, col_s(j, l), sj.a[i * m + l]);
                        }
                    }
                    for bb in 0..4 {
                        put(row, 2 * j + bb, sj.b[i * 4 + bb]);
                    }
                    if free {
                        put(row, col_t, sj.t[i]);
                    }
                    if j + 1 < mm {
                        put(row, col_s(j + 1, i), -1.0);
                    }
                    b.push(-e.defects[j * m + i] / scale);
                    row += 1;
                }
            }
        }
        // the cart's end velocity and position
        let (i_end, j_end) = (&self.first[mm], &self.second[mm]);
        for a in 0..k {
            put(row, a, t * i_end[a]);
            put(row + 1, a, t * t * j_end[a]);
        }
        if free {
            put(row, col_t, dot(i_end, &w.c));
            put(
                row + 1,
                col_t,
                self.cart.v_start + 2.0 * t * dot(j_end, &w.c),
            );
        }
        b.push(-e.cart[0] / scale);
        b.push(-e.cart[1] / scale);
        row += 2;
        if self.cart.a_start.is_some() {
            put(row, 0, 1.0);
            b.push(-e.cart[2] / scale);
            row += 1;
        }
        if self.cart.a_end.is_some() {
            put(row, 2 * mm, 1.0);
            b.push(-e.cart[3] / scale);
            row += 1;
        }
        let equalities = row;
        // inequalities A Δz ≤ b
        let cs = self.cart;
        let mut ineq = |coeffs: &[(usize, f64)], value: f64, bound: f64| {
            // value + coeffs·Δz ≤ bound
            for &(c, v) in coeffs {
                put(row, c, v);
            }
            b.push((bound - value) / scale);
            row += 1;
        };
        if let Some(a_max) = cs.a_max {
            for kn in 0..=mm {
                for sign in [1.0, -1.0] {
                    ineq(&[(2 * kn, sign)], sign * w.c[2 * kn], a_max);
                }
            }
            // inside each interval through the cubic's Bernstein control points
            // (v_j + w_j/3, v_{j+1} − w_{j+1}/3): the cubic lies in their hull, so the bound
            // holds everywhere, and exactly where the input rests on it
            for j in 0..mm {
                let rows = [
                    (
                        [(2 * j, 1.0), (2 * j + 1, 1.0 / 3.0)],
                        w.c[2 * j] + w.c[2 * j + 1] / 3.0,
                    ),
                    (
                        [(2 * j + 2, 1.0), (2 * j + 3, -1.0 / 3.0)],
                        w.c[2 * j + 2] - w.c[2 * j + 3] / 3.0,
                    ),
                ];
                for (cc, value) in rows {
                    for sign in [1.0, -1.0] {
                        let cc: Vec<_> = cc.iter().map(|&(col, v)| (col, sign * v)).collect();
                        ineq(&cc, sign * value, a_max);
                    }
                }
            }
        }
        if let Some(j_max) = cs.j_max {
            // jerk at knot k: w_k / (h T); |w_k| ≤ j_max h T is linear in (w, T)
            let h = g.h();
            for kn in 0..=mm {
                for sign in [1.0, -1.0] {
                    let mut cc = vec![(2 * kn + 1, sign)];
                    if free {
                        cc.push((col_t, -j_max * h));
                    }
                    ineq(&cc, sign * w.c[2 * kn + 1] - j_max * h * t, 0.0);
                }
            }
            // inside: h du/dτ is a quadratic whose middle Bernstein control point is
            // 3 (v1 − v0) − w0 − w1 (the ends' are the knots' w): the hull bounds it
            for j in 0..mm {
                let coeffs = [-3.0, -1.0, 3.0, -1.0];
                let val: f64 = (0..4).map(|bb| coeffs[bb] * w.c[2 * j + bb]).sum();
                for sign in [1.0, -1.0] {
                    let mut cc: Vec<_> = (0..4).map(|bb| (2 * j + bb, sign * coeffs[bb])).collect();
                    if free {
                        cc.push((col_t, -j_max * h));
                    }
                    ineq(&cc, sign * val - j_max * h * t, 0.0);
                }
            }
        }
        if let Some(v_max) = cs.v_max {
            for kn in 1..mm {
                let ik = &self.first[kn];
                let v = cs.v_start + t * dot(ik, &w.c);
                for sign in [1.0, -1.0] {
                    let mut cc: Vec<_> = (0..k)
                        .filter(|&a| ik[a] != 0.0)
                        .map(|a| (a, sign * t * ik[a]))
                        .collect();
                    if free {
                        cc.push((col_t, sign * dot(ik, &w.c)));
                    }
                    ineq(&cc, sign * v, v_max);
                }
            }
        }
        if cs.x_min.is_some() || cs.x_max.is_some() {
            for kn in 1..mm {
                let jk = &self.second[kn];
                let tau = g.knot(kn);
                let x = cs.x_start + cs.v_start * t * tau + t * t * dot(jk, &w.c);
                let dt = cs.v_start * tau + 2.0 * t * dot(jk, &w.c);
                for (sign, bound) in [(1.0, cs.x_max), (-1.0, cs.x_min.map(|v| -v))] {
                    let Some(bound) = bound else { continue };
                    let mut cc: Vec<_> = (0..k)
                        .filter(|&a| jk[a] != 0.0)
                        .map(|a| (a, sign * t * t * jk[a]))
                        .collect();
                    if free {
                        cc.push((col_t, sign * dt));
                    }
                    ineq(&cc, sign * x, bound);
                }
            }
        }
        if let (Some(f_max), Some(forces), false) = (cs.f_max, forces, cart_only) {
            // (T12.34): the linearised force within ±f_max at every knot
            for f in forces {
                for sign in [1.0, -1.0] {
                    let cc: Vec<_> = f.row.iter().map(|&(c, v)| (c, sign * v)).collect();
                    ineq(&cc, sign * f.value, f_max);
                }
            }
        }
        if let (Some(th), false) = (cs.theta_max, cart_only) {
            let n = m / 2;
            for kn in 1..mm {
                for i in 0..n {
                    for sign in [1.0, -1.0] {
                        ineq(&[(col_s(kn, i), sign)], sign * w.s[kn * m + i], th);
                    }
                }
            }
        }
        if free {
            // a trust region on T, and T above its floor
            ineq(&[(col_t, 1.0)], 0.0, 0.25 * t);
            ineq(
                &[(col_t, -1.0)],
                0.0,
                (0.25 * t).min(t - self.settings.t_min),
            );
        }
        let rows = row;
        let a = CscMatrix::new_from_triplets(rows, nv, ar, ac, av);
        let mut cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(equalities)];
        if rows > equalities {
            cones.push(NonnegativeConeT(rows - equalities));
        }
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_feas(1e-10)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .build()
            .map_err(|e| QpFailure::Failed(e.to_string()))?;
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
            .map_err(|e| QpFailure::Failed(format!("{e}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                if sol.x.iter().any(|v| !v.is_finite()) {
                    return Err(QpFailure::Failed("a non-finite step".into()));
                }
                let multiplier = sol.z[..equalities]
                    .iter()
                    .fold(0.0, |acc: f64, v| acc.max(v.abs()));
                Ok((sol.x.iter().map(|v| v * scale).collect(), multiplier))
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Err(QpFailure::Infeasible)
            }
            s => Err(QpFailure::Failed(format!("the QP stopped with {s:?}"))),
        }
    }

    /// Every interval's sensitivities and, when the force is needed, those of its inner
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

    /// Solves the grid's problem from `init`.
    pub fn solve(&self, init: Iterate) -> Result<Solved, OcpError> {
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
            let (dz, multiplier) =
                match self.step(&w, &e, &sens, forces.as_deref(), feasibility, false) {
                    Ok(s) => s,
                    Err(QpFailure::Infeasible) => {
                        // the cart's own rows are exact (linear in the input for a given T): if they
                        // alone have no solution, no motion of this duration meets the limits
                        return Err(match self.step(&w, &e, &sens, None, true, true) {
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
                    });
                }
                if !feasibility {
                    // the merit cannot decrease along the optimality step: restore feasibility
                    feasibility = true;
                    continue;
                }
                return Err(self.not_converged(iteration, &e, "the line search failed"));
            };
            w = trial;
            e = et;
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
            });
        }
        Err(self.not_converged(st.max_iterations, &e, "the iteration budget is spent"))
    }
}
