//! Gauss–Legendre quadrature on `[0, 1]` (`docs/theory.md` (T4.2)).
//!
//! An `n`-node rule integrates polynomials of degree `2n − 1` exactly, so the integral
//! conditions of a polynomial ansatz are exact once enough nodes are used; for smooth
//! non-polynomial integrands (sine series, the sinh/cosh robustness kernels) it converges
//! geometrically. Rules are computed once per node count and cached for the process.

use std::sync::OnceLock;

/// Largest node count a rule may have.
pub const MAX_NODES: usize = 2048;

/// A Gauss–Legendre rule on `[0, 1]`: nodes in increasing order and their weights.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

static CACHE: [OnceLock<GaussLegendre>; MAX_NODES + 1] = [const { OnceLock::new() }; MAX_NODES + 1];

impl GaussLegendre {
    /// The `n`-node rule on `[0, 1]` (cached). `n` is clamped to `1..=MAX_NODES`.
    ///
    /// ```
    /// use sta_core::quadrature::GaussLegendre;
    /// let rule = GaussLegendre::new(4);
    /// // exact for degree 7
    /// let i = rule.integrate(|t| t.powi(7));
    /// assert!((i - 0.125).abs() < 1e-15);
    /// ```
    pub fn new(n: usize) -> &'static GaussLegendre {
        let n = n.clamp(1, MAX_NODES);
        CACHE[n].get_or_init(|| Self::compute(n))
    }

    /// Nodes τ_i in (0, 1).
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights w_i, summing to 1.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// `∫₀¹ f(τ) dτ` by this rule.
    pub fn integrate(&self, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&t, &w)| w * f(t))
            .sum()
    }

    /// Nodes by Newton iteration on `P_n` from Tricomi's initial guesses; weights from `P_n'`.
    fn compute(n: usize) -> Self {
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            // i-th root of P_n on [-1, 1], largest first.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 1.0;
            // P_n' at the final x, when the last iteration was already there
            let mut at_root = None;
            for _ in 0..100 {
                let (p, d) = legendre_and_derivative(n, x);
                dp = d;
                let dx = p / d;
                if x - dx == x {
                    // a step below half an ulp: every further iteration would be this one
                    // (an O(n) recurrence each, the rule's whole cost), so it ends here with
                    // the same x and the derivative already at hand
                    at_root = Some(d);
                    break;
                }
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let d = at_root.unwrap_or_else(|| legendre_and_derivative(n, x).1);
            dp = if d.is_finite() { d } else { dp };
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            // map [-1, 1] → [0, 1]; node order increasing
            nodes[n - 1 - i] = 0.5 * (1.0 + x);
            weights[n - 1 - i] = 0.5 * w;
            nodes[i] = 0.5 * (1.0 - x);
            weights[i] = 0.5 * w;
        }
        Self { nodes, weights }
    }
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    (p1, nf * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_degree_2n_minus_1() {
        for n in [1usize, 2, 3, 5, 8, 16, 33, 64] {
            let rule = GaussLegendre::new(n);
            assert!((rule.weights().iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let deg = 2 * n - 1;
            let i = rule.integrate(|t| t.powi(deg as i32));
            assert!((i - 1.0 / (deg as f64 + 1.0)).abs() < 1e-13, "n={n}: {i}");
            assert!(rule.nodes().windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn smooth_transcendental_integrand() {
        // ∫₀¹ sinh(20(1−τ)) dτ = (cosh 20 − 1)/20
        let i = GaussLegendre::new(64).integrate(|t| (20.0 * (1.0 - t)).sinh());
        let exact = (20f64.cosh() - 1.0) / 20.0;
        assert!(((i - exact) / exact).abs() < 1e-14);
    }
}
