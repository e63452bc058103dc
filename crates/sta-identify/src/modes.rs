//! Modes of a chain from a measured angle (`docs/theory.md` (T14.10)–(T14.13)): near rest the
//! swing is a sum of damped oscillations, θ_j(t) = Σ_k e^{−ζ_k ω_k t'}(a_jk cos ω_dk t' +
//! b_jk sin ω_dk t'), t' = t − t_0, ω_dk = ω_k √(1 − ζ_k²), with the modes (ω_k, ζ_k) shared by
//! every measured link; the first guess of the frequencies from the periodogram's peaks.

use crate::levenberg_marquardt::Residuals;
use crate::trace::Trace;

/// Parameters: per mode ω_k, ζ_k, then per measured signal and mode a, b.
pub(crate) struct Modes<'a> {
    pub trace: &'a Trace,
    pub modes: usize,
}

impl Residuals for Modes<'_> {
    fn count(&self) -> usize {
        self.trace.t.len() * self.trace.signals.len()
    }

    fn eval(&self, p: &[f64], r: &mut [f64]) -> bool {
        let (t, n) = (&self.trace.t, self.trace.t.len());
        let k = self.modes;
        for m in 0..k {
            let (w, z) = (p[2 * m], p[2 * m + 1]);
            if !(w > 0.0 && z > -0.5 && z < 0.99) {
                return false;
            }
        }
        for (j, y) in self.trace.signals.iter().enumerate() {
            for i in 0..n {
                let tt = t[i] - t[0];
                let mut v = 0.0;
                for m in 0..k {
                    let (w, z) = (p[2 * m], p[2 * m + 1]);
                    let wd = w * (1.0 - z * z).sqrt();
                    let (a, b) = (p[2 * k + 2 * (j * k + m)], p[2 * k + 2 * (j * k + m) + 1]);
                    v += (-z * w * tt).exp() * (a * (wd * tt).cos() + b * (wd * tt).sin());
                }
                r[j * n + i] = v - y[i];
            }
        }
        true
    }
}

/// The `modes` highest separated peaks of the first signal's periodogram, rad/s, slowest first.
pub(crate) fn frequency_guess(trace: &Trace, modes: usize) -> Vec<f64> {
    let (t, y) = (&trace.t, &trace.signals[0]);
    let span = t[t.len() - 1] - t[0];
    let dt = span / (t.len() - 1) as f64;
    let (lo, hi) = (std::f64::consts::TAU / span, std::f64::consts::PI / dt);
    let grid = 4000;
    let power: Vec<(f64, f64)> = (0..grid)
        .map(|i| {
            let w = lo * (hi / lo).powf(i as f64 / (grid - 1) as f64);
            let (mut c, mut s) = (0.0, 0.0);
            for (ti, yi) in t.iter().zip(y) {
                c += yi * (w * (ti - t[0])).cos();
                s += yi * (w * (ti - t[0])).sin();
            }
            (w, c * c + s * s)
        })
        .collect();
    let mut peaks: Vec<(f64, f64)> = (1..grid - 1)
        .filter(|&i| power[i].1 > power[i - 1].1 && power[i].1 >= power[i + 1].1)
        .map(|i| power[i])
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut chosen: Vec<f64> = Vec::new();
    for (w, _) in peaks {
        if chosen.iter().all(|c| (w / c).ln().abs() > 0.2) {
            chosen.push(w);
        }
        if chosen.len() == modes {
            break;
        }
    }
    chosen.sort_by(f64::total_cmp);
    chosen
}
