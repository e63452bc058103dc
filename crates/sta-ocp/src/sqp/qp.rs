//! The SQP's subproblem (`docs/theory.md` (T12.26)–(T12.27)): the QP of one iteration, the
//! objective's Hessian and gradient, the defects and the cart's end conditions linearised as
//! equalities, every limit an inequality row (the acceleration and jerk through the cubic's
//! Bernstein control points, the force (T12.34)), solved by Clarabel.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};

use crate::segment::Sensitivity;

use super::curvature::{Curvature, Multipliers};
use super::newton::{newton, Qp};
use super::objective::{simpson, ForceRow};
use super::{dot, Eval, Iterate, Sqp};

/// A QP's answer.
pub(super) struct QpStep {
    /// The step in the unknowns.
    pub dz: Vec<f64>,
    /// The largest equality multiplier (the ℓ1 merit's weight must exceed it).
    pub max_multiplier: f64,
    /// The multipliers that weight the constraints' curvature.
    pub multipliers: Multipliers,
}

/// Why a QP gave no step.
pub(super) enum QpFailure {
    Infeasible,
    Failed(String),
}

impl Sqp<'_> {
    /// The QP step, with `curvature` beside the objective's Hessian. `feasibility`: no
    /// objective, everything scaled by `scale`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn step(
        &self,
        w: &Iterate,
        e: &Eval,
        sens: &[Sensitivity],
        forces: Option<&[ForceRow]>,
        curvature: &Curvature,
        feasibility: bool,
        cart_only: bool,
    ) -> Result<QpStep, QpFailure> {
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
        // the Newton step's QP: the full curvature, no ρ ([`newton`])
        let exact = if feasibility || cart_only || free || !curvature.newton {
            None
        } else {
            curvature.triplets(true).map(|curv| {
                let (mut r, mut c, mut v) = (pr.clone(), pc.clone(), pv.clone());
                for (a, b, x) in curv {
                    r.push(a);
                    c.push(b);
                    v.push(x);
                }
                (r, c, v, q.clone())
            })
        };
        if !(feasibility || cart_only || free) {
            if let Some((extra, shift)) =
                curvature.convexified((&pr, &pc, &pv), sens, &e.defects, nv)
            {
                for (r, c, v) in extra {
                    pr.push(r);
                    pc.push(c);
                    pv.push(v);
                }
                q.iter_mut().zip(shift).for_each(|(a, b)| *a += b);
            }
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
        // last, so that their multipliers are the last rows'
        let mut force_rows = None;
        if let (Some(f_max), Some(forces), false) = (cs.f_max, forces, cart_only) {
            // (T12.34): the linearised force within ±f_max at every knot
            force_rows = Some(forces.len());
            for f in forces {
                for sign in [1.0, -1.0] {
                    let cc: Vec<_> = f.row.iter().map(|&(c, v)| (c, sign * v)).collect();
                    ineq(&cc, sign * f.value, f_max);
                }
            }
        }
        let rows = row;
        let n_defects = if cart_only { 0 } else { mm * m };
        if let Some((r, c, v, q0)) = &exact {
            let qp = Qp {
                nv,
                p: (r, c, v),
                q: q0,
                a: (&ar, &ac, &av),
                b: &b,
                equalities,
            };
            if let Some((dz, y)) = newton(&qp) {
                return Ok(QpStep {
                    dz,
                    max_multiplier: y.iter().fold(0.0, |acc: f64, v| acc.max(v.abs())),
                    multipliers: Multipliers {
                        defects: y[..n_defects].to_vec(),
                        force: Vec::new(),
                    },
                });
            }
        }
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
                let max_multiplier = sol.z[..equalities]
                    .iter()
                    .fold(0.0, |acc: f64, v| acc.max(v.abs()));
                let force = match force_rows {
                    Some(n) => {
                        let first = rows - 2 * n;
                        (0..n)
                            .map(|p| sol.z[first + 2 * p] - sol.z[first + 2 * p + 1])
                            .collect()
                    }
                    None => Vec::new(),
                };
                Ok(QpStep {
                    dz: sol.x.iter().map(|v| v * scale).collect(),
                    max_multiplier,
                    multipliers: Multipliers {
                        defects: sol.z[..n_defects].to_vec(),
                        force,
                    },
                })
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Err(QpFailure::Infeasible)
            }
            s => Err(QpFailure::Failed(format!("the QP stopped with {s:?}"))),
        }
    }
}
