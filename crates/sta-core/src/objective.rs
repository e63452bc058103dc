//! Objectives that spend the freedom left after the conditions (`docs/theory.md` (T4.4)).
//!
//! When an ansatz has more coefficients than independent conditions, the coefficients are
//! `c = c_p + N z` (particular solution plus null space of `A`), and a quadratic objective
//! `cᵀ Q c` fixes `z`. This module gives the quadratic ones the core can solve by itself
//! (least acceleration energy); linear programs such as least peak acceleration live in the
//! optimisation crate.

use nalgebra::{DMatrix, DVector};

use crate::ansatz::Ansatz;
use crate::kinematics::{CartQuantity, Kinematics};
use crate::quadrature::GaussLegendre;

/// A convex quadratic objective `cᵀ Q c` on the coefficients.
pub trait Objective: Send + Sync {
    /// Name for reports (`accel-energy`).
    fn name(&self) -> String;

    /// The symmetric positive semi-definite matrix `Q`.
    fn hessian(&self, kinematics: &Kinematics, ansatz: &dyn Ansatz) -> DMatrix<f64>;
}

/// Least acceleration energy `∫₀^tf x0''(t)² dt = tf ∫₀¹ x0''(τ)² dτ`, m²/s³.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AccelerationEnergy;

impl Objective for AccelerationEnergy {
    fn name(&self) -> String {
        "accel-energy".into()
    }

    fn hessian(&self, kinematics: &Kinematics, ansatz: &dyn Ansatz) -> DMatrix<f64> {
        gram(kinematics, ansatz, CartQuantity::Acceleration)
    }
}

/// `tf ∫₀¹ r(τ) r(τ)ᵀ dτ` for the row `r` of a cart quantity, by Gauss–Legendre quadrature
/// with enough nodes to be exact for a polynomial basis.
pub fn gram(kinematics: &Kinematics, ansatz: &dyn Ansatz, quantity: CartQuantity) -> DMatrix<f64> {
    quadratic_of(
        ansatz,
        kinematics.tf,
        |t, row| kinematics.row(ansatz, quantity, t, row),
        |_| 0.0,
    )
    .q
}

/// `∫₀^tf (r·c + f)² dt = cᵀ Q c + 2 bᵀ c + e` of a quantity given by its row `r(τ)` in the
/// coefficients and a part `f(τ)` no coefficient carries (SI units of the quantity squared
/// times s).
#[derive(Debug, Clone, PartialEq)]
pub struct Quadratic {
    /// `Q = tf ∫₀¹ r rᵀ dτ`.
    pub q: DMatrix<f64>,
    /// `b = tf ∫₀¹ r f dτ`.
    pub b: DVector<f64>,
    /// `e = tf ∫₀¹ f² dτ`.
    pub e: f64,
}

impl Quadratic {
    /// The objective's value at `c`.
    pub fn value(&self, c: &DVector<f64>) -> f64 {
        c.dot(&(&self.q * c)) + 2.0 * self.b.dot(c) + self.e
    }
}

/// [`Quadratic`] of the row map `row(τ, out)` (out of length `ansatz.len()`) and the free part
/// `f(τ)`, by the quadrature of [`gram`] (a time-varying map such as the hoisting crane's
/// trolley (T11.22) is sampled on the same nodes as a constant-coefficient one).
pub fn quadratic_of(
    ansatz: &dyn Ansatz,
    tf: f64,
    mut row: impl FnMut(f64, &mut [f64]),
    mut f: impl FnMut(f64) -> f64,
) -> Quadratic {
    let n = ansatz.len();
    let rule = GaussLegendre::new(ansatz.quadrature_nodes().max(n + 8));
    let mut q = DMatrix::zeros(n, n);
    let (mut b, mut e) = (DVector::zeros(n), 0.0);
    let mut r = vec![0.0; n];
    for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
        row(t, &mut r);
        let r = DVector::from_column_slice(&r);
        q.ger(w * tf, &r, &r, 1.0);
        let v = f(t);
        if v != 0.0 {
            b.axpy(w * tf * v, &r, 1.0);
            e += w * tf * v * v;
        }
    }
    Quadratic { q, b, e }
}
