//! A primal-infeasibility certificate checked before it is believed (`docs/theory.md` (T4.6)).
//!
//! Clarabel's certificate is a Farkas vector `w ≥ 0` of the inequality rows `G y ≤ h` with
//! `Gᵀw = 0` and `hᵀw < 0`; then no `y` meets the rows, since `0 = wᵀG y ≤ wᵀh < 0`. Returned
//! by an interior-point method it is only approximate, `Gᵀw = r ≠ 0`, and on badly scaled rows
//! (a basis of 30 coefficients, a robust crane) it can be plainly wrong: `bernstein:30` was
//! certified infeasible where `bernstein:24`, which it contains, designs. What the vector does
//! prove, in floating point with its rounding bounded, is that no point with
//! `‖y‖ < −hᵀw / ‖r‖` is feasible. A pair of two-sided rows (`|G y| ≤ c` on the constraint
//! grid: a speed, acceleration, jerk or angle limit, or both track limits) bounds every
//! feasible point, `‖y‖ ≤ ‖c‖ / σ_min(G)`; the certificate is accepted only when that ball
//! holds the whole feasible set with room to spare. Otherwise the solver's verdict is "no
//! solution found", which proves nothing about the limits.

use sta_core::builder::bounded_svd;

use crate::problem::Rows;

/// The certified radius must exceed the feasible set's bound by this factor.
const SAFETY: f64 = 2.0;
/// A component of the vector below `−NEGATIVE·max|w|` leaves the dual cone.
const NEGATIVE: f64 = 1e-6;

/// Whether the Farkas vector `z` (one entry per row of `subset`, as Clarabel returns it)
/// proves that no point meets the rows of `rows` (see the module documentation). Rows with
/// the epigraph variable are left out of the proof: they can always be met by a large peak,
/// so a true certificate does not need them.
pub(crate) fn certifies_infeasible(rows: &Rows, subset: &[usize], z: &[f64]) -> bool {
    let Some(ball) = feasible_ball(rows) else {
        return false;
    };
    let free = rows.free;
    let zmax = z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if subset.len() != z.len() || !(zmax.is_finite() && zmax > 0.0) {
        return false;
    }
    if z.iter().any(|&v| v < -NEGATIVE * zmax) {
        return false;
    }
    let mut r = vec![0.0; free];
    let (mut hw, mut magnitude) = (0.0, 0.0);
    for (&i, &zi) in subset.iter().zip(z) {
        if rows.with_s[i] || zi <= 0.0 {
            continue;
        }
        let w = zi / zmax;
        let row = rows.row(i);
        for (rk, g) in r.iter_mut().zip(row) {
            *rk += w * g;
        }
        hw += w * rows.h[i];
        magnitude += w * (row.iter().map(|g| g * g).sum::<f64>().sqrt() + rows.h[i].abs());
    }
    // rounding of the sums above, bounded as for any dot product of this length
    let rounding = 2.0 * f64::EPSILON * (subset.len() + free) as f64 * magnitude;
    let residual = r.iter().map(|v| v * v).sum::<f64>().sqrt() + rounding;
    let margin = -hw - rounding;
    margin > 0.0 && residual * ball * SAFETY < margin
}

/// A radius that every point meeting all grid rows of `rows` lies within, from its tightest
/// pair of two-sided families; `None` when no pair bounds every direction.
fn feasible_ball(rows: &Rows) -> Option<f64> {
    let free = rows.free;
    if free == 0 {
        return None;
    }
    let mut best: Option<f64> = None;
    for &(p, q) in &rows.pairs {
        let ((first_p, grid, _), (first_q, grid_q, _)) = (rows.families[p], rows.families[q]);
        if grid != grid_q || grid < free {
            continue;
        }
        let g = nalgebra::DMatrix::from_fn(grid, free, |j, k| rows.row(first_p + j)[k]);
        let c: f64 = (0..grid)
            .map(|j| {
                let v = rows.h[first_p + j].abs().max(rows.h[first_q + j].abs());
                v * v
            })
            .sum::<f64>()
            .sqrt();
        let Ok(svd) = bounded_svd(g, "the bound on feasible points") else {
            continue;
        };
        let smin = svd
            .singular_values
            .iter()
            .fold(f64::INFINITY, |a, &s| a.min(s));
        let smax = svd.singular_values.iter().fold(0.0f64, |a, &s| a.max(s));
        // a singular value at rounding level bounds nothing
        if smin.is_nan() || smin <= 1e3 * f64::EPSILON * smax {
            continue;
        }
        let radius = c / smin;
        best = Some(best.map_or(radius, |b: f64| b.min(radius)));
    }
    best
}
