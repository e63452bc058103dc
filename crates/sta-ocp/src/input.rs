//! The cart's acceleration on the shooting grid and the cart's kinematics it implies
//! (`docs/theory.md` (T12.20)–(T12.22)).
//!
//! Time is scaled, `t = T τ` with `τ ∈ [0, 1]` and `T = tf` (an unknown for least time), and
//! `[0, 1]` is cut into `M` equal intervals of width `h = 1/M`. On interval `j` the input is the
//! cubic Hermite interpolant
//!
//! ```text
//! u(τ) = v_j H00(s) + w_j H10(s) + v_{j+1} H01(s) + w_{j+1} H11(s),   s = (τ − τ_j)/h
//! ```
//!
//! with `v_j = u(τ_j)` (m/s²) and `w_j = h du/dτ(τ_j)` (m/s²): C¹ in time, the jerk
//! `du/dt = w_j M / T` continuous at the knots. The coefficients `c = (v_0, w_0, v_1, w_1, …)`
//! enter the cart's velocity and position linearly for a given `T`:
//! `x0'(τ_k) = v_s + T I_k·c`, `x0(τ_k) = x_s + v_s T τ_k + T² J_k·c`.

// Index loops over the Hermite blocks read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

/// `∫_0^1 H(s) ds` for `H = (H00, H10, H01, H11)`.
const INT1: [f64; 4] = [0.5, 1.0 / 12.0, 0.5, -1.0 / 12.0];
/// `∫_0^1 (1 − s) H(s) ds`.
const INT2: [f64; 4] = [7.0 / 20.0, 1.0 / 20.0, 3.0 / 20.0, -1.0 / 30.0];
/// `∫_0^1 H_a H_b ds` (the Hermite mass matrix).
pub(crate) const GRAM: [[f64; 4]; 4] = [
    [156.0 / 420.0, 22.0 / 420.0, 54.0 / 420.0, -13.0 / 420.0],
    [22.0 / 420.0, 4.0 / 420.0, 13.0 / 420.0, -3.0 / 420.0],
    [54.0 / 420.0, 13.0 / 420.0, 156.0 / 420.0, -22.0 / 420.0],
    [-13.0 / 420.0, -3.0 / 420.0, -22.0 / 420.0, 4.0 / 420.0],
];

/// The cubic Hermite basis `(H00, H10, H01, H11)` at `s ∈ [0, 1]`.
#[inline]
pub(crate) fn hermite(s: f64) -> [f64; 4] {
    let s2 = s * s;
    let s3 = s2 * s;
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

/// `d/ds` of [`hermite`].
#[inline]
pub(crate) fn hermite_rate(s: f64) -> [f64; 4] {
    let s2 = s * s;
    [
        6.0 * s2 - 6.0 * s,
        3.0 * s2 - 4.0 * s + 1.0,
        -6.0 * s2 + 6.0 * s,
        3.0 * s2 - 2.0 * s,
    ]
}

/// The input grid: `M` intervals on `τ ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    /// Number of intervals `M`.
    pub intervals: usize,
}

impl Grid {
    /// Interval width in τ.
    pub fn h(&self) -> f64 {
        1.0 / self.intervals as f64
    }

    /// Number of input coefficients, `2(M + 1)`.
    pub fn coefficients(&self) -> usize {
        2 * (self.intervals + 1)
    }

    /// Knot `τ_j`.
    pub fn knot(&self, j: usize) -> f64 {
        j as f64 * self.h()
    }

    /// The interval holding `tau` and the local coordinate `s` in it.
    pub fn locate(&self, tau: f64) -> (usize, f64) {
        let m = self.intervals;
        let x = (tau.clamp(0.0, 1.0)) * m as f64;
        let j = (x.floor() as usize).min(m - 1);
        (j, x - j as f64)
    }

    /// `u(τ)` on interval `j` at local `s`.
    #[inline]
    pub fn input(&self, c: &[f64], j: usize, s: f64) -> f64 {
        let hb = hermite(s);
        let p = &c[2 * j..2 * j + 4];
        hb[0] * p[0] + hb[1] * p[1] + hb[2] * p[2] + hb[3] * p[3]
    }

    /// `du/dτ` on interval `j` at local `s`.
    pub fn input_rate(&self, c: &[f64], j: usize, s: f64) -> f64 {
        let hb = hermite_rate(s);
        let p = &c[2 * j..2 * j + 4];
        (hb[0] * p[0] + hb[1] * p[1] + hb[2] * p[2] + hb[3] * p[3]) / self.h()
    }

