//! The robust variant (`docs/theory.md` (T8.7)): the final state made insensitive, to first
//! order, to a common relative error `ε` in every length (equivalently in `g`).
//!
//! With `q(t; ε)` the motion of the plant whose lengths are multiplied by `1 + ε`, the
//! sensitivity `r = ∂q/∂ε` at `ε = 0` obeys the variational equation
//! `r'' = ∂a/∂q r + ∂a/∂q' r' + ∂a/∂ε` along the nominal motion, from `r(0) = r'(0) = 0`.
//! Carrying `(r, r')` as more state, the augmented system `X = (q, q', r, r')` of dimension
//! `4n` is shot exactly like the plant (T8.2), and its rest conditions at `tf` say both that the
//! nominal plant ends at rest and that a slightly longer or shorter one does too, to first
//! order.
//!
//! **`∂a/∂ε` in closed form.** A plant whose only dimensional parameters are its lengths and
//! `g` (a chain of point masses, the pendulum) obeys, by dimensional analysis,
//! `a_f(q, q', u) = a(q, √f q', u)/f` for lengths scaled by `f` (the inertia terms scale as `f²`,
//! gravity and the cart's push as `f`), so `∂a/∂ε = −a + ½ (∂a/∂q') q'` (T8.7): no difference
//! quotient, hence no rounding noise in the right-hand side, which the residual integrations at
//! rtol 1e-13 would otherwise chase with ever smaller steps. The identity is checked against a
//! central difference of the plants with factors `1 ± h` when the system is built; a plant for
//! which it fails (another dimensional parameter, e.g. a damping rate) uses that central
//! difference instead.
//!
//! **The Jacobian.** `∂f/∂X` has the plant's Jacobian `J = (∂a/∂q, ∂a/∂q')` on the diagonal
//! blocks (the `r`-part is linear in `(r, r')`), and the `q`-part of the `r` rows,
//! `∂/∂(q, q', u) [J (r, r') + ∂a/∂ε]`, is, by the symmetry of second derivatives, the
//! derivative of `J` (and of `∂a/∂u`) in the single direction `z = (r, r' + ½ q')` minus
//! `(∂a/∂q, ½ ∂a/∂q')` (`−∂a/∂u` for `u`): one central difference of the plant's Jacobian
//! along `z`, not `4n + 1` differences of the whole right-hand side.

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use sta_core::{Plant, MAX_COORDINATES};

use super::dynamics::Dynamics;
use super::error::ShootingError;

/// Scratch for `n×n` blocks of the plant's Jacobian.
const BLOCK: usize = MAX_COORDINATES * MAX_COORDINATES;

/// How `∂a/∂ε` is evaluated.
enum LengthDerivative {
    /// The scaling identity `∂a/∂ε = −a + ½ (∂a/∂q') q'` (verified on the plant).
    Scaling,
    /// A central difference of the plants with length factors `1 ± step`.
    Difference {
        longer: Arc<dyn Plant>,
        shorter: Arc<dyn Plant>,
        step: f64,
    },
}

/// The plant with its length sensitivity, `X = (q, q', r, r')`.
pub(crate) struct RobustDynamics {
    plant: Arc<dyn Plant>,
    length: LengthDerivative,
    n: usize,
}

/// The plant's Jacobian at one point: `∂a/∂q`, `∂a/∂q'` (row-major `n×n`) and `∂a/∂u`.
struct PlantJacobian {
    dq: [f64; BLOCK],
    dqd: [f64; BLOCK],
    du: [f64; MAX_COORDINATES],
}

impl PlantJacobian {
    /// Adds `(plus − minus) / (2 h)`, the central difference of two Jacobians a step `h` apart,
    /// to the sensitivity rows `r''` of the augmented Jacobian of `n` coordinates (`a`
    /// row-major `4n × 4n`, `b`).
    fn add_central_difference(
        plus: &Self,
        minus: &Self,
        h: f64,
        n: usize,
        a: &mut [f64],
        b: &mut [f64],
    ) {
        let m = 4 * n;
        let inv = 0.5 / h;
        for i in 0..n {
            for j in 0..n {
                let k = i * n + j;
                a[(3 * n + i) * m + j] += (plus.dq[k] - minus.dq[k]) * inv;
                a[(3 * n + i) * m + n + j] += (plus.dqd[k] - minus.dqd[k]) * inv;
            }
            b[3 * n + i] += (plus.du[i] - minus.du[i]) * inv;
        }
    }

