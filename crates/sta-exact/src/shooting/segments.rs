//! The segment grid and the cart's acceleration on it (`docs/theory.md` (T8.1)–(T8.2)).
//!
//! `[0, tf]` is cut into `S` equal segments `[t_j, t_{j+1}]`, `h = tf/S`. The cart's
//! acceleration is the linear design's, scaled by the continuation parameter `λ`, plus a
//! correction: a C¹ cubic Hermite spline on the same knots (T8.1),
//!
//! ```text
//! u(t) = λ u_lin(t) + Σ_j [v_j H00(τ) + w_j H10(τ) + v_{j+1} H01(τ) + w_{j+1} H11(τ)],   τ = (t − t_j)/h
//! ```
//!
//! with `v_j = u_c(t_j)` and `w_j = h u_c'(t_j)` (both in m/s²): `K = 2(S + 1)` coefficients
//! `c = (v_0, w_0, v_1, w_1, …)`, four of them acting on each segment. The cart conditions are
//! four linear equalities `L c = 0` (T8.2): `v_0 = v_S = 0` (x0'' = 0 at the ends),
//! `∫ u_c dt = 0` (x0'(tf) = 0) and `∫ (tf − t) u_c dt = 0` (x0(tf) = d) — the linear design
//! meets its own. The objective is `∫ u² dt`, a quadratic in `c` with a banded Hessian.

use std::sync::Arc;

use sta_core::quadrature::GaussLegendre;
use sta_core::CartMotion;

/// Cubic Hermite basis on `[0, 1]`: `[H00, H10, H01, H11]`.
#[inline]
pub(crate) fn hermite(tau: f64) -> [f64; 4] {
    let t2 = tau * tau;
    let t3 = t2 * tau;
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + tau,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    ]
}

/// Monomial coefficients (in τ) of the four Hermite functions: `HERMITE_POWERS[k][p]` is the
/// coefficient of `τ^p` in basis function `k`.
pub(crate) const HERMITE_POWERS: [[f64; 4]; 4] = [
    [1.0, 0.0, -3.0, 2.0],
    [0.0, 1.0, -2.0, 1.0],
    [0.0, 0.0, 3.0, -2.0],
    [0.0, 0.0, -1.0, 1.0],
];

/// The segment grid, the linear design's input and the correction spline.
#[derive(Clone)]
pub(crate) struct Grid {
    /// Duration, s.
    pub tf: f64,
    /// Number of segments `S`.
    pub segments: usize,
    /// Segment length `h`, s.
    pub h: f64,
    /// The linear design (its acceleration is `u_lin`, at the full `d`).
    pub linear: Arc<dyn CartMotion>,
    /// `∫ u_lin² dt` at the full `d` (the objective's scale).
    pub energy_lin: f64,
    /// `∫ u_lin φ_k dt`, length `K`.
    pub cross: Vec<f64>,
    /// `∫ φ_k φ_l dt`, dense `K×K` row-major (banded: |k − l| < 4).
    pub gram: Vec<f64>,
    /// The four linear cart conditions, rows of length `K`.
    pub rows: [Vec<f64>; 4],
}

impl Grid {
    /// Builds the grid for `segments` segments over the linear design `linear`.
    pub fn new(linear: Arc<dyn CartMotion>, segments: usize) -> Self {
        let tf = linear.duration();
        let h = tf / segments as f64;
        let k = 2 * (segments + 1);
        let rule = GaussLegendre::new(12);
        let mut cross = vec![0.0; k];
        let mut gram = vec![0.0; k * k];
        let mut energy_lin = 0.0;
        let mut integral = vec![0.0; k];
        let mut moment = vec![0.0; k];
        for j in 0..segments {
            let t0 = j as f64 * h;
            for (&tau, &w) in rule.nodes().iter().zip(rule.weights()) {
                let t = t0 + tau * h;
                let ul = linear.acceleration(t);
                let phi = hermite(tau);
                energy_lin += w * h * ul * ul;
                for a in 0..4 {
                    let ia = 2 * j + a;
                    cross[ia] += w * h * ul * phi[a];
                    integral[ia] += w * h * phi[a];
                    moment[ia] += w * h * (tf - t) * phi[a];
                    for b in 0..4 {
                        gram[ia * k + 2 * j + b] += w * h * phi[a] * phi[b];
                    }
                }
            }
        }
        let mut first = vec![0.0; k];
        first[0] = 1.0;
        let mut last = vec![0.0; k];
        last[2 * segments] = 1.0;
        Self {
            tf,
            segments,
            h,
            linear,
            energy_lin,
            cross,
            gram,
            rows: [first, last, integral, moment],
        }
    }

    /// Number of spline coefficients `K`.
    pub fn coefficients(&self) -> usize {
        2 * (self.segments + 1)
    }

    /// Start of segment `j`, s.
    pub fn knot(&self, j: usize) -> f64 {
        if j >= self.segments {
            self.tf
        } else {
            j as f64 * self.h
        }
    }

    /// `u(t)` on segment `j` for continuation parameter `lambda` and coefficients `c`.
    #[inline]
    pub fn input(&self, lambda: f64, c: &[f64], j: usize, t: f64) -> f64 {
        let tau = (t - self.knot(j)) / self.h;
        let phi = hermite(tau);
        let local = &c[2 * j..2 * j + 4];
        lambda * self.linear.acceleration(t)
            + phi[0] * local[0]
            + phi[1] * local[1]
            + phi[2] * local[2]
            + phi[3] * local[3]
    }

    /// The objective `∫ u² dt / ∫ u_lin² dt` (scaled to be about 1).
    pub fn objective(&self, lambda: f64, c: &[f64]) -> f64 {
        let k = c.len();
        let mut quad = 0.0;
        for a in 0..k {
            let lo = a.saturating_sub(3);
            let hi = (a + 4).min(k);
            let mut row = 0.0;
            for b in lo..hi {
                row += self.gram[a * k + b] * c[b];
            }
            quad += c[a] * row;
        }
        let lin: f64 = self.cross.iter().zip(c).map(|(x, y)| x * y).sum();
        (lambda * lambda * self.energy_lin + 2.0 * lambda * lin + quad) / self.scale()
    }

    /// Gradient of [`objective`](Grid::objective) in `c`.
    pub fn gradient(&self, lambda: f64, c: &[f64], out: &mut [f64]) {
        let k = c.len();
        let s = self.scale();
        for a in 0..k {
            let lo = a.saturating_sub(3);
            let hi = (a + 4).min(k);
            let mut row = 0.0;
            for b in lo..hi {
                row += self.gram[a * k + b] * c[b];
            }
            out[a] = 2.0 * (row + lambda * self.cross[a]) / s;
        }
    }

    /// Entry `(a, b)` of the objective's Hessian in `c`.
    pub fn hessian(&self, a: usize, b: usize) -> f64 {
        2.0 * self.gram[a * self.coefficients() + b] / self.scale()
    }

    fn scale(&self) -> f64 {
        if self.energy_lin > 0.0 {
            self.energy_lin
        } else {
            1.0
        }
    }
}
