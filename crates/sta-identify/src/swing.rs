//! The swing of one hanging link on the exact model (`docs/theory.md` (T14.1)–(T14.4), and
//! (T14.41)–(T14.42) when the cart moved): θ'' = −ω0² sin θ − 2ζω0 θ' − (ω0²/g) x0''(t) cos θ
//! (a point mass at the effective length l = g/ω0², the joint's viscous damping β = 2ζω0 m l²,
//! §10.2; x0'' = 0 for a free swing), integrated by classical Runge–Kutta with at least 400
//! steps per period between the samples, observed as θ or as the load's position l sin θ. The
//! nonlinear period is in the model, so a large-amplitude swing is fitted without bias; the
//! cart's acceleration is that of the natural cubic spline through its measured positions.

use crate::levenberg_marquardt::Residuals;
use crate::trace::{Measured, Trace};

/// Parameters: ω0 (rad/s), ζ, θ(t_0) (rad), θ'(t_0) (rad/s).
pub(crate) struct Swing<'a> {
    pub trace: &'a Trace,
    pub g: f64,
    /// The cart's acceleration at the trace's instants, m/s² ([`cart_acceleration`]); empty
    /// for a free swing.
    pub accel: Vec<f64>,
}

/// The second derivative at the knots `t` of the natural cubic spline through `x` (T14.41):
/// the tridiagonal system h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} =
/// 6((x_{i+1} − x_i)/h_i − (x_i − x_{i−1})/h_{i−1}), M_0 = M_n = 0, by the Thomas algorithm
/// (diagonally dominant: no pivoting needed). Between the knots the spline's acceleration is
/// linear in t.
pub(crate) fn cart_acceleration(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    // forward sweep over the interior knots 1..n-1
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    for i in 1..n - 1 {
        let b = 2.0 * (h[i - 1] + h[i]);
        let r = 6.0 * ((x[i + 1] - x[i]) / h[i] - (x[i] - x[i - 1]) / h[i - 1]);
        let den = b - h[i - 1] * c[i - 1];
        c[i] = h[i] / den;
        d[i] = (r - h[i - 1] * d[i - 1]) / den;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

/// θ at the trace's instants for parameters `p`, into `out`, the cart accelerating by `accel`
/// (its values at the instants, linear between them; empty: at rest) (T14.42); `false`
/// outside the domain.
pub(crate) fn simulate(t: &[f64], p: &[f64], g: f64, accel: &[f64], out: &mut [f64]) -> bool {
    let (w0, zeta) = (p[0], p[1]);
    if !(w0 > 0.0 && w0.is_finite() && zeta > -1.0 && zeta < 10.0) {
        return false;
    }
    let per_l = w0 * w0 / g;
    let f = |th: f64, om: f64, a: f64| {
        (
            om,
            -w0 * w0 * th.sin() - 2.0 * zeta * w0 * om - per_l * a * th.cos(),
        )
    };
    let h_max = std::f64::consts::TAU / w0 / 400.0;
    let (mut th, mut om) = (p[2], p[3]);
    out[0] = th;
    for i in 1..t.len() {
        let span = t[i] - t[i - 1];
        let steps = (span / h_max).ceil().max(1.0) as usize;
        let h = span / steps as f64;
        let (a0, a1) = match accel {
            [] => (0.0, 0.0),
            a => (a[i - 1], a[i]),
        };
        let at = |s: f64| a0 + (a1 - a0) * s / span;
        for k in 0..steps {
            let s = k as f64 * h;
            let (ua, um, ub) = (at(s), at(s + 0.5 * h), at(s + h));
            let k1 = f(th, om, ua);
            let k2 = f(th + 0.5 * h * k1.0, om + 0.5 * h * k1.1, um);
            let k3 = f(th + 0.5 * h * k2.0, om + 0.5 * h * k2.1, um);
            let k4 = f(th + h * k3.0, om + h * k3.1, ub);
            th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            om += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        out[i] = th;
    }
    th.is_finite()
}

impl Residuals for Swing<'_> {
    fn count(&self) -> usize {
        self.trace.t.len()
    }

    fn eval(&self, p: &[f64], r: &mut [f64]) -> bool {
        if !simulate(&self.trace.t, p, self.g, &self.accel, r) {
            return false;
        }
        let l = self.g / (p[0] * p[0]);
        for (ri, y) in r.iter_mut().zip(&self.trace.signals[0]) {
            let model = match self.trace.measured {
                Measured::Angle => *ri,
                Measured::LoadPosition => l * ri.sin(),
            };
            *ri = model - y;
        }
        true
    }
}

/// A first guess (T14.4): the period from the mean-crossings, ζ from the decay of the
/// extremes, the initial state from the first samples.
pub(crate) fn first_guess(trace: &Trace, g: f64) -> Option<[f64; 4]> {
    let (t, y) = (&trace.t, &trace.signals[0]);
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let crossings: Vec<f64> = (1..y.len())
        .filter(|&i| (y[i - 1] - mean) * (y[i] - mean) < 0.0)
        .map(|i| {
            let (a, b) = (y[i - 1] - mean, y[i] - mean);
            t[i - 1] + (t[i] - t[i - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        return None;
    }
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let w = std::f64::consts::PI / half;
    // the extremes between crossings: their logarithmic decay gives ζω
    let peaks: Vec<(f64, f64)> = crossings
        .windows(2)
        .filter_map(|c| {
            (0..t.len())
                .filter(|&i| t[i] > c[0] && t[i] < c[1])
                .map(|i| (t[i], (y[i] - mean).abs()))
                .max_by(|a, b| a.1.total_cmp(&b.1))
        })
        .collect();
    let zeta = match (peaks.first(), peaks.last()) {
        (Some(a), Some(b)) if b.0 > a.0 && a.1 > 0.0 && b.1 > 0.0 => {
            ((a.1 / b.1).ln() / (w * (b.0 - a.0))).clamp(0.0, 0.5)
        }
        _ => 0.0,
    };
    let angle = |v: f64| match trace.measured {
        Measured::Angle => v,
        Measured::LoadPosition => (v / (g / (w * w))).clamp(-1.0, 1.0).asin(),
    };
    let th0 = angle(y[0]);
    let om0 = (angle(y[1]) - th0) / (t[1] - t[0]);
    Some([w, zeta.max(1e-4), th0, om0])
}
