//! The largest |θ| of a design over `[0, 1]` (`docs/theory.md` §5: the inversion (T5.1) holds
//! only for |θ| < π/2, and `theta_max` bounds it): found from θ's own derivative, the roots of
//! θ' = 0 at each hump of |θ|, instead of a fine grid of θ.

use sta_core::Ansatz;

/// Intervals of the coarse grid per coefficient of the ansatz (at least [`MIN_GRID`]): it
/// only has to separate the humps of |θ|, which an ansatz of `n` functions has at most about
/// `n` of; each hump's top is then found by its root of θ'.
const GRID_PER_COEFFICIENT: usize = 8;

/// Fewest intervals of the coarse grid.
const MIN_GRID: usize = 64;

/// Most intervals of the coarse grid (a very long ansatz).
const MAX_GRID: usize = 1000;

/// Iterations of the safeguarded Newton on θ' = 0 in one bracket: bisection alone halves a
/// bracket of 1/64 to an ulp of 1 in about 50.
const MAX_ITERATIONS: usize = 60;

/// max |θ| over `[0, 1]`, rad, for θ = Σ c_k φ_k: a coarse grid, and at each of its local
/// maxima of |θ| the top of the hump, where θ' changes sign, by Newton on θ' safeguarded by
/// bisection; never below a grid value. NaN when θ is not finite at a grid point.
pub(crate) fn max_abs_theta(ansatz: &dyn Ansatz, c: &[f64]) -> f64 {
    let mono = ansatz.monomial_coefficients(c).map(|p0| {
        let p1 = derivative(&p0);
        let p2 = derivative(&p1);
        [p0, p1, p2]
    });
    let eval = |t: f64, order: usize| match &mono {
        Some(p) => horner(&p[order], t),
        None => ansatz.eval(c, t, order),
    };
    let n = (GRID_PER_COEFFICIENT * ansatz.len()).clamp(MIN_GRID, MAX_GRID);
    let at = |i: usize| i as f64 / n as f64;
    let vals: Vec<f64> = (0..=n).map(|i| eval(at(i), 0)).collect();
    if vals.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let mut best = vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 1..n {
        let (a, b, c) = (vals[i - 1].abs(), vals[i].abs(), vals[i + 1].abs());
        if b < a || b < c {
            continue;
        }
        // the sign of θ on the hump, so that s θ' falls through zero at its top
        let s = if vals[i] < 0.0 { -1.0 } else { 1.0 };
        let slope = |t: f64| s * eval(t, 1);
        let (g0, g1, g2) = (slope(at(i - 1)), slope(at(i)), slope(at(i + 1)));
        let bracket = if g1 <= 0.0 && g0 >= 0.0 {
            Some((at(i - 1), at(i)))
        } else if g1 >= 0.0 && g2 <= 0.0 {
            Some((at(i), at(i + 1)))
        } else {
            None
        };
        if let Some((lo, hi)) = bracket {
            let t = top(&slope, &|t| s * eval(t, 2), lo, hi);
            best = best.max(eval(t, 0).abs());
        }
    }
    best
}

/// The root of `slope` in `[lo, hi]`, where it falls from ≥ 0 to ≤ 0: Newton with `curve`
/// (its derivative), a bisection whenever a step leaves the bracket.
fn top(slope: &dyn Fn(f64) -> f64, curve: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut t = 0.5 * (lo + hi);
    for _ in 0..MAX_ITERATIONS {
        let g = slope(t);
        if g == 0.0 {
            return t;
        }
        if g > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - g / curve(t);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if next == t || hi <= lo {
            return t;
        }
        t = next;
    }
    t
}

/// `Σ p_k τ^k` at `t` by Horner's rule.
fn horner(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &a| acc * t + a)
}

/// The coefficients of the derivative of `Σ p_k τ^k`.
fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, a)| k as f64 * a)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::bases::{Fourier, Polynomial};

    /// The brute force the roots replace: a grid 100 times finer than the coarse one, each
    /// sample from the ansatz's own evaluation.
    fn by_fine_grid(ansatz: &dyn Ansatz, c: &[f64]) -> f64 {
        let n = 100_000;
        (0..=n)
            .map(|i| ansatz.eval(c, i as f64 / n as f64, 0).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn matches_a_fine_grid_on_polynomials_and_sines() {
        let poly = Polynomial::paper();
        // θ = τ³(1−τ)³(a + bτ) in monomials: the paper's two humps, and a skewed one
        for (a, b) in [(68.3, -136.7), (1.0, 0.0), (-3.0, 10.0), (0.2, -0.5)] {
            let mut c = vec![0.0; 8];
            // τ³(1−τ)³ = τ³ − 3τ⁴ + 3τ⁵ − τ⁶
            for (k, w) in [(3, 1.0), (4, -3.0), (5, 3.0), (6, -1.0)] {
                c[k] += a * w;
                c[k + 1] += b * w;
            }
            let (got, want) = (max_abs_theta(&poly, &c), by_fine_grid(&poly, &c));
            assert!(got >= want * (1.0 - 1e-14), "{a} {b}: {got} vs {want}");
            assert!(got <= want * (1.0 + 1e-9), "{a} {b}: {got} vs {want}");
        }
        let sine = Fourier::new(6).unwrap();
        let c = [0.3, -0.2, 0.5, 0.05, -0.4, 0.1];
        let (got, want) = (max_abs_theta(&sine, &c), by_fine_grid(&sine, &c));
        assert!(got >= want * (1.0 - 1e-14) && got <= want * (1.0 + 1e-9));
    }

    #[test]
    fn derivatives_of_monomials() {
        let p = [1.0, -2.0, 0.5, 3.0];
        assert_eq!(derivative(&p), vec![-2.0, 1.0, 9.0]);
        assert_eq!(derivative(&derivative(&p)), vec![1.0, 18.0]);
    }

    #[test]
    fn not_finite_is_nan() {
        let poly = Polynomial::paper();
        let mut c = vec![0.0; 8];
        c[3] = f64::NAN;
        assert!(max_abs_theta(&poly, &c).is_nan());
    }
}
