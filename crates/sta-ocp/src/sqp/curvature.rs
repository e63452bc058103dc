//! The constraints' curvature in the QP's Hessian (`docs/theory.md` (T12.37)): beside the
//! objective's own (`2T G`, or the Gauss–Newton term of `∫F² dt`), the Hessian of the rest of
//! the Lagrangian, interval by interval, made convex for Clarabel without changing the step.
//!
//! The Lagrangian is partially separable by interval: the defect `F_j(s_j, c_j) − s_{j+1}` and
//! the force samples of interval `j` (knot `j` and its inner points) depend on the interval's
//! own variables `z_j = (s_j, c_j)` alone (the force is affine in the cart's velocity, the one
//! global thing it sees, with a constant coefficient). Each interval's block
//! `B_j = ∇²_{z_j} (λ_jᵀ F_j + Σ_p κ_p F_p)`, `κ_p = 2 T ω_p F_p + ν_p` (the Gauss–Newton
//! residual and the force limit's multiplier), is taken by forward differences of its
//! gradient through the interval's sensitivities. `Σ_j B_j` is indefinite; the QP gets
//! `½ ρ |J Δz + d|²` besides, which vanishes with its gradient on the linearised dynamics (the
//! step and the multipliers are unchanged) and makes the whole Hessian definite for a large
//! enough `ρ` wherever the reduced Hessian is.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use crate::force::knot_force;
use crate::input::{hermite, Grid};
use crate::segment::{Sensitivity, INNER};

use super::objective::{simpson, ForceRow};
use super::{Iterate, Sqp};

/// Upper-triangle entries `(row, column, value)` of a matrix in the QP's columns.
pub(super) type Triplets = Vec<(usize, usize, f64)>;

/// The multipliers of one QP that weight the constraints' curvature.
#[derive(Debug, Clone)]
pub(crate) struct Multipliers {
    /// One per defect row, `M·m`.
    pub defects: Vec<f64>,
    /// Per force sample (knots, then inner points), the limit rows' `ν₊ − ν₋`; empty without a
    /// force limit.
    pub force: Vec<f64>,
}

impl Multipliers {
    /// The multipliers on the grid of twice as many intervals, for states of dimension `m`:
    /// a defect's multiplier is the costate at the interval's end knot, so the fine interval
    /// ending on a coarse knot takes that knot's, the one ending between two knots their mean.
    /// The force limit's are left out (zero): they scale with the quadrature's weights, and
    /// the fine grid's first QP gives its own.
    pub(crate) fn refined(&self, m: usize) -> Self {
        let mm = self.defects.len() / m;
        let mut defects = vec![0.0; 2 * mm * m];
        for j in 0..mm {
            let at = &self.defects[j * m..(j + 1) * m];
            let before = if j > 0 {
                &self.defects[(j - 1) * m..j * m]
            } else {
                at
            };
            for i in 0..m {
                defects[2 * j * m + i] = 0.5 * (before[i] + at[i]);
                defects[(2 * j + 1) * m + i] = at[i];
            }
        }
        Self {
            defects,
            force: Vec::new(),
        }
    }
}

/// The share of the objective's own Hessian the whole Hessian must keep: the curvature may
/// not make a step longer than `1/MARGIN` times the objective's own would.
const MARGIN: f64 = 0.01;

/// The shares of the curvature tried, largest first: the largest with which some `ρ` makes
/// the Hessian definite is taken (the step's rate of convergence falls with it).
const WEIGHTS: [f64; 8] = [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.25, 0.125];

/// The `ρ` tried: zero, then `10⁻² … 10³` times the curvature's largest entry, in decades.
const DECADES: usize = 7;

/// One interval's variables and its curvature.
#[derive(Debug, Clone)]
struct Block {
    /// The global columns of `z_j`: `s_j` (not for the first interval, whose start is the
    /// boundary's), then the four coefficients.
    cols: Vec<usize>,
    /// Row-major `B_j`; `None` (zero) until the first multipliers.
    b: Option<Vec<f64>>,
}

/// The per-interval curvature of one grid's SQP.
#[derive(Debug, Clone)]
pub(super) struct Curvature {
    blocks: Vec<Block>,
    m: usize,
    k: usize,
    /// The last convexification's `(weight, decade)` indices that made the Hessian definite.
    last: std::cell::Cell<Option<(usize, usize)>>,
    /// Whether the QP may try the Newton step with the full curvature (near a solution).
    pub newton: bool,
}

