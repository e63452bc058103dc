//! The first-order system the shooting design integrates (`docs/theory.md` (T8.1), (T8.7)): the
//! plant's exact model `x = (q, q')`, `x' = (q', a(q, q', u))`, or the same with the
//! sensitivity to a common length factor carried alongside for the robust design ([`robust`]).
//!
//! [`robust`]: super::robust

use std::sync::Arc;

use sta_core::Plant;

/// A first-order system `x' = f(x, u)` driven by the cart acceleration `u`, with its Jacobian.
pub(crate) trait Dynamics: Send + Sync {
    /// State dimension `m`.
    fn dim(&self) -> usize;
    /// Writes `f(x, u)` into `dx`.
    fn rhs(&self, x: &[f64], u: f64, dx: &mut [f64]);
    /// Writes `A = ∂f/∂x` (row-major `m×m`) and `b = ∂f/∂u` (length `m`).
    fn jacobian(&self, x: &[f64], u: f64, a: &mut [f64], b: &mut [f64]);
    /// Whether the state counts as fallen (a link at 90° from its rest position).
    fn fallen(&self, x: &[f64]) -> bool;
}

/// The plant's exact model (T7.1) as a first-order system, `x = (q, q')`.
pub(crate) struct PlantDynamics {
    pub plant: Arc<dyn Plant>,
    n: usize,
}

impl PlantDynamics {
    pub fn new(plant: Arc<dyn Plant>) -> Self {
        let n = plant.coordinates();
        Self { plant, n }
    }
}

impl Dynamics for PlantDynamics {
    fn dim(&self) -> usize {
        2 * self.n
    }

    #[inline]
    fn rhs(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        let n = self.n;
        dx[..n].copy_from_slice(&x[n..2 * n]);
        self.plant
            .acceleration(&x[..n], &x[n..2 * n], u, &mut dx[n..2 * n]);
    }

    fn jacobian(&self, x: &[f64], u: f64, a: &mut [f64], b: &mut [f64]) {
        let n = self.n;
        let m = 2 * n;
        let mut dq = [0.0; 64];
        let mut dqd = [0.0; 64];
        let mut du = [0.0; 8];
        self.plant.jacobian(
            &x[..n],
            &x[n..m],
            u,
            &mut dq[..n * n],
            &mut dqd[..n * n],
            &mut du[..n],
        );
        a[..m * m].fill(0.0);
        b[..m].fill(0.0);
        for i in 0..n {
            a[i * m + n + i] = 1.0;
            for j in 0..n {
                a[(n + i) * m + j] = dq[i * n + j];
                a[(n + i) * m + n + j] = dqd[i * n + j];
            }
            b[n + i] = du[i];
        }
    }

    fn fallen(&self, x: &[f64]) -> bool {
        self.plant.fallen(&x[..self.n])
    }
}
