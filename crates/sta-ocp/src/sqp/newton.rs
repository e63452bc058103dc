//! The Newton step of the SQP near a solution (`docs/theory.md` (T12.38)): the QP with the
//! full, indefinite curvature of (T12.37) and no inequality active is the linear KKT system
//!
//! ```text
//! [ H   Aᵀ ] [Δz]   [−q]
//! [ A   0  ] [ y] = [ b ],   H = H_f + Σ_j B_j,
//! ```
//!
//! solved by a sparse LDLᵀ (Clarabel's QDLDL). Its inertia, `nv` positive pivots, certifies
//! that `H` is definite on the equality rows' null space (the second-order condition the
//! convexification of (T12.37) has to buy with `ρ` and a reduced curvature); the step is taken
//! only then and when it keeps every inequality row, otherwise Clarabel solves the convexified
//! QP as before.

use clarabel::algebra::CscMatrix;
use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettingsBuilder};

/// The dual block's regularisation, relative: it keeps the factorisation of a KKT matrix
/// whose rows are nearly dependent regular, and iterative refinement against the exact
/// matrix removes its error.
const DUAL_REGULARISATION: f64 = 1e-12;

/// A QP in Clarabel's form: `½ Δzᵀ P Δz + qᵀ Δz` subject to `A Δz + s = b`, `s = 0` on the
/// first `equalities` rows and `s ≥ 0` on the rest.
pub(super) struct Qp<'a> {
    pub nv: usize,
    /// Upper-triangle triplets of `P`.
    pub p: (&'a [usize], &'a [usize], &'a [f64]),
    pub q: &'a [f64],
    pub a: (&'a [usize], &'a [usize], &'a [f64]),
    pub b: &'a [f64],
    pub equalities: usize,
}

/// `(Δz, y)`, the step and the equality rows' multipliers (Clarabel's sign, `P Δz + q + Aᵀ y
/// = 0`), when `P` is definite on the equality rows' null space and the step keeps every
/// inequality row with a margin; `None` otherwise.
pub(super) fn newton(qp: &Qp<'_>) -> Option<(Vec<f64>, Vec<f64>)> {
    let (nv, ne) = (qp.nv, qp.equalities);
    let n = nv + ne;
    let (mut r, mut c, mut v) = (Vec::new(), Vec::new(), Vec::new());
    let (pr, pc, pv) = qp.p;
    let mut diag_scale = 0.0_f64;
    for i in 0..pr.len() {
        let (lo, hi) = (pr[i].min(pc[i]), pr[i].max(pc[i]));
        r.push(lo);
        c.push(hi);
        v.push(pv[i]);
        if lo == hi {
            diag_scale = diag_scale.max(pv[i].abs());
        }
    }
    // every column needs an entry
    for i in 0..nv {
        r.push(i);
        c.push(i);
        v.push(0.0);
    }
    let (ar, ac, av) = qp.a;
    let mut rows_eq = Vec::new();
    for i in 0..ar.len() {
        if ar[i] < ne {
            r.push(ac[i]);
            c.push(nv + ar[i]);
            v.push(av[i]);
            rows_eq.push(i);
        }
    }
    let delta = DUAL_REGULARISATION * diag_scale.max(1.0);
    for i in 0..ne {
        r.push(nv + i);
        c.push(nv + i);
        v.push(-delta);
    }
    let k = CscMatrix::new_from_triplets(n, n, r, c, v);
    let mut signs = vec![1_i8; n];
    signs[nv..].iter_mut().for_each(|s| *s = -1);
    let settings = QDLDLSettingsBuilder::default()
        .Dsigns(signs)
        .regularize_enable(false)
        .build()
        .ok()?;
    let mut ldl = QDLDLFactorisation::new(&k, Some(settings)).ok()?;
    if ldl.positive_inertia() != nv || ldl.D.iter().any(|d| !d.is_finite() || *d == 0.0) {
        return None;
    }
    let mut rhs: Vec<f64> = qp.q.iter().map(|x| -x).collect();
    rhs.extend_from_slice(&qp.b[..ne]);
    let mut x = rhs.clone();
    ldl.solve(&mut x);
    // the exact matrix's residual (without the regularisation), refined twice
    let residual = |x: &[f64]| -> Vec<f64> {
        let mut out = rhs.clone();
        for i in 0..pr.len() {
            let (a, b, val) = (pr[i], pc[i], pv[i]);
            out[a] -= val * x[b];
            if a != b {
                out[b] -= val * x[a];
            }
        }
        for &i in &rows_eq {
            let (row, col, val) = (nv + ar[i], ac[i], av[i]);
            out[col] -= val * x[row];
            out[row] -= val * x[col];
        }
        out
    };
    for _ in 0..2 {
        let mut d = residual(&x);
        ldl.solve(&mut d);
        x.iter_mut().zip(&d).for_each(|(a, b)| *a += b);
    }
    let norm = |u: &[f64]| u.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    if !x.iter().all(|v| v.is_finite()) || norm(&residual(&x)) > 1e-9 * norm(&rhs).max(1e-300) {
        return None;
    }
    // every inequality row kept: A Δz ≤ b
    let mut ax = vec![0.0; qp.b.len()];
    for i in 0..ar.len() {
        ax[ar[i]] += av[i] * x[ac[i]];
    }
    if (ne..qp.b.len()).any(|row| ax[row] > qp.b[row]) {
        return None;
    }
    let y = x.split_off(nv);
    Some((x, y))
}
