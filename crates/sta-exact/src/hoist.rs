//! The exact-model design of a hoisting move: the angle chosen, the trolley read off the
//! exact model with the rope's length l(t) given (`docs/theory.md` §11.1, (T11.13)–(T11.16)).
//!
//! The exact model `l θ'' + 2 l' θ' + g sin θ = −x0'' cos θ` (T11.1) is solved for the trolley:
//! `x0'' = −(l θ'' + 2 l' θ' + g sin θ)/cos θ` (T11.13). The angle is the linear design's
//! (T11.3) plus two terms that vanish with their first two derivatives at both ends,
//! `θ = θ_lin + c1 τ³(1−τ)³ + c2 τ³(1−τ)³(2τ−1)` (T11.14), so the load starts and ends at rest on
//! the exact model by construction; `c` solves the two conditions that the trolley ends at rest
//! at d, `∫ x0'' dt = 0` and `∫ (tf − t) x0'' dt = d` (T11.15), by Newton's method from `c = 0`.
//! The trolley's velocity and position are these integrals up to t (T11.16), by composite
//! Gauss–Legendre quadrature.

use sta_core::hoist::polynomial_derivatives;
use sta_core::quadrature::GaussLegendre;
use sta_core::{CartMotion, CartState, HoistMove, Plant};

use crate::error::{ExactError, Failure};

/// `τ³(1−τ)³` and `τ³(1−τ)³(2τ−1)`, monomial coefficients (T11.14).
const CORRECTIONS: [[f64; 8]; 2] = [
    [0.0, 0.0, 0.0, 1.0, -3.0, 3.0, -1.0, 0.0],
    [0.0, 0.0, 0.0, -1.0, 5.0, -9.0, 7.0, -2.0],
];
/// Panels and nodes per panel of the quadrature over the whole move.
const PANELS: usize = 32;
const NODES: usize = 24;
/// Newton iterations at most.
const ITERATIONS: usize = 60;
/// The angle beyond which the inversion (T11.13) is refused, rad (cos θ → 0).
const ANGLE_LIMIT: f64 = 1.4;

/// The exact-model design of a hoisting move (T11.13)–(T11.16): a [`CartMotion`] whose
/// reference is the designed angle on the exact model.
#[derive(Debug, Clone)]
pub struct HoistExactDesign {
    linear: HoistMove,
    c: [f64; 2],
    iterations: usize,
}

/// `∫_a^b f` of a pair of integrands by `PANELS` panels of `NODES`-point Gauss–Legendre.
fn integrate(a: f64, b: f64, mut f: impl FnMut(f64) -> [f64; 2]) -> [f64; 2] {
    let rule = GaussLegendre::new(NODES);
    let h = (b - a) / PANELS as f64;
    let mut sum = [0.0; 2];
    for p in 0..PANELS {
        let lo = a + p as f64 * h;
        for (&s, &w) in rule.nodes().iter().zip(rule.weights()) {
            let v = f(lo + s * h);
            sum[0] += h * w * v[0];
            sum[1] += h * w * v[1];
        }
    }
    sum
}

impl HoistExactDesign {
    /// Designs the exact-model counterpart of `linear` (same move, rope and gravity).
    pub fn solve(linear: HoistMove) -> Result<Self, ExactError> {
        let (d, tf) = (linear.movement().d(), linear.movement().tf());
        let mut design = Self {
            linear,
            c: [0.0; 2],
            iterations: 0,
        };
        let fail = |cause| ExactError::NoSolution {
            d_target: d,
            d_reached: 0.0,
            continuation_steps: 0,
            cause,
        };
        // the residuals' scales: an acceleration d/tf² over tf, and d
        let scale = [d.abs() / tf + 1e-300, d.abs() + 1e-300];
        let tolerance = 1e-13;
        let mut last = f64::INFINITY;
        for k in 0..ITERATIONS {
            let (f, jac, max_theta) = design.residuals();
            if max_theta >= ANGLE_LIMIT {
                return Err(fail(Failure::AngleLimit {
                    max_theta_deg: max_theta.to_degrees(),
                }));
            }
            let rel = (f[0] / scale[0]).abs().max((f[1] / scale[1]).abs());
            design.iterations = k;
            if rel <= tolerance {
                return Ok(design);
            }
            if k > 8 && rel >= last {
                return Err(fail(Failure::NotConverging {
                    relative_residual: rel / tolerance,
                }));
            }
            last = rel;
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if !(det.is_finite() && det != 0.0) {
                return Err(fail(Failure::Singular));
            }
            let dc = [
                (f[0] * jac[1][1] - f[1] * jac[0][1]) / det,
                (jac[0][0] * f[1] - jac[1][0] * f[0]) / det,
            ];
            design.c = [design.c[0] - dc[0], design.c[1] - dc[1]];
        }
        Err(fail(Failure::NotConverging {
            relative_residual: last / tolerance,
        }))
    }

    /// Newton iterations taken.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The correction's coefficients `c` of (T11.14), rad.
    pub fn coefficients(&self) -> [f64; 2] {
        self.c
    }