    fn at(plant: &dyn Plant, q: &[f64], qd: &[f64], u: f64) -> Self {
        let n = q.len();
        let mut j = Self {
            dq: [0.0; BLOCK],
            dqd: [0.0; BLOCK],
            du: [0.0; MAX_COORDINATES],
        };
        plant.jacobian(
            q,
            qd,
            u,
            &mut j.dq[..n * n],
            &mut j.dqd[..n * n],
            &mut j.du[..n],
        );
        j
    }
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
        if n > MAX_COORDINATES {
            return Err(ShootingError::InvalidInput {
                name: "robust",
                value: n as f64,
                reason: "the plant has more coordinates than the robust design supports",
            });
        }
        let difference = LengthDerivative::Difference {
            longer,
            shorter,
            step,
        };
        let mut dynamics = Self {
            plant,
            length: difference,
            n,
        };
        if dynamics.scaling_holds() {
            dynamics.length = LengthDerivative::Scaling;
        }
        Ok(dynamics)
    }

    /// Whether the closed form `−a + ½ (∂a/∂q') q'` agrees with the central difference of the
    /// scaled plants at a few states away from rest (to 1e-6 relative: the difference itself is
    /// good to about 1e-9 there).
    fn scaling_holds(&self) -> bool {
        let n = self.n;
        let mut closed = [0.0; MAX_COORDINATES];
        let mut difference = [0.0; MAX_COORDINATES];
        for (k, u) in [(1.0, 0.7), (-0.6, -2.3), (0.25, 4.1)] {
            let q: Vec<f64> = (0..n).map(|i| k * 0.3 * (i as f64 + 1.0).sqrt()).collect();
            let qd: Vec<f64> = (0..n)
                .map(|i| k * 0.8 * if i % 2 == 0 { 1.0 } else { -0.5 })
                .collect();
            let jac = PlantJacobian::at(&*self.plant, &q, &qd, u);
            self.length_derivative(&q, &qd, u, &jac, &mut difference[..n]);
            let mut a = [0.0; MAX_COORDINATES];
            self.plant.acceleration(&q, &qd, u, &mut a[..n]);
            let mut scale = 1.0_f64;
            for i in 0..n {
                let mut v = -a[i];
                for j in 0..n {
                    v += 0.5 * jac.dqd[i * n + j] * qd[j];
                }
                closed[i] = v;
                scale = scale.max(a[i].abs());
            }
            // written as "all agree" so that a NaN anywhere counts as disagreement
            let agree = (0..n).all(|i| (closed[i] - difference[i]).abs() <= 1e-6 * scale);
            if !agree {
                return false;
            }
        }
        true
    }

    /// `∂a/∂ε` at `(q, q', u)` into `out`, given the plant's Jacobian there.
    #[inline]
    fn length_derivative(
        &self,
        q: &[f64],
        qd: &[f64],
        u: f64,
        jac: &PlantJacobian,
        out: &mut [f64],
    ) {
        let n = self.n;
        match &self.length {
            LengthDerivative::Scaling => {
                self.plant.acceleration(q, qd, u, out);
                for i in 0..n {
                    let mut v = -out[i];
                    for j in 0..n {
                        v += 0.5 * jac.dqd[i * n + j] * qd[j];
                    }
                    out[i] = v;
                }
            }
            LengthDerivative::Difference {
                longer,
                shorter,
                step,
            } => {
                let (mut plus, mut minus) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                longer.acceleration(q, qd, u, &mut plus[..n]);
                shorter.acceleration(q, qd, u, &mut minus[..n]);
                for i in 0..n {
                    out[i] = (plus[i] - minus[i]) / (2.0 * step);
                }
            }
        }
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
        let jac = PlantJacobian::at(&*self.plant, q, qd, u);
        dx[..n].copy_from_slice(qd);
        self.plant.acceleration(q, qd, u, &mut dx[n..2 * n]);
        dx[2 * n..3 * n].copy_from_slice(rd);
        let mut s = [0.0; MAX_COORDINATES];
        match self.length {
            // −a + ½ (∂a/∂q') q', with the a just computed
            LengthDerivative::Scaling => {
                for i in 0..n {
                    let mut v = -dx[n + i];
                    for j in 0..n {
                        v += 0.5 * jac.dqd[i * n + j] * qd[j];
                    }
                    s[i] = v;
                }
            }
            LengthDerivative::Difference { .. } => {
                self.length_derivative(q, qd, u, &jac, &mut s[..n]);
            }
        }
        for i in 0..n {
            let mut v = s[i];
            for j in 0..n {
                v += jac.dq[i * n + j] * r[j] + jac.dqd[i * n + j] * rd[j];
            }
            dx[3 * n + i] = v;
        }
    }

    fn jacobian(&self, x: &[f64], u: f64, a: &mut [f64], b: &mut [f64]) {
        let n = self.n;
        let m = 4 * n;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        let (r, rd) = (&x[2 * n..3 * n], &x[3 * n..4 * n]);
        let jac = PlantJacobian::at(&*self.plant, q, qd, u);
        a[..m * m].fill(0.0);
        b[..m].fill(0.0);
        // the plant's own blocks: (q, q') rows, and the r rows' dependence on (r, r')
        for i in 0..n {
            a[i * m + n + i] = 1.0;
            a[(2 * n + i) * m + 3 * n + i] = 1.0;
            for j in 0..n {
                let (gq, gqd) = (jac.dq[i * n + j], jac.dqd[i * n + j]);
                a[(n + i) * m + j] = gq;
                a[(n + i) * m + n + j] = gqd;
                a[(3 * n + i) * m + 2 * n + j] = gq;
                a[(3 * n + i) * m + 3 * n + j] = gqd;
            }
            b[n + i] = jac.du[i];
        }
        // the r rows' dependence on (q, q', u): the derivative of J along z
        let scaling = matches!(self.length, LengthDerivative::Scaling);
        let mut z = [0.0; 2 * MAX_COORDINATES];
        for i in 0..n {
            z[i] = r[i];
            z[n + i] = rd[i] + if scaling { 0.5 * qd[i] } else { 0.0 };
        }
        let size = z[..2 * n].iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        if size > 0.0 {
            let scale = x[..2 * n].iter().fold(1.0_f64, |s, v| s.max(v.abs()));
            let delta = f64::EPSILON.cbrt() * scale / size;
            let shifted = |sign: f64| {
                let (mut qs, mut qds) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                for i in 0..n {
                    qs[i] = q[i] + sign * delta * z[i];
                    qds[i] = qd[i] + sign * delta * z[n + i];
                }
                PlantJacobian::at(&*self.plant, &qs[..n], &qds[..n], u)
            };
            PlantJacobian::add_central_difference(&shifted(1.0), &shifted(-1.0), delta, n, a, b);
        }
        match &self.length {
            LengthDerivative::Scaling => {
                for i in 0..n {
                    for j in 0..n {
                        a[(3 * n + i) * m + j] -= jac.dq[i * n + j];
                        a[(3 * n + i) * m + n + j] -= 0.5 * jac.dqd[i * n + j];
                    }
                    b[3 * n + i] -= jac.du[i];
                }
            }
            LengthDerivative::Difference {
                longer,
                shorter,
                step,
            } => {
                // ∂/∂x (∂a/∂ε) = ∂/∂ε (∂a/∂x): the scaled plants' Jacobians
                let plus = PlantJacobian::at(&**longer, q, qd, u);
                let minus = PlantJacobian::at(&**shorter, q, qd, u);
                PlantJacobian::add_central_difference(&plus, &minus, *step, n, a, b);
            }
        }
    }

    fn fallen(&self, x: &[f64]) -> bool {
        self.plant.fallen(&x[..self.n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{Chain, Orientation};

    fn chain(orientation: Orientation) -> Arc<dyn Plant> {
        Arc::new(
            Chain::new(vec![1.0, 0.7], vec![1.0, 0.5])
                .unwrap()
                .with_orientation(orientation),
        )
    }

    fn difference(plant: &Arc<dyn Plant>) -> RobustDynamics {
        let step = f64::EPSILON.cbrt();
        RobustDynamics {
            plant: plant.clone(),
            length: LengthDerivative::Difference {
                longer: plant.with_length_factor(1.0 + step).unwrap(),
                shorter: plant.with_length_factor(1.0 - step).unwrap(),
                step,
            },
            n: plant.coordinates(),
        }
    }

    const X: [f64; 8] = [0.3, -0.2, 0.5, 0.1, 0.7, -0.4, 0.2, 0.9];

    /// A chain has no dimensional parameter but its lengths and g: the closed form is used,
    /// and it agrees with the difference of the scaled plants.
    #[test]
    fn chains_use_the_scaling_identity() {
        for o in [Orientation::Inverted, Orientation::Hanging] {
            let plant = chain(o);
            let closed = RobustDynamics::new(plant.clone()).unwrap();
            assert!(matches!(closed.length, LengthDerivative::Scaling));
            let (mut a, mut b) = ([0.0; 8], [0.0; 8]);
            closed.rhs(&X, 1.3, &mut a);
            difference(&plant).rhs(&X, 1.3, &mut b);
            for i in 0..8 {
                assert!(
                    (a[i] - b[i]).abs() < 1e-8 * a[i].abs().max(1.0),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    /// The Jacobian (closed-form blocks and one directional difference) against central
    /// differences of the whole right-hand side, for both ways of evaluating `∂a/∂ε`.
    #[test]
    fn jacobian_matches_differences_of_the_rhs() {
        let plant = chain(Orientation::Inverted);
        for dynamics in [
            RobustDynamics::new(plant.clone()).unwrap(),
            difference(&plant),
        ] {
            let (m, u) = (8, 1.3);
            let (mut a, mut b) = (vec![0.0; m * m], vec![0.0; m]);
            dynamics.jacobian(&X, u, &mut a, &mut b);
            let h = 1e-5;
            let (mut plus, mut minus) = ([0.0; 8], [0.0; 8]);
            for j in 0..=m {
                let (mut xp, mut xm) = (X, X);
                let (mut up, mut um) = (u, u);
                if j < m {
                    xp[j] += h;
                    xm[j] -= h;
                } else {
                    up += h;
                    um -= h;
                }
                dynamics.rhs(&xp, up, &mut plus);
                dynamics.rhs(&xm, um, &mut minus);
                for i in 0..m {
                    let fd = (plus[i] - minus[i]) / (2.0 * h);
                    let got = if j < m { a[i * m + j] } else { b[i] };
                    assert!(
                        (fd - got).abs() < 1e-5 * fd.abs().max(1.0),
                        "({i}, {j}): {fd} vs {got}"
                    );
                }
            }
        }
    }
}
