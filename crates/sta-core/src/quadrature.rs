//! Gauss–Legendre quadrature on `[0, 1]` (`docs/theory.md` (T4.2)).
//!
//! An `n`-node rule integrates polynomials of degree `2n − 1` exactly, so the integral
//! conditions of a polynomial ansatz are exact once enough nodes are used; for smooth
//! non-polynomial integrands (sine series, the sinh/cosh robustness kernels) it converges
//! geometrically. Rules are computed once per node count and cached for the process; the
//! default exact design's 96-node rule is read from a table of the same bits.

use std::sync::OnceLock;

mod table96;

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
        CACHE[n].get_or_init(|| {
            if n == table96::NODES {
                Self::tabulated()
            } else {
                Self::compute(n)
            }
        })
    }

    /// The 96-node rule from its table, bit for bit [`Self::compute`]'s.
    fn tabulated() -> Self {
        let nodes = table96::NODE_BITS.map(f64::from_bits).to_vec();
        let half = table96::WEIGHT_BITS.map(f64::from_bits);
        let weights = half.iter().chain(half.iter().rev()).copied().collect();
        Self { nodes, weights }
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
    ///
    /// Each iteration is an O(n) recurrence whose divisions wait on each other, so the roots
    /// are iterated [`LANES`] at a time: every root sees exactly the operations it would alone
    /// (the same nodes, bit for bit), and the lanes' divisions overlap.
    fn compute(n: usize) -> Self {
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        let half = n.div_ceil(2);
        for first in (0..half).step_by(LANES) {
            let lanes = (half - first).min(LANES);
            // i-th root of P_n on [-1, 1], largest first; idle lanes start done
            let mut x = [0.0; LANES];
            let mut done = [true; LANES];
            for j in 0..lanes {
                x[j] = (std::f64::consts::PI * ((first + j) as f64 + 0.75) / (nf + 0.5)).cos();
                done[j] = false;
            }
            let mut dp = [1.0; LANES];
            // P_n' at the final x, when the last iteration was already there
            let mut at_root = [None; LANES];
            for _ in 0..100 {
                if done.iter().all(|&d| d) {
                    break;
                }
                let (p, d) = legendre_and_derivative(n, x);
                for j in 0..LANES {
                    if done[j] {
                        continue;
                    }
                    dp[j] = d[j];
                    let dx = p[j] / d[j];
                    if x[j] - dx == x[j] {
                        // a step below half an ulp: every further iteration would be this
                        // one, so it ends here with the same x and the derivative at hand
                        at_root[j] = Some(d[j]);
                        done[j] = true;
                        continue;
                    }
                    x[j] -= dx;
                    done[j] = dx.abs() < 1e-16;
                }
            }
            let last = at_root
                .iter()
                .any(Option::is_none)
                .then(|| legendre_and_derivative(n, x).1);
            for j in 0..lanes {
                let d = at_root[j].or(last.map(|l| l[j])).unwrap_or(dp[j]);
                let dpj = if d.is_finite() { d } else { dp[j] };
                let w = 2.0 / ((1.0 - x[j] * x[j]) * dpj * dpj);
                // map [-1, 1] → [0, 1]; node order increasing
                let i = first + j;
                nodes[n - 1 - i] = 0.5 * (1.0 + x[j]);
                weights[n - 1 - i] = 0.5 * w;
                nodes[i] = 0.5 * (1.0 - x[j]);
                weights[i] = 0.5 * w;
            }
        }
        Self { nodes, weights }
    }
}

/// Roots of `P_n` iterated together by [`GaussLegendre::compute`].
const LANES: usize = 4;

/// `P_n(x)` and `P_n'(x)` at [`LANES`] points by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    if n == 0 {
        return ([1.0; LANES], [0.0; LANES]);
    }
    let mut p0 = [1.0; LANES];
    let mut p1 = x;
    for k in 2..=n {
        let kf = k as f64;
        for j in 0..LANES {
            let p2 = ((2.0 * kf - 1.0) * x[j] * p1[j] - (kf - 1.0) * p0[j]) / kf;
            p0[j] = p1[j];
            p1[j] = p2;
        }
    }
    let nf = n as f64;
    let mut d = [0.0; LANES];
    for j in 0..LANES {
        d[j] = nf * (x[j] * p1[j] - p0[j]) / (x[j] * x[j] - 1.0);
    }
    (p1, d)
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

    /// The rule as it was computed one root at a time (Newton from Tricomi's guesses until a
    /// step below 1e-16, at most 100): the lanes must give the same nodes and weights, bit for
    /// bit, since every figure that integrates with them would otherwise move in its last digits.
    fn one_root_at_a_time(n: usize) -> (Vec<f64>, Vec<f64>) {
        let scalar = |x: f64| {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
        };
        let (mut nodes, mut weights) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n.div_ceil(2) {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, d) = scalar(x);
                x -= p / d;
                if (p / d).abs() < 1e-16 {
                    break;
                }
            }
            let d = scalar(x).1;
            let w = 2.0 / ((1.0 - x * x) * d * d);
            (nodes[n - 1 - i], weights[n - 1 - i]) = (0.5 * (1.0 + x), 0.5 * w);
            (nodes[i], weights[i]) = (0.5 * (1.0 - x), 0.5 * w);
        }
        (nodes, weights)
    }

    #[test]
    fn lanes_give_the_rule_of_one_root_at_a_time() {
        for n in (2..=41).chain([96, 192, 400]) {
            let (nodes, weights) = one_root_at_a_time(n);
            let rule = GaussLegendre::compute(n);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(rule.nodes()), bits(&nodes), "nodes, n = {n}");
            assert_eq!(bits(rule.weights()), bits(&weights), "weights, n = {n}");
        }
    }

    #[test]
    fn the_table_is_the_computed_rule() {
        let n = table96::NODES;
        let (table, computed) = (GaussLegendre::tabulated(), GaussLegendre::compute(n));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(table.nodes()), bits(computed.nodes()));
        assert_eq!(bits(table.weights()), bits(computed.weights()));
        assert_eq!(GaussLegendre::new(n), &computed);
    }

    #[test]
    fn smooth_transcendental_integrand() {
        // ∫₀¹ sinh(20(1−τ)) dτ = (cosh 20 − 1)/20
        let i = GaussLegendre::new(64).integrate(|t| (20.0 * (1.0 - t)).sinh());
        let exact = (20f64.cosh() - 1.0) / 20.0;
        assert!(((i - exact) / exact).abs() < 1e-14);
    }
}
