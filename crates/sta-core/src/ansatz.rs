//! The [`Ansatz`] trait: a finite family of basis functions for α (`docs/theory.md` (T4.1)).
//!
//! α(τ) = Σ_k c_k φ_k(τ), τ = t/tf ∈ [0, 1], coefficients `c_k` in metres. An implementation
//! gives the basis and its τ-derivatives of any order; everything else has a default: integrals
//! by Gauss–Legendre quadrature, antiderivatives for the cart position (T2.3), no extra
//! conditions. Override a default where a closed form is cheaper or more exact.
//!
//! A new basis in a few lines:
//!
//! ```
//! use sta_core::{Ansatz, CartMotion, LinearDesign, Move, Pendulum};
//!
//! /// α = Σ c_k τ^(k+3) (1 − τ)^3: meets the six end conditions (T2.4) by construction.
//! struct Bump(usize);
//!
//! impl Ansatz for Bump {
//!     fn name(&self) -> String { format!("bump:{}", self.0) }
//!     fn len(&self) -> usize { self.0 }
//!     fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
//!         // derivatives by the product rule on p(τ) = τ^(k+3), r(τ) = (1−τ)^3
//!         for (k, o) in out.iter_mut().enumerate().take(self.0) {
//!             *o = sta_core::bases::product_derivative(
//!                 |j| sta_core::bases::monomial_derivative(k + 3, j, tau),
//!                 |j| sta_core::bases::monomial_derivative(3, j, 1.0 - tau) * if j % 2 == 1 { -1.0 } else { 1.0 },
//!                 order,
//!             );
//!         }
//!     }
//! }
//!
//! let protocol = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Bump(2)).solve()?;
//! // the six end conditions were met identically, the two integral conditions fixed c
//! assert_eq!(protocol.report().identically_met.len(), 6);
//! assert!((protocol.cart(6.0).position - 2.0).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use crate::condition::{Condition, Functional, Weight};
use crate::quadrature::GaussLegendre;

/// A basis `φ_k(τ)`, k = 0..len, for the auxiliary function α.
///
/// Only [`name`](Ansatz::name), [`len`](Ansatz::len) and [`basis`](Ansatz::basis) are required.
pub trait Ansatz: Send + Sync {
    /// Short name, as the CLI spells it (`poly7`, `poly:9`, `fourier:8`).
    fn name(&self) -> String;

    /// Number of coefficients `n`.
    fn len(&self) -> usize;

    /// `true` when the basis has no functions.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes `d^order φ_k / dτ^order` at `tau` into `out[k]`, k = 0..len.
    fn basis(&self, tau: f64, order: usize, out: &mut [f64]);

    /// Writes `∫₀¹ w(τ) φ_k^(order)(τ) dτ` into `out[k]`.
    ///
    /// Default: Gauss–Legendre with [`quadrature_nodes`](Ansatz::quadrature_nodes) nodes.
    fn integrals(&self, weight: &Weight, order: usize, out: &mut [f64]) {
        quadrature_integrals(self, weight, order, self.quadrature_nodes(), out);
    }

    /// Nodes used by the default quadratures (exact for polynomial integrands of degree
    /// `2·nodes − 1`). Default 64.
    fn quadrature_nodes(&self) -> usize {
        64
    }

    /// Writes `∫₀^τ φ_k(s) ds` into `first[k]` and `∫₀^τ (τ − s) φ_k(s) ds` into `second[k]`:
    /// the antiderivatives the cart velocity and position (T2.2)–(T2.3) need.
    ///
    /// Default: Gauss–Legendre on `[0, τ]`.
    fn antiderivatives(&self, tau: f64, first: &mut [f64], second: &mut [f64]) {
        let n = self.len();
        first[..n].iter_mut().for_each(|v| *v = 0.0);
        second[..n].iter_mut().for_each(|v| *v = 0.0);
        let rule = GaussLegendre::new(self.quadrature_nodes());
        let mut buf = vec![0.0; n];
        for (&u, &w) in rule.nodes().iter().zip(rule.weights()) {
            self.basis(tau * u, 0, &mut buf);
            for k in 0..n {
                first[k] += w * tau * buf[k];
                second[k] += w * tau * tau * (1.0 - u) * buf[k];
            }
        }
    }

    /// Conditions the family imposes beyond those of the move (e.g. the higher end derivatives
    /// of `poly:N`, (T4.9)). Default: none.
    fn extra_conditions(&self) -> Vec<Condition> {
        Vec::new()
    }

    /// α's coefficients in powers of τ (metres), when the basis is polynomial and the
    /// conversion is numerically faithful; `None` otherwise (the default).
    fn monomial_coefficients(&self, _c: &[f64]) -> Option<Vec<f64>> {
        None
    }

