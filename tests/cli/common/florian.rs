//! The classic cart-pole's published equations (Florian 2007, the Barto–Sutton–Anderson
//! benchmark; Gym's `CartPole`), with θ from upright and a horizontal force F on the cart,
//! integrated by an RK4 of their own under a force sampled at a fixed rate: the independent
//! check of a force read off `sta`'s inverse dynamics (`docs/theory.md` §10.3).
//!
//! Shared, by path, by the library test of `sta-exact` and the command-line test of the root
//! package.

#![allow(dead_code)]

/// Gravity of the checks, m/s².
pub const G: f64 = 9.81;

/// A cart-pole: cart mass (kg), pole mass (kg), the pole's centre of mass from the joint `c`
/// (m) and `k = (J + m c²)/(m c)` (m; 4/3 c for a uniform rod, c for a point mass).
#[derive(Debug, Clone, Copy)]
pub struct CartPole {
    /// Cart mass, kg.
    pub cart: f64,
    /// Pole mass, kg.
    pub pole: f64,
    /// Centre of mass from the joint, m.
    pub c: f64,
    /// `(J + m c²)/(m c)`, m.
    pub k: f64,
}

impl CartPole {
    /// `(x'', θ'')` under force `f` (N) at angle `theta` (rad from upright) and rate `omega`.
    pub fn accelerations(&self, f: f64, theta: f64, omega: f64) -> (f64, f64) {
        let (s, co) = theta.sin_cos();
        let total = self.cart + self.pole;
        let tmp = (-f - self.pole * self.c * omega * omega * s) / total;
        let theta_dd = (G * s + co * tmp) / (self.k - self.pole * self.c * co * co / total);
        let x_dd = (f + self.pole * self.c * (omega * omega * s - theta_dd * co)) / total;
        (x_dd, theta_dd)
    }

    /// RK4 from rest with step `duration / steps` under the force sampled at `rate` (Hz) from
    /// t = 0: the final `[x, x', θ, θ']`.
    pub fn integrate(&self, samples: &[f64], rate: f64, duration: f64, steps: usize) -> [f64; 4] {
        let h = duration / steps as f64;
        let rhs = |t: f64, y: [f64; 4]| {
            let (xdd, tdd) = self.accelerations(interpolate(samples, rate, t), y[2], y[3]);
            [y[1], xdd, y[3], tdd]
        };
        let add = |y: [f64; 4], k: [f64; 4], a: f64| std::array::from_fn(|i| y[i] + a * k[i]);
        let mut y = [0.0; 4];
        for n in 0..steps {
            let t = n as f64 * h;
            let k1 = rhs(t, y);
            let k2 = rhs(t + h / 2.0, add(y, k1, h / 2.0));
            let k3 = rhs(t + h / 2.0, add(y, k2, h / 2.0));
            let k4 = rhs(t + h, add(y, k3, h));
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        y
    }
}

/// F at `t` from samples at `rate` (Hz) from t = 0: the degree-7 Lagrange polynomial on the
/// eight nearest samples (its error, h⁸ F⁽⁸⁾, is far below what the pole's growth amplifies).
pub fn interpolate(samples: &[f64], rate: f64, t: f64) -> f64 {
    let x = t * rate;
    let last = samples.len() - 1;
    let first = ((x.floor() as isize) - 3).clamp(0, last as isize - 7) as usize;
    let mut sum = 0.0;
    for (i, &f) in samples.iter().enumerate().skip(first).take(8) {
        let mut w = 1.0;
        for j in first..first + 8 {
            if j != i {
                w *= (x - j as f64) / (i as f64 - j as f64);
            }
        }
        sum += w * f;
    }
    sum
}
