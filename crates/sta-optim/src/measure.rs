//! True peaks on the fine check grid (`docs/theory.md` (T4.5)–(T4.6)).
//!
//! The optimisation imposes its bounds on a grid; what the cart really does is measured here
//! on a grid at least ten times finer. To make that cheap for any smooth ansatz, x0''(τ) is
//! interpolated once by a Chebyshev series (Lobatto points, doubled until the tail is at
//! rounding level: exact for polynomial bases, spectrally accurate for sine series); jerk,
//! velocity and position are its derivative and integrals, all evaluated by Clenshaw's rule.
//! An ansatz whose series does not converge (a spline, say) is measured point by point.

use serde::Serialize;
use sta_core::chebyshev::Chebyshev;
use sta_core::motion::{refined_max, refined_peak};
use sta_core::{Ansatz, CartQuantity, Kinematics};

/// The cart motion and α of a design as evaluable series (or point by point).
pub(crate) enum CartEvaluator<'a> {
    Series {
        pos: Chebyshev,
        vel: Chebyshev,
        acc: Chebyshev,
        jerk: Chebyshev,
        alpha: Chebyshev,
        tf: f64,
    },
    Direct {
        kin: Kinematics,
        ansatz: &'a dyn Ansatz,
        c: &'a [f64],
    },
}

impl<'a> CartEvaluator<'a> {
    pub(crate) fn new(kin: Kinematics, ansatz: &'a dyn Ansatz, c: &'a [f64]) -> Self {
        let (tf, s) = (kin.tf, kin.sigma * kin.omega2);
        let acc = Chebyshev::fit(|t| s * ansatz.eval(c, t, 0) - ansatz.eval(c, t, 2) / (tf * tf));
        let alpha = Chebyshev::fit(|t| ansatz.eval(c, t, 0));
        match (acc, alpha) {
            (Some(acc), Some(alpha)) => {
                let vel = acc.integral();
                let pos = vel.integral();
                let jerk = acc.derivative();
                Self::Series {
                    pos,
                    vel,
                    acc,
                    jerk,
                    alpha,
                    tf,
                }
            }
            _ => Self::Direct { kin, ansatz, c },
        }
    }

    /// `(x0, x0', x0'', x0''', α)` at τ, SI units.
    pub(crate) fn at(&self, tau: f64) -> [f64; 5] {
        match self {
            Self::Series {
                pos,
                vel,
                acc,
                jerk,
                alpha,
                tf,
            } => [
                tf * tf * pos.eval(tau),
                tf * vel.eval(tau),
                acc.eval(tau),
                jerk.eval(tau) / tf,
                alpha.eval(tau),
            ],
            Self::Direct { kin, ansatz, c } => {
                let e = |q| kin.eval(*ansatz, c, q, tau);
                [
                    e(CartQuantity::Position),
                    e(CartQuantity::Velocity),
                    e(CartQuantity::Acceleration),
                    e(CartQuantity::Jerk),
                    ansatz.eval(c, tau, 0),
                ]
            }
        }
    }
}

/// The true figures of a design, measured on the check grid with parabolic refinement of
/// each peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peaks {
    /// max |x0'|, m/s.
    pub peak_velocity: f64,
    /// max |x0''|, m/s².
    pub peak_acceleration: f64,
    /// max |x0'''|, m/s³.
    pub peak_jerk: f64,
    /// min x0, m.
    pub min_position: f64,
    /// max x0, m.
    pub max_position: f64,
    /// max |α|, m.
    pub peak_alpha: f64,
    /// max |θ| of the linear model, `asin(max|α|/l)` in degrees; `None` when |α| reaches `l`.
    pub peak_theta_deg: Option<f64>,
    /// Points of the check grid.
    pub points: usize,
}

/// Samples of the five quantities on an even grid of `[0, 1]`.
pub(crate) struct Samples {
    pub taus: Vec<f64>,
    /// `[quantity][point]`: position, velocity, acceleration, jerk, α.
    pub values: [Vec<f64>; 5],
}

impl Samples {
    pub(crate) fn take(eval: &CartEvaluator<'_>, points: usize) -> Self {
        let points = points.max(3);
        let taus: Vec<f64> = (0..points)
            .map(|i| i as f64 / (points - 1) as f64)
            .collect();
        let mut values: [Vec<f64>; 5] = Default::default();
        for v in values.iter_mut() {
            v.reserve(points);
        }
        for &t in &taus {
            let q = eval.at(t);
            for (v, x) in values.iter_mut().zip(q) {
                v.push(x);
            }
        }
        Self { taus, values }
    }

    pub(crate) fn peaks(&self, l: f64) -> Peaks {
        let neg: Vec<f64> = self.values[0].iter().map(|v| -v).collect();
        let peak_alpha = refined_peak(&self.values[4]);
        Peaks {
            peak_velocity: refined_peak(&self.values[1]),
            peak_acceleration: refined_peak(&self.values[2]),
            peak_jerk: refined_peak(&self.values[3]),
            min_position: -refined_max(&neg),
            max_position: refined_max(&self.values[0]),
            peak_alpha,
            peak_theta_deg: (peak_alpha < l).then(|| (peak_alpha / l).asin().to_degrees()),
            points: self.taus.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_calculus_is_exact_for_polynomials() {
        let f = |t: f64| 3.0 * t.powi(5) - 2.0 * t * t + 0.5;
        let s = Chebyshev::fit(f).unwrap();
        assert!(s.coefficients().len() <= 7);
        let d = s.derivative();
        let i = s.integral();
        for t in [0.0, 0.2, 0.5, 0.93, 1.0] {
            assert!((s.eval(t) - f(t)).abs() < 1e-14);
            assert!((d.eval(t) - (15.0 * t.powi(4) - 4.0 * t)).abs() < 1e-13);
            let exact = 0.5 * t.powi(6) - 2.0 / 3.0 * t.powi(3) + 0.5 * t;
            assert!((i.eval(t) - exact).abs() < 1e-14);
        }
    }

    #[test]
    fn converges_on_a_sine_series_and_refuses_a_kink() {
        let s = Chebyshev::fit(|t| (20.0 * std::f64::consts::PI * t).sin()).unwrap();
        for t in [0.013, 0.4, 0.77] {
            assert!((s.eval(t) - (20.0 * std::f64::consts::PI * t).sin()).abs() < 1e-13);
        }
        assert!(Chebyshev::fit(|t| (t - 0.3).abs()).is_none());
    }
}