impl Curvature {
    /// No curvature yet on `grid` for states of dimension `m` (a fixed duration: least time
    /// keeps its proximal Hessian).
    pub fn new(grid: Grid, m: usize) -> Self {
        let (mm, k) = (grid.intervals, grid.coefficients());
        let blocks = (0..mm)
            .map(|j| {
                let mut cols = Vec::with_capacity(m + 5);
                if j > 0 {
                    cols.extend((0..m).map(|i| k + (j - 1) * m + i));
                }
                cols.extend(2 * j..2 * j + 4);
                Block { cols, b: None }
            })
            .collect();
        Self {
            blocks,
            m,
            k,
            last: std::cell::Cell::new(None),
            newton: false,
        }
    }

    /// The upper-triangle triplets of `w Σ_j B_j + ρ Σ_j J_jᵀ J_j` in the QP's columns and
    /// the linear term's shift `ρ Σ_j J_jᵀ d_j` (`J_j = [Φ_j  Ψ_j  −I]` the defect's rows, `d_j`
    /// the defect): `½ ρ |J Δz + d|²` vanishes on the QP's feasible set with its gradient, so
    /// the step and the multipliers are those of `base + w Σ_j B_j` there, while a `ρ` in
    /// decades that makes the whole Hessian positive definite (tested by a banded Cholesky)
    /// lets Clarabel take the indefinite curvature. The weight `w` is the largest of
    /// [`WEIGHTS`] for which some `ρ` up to `10³` times the curvature's largest entry does it
    /// (far from a solution the reduced Hessian need not be definite; on refined grids the full
    /// curvature needs a larger `ρ`, which leaves Clarabel's steps inaccurate); the last
    /// iteration's choice is tried first. `None` when there is none yet, when `base` is not
    /// banded (a cart friction's velocity rows), or when nothing makes it definite: the QP then
    /// has the objective's own Hessian alone.
    pub fn convexified(
        &self,
        base: (&[usize], &[usize], &[f64]),
        sens: &[Sensitivity],
        defects: &[f64],
        nv: usize,
    ) -> Option<(Triplets, Vec<f64>)> {
        let (m, k, mm) = (self.m, self.k, self.blocks.len());
        let curv = self.triplets(false)?;
        let scale = curv.iter().fold(0.0_f64, |a, t| a.max(t.2.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        // J_jᵀ J_j and J_jᵀ d_j over the defect's columns (s_j, c_j, s_{j+1})
        let (mut gauss, mut shift) = (Vec::new(), vec![0.0; nv]);
        for j in 0..mm {
            let sj = &sens[j];
            let mut cols: Vec<usize> = Vec::with_capacity(2 * m + 4);
            if j > 0 {
                cols.extend((0..m).map(|i| k + (j - 1) * m + i));
            }
            cols.extend(2 * j..2 * j + 4);
            if j + 1 < mm {
                cols.extend((0..m).map(|i| k + j * m + i));
            }
            let off = if j > 0 { m } else { 0 };
            let row = |i: usize| -> Vec<f64> {
                let mut r = vec![0.0; cols.len()];
                if j > 0 {
                    r[..m].copy_from_slice(&sj.a[i * m..(i + 1) * m]);
                }
                r[off..off + 4].copy_from_slice(&sj.b[i * 4..(i + 1) * 4]);
                if j + 1 < mm {
                    r[off + 4 + i] = -1.0;
                }
                r
            };
            let rows: Vec<Vec<f64>> = (0..m).map(row).collect();
            for (i, r) in rows.iter().enumerate() {
                for (a, &ca) in cols.iter().enumerate() {
                    shift[ca] += r[a] * defects[j * m + i];
                }
            }
            for a in 0..cols.len() {
                for c in 0..cols.len() {
                    if cols[a] <= cols[c] {
                        let v: f64 = rows.iter().map(|r| r[a] * r[c]).sum();
                        if v != 0.0 {
                            gauss.push((cols[a], cols[c], v));
                        }
                    }
                }
            }
        }
        let band = Band::layout(m, mm);
        // the whole Hessian must stay above MARGIN times the objective's own; where no ρ makes
        // it, the curvature is scaled down
        let mut kept = band.zero();
        for ((&r, &c), &v) in base.0.iter().zip(base.1).zip(base.2) {
            band.add(&mut kept, r, c, (1.0 - MARGIN) * v)?;
        }
        let rho = |decade: usize| {
            if decade == 0 {
                0.0
            } else {
                scale * 10f64.powi(decade as i32 - 3)
            }
        };
        let definite = |(w, d): (usize, usize)| -> Option<bool> {
            let mut trial = kept.clone();
            for &(r, c, v) in &curv {
                band.add(&mut trial, r, c, WEIGHTS[w] * v)?;
            }
            for &(r, c, v) in &gauss {
                band.add(&mut trial, r, c, rho(d) * v)?;
            }
            Some(band.definite(trial))
        };
        // the last iteration's choice first: between two iterates it seldom changes, and each
        // try is a factorisation
        let mut choice = None;
        if let Some(last) = self.last.get() {
            if definite(last)? {
                choice = Some(last);
                // a larger weight again, when it has become definite
                if last.0 > 0 && definite((last.0 - 1, last.1))? {
                    choice = Some((last.0 - 1, last.1));
                }
            }
        }
        'search: for w in 0..WEIGHTS.len() {
            if choice.is_some() {
                break;
            }
            for d in 0..DECADES {
                if definite((w, d))? {
                    choice = Some((w, d));
                    break 'search;
                }
            }
        }
        self.last.set(choice);
        let (w, d) = choice?;
        let (weight, rho) = (WEIGHTS[w], rho(d));
        let mut out: Vec<_> = curv.iter().map(|&(r, c, v)| (r, c, weight * v)).collect();
        out.extend(gauss.into_iter().map(|(r, c, v)| (r, c, rho * v)));
        shift.iter_mut().for_each(|v| *v *= rho);
        Some((out, shift))
    }

    /// The upper-triangle triplets of `Σ_j B_j`; `None` when `every` and a block has no
    /// curvature yet.
    pub fn triplets(&self, every: bool) -> Option<Triplets> {
        let mut curv = Vec::new();
        for block in &self.blocks {
            let Some(b) = &block.b else {
                if every {
                    return None;
                }
                continue;
            };
            let nb = block.cols.len();
            for a in 0..nb {
                for c in 0..nb {
                    let (ra, cc) = (block.cols[a], block.cols[c]);
                    if ra <= cc && b[a * nb + c] != 0.0 {
                        curv.push((ra, cc, b[a * nb + c]));
                    }
                }
            }
        }
        Some(curv)
    }

    /// The force samples' weights `κ_p = 2 T ω_p F_p + ν_p` at the new iterate (`forces`, with
    /// `weighted` when `∫F² dt` is the objective).
    pub fn kappa(
        forces: Option<&[ForceRow]>,
        mult: &Multipliers,
        grid: Grid,
        t: f64,
        weighted: bool,
    ) -> Vec<f64> {
        let Some(forces) = forces else {
            return Vec::new();
        };
        let (mm, h) = (grid.intervals, grid.h());
        forces
            .iter()
            .enumerate()
            .map(|(p, f)| {
                let gn = if weighted {
                    2.0 * t * simpson(p, mm, h) * f.value
                } else {
                    0.0
                };
                gn + mult.force.get(p).copied().unwrap_or(0.0)
            })
            .collect()
    }
}

impl Sqp<'_> {
    /// `∇_{z_j}` of interval `j`'s part of the Lagrangian beyond the objective's own Hessian,
    /// `λ_jᵀ F_j + Σ_p κ_p F_p`, at `(s_j, c)`, with one integration of the interval and its
    /// sensitivities; the force's velocity term is affine with a constant coefficient and left
    /// out.
    fn interval_gradient(
        &self,
        j: usize,
        s_j: &[f64],
        c: &[f64],
        t: f64,
        lambda: &[f64],
        kappa: &[f64],
    ) -> Option<Vec<f64>> {
        let split = !kappa.is_empty();
        let (end, inner) = self.shooter.sensitivity(c, t, j, s_j, split)?;
        self.gradient_from(j, s_j, c, t, lambda, kappa, (&end, &inner))
    }

