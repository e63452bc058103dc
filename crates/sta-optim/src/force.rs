//! The force on the cart as a row of the coefficients (`docs/theory.md` §10.3, (T10.21),
//! (T10.24)–(T10.25)): on the linear model `F(τ) = mass·x0''(τ) + friction·x0'(τ) +
//! Σ_i coupling_i q_i''(τ)`, each term a linear functional of the coefficients (the cart rows
//! (T7.4), the coordinate rows (T7.5)), so `|F| ≤ F_max` is two rows per grid point, like every
//! other limit, and `∫ F² dt` a quadratic objective ([`ForceEnergy`]).

use nalgebra::{DMatrix, DVector};
use sta_core::quadrature::GaussLegendre;
use sta_core::{Ansatz, CartForceModel, CartQuantity, Kinematics};

/// Writes the row `r` with `F(τ) = r·c` (N) on the linear force model into `out`.
pub(crate) fn force_row(
    kin: &Kinematics,
    ansatz: &dyn Ansatz,
    model: &CartForceModel,
    tau: f64,
    out: &mut [f64],
) {
    let n = ansatz.len();
    let mut part = vec![0.0; n];
    kin.row(ansatz, CartQuantity::Acceleration, tau, out);
    for v in out[..n].iter_mut() {
        *v *= model.mass;
    }
    if model.friction != 0.0 {
        kin.row(ansatz, CartQuantity::Velocity, tau, &mut part);
        for (o, p) in out[..n].iter_mut().zip(&part) {
            *o += model.friction * p;
        }
    }
    for (i, &h) in model
        .coupling
        .iter()
        .enumerate()
        .take(kin.coordinates.len())
    {
        kin.coordinate_row(ansatz, i, 2, tau, &mut part);
        for (o, p) in out[..n].iter_mut().zip(&part) {
            *o += h * p;
        }
    }
}

/// Least force energy `∫₀^tf F(t)² dt` on the linear force model (T10.25), N² s: the copper loss
/// a motor's current follows. A quadratic objective of the coefficients, set on a
/// [`LinearDesign`](sta_core::LinearDesign) like any other or chosen by name
/// ([`Objective::ForceEnergy`](crate::Objective::ForceEnergy)).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceEnergy {
    /// The plant's force model (`Plant::cart_force_model`).
    pub model: CartForceModel,
}

impl sta_core::Objective for ForceEnergy {
    fn name(&self) -> String {
        "force-energy".into()
    }

    /// `tf ∫₀¹ r_F r_Fᵀ dτ` by Gauss–Legendre quadrature, exact for a polynomial basis.
    fn hessian(&self, kin: &Kinematics, ansatz: &dyn Ansatz) -> DMatrix<f64> {
        let n = ansatz.len();
        let rule = GaussLegendre::new(ansatz.quadrature_nodes().max(n + 8));
        let mut q = DMatrix::zeros(n, n);
        let mut row = vec![0.0; n];
        for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
            force_row(kin, ansatz, &self.model, t, &mut row);
            let r = DVector::from_column_slice(&row);
            q.ger(w * kin.tf, &r, &r, 1.0);
        }
        q
    }
}
