//! The SQP's objective (`∫u² dt`, `T`, or `∫F² dt` by Simpson's 3/8 rule, `docs/theory.md`
//! (T12.33)) and the cart's force at the knots and inner points linearised in the unknowns
//! (T12.32)–(T12.34): what the QP's gradient, Gauss–Newton Hessian and force rows are made of.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use crate::force::knot_force;
use crate::segment::{Sensitivity, INNER};

use super::{dot, Iterate, Sqp};

/// The force at one knot, linearised in the unknowns `z`.
pub(super) struct ForceRow {
    pub value: f64,
    /// `∂F_k/∂z` as `(column, value)`, one entry per column.
    pub row: Vec<(usize, f64)>,
}

/// The weight of force sample `k` on `mm` intervals of width `h` by Simpson's 3/8 rule
/// (T12.33): the knots `0..=mm` first, then each interval's [`INNER`] points in turn.
pub(super) fn simpson(k: usize, mm: usize, h: f64) -> f64 {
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

impl Sqp<'_> {
    /// `p / INNER.len()`).
    pub(super) fn inner_row(&self, p: usize) -> Vec<f64> {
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
    pub(super) fn inner_dot(&self, p: usize, c: &[f64]) -> f64 {
        let j = p / INNER.len();
        let (h, part) = (self.grid().h(), partial_int1(INNER[p % INNER.len()]));
        dot(&self.first[j], c) + h * dot(&part, &c[2 * j..2 * j + 4])
    }

    /// `f`: `∫u² dt = T ∫u² dτ`, `T` for least time, or `∫F² dt` by Simpson's 3/8 rule on the
    /// knots and inner points (T12.33); `None` when a force cannot be evaluated.
    pub(super) fn objective(&self, w: &Iterate, mids: &[f64]) -> Option<f64> {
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
    pub(super) fn force_rows(
        &self,
        w: &Iterate,
        mids: &[f64],
        sens: &[Sensitivity],
    ) -> Option<Vec<ForceRow>> {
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
    pub(super) fn force_gradient(
        &self,
        w: &Iterate,
        forces: &[ForceRow],
        eps: f64,
        nv: usize,
    ) -> Vec<f64> {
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
}
