//! Objectives that spend the freedom left after the conditions (`docs/theory.md` (T4.4)).
//!
//! When an ansatz has more coefficients than independent conditions, the coefficients are
//! `c = c_p + N z` (particular solution plus null space of `A`), and a quadratic objective
//! `cᵀ Q c` fixes `z`. This module gives the quadratic ones the core can solve by itself
//! (least acceleration energy); linear programs such as least peak acceleration live in the
//! optimisation crate.

use nalgebra::DMatrix;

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
    let n = ansatz.len();
    let rule = GaussLegendre::new(ansatz.quadrature_nodes().max(n + 8));
    let mut q = DMatrix::zeros(n, n);
    let mut row = vec![0.0; n];
    for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
        kinematics.row(ansatz, quantity, t, &mut row);
        let r = nalgebra::DVector::from_column_slice(&row);
        q.ger(w * kinematics.tf, &r, &r, 1.0);
    }
    q
}