    /// [`Sqp::interval_gradient`] from the interval's sensitivities already integrated at
    /// `(s_j, c)`: its end's and, with `kappa`, its [`INNER`] points'.
    #[allow(clippy::too_many_arguments)]
    fn gradient_from(
        &self,
        j: usize,
        s_j: &[f64],
        c: &[f64],
        t: f64,
        lambda: &[f64],
        kappa: &[f64],
        (end, inner): (&Sensitivity, &[Sensitivity]),
    ) -> Option<Vec<f64>> {
        let (m, mm, q) = (self.m(), self.grid().intervals, INNER.len());
        let off = if j > 0 { m } else { 0 };
        let mut g = vec![0.0; off + 4];
        let split = !kappa.is_empty();
        let add = |g: &mut [f64], sens: &Sensitivity, weights: &[f64]| {
            for i in 0..m {
                if weights[i] == 0.0 {
                    continue;
                }
                if j > 0 {
                    for l in 0..m {
                        g[l] += weights[i] * sens.a[i * m + l];
                    }
                }
                for b in 0..4 {
                    g[off + b] += weights[i] * sens.b[i * 4 + b];
                }
            }
        };
        add(&mut g, end, lambda);
        if split {
            let plant = self.shooter.model.plant;
            // the knot's force: its state is s_j, its input v_j
            if j > 0 && kappa[j] != 0.0 {
                let v = self.cart.v_start + t * dot(&self.first[j], c);
                let f = knot_force(plant, s_j, c[2 * j], v)?;
                for l in 0..m {
                    g[l] += kappa[j] * f.state[l];
                }
                g[off] += kappa[j] * f.input;
            }
            for (p, sens) in inner.iter().enumerate() {
                let kp = kappa[mm + 1 + j * q + p];
                if kp == 0.0 {
                    continue;
                }
                let at = INNER[p];
                let v = self.cart.v_start + t * self.inner_dot(j * q + p, c);
                let f = knot_force(plant, &sens.end, self.grid().input(c, j, at), v)?;
                let weights: Vec<f64> = f.state.iter().map(|d| kp * d).collect();
                add(&mut g, sens, &weights);
                let hb = hermite(at);
                for b in 0..4 {
                    g[off + b] += kp * f.input * hb[b];
                }
            }
        }
        Some(g)
    }