    /// The rows `I_k` (`∫_0^{τ_k} u dτ = I_k·c`) and `J_k` (`∫_0^{τ_k} (τ_k − σ) u dσ =
    /// J_k·c`) for every knot `k = 0..=M`, each a dense row of length `2(M + 1)`.
    pub fn integral_rows(&self) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let k = self.coefficients();
        let h = self.h();
        let mut first = vec![vec![0.0; k]];
        let mut second = vec![vec![0.0; k]];
        for j in 0..self.intervals {
            let (i_prev, j_prev) = (&first[j], &second[j]);
            let mut i_next = i_prev.clone();
            let mut j_next: Vec<f64> = j_prev.iter().zip(i_prev).map(|(a, b)| a + h * b).collect();
            for b in 0..4 {
                i_next[2 * j + b] += h * INT1[b];
                j_next[2 * j + b] += h * h * INT2[b];
            }
            first.push(i_next);
            second.push(j_next);
        }
        (first, second)
    }

    /// `∫_0^1 u² dτ = cᵀ G c` as upper-triangle triplets `(row, col, G)` of the block-banded
    /// Gram matrix.
    pub fn gram_triplets(&self) -> Vec<(usize, usize, f64)> {
        let h = self.h();
        let mut acc = std::collections::BTreeMap::new();
        for j in 0..self.intervals {
            for a in 0..4 {
                for b in a..4 {
                    *acc.entry((2 * j + a, 2 * j + b)).or_insert(0.0) += h * GRAM[a][b];
                }
            }
        }
        acc.into_iter().map(|((r, c), v)| (r, c, v)).collect()
    }

    /// `∫_0^1 u² dτ`, interval by interval (`h pᵀ GRAM p` for each interval's four
    /// coefficients `p`), without assembling the Gram matrix: it is taken at every
    /// line-search trial.
    pub fn energy(&self, c: &[f64]) -> f64 {
        let h = self.h();
        (0..self.intervals)
            .map(|j| {
                let p = &c[2 * j..2 * j + 4];
                let mut acc = 0.0;
                for a in 0..4 {
                    for b in 0..4 {
                        acc += p[a] * GRAM[a][b] * p[b];
                    }
                }
                h * acc
            })
            .sum()
    }

    /// The coefficients of the same input on the grid with twice the intervals (a cubic split
    /// in two is two cubics: the refinement is exact).
    pub fn refine(&self, c: &[f64]) -> Vec<f64> {
        let fine = Grid {
            intervals: 2 * self.intervals,
        };
        let mut out = Vec::with_capacity(fine.coefficients());
        for j in 0..self.intervals {
            out.push(c[2 * j]);
            out.push(0.5 * c[2 * j + 1]);
            out.push(self.input(c, j, 0.5));
            out.push(self.input_rate(c, j, 0.5) * fine.h());
        }
        out.push(c[2 * self.intervals]);
        out.push(0.5 * c[2 * self.intervals + 1]);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss–Legendre on 5 nodes, exact to degree 9.
    fn quad(f: impl Fn(f64) -> f64) -> f64 {
        let x = [
            0.0,
            -0.538_469_310_105_683,
            0.538_469_310_105_683,
            -0.906_179_845_938_664,
            0.906_179_845_938_664,
        ];
        let w = [
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
            0.236_926_885_056_189,
        ];
        x.iter()
            .zip(w)
            .map(|(xi, wi)| 0.5 * wi * f(0.5 * (xi + 1.0)))
            .sum()
    }

    #[test]
    fn the_closed_form_integrals_are_the_quadratures() {
        for a in 0..4 {
            assert!((quad(|s| hermite(s)[a]) - INT1[a]).abs() < 1e-12);
            assert!((quad(|s| (1.0 - s) * hermite(s)[a]) - INT2[a]).abs() < 1e-12);
            for b in 0..4 {
                assert!((quad(|s| hermite(s)[a] * hermite(s)[b]) - GRAM[a][b]).abs() < 1e-12);
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn refining_keeps_the_input_and_its_integrals(
            c in proptest::collection::vec(-3.0f64..3.0, 10), tau in 0.0f64..1.0
        ) {
            let g = Grid { intervals: 4 };
            let f = Grid { intervals: 8 };
            let cf = g.refine(&c);
            let (j, s) = g.locate(tau);
            let (jf, sf) = f.locate(tau);
            proptest::prop_assert!((g.input(&c, j, s) - f.input(&cf, jf, sf)).abs() < 1e-12);
            proptest::prop_assert!((g.energy(&c) - f.energy(&cf)).abs() < 1e-10);
            let (i1, j1) = g.integral_rows();
            let (i2, j2) = f.integral_rows();
            let dot = |r: &[f64], c: &[f64]| r.iter().zip(c).map(|(a, b)| a * b).sum::<f64>();
            proptest::prop_assert!((dot(&i1[4], &c) - dot(&i2[8], &cf)).abs() < 1e-12);
            proptest::prop_assert!((dot(&j1[2], &c) - dot(&j2[4], &cf)).abs() < 1e-12);
        }
    }
}
