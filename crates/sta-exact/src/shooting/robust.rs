//! The robust variant (`docs/theory.md` (T8.7)): the final state made insensitive, to first
//! order, to a common relative error `ε` in every length (equivalently in `g`).
//!
//! With `q(t; ε)` the motion of the plant whose lengths are multiplied by `1 + ε`, the
//! sensitivity `r = ∂q/∂ε` at `ε = 0` obeys the variational equation
//! `r'' = ∂a/∂q r + ∂a/∂q' r' + ∂a/∂ε` along the nominal motion, from `r(0) = r'(0) = 0`.
//! Carrying `(r, r')` as more state, the augmented system `X = (q, q', r, r')` of dimension
//! `4n` is shot exactly like the plant (T8.2), and its rest conditions at `tf` say both that the
//! nominal plant ends at rest and that a slightly longer or shorter one does too, to first
//! order. `∂a/∂ε` is a central difference between the plants with factors `1 ± h`,
//! `h = ε_mach^{1/3}`; the Jacobian of the augmented system is a central difference of its
//! right-hand side (it only steers Newton's method: the conditions themselves are exact).

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use sta_core::Plant;

use super::dynamics::Dynamics;
use super::error::ShootingError;

/// The plant with its length sensitivity, `X = (q, q', r, r')`.
pub(crate) struct RobustDynamics {
    plant: Arc<dyn Plant>,
    longer: Arc<dyn Plant>,
    shorter: Arc<dyn Plant>,
    step: f64,
    n: usize,
}

impl RobustDynamics {
    /// The augmented system, or an error when the plant has no lengths to scale.
    pub fn new(plant: Arc<dyn Plant>) -> Result<Self, ShootingError> {
        let step = f64::EPSILON.cbrt();
        let scaled = |f: f64| {
            plant
                .with_length_factor(f)
                .ok_or(ShootingError::InvalidInput {
                    name: "robust",
                    value: 1.0,
                    reason: "the plant has no lengths to make the design robust to",
                })
        };
        let (longer, shorter) = (scaled(1.0 + step)?, scaled(1.0 - step)?);
        let n = plant.coordinates();
        Ok(Self {
            plant,
            longer,
            shorter,
            step,
            n,
        })
    }
}

impl Dynamics for RobustDynamics {
    fn dim(&self) -> usize {
        4 * self.n
    }

    fn rhs(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        let n = self.n;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        let (r, rd) = (&x[2 * n..3 * n], &x[3 * n..4 * n]);
        dx[..n].copy_from_slice(qd);
        self.plant.acceleration(q, qd, u, &mut dx[n..2 * n]);
        dx[2 * n..3 * n].copy_from_slice(rd);
        let (mut dq, mut dqd, mut du) = ([0.0; 64], [0.0; 64], [0.0; 8]);
        self.plant
            .jacobian(q, qd, u, &mut dq[..n * n], &mut dqd[..n * n], &mut du[..n]);
        let (mut plus, mut minus) = ([0.0; 8], [0.0; 8]);
        self.longer.acceleration(q, qd, u, &mut plus[..n]);
        self.shorter.acceleration(q, qd, u, &mut minus[..n]);
        for i in 0..n {
            let mut s = (plus[i] - minus[i]) / (2.0 * self.step);
            for j in 0..n {
                s += dq[i * n + j] * r[j] + dqd[i * n + j] * rd[j];
            }
            dx[3 * n + i] = s;
        }
    }

    fn jacobian(&self, x: &[f64], u: f64, a: &mut [f64], b: &mut [f64]) {
        let m = self.dim();
        let mut y = [0.0; 32];
        y[..m].copy_from_slice(&x[..m]);
        let (mut plus, mut minus) = ([0.0; 32], [0.0; 32]);
        let h = |v: f64| 1e-5 * v.abs().max(1.0);
        for j in 0..m {
            let (v, s) = (y[j], h(y[j]));
            y[j] = v + s;
            self.rhs(&y[..m], u, &mut plus[..m]);
            y[j] = v - s;
            self.rhs(&y[..m], u, &mut minus[..m]);
            y[j] = v;
            for i in 0..m {
                a[i * m + j] = (plus[i] - minus[i]) / (2.0 * s);
            }
        }
        let s = h(u);
        self.rhs(&y[..m], u + s, &mut plus[..m]);
        self.rhs(&y[..m], u - s, &mut minus[..m]);
        for i in 0..m {
            b[i] = (plus[i] - minus[i]) / (2.0 * s);
        }
    }

    fn fallen(&self, x: &[f64]) -> bool {
        self.plant.fallen(&x[..self.n])
    }
}