    /// Sets every interval's `B_j` to the Hessian of its part of the Lagrangian at `w`, by
    /// forward differences of [`Sqp::interval_gradient`] (one more integration of the interval
    /// per variable; the gradient at `w` itself from the iteration's own sensitivities `sens`
    /// and, with `kappa`, `mids`), symmetrised.
    pub(super) fn exact_curvature(
        &self,
        curvature: &mut Curvature,
        w: &Iterate,
        mult: &Multipliers,
        kappa: &[f64],
        (sens, mids): (&[Sensitivity], &[Sensitivity]),
    ) -> Option<()> {
        let (m, q) = (self.m(), INNER.len());
        for j in 0..self.grid().intervals {
            let lambda = &mult.defects[j * m..(j + 1) * m];
            let s_j = &w.s[j * m..(j + 1) * m];
            let inner = if kappa.is_empty() {
                &[][..]
            } else {
                &mids[j * q..(j + 1) * q]
            };
            let g0 = self.gradient_from(j, s_j, &w.c, w.t, lambda, kappa, (&sens[j], inner))?;
            let nb = g0.len();
            let off = nb - 4;
            let mut h = vec![0.0; nb * nb];
            for a in 0..nb {
                let (mut c, mut s) = (w.c.clone(), s_j.to_vec());
                let x = if a < off {
                    &mut s[a]
                } else {
                    &mut c[2 * j + a - off]
                };
                // above the sensitivities' tolerance (1e-9) by enough that their noise stays small
                let eps = 1e-4 * (1.0 + x.abs());
                *x += eps;
                let g1 = self.interval_gradient(j, &s, &c, w.t, lambda, kappa)?;
                for r in 0..nb {
                    h[r * nb + a] = (g1[r] - g0[r]) / eps;
                }
            }
            for r in 0..nb {
                for c in 0..r {
                    let v = 0.5 * (h[r * nb + c] + h[c * nb + r]);
                    h[r * nb + c] = v;
                    h[c * nb + r] = v;
                }
            }
            curvature.blocks[j].b = Some(h);
        }
        Some(())
    }
}