    /// `Σ c_k φ_k^(order)(τ)`.
    fn eval(&self, c: &[f64], tau: f64, order: usize) -> f64 {
        with_buffer(self.len(), |buf| {
            self.basis(tau, order, buf);
            buf.iter().zip(c).map(|(a, b)| a * b).sum()
        })
    }
}

/// Runs `f` with a zeroed scratch slice of length `n`, on the stack when it is small.
pub(crate) fn with_buffer<R>(n: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    if n <= 64 {
        let mut buf = [0.0; 64];
        f(&mut buf[..n])
    } else {
        let mut buf = vec![0.0; n];
        f(&mut buf)
    }
}

macro_rules! forward_ansatz {
    ($($ty:ty),*) => {$(
        impl<A: Ansatz + ?Sized> Ansatz for $ty {
            fn name(&self) -> String { (**self).name() }
            fn len(&self) -> usize { (**self).len() }
            fn basis(&self, tau: f64, order: usize, out: &mut [f64]) { (**self).basis(tau, order, out) }
            fn integrals(&self, weight: &Weight, order: usize, out: &mut [f64]) {
                (**self).integrals(weight, order, out)
            }
            fn quadrature_nodes(&self) -> usize { (**self).quadrature_nodes() }
            fn antiderivatives(&self, tau: f64, first: &mut [f64], second: &mut [f64]) {
                (**self).antiderivatives(tau, first, second)
            }
            fn extra_conditions(&self) -> Vec<Condition> { (**self).extra_conditions() }
            fn monomial_coefficients(&self, c: &[f64]) -> Option<Vec<f64>> { (**self).monomial_coefficients(c) }
            fn eval(&self, c: &[f64], tau: f64, order: usize) -> f64 { (**self).eval(c, tau, order) }
        }
    )*};
}

forward_ansatz!(Box<A>, Arc<A>, &A);

// How a condition reads an ansatz lives beside the trait, so that conditions stay plain data
// that the trait's `extra_conditions` can name.
impl Condition {
    /// The row `ℓ(φ_k)`, k = 0..n, of this condition for `ansatz`.
    pub fn row(&self, ansatz: &dyn Ansatz, out: &mut [f64]) {
        match &self.functional {
            Functional::Point { tau, order } => ansatz.basis(*tau, *order, out),
            Functional::Integral { weight, order } => ansatz.integrals(weight, *order, out),
        }
    }

    /// A size against which this condition's row counts as zero: the largest `|w φ_k^(j)|` over
    /// a grid of `[0, 1]`. A row far below it is one the ansatz meets identically, whatever the
    /// natural scale of other rows (high end derivatives of monomials are huge).
    pub fn natural_scale(&self, ansatz: &dyn Ansatz) -> f64 {
        let (order, weight) = match &self.functional {
            Functional::Point { order, .. } => (*order, None),
            Functional::Integral { weight, order } => (*order, Some(weight)),
        };
        let mut buf = vec![0.0; ansatz.len()];
        let mut m: f64 = 0.0;
        for i in 0..=16 {
            let t = i as f64 / 16.0;
            ansatz.basis(t, order, &mut buf);
            let w = weight.map_or(1.0, |w| w.eval(t).abs());
            m = buf.iter().fold(m, |m, v| m.max(w * v.abs()));
        }
        m
    }

    /// `ℓ(α) − target` for coefficients `c`.
    pub fn residual(&self, ansatz: &dyn Ansatz, c: &[f64]) -> f64 {
        let mut row = vec![0.0; ansatz.len()];
        self.row(ansatz, &mut row);
        row.iter().zip(c).map(|(a, b)| a * b).sum::<f64>() - self.target
    }
}

/// `∫₀¹ w(τ) φ_k^(order)(τ) dτ` for every k by an `nodes`-point Gauss–Legendre rule: the
/// default behind [`Ansatz::integrals`].
pub fn quadrature_integrals(
    ansatz: &(impl Ansatz + ?Sized),
    weight: &Weight,
    order: usize,
    nodes: usize,
    out: &mut [f64],
) {
    let rule = GaussLegendre::new(nodes + weight.extra_quadrature_nodes());
    let n = ansatz.len();
    out[..n].iter_mut().for_each(|v| *v = 0.0);
    let mut buf = vec![0.0; n];
    for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
        ansatz.basis(t, order, &mut buf);
        let ww = w * weight.eval(t);
        for (o, b) in out.iter_mut().zip(&buf) {
            *o += ww * b;
        }
    }
}
