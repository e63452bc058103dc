//! True peaks on the fine check grid (`docs/theory.md` (T4.5)–(T4.6)).
//!
//! The optimisation imposes its bounds on a grid; what the cart really does is measured here
//! on a grid at least ten times finer. To make that cheap for any smooth ansatz, x0''(τ) is
//! interpolated once by a Chebyshev series (Lobatto points, doubled until the tail is at
//! rounding level: exact for polynomial bases, spectrally accurate for sine series); jerk,
//! velocity and position are its derivative and integrals, all evaluated by Clenshaw's rule.
//! An ansatz whose series does not converge (a spline, say) is measured point by point.

use serde::Serialize;
use sta_core::motion::{refined_max, refined_peak};
use sta_core::{Ansatz, CartQuantity, Kinematics};

/// A Chebyshev series on `τ ∈ [0, 1]` (variable `x = 2τ − 1`), full-weight `a_0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chebyshev {
    coef: Vec<f64>,
}

impl Chebyshev {
    /// Interpolates `f` at the `k + 1` Chebyshev–Lobatto points.
    pub fn interpolate(f: impl Fn(f64) -> f64, k: usize) -> Self {
        let k = k.max(1);
        let kf = k as f64;
        let vals: Vec<f64> = (0..=k)
            .map(|j| f(0.5 * (1.0 + (std::f64::consts::PI * j as f64 / kf).cos())))
            .collect();
        let table: Vec<f64> = (0..2 * k)
            .map(|m| (std::f64::consts::PI * m as f64 / kf).cos())
            .collect();
        let mut coef = vec![0.0; k + 1];
        for (n, c) in coef.iter_mut().enumerate() {
            let mut s = 0.0;
            for (j, v) in vals.iter().enumerate() {
                let w = if j == 0 || j == k { 0.5 } else { 1.0 };
                s += w * v * table[(j * n) % (2 * k)];
            }
            *c = 2.0 * s / kf;
        }
        coef[0] *= 0.5;
        coef[k] *= 0.5;
        Self { coef }
    }

    /// Interpolates `f` with 16, 32, … up to 512 intervals until the last coefficients are
    /// below `1e-14` of the largest, or stay on a noise floor below `1e-10` for two doublings
    /// (an `f` that is itself evaluated with cancellation, like high-degree monomials);
    /// `None` if neither happens.
    pub fn fit(f: impl Fn(f64) -> f64) -> Option<Self> {
        let mut k = 16;
        let mut floor = false;
        while k <= 512 {
            let s = Self::interpolate(&f, k);
            let scale = s.coef.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if !scale.is_finite() {
                return None;
            }
            let tail = s.coef[k - 3..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if scale == 0.0 || tail <= 1e-14 * scale {
                return Some(s.chopped(1e-15 * scale));
            }
            let noisy = tail <= 1e-10 * scale;
            if noisy && floor {
                return Some(s.chopped(tail));
            }
            floor = noisy;
            k *= 2;
        }
        None
    }

    fn chopped(mut self, below: f64) -> Self {
        while self.coef.len() > 1 && self.coef.last().is_some_and(|v| v.abs() <= below) {
            self.coef.pop();
        }
        self
    }

    /// Coefficients, lowest degree first.
    pub fn coefficients(&self) -> &[f64] {
        &self.coef
    }

    /// The value at `tau` (Clenshaw).
    #[inline]
    pub fn eval(&self, tau: f64) -> f64 {
        let x = 2.0 * tau - 1.0;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &a in self.coef.iter().skip(1).rev() {
            let b = a + 2.0 * x * b1 - b2;
            b2 = b1;
            b1 = b;
        }
        self.coef[0] + x * b1 - b2
    }

    /// `d/dτ` of the series.
    pub fn derivative(&self) -> Self {
        let n = self.coef.len();
        if n < 2 {
            return Self { coef: vec![0.0] };
        }
        let mut d = vec![0.0; n + 1];
        for k in (1..n).rev() {
            d[k - 1] = d[k + 1] + 2.0 * k as f64 * self.coef[k];
        }
        d[0] *= 0.5;
        d.truncate(n - 1);
        // d/dτ = 2 d/dx
        Self {
            coef: d.into_iter().map(|v| 2.0 * v).collect(),
        }
    }

    /// `∫₀^τ` of the series (zero at τ = 0).
    pub fn integral(&self) -> Self {
        let a = |k: usize| self.coef.get(k).copied().unwrap_or(0.0);
        let n = self.coef.len();
        let mut c = vec![0.0; n + 1];
        c[1] = a(0) - a(2) / 2.0;
        for (k, ck) in c.iter_mut().enumerate().skip(2) {
            *ck = (a(k - 1) - a(k + 1)) / (2.0 * k as f64);
        }
        // value at x = −1 must vanish: T_k(−1) = (−1)^k
        c[0] = -c
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, v)| if k % 2 == 0 { *v } else { -*v })
            .sum::<f64>();
        // dτ = dx/2
        Self {
            coef: c.into_iter().map(|v| 0.5 * v).collect(),
        }
    }
}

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