    /// The linear design it corrects.
    pub fn linear(&self) -> &HoistMove {
        &self.linear
    }

    /// The angle (T11.14) and its derivatives to the third, and the corrections' own, at t.
    fn angle(&self, t: f64) -> ([f64; 4], [[f64; 3]; 2]) {
        let tf = self.linear.movement().tf();
        let mut th = self.linear.designed_angle_jet(t);
        let mut phis = [[0.0; 3]; 2];
        if t <= 0.0 || t >= tf {
            return (th, phis);
        }
        for (i, coefficients) in CORRECTIONS.iter().enumerate() {
            let mut p = [0.0; 4];
            polynomial_derivatives(coefficients, t / tf, &mut p);
            let mut scale = 1.0;
            for (k, v) in p.iter_mut().enumerate() {
                *v *= scale;
                th[k] += self.c[i] * *v;
                scale /= tf;
            }
            phis[i] = [p[0], p[1], p[2]];
        }
        (th, phis)
    }

    /// x0'' and x0''' of (T11.13) at t, with x0'''s derivatives in c.
    fn trolley(&self, t: f64) -> (f64, f64, [f64; 2], f64) {
        let (th, phis) = self.angle(t);
        self.trolley_at(t, th, phis)
    }

    /// [`trolley`](Self::trolley) from the angle's jet and the corrections' at t.
    fn trolley_at(&self, t: f64, th: [f64; 4], phis: [[f64; 3]; 2]) -> (f64, f64, [f64; 2], f64) {
        let mut l = [0.0; 3];
        self.linear.rope().derivatives(t, &mut l);
        let g = self.linear.g();
        let (s, c) = th[0].sin_cos();
        let n = l[0] * th[2] + 2.0 * l[1] * th[1] + g * s;
        let dn = 3.0 * l[1] * th[2] + l[0] * th[3] + 2.0 * l[2] * th[1] + g * c * th[1];
        let accel = -n / c;
        let jerk = -(dn * c + n * s * th[1]) / (c * c);
        let mut grad = [0.0; 2];
        for (i, p) in phis.iter().enumerate() {
            let ni = l[0] * p[2] + 2.0 * l[1] * p[1] + g * c * p[0];
            grad[i] = -(ni * c + n * s * p[0]) / (c * c);
        }
        (accel, jerk, grad, th[0].abs())
    }

    /// The two conditions (T11.15), their Jacobian in c, and the largest |θ| at the nodes.
    fn residuals(&self) -> ([f64; 2], [[f64; 2]; 2], f64) {
        let (d, tf) = (self.linear.movement().d(), self.linear.movement().tf());
        let (mut f, mut jac, mut peak) = ([0.0, -d], [[0.0; 2]; 2], 0.0f64);
        let rule = GaussLegendre::new(NODES);
        let h = tf / PANELS as f64;
        for p in 0..PANELS {
            for (&s, &w) in rule.nodes().iter().zip(rule.weights()) {
                let t = (p as f64 + s) * h;
                let (a, _, grad, th) = self.trolley(t);
                peak = peak.max(th);
                let ww = [w * h, w * h * (tf - t)];
                for ((fr, row), wr) in f.iter_mut().zip(jac.iter_mut()).zip(ww) {
                    *fr += wr * a;
                    for (j, g) in row.iter_mut().zip(grad) {
                        *j += wr * g;
                    }
                }
            }
        }
        (f, jac, peak)
    }
}

impl CartMotion for HoistExactDesign {
    fn duration(&self) -> f64 {
        self.linear.movement().tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let (d, tf) = (self.linear.movement().d(), self.linear.movement().tf());
        if t <= 0.0 {
            return CartState::default();
        }
        if t >= tf {
            return CartState {
                position: d,
                ..CartState::default()
            };
        }
        let (acceleration, jerk, _, _) = self.trolley(t);
        // one pass for both integrals of (T11.16): x0'' is the costly part
        let [velocity, position] = integrate(0.0, t, |s| {
            let a = self.trolley(s).0;
            [a, (t - s) * a]
        });
        CartState {
            position,
            velocity,
            acceleration,
            jerk,
        }
    }

    fn acceleration(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.linear.movement().tf() {
            return 0.0;
        }
        self.trolley(t).0
    }

    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        let (th, _) = self.angle(t);
        out[0] = [th[0], th[1], th[2]];
    }

    /// The angle and the acceleration (T11.13) from one evaluation of the angle.
    fn reference_and_acceleration(&self, t: f64, out: &mut [[f64; 3]]) -> f64 {
        let (th, phis) = self.angle(t);
        out[0] = [th[0], th[1], th[2]];
        if t <= 0.0 || t >= self.linear.movement().tf() {
            return 0.0;
        }
        self.trolley_at(t, th, phis).0
    }

    fn reference_is_exact(&self) -> bool {
        true
    }

    fn plant(&self) -> &dyn Plant {
        self.linear.plant()
    }

    fn rope(&self) -> Option<&sta_core::HoistProfile> {
        Some(self.linear.rope())
    }

    fn label(&self) -> String {
        "hoist exact".into()
    }
}

#[cfg(test)]
mod tests;