/// The QP's columns ordered knot by knot, `(s_k, v_k, w_k)`, in which every interval's
/// variables and its defect's lie within a band of half-width `2m + 3`: the Hessian's lower
/// band, row by row.
struct Band {
    m: usize,
    mm: usize,
    n: usize,
    width: usize,
}

impl Band {
    fn layout(m: usize, mm: usize) -> Self {
        Self {
            m,
            mm,
            n: 2 * (mm + 1) + m * (mm - 1),
            width: 2 * m + 3,
        }
    }

    fn zero(&self) -> Vec<f64> {
        vec![0.0; self.n * (self.width + 1)]
    }

    /// The band position of the QP's column `col`.
    fn position(&self, col: usize) -> usize {
        let (m, k) = (self.m, 2 * (self.mm + 1));
        if col < k {
            let kn = col / 2;
            2 * kn + m * kn.min(self.mm - 1) + col % 2
        } else {
            let kn = (col - k) / m + 1;
            2 * kn + m * (kn - 1) + (col - k) % m
        }
    }

    /// Adds `v` at `(r, c)` and its mirror; `None` outside the band.
    fn add(&self, a: &mut [f64], r: usize, c: usize, v: f64) -> Option<()> {
        let (pr, pc) = (self.position(r), self.position(c));
        let (hi, lo) = (pr.max(pc), pr.min(pc));
        if hi - lo > self.width {
            return None;
        }
        a[hi * (self.width + 1) + hi - lo] += v;
        Some(())
    }

    /// Whether the banded Cholesky factorisation of `a` succeeds with every pivot above
    /// `1e-13` of its diagonal's largest entry.
    fn definite(&self, mut a: Vec<f64>) -> bool {
        let (n, w) = (self.n, self.width + 1);
        let floor = 1e-13 * (0..n).fold(0.0_f64, |acc, i| acc.max(a[i * w].abs()));
        for i in 0..n {
            let first = i.saturating_sub(self.width);
            for j in first..=i {
                let mut sum = a[i * w + i - j];
                for p in first.max(j.saturating_sub(self.width))..j {
                    sum -= a[i * w + i - p] * a[j * w + j - p];
                }
                if j == i {
                    if sum.is_nan() || sum <= floor {
                        return false;
                    }
                    a[i * w] = sum.sqrt();
                } else {
                    a[i * w + i - j] = sum / a[j * w];
                }
            }
        }
        true
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refined_multipliers_keep_each_knots_costate() {
        // two intervals of a one-link plant: a defect's multiplier belongs to its end knot
        let coarse = Multipliers {
            defects: vec![1.0, 10.0, 3.0, 30.0],
            force: vec![0.5; 7],
        };
        let fine = coarse.refined(2);
        // fine knots 1..=4 are the coarse knots 0.5, 1, 1.5, 2
        assert_eq!(
            fine.defects,
            vec![1.0, 10.0, 1.0, 10.0, 2.0, 20.0, 3.0, 30.0]
        );
        assert!(fine.force.is_empty());
    }

    #[test]
    fn the_banded_cholesky_tells_definite_from_indefinite() {
        // M = 3 intervals of a one-link plant: 8 input coefficients and 4 states
        let band = Band::layout(2, 3);
        let n = 12;
        let build = |shift: f64| {
            let mut a = band.zero();
            for col in 0..n {
                band.add(&mut a, col, col, 2.0 + shift).unwrap();
            }
            // couplings inside each interval's band, the tridiagonal −1 of a Laplacian
            for col in 0..n - 1 {
                let (p, q) = (band.position(col), band.position(col + 1));
                if p.abs_diff(q) <= band.width {
                    band.add(&mut a, col, col + 1, -1.0).unwrap();
                }
            }
            a
        };
        assert!(band.definite(build(0.1)));
        assert!(!band.definite(build(-2.5)));
        // the layout is a permutation of the columns
        let mut seen: Vec<usize> = (0..n).map(|c| band.position(c)).collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..n).collect::<Vec<_>>());
        // outside the band is refused, not dropped
        // v_0 and w_3, the first and last positions
        assert!(band.add(&mut band.zero(), 0, 7, 1.0).is_none());
    }
}
