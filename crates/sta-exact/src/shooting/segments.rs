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
//! four linear equalities `L c = λ b` (T8.2) on the whole input: `u(0) = u(tf) = 0`,
//! `∫ u dt = 0` (x0'(tf) = 0) and `∫ (tf − t) u dt = λ d` (x0(tf) = λ d). The linear design
//! meets them itself; `u_lin` is held as one Chebyshev series (smooth whatever evaluation the
//! design uses), and `b` takes up the rounding of that representation, so the conditions hold
//! to round-off on the motion actually integrated. The objective is `∫ u² dt`, a quadratic in
//! `c` with a banded Hessian.

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use sta_core::chebyshev::Chebyshev;
use sta_core::quadrature::GaussLegendre;
use sta_core::{Boundary, CartMotion};

/// Chebyshev–Lobatto intervals of the series that stands for the linear design's acceleration
/// when the adaptive fit does not settle (its polynomial degree is `4N + 5` for an N-link chain:
/// 64 reproduce it for N ≤ 14).
const LINEAR_POINTS: usize = 64;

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
    /// The linear design's `u_lin(τ)` at the full `d` (m/s²), as a Chebyshev series: one
    /// smooth polynomial, whatever the evaluation the design itself uses.
    pub linear: Chebyshev,
    /// `[x_lin, x_lin', x_lin'', x_lin''']` at the full `d` as series in τ (SI units).
    pub cart: [Chebyshev; 4],
    /// Right-hand side of `L c = λ b` at `λ = 1`: what the correction must add for the cart
    /// conditions to hold exactly on `u_lin` as represented.
    pub target: [f64; 4],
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
    /// Builds the grid for `segments` segments over the linear design `motion` between the
    /// states of `ends` (`docs/theory.md` (T12.11)): the cart conditions take the boundary's
    /// end accelerations, velocity change and displacement beyond the start velocity's
    /// drift as targets, and the cart's series start at the start position and velocity.
    pub fn new(motion: &dyn CartMotion, ends: &Boundary, segments: usize) -> Self {
        let tf = motion.duration();
        // the fit chops the coefficients past the polynomial's degree (rounding noise): the
        // input is evaluated at every stage of every integration, and a series of 14 terms
        // (two links) costs a fifth of one of 65
        let accel = |tau: f64| motion.acceleration(tau * tf);
        let linear =
            Chebyshev::fit(accel).unwrap_or_else(|| Chebyshev::interpolate(accel, LINEAR_POINTS));
        let velocity = linear.integral().scaled(tf);
        let position = velocity.integral().scaled(tf);
        let jerk = linear.derivative().scaled(1.0 / tf);
        let (x0, v0) = (ends.start.x, ends.start.v);
        // (T12.11): ∫u dt = v_end − v_start, ∫(tf − t) u dt = x_end − x_start − v_start tf
        let target = [
            ends.start.a - linear.eval(0.0),
            ends.end.a - linear.eval(1.0),
            ends.end.v - v0 - velocity.eval(1.0),
            ends.end.x - x0 - v0 * tf - position.eval(1.0),
        ];
        // the series above are integrals from rest at 0; the cart starts at (x0, v0), a
        // polynomial of the same degree reproduced exactly by interpolation
        let (velocity, position) = if x0 == 0.0 && v0 == 0.0 {
            (velocity, position)
        } else {
            let k = |s: &Chebyshev| s.coefficients().len().max(2) - 1;
            (
                Chebyshev::interpolate(|tau| velocity.eval(tau) + v0, k(&velocity)),
                Chebyshev::interpolate(|tau| position.eval(tau) + x0 + v0 * tf * tau, k(&position)),
            )
        };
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
                let ul = linear.eval(t / tf);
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
            linear: linear.clone(),
            cart: [position, velocity, linear.clone(), jerk],
            target,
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
        lambda * self.linear.eval(t / self.tf)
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
