//! The cart as a body (`docs/theory.md` §10.3): a cart of mass `M_c` (kg) driven by a horizontal
//! force F (N) against viscous friction `b_x x0'`, carrying a chain whose link k has first moment
//! `h_k` (kg m) about its joint of everything beyond it. Newton on the whole system gives the
//! exact inverse dynamics (T10.20)
//!
//! ```text
//! F = (M_c + Σ m_k) x0'' + b_x x0' + Σ_k h_k (θ_k'' cos θ_k − θ_k'² sin θ_k)
//! ```
//!
//! and its linearisation about rest (T10.21), `F ≈ (M_c + Σ m_k) x0'' + b_x x0' + hᵀ θ''`, which
//! is linear in a design's coefficients.

use serde::Serialize;

use crate::error::CoreError;
use crate::plant::CartForceModel;

/// A cart with a mass and viscous friction on its rail.
///
/// ```
/// use sta_core::chain::Cart;
/// let cart = Cart::new(1.0, 0.2)?;
/// // at rest and upright, the force is the whole mass times the acceleration plus friction
/// let f = cart.force(0.1, &[0.05], &[0.0], &[0.0], &[0.0], 0.5, 2.0);
/// assert!((f - (1.1 * 2.0 + 0.2 * 0.5)).abs() < 1e-15);
/// assert!(Cart::new(-1.0, 0.0).is_err() && Cart::new(1.0, f64::NAN).is_err());
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cart {
    mass: f64,
    friction: f64,
}

impl Cart {
    /// A cart of `mass` (kg, ≥ 0) with viscous friction `friction` (N s/m, ≥ 0). A massless,
    /// frictionless cart is allowed: the force is then the chain's reaction alone.
    pub fn new(mass: f64, friction: f64) -> Result<Self, CoreError> {
        Ok(Self {
            mass: non_negative("cart mass", mass)?,
            friction: non_negative("cart friction", friction)?,
        })
    }

    /// The cart's own mass `M_c`, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The viscous friction coefficient `b_x`, N s/m.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// (T10.20): the force (N) that gives the cart acceleration `u` (m/s²) at velocity `v`
    /// (m/s) while the chain of total mass `chain_mass` (kg) and first moments `h` (kg m) is at
    /// angles `q`, rates `qd` and angular accelerations `qdd`.
    #[allow(clippy::too_many_arguments)]
    pub fn force(
        &self,
        chain_mass: f64,
        h: &[f64],
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        v: f64,
        u: f64,
    ) -> f64 {
        let chain: f64 = (0..h.len())
            .map(|k| {
                let (s, c) = q[k].sin_cos();
                h[k] * (qdd[k] * c - qd[k] * qd[k] * s)
            })
            .sum();
        (self.mass + chain_mass) * u + self.friction * v + chain
    }

    /// (T10.21): the linear force model of this cart under a chain of total mass `chain_mass`
    /// (kg) and first moments `h` (kg m).
    pub fn force_model(&self, chain_mass: f64, h: &[f64]) -> CartForceModel {
        CartForceModel {
            mass: self.mass + chain_mass,
            friction: self.friction,
            coupling: h.to_vec(),
        }
    }
}

/// Checks that `value` is finite and not negative.
fn non_negative(name: &'static str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be a finite number",
        });
    }
    if value < 0.0 {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must not be negative",
        });
    }
    Ok(value)
}
