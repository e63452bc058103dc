//! Chebyshev series on `τ ∈ [0, 1]`: interpolation at Chebyshev–Lobatto points with a size
//! chosen by the decay of the coefficients, evaluation by Clenshaw's rule, exact
//! differentiation and integration of the series.
//!
//! A protocol in a basis without a faithful monomial form (Bernstein, sine series, a user's
//! basis) is turned once into such series for x0'' and α (`docs/theory.md` (T2.1)–(T2.3)):
//! exact for polynomial bases (interpolation at more points than the degree reproduces the
//! polynomial), spectrally accurate for smooth ones. Velocity and position are the integrals
//! of the acceleration series, jerk its derivative, so the simulator's right-hand side costs a
//! few dozen flops whatever the basis.

/// A Chebyshev series on `τ ∈ [0, 1]` (variable `x = 2τ − 1`), full-weight `a_0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chebyshev {
    coef: Vec<f64>,
}

impl Chebyshev {
    /// Interpolates `f` at the `k + 1` Chebyshev–Lobatto points.
    pub fn interpolate(f: impl Fn(f64) -> f64, k: usize) -> Self {
        let k = k.max(1);
        let table = cosines(k);
        // the points of `lobatto_points`, from the transform's own cosines
        let vals: Vec<f64> = table[..=k].iter().map(|&c| f(0.5 * (1.0 + c))).collect();
        Self::transform(&vals, &table)
    }

    /// The `k + 1` Chebyshev–Lobatto points on `[0, 1]` (`k ≥ 1`), from τ = 1 down to τ = 0:
    /// where [`from_lobatto_values`](Self::from_lobatto_values) takes its values.
    pub fn lobatto_points(k: usize) -> Vec<f64> {
        let kf = k.max(1) as f64;
        (0..=k.max(1))
            .map(|j| 0.5 * (1.0 + (std::f64::consts::PI * j as f64 / kf).cos()))
            .collect()
    }

    /// The series of degree `k` through `vals[j]` at the `k + 1` points of
    /// [`lobatto_points`](Self::lobatto_points) (`k = vals.len() − 1 ≥ 1`): exact for a
    /// polynomial of degree `≤ k`, and as well conditioned as interpolation gets (the error
    /// of the values is amplified by the Lebesgue constant, `O(log k)`).
    pub fn from_lobatto_values(vals: &[f64]) -> Self {
        let k = vals.len().saturating_sub(1).max(1);
        if vals.len() < 2 {
            return Self {
                coef: vec![vals.first().copied().unwrap_or(0.0)],
            };
        }
        Self::transform(vals, &cosines(k))
    }

    /// [`from_lobatto_values`](Self::from_lobatto_values) with the `2k` cosines of
    /// [`cosines`] at hand (`vals.len() = k + 1 ≥ 2`).
    fn transform(vals: &[f64], table: &[f64]) -> Self {
        let k = vals.len() - 1;
        let (kf, period) = (k as f64, 2 * k);
        let mut coef = vec![0.0; k + 1];
        for (n, c) in coef.iter_mut().enumerate() {
            let mut s = 0.0;
            // (j n) mod 2k, stepped: a division per term cost more than the term
            let mut at = 0;
            for (j, v) in vals.iter().enumerate() {
                let w = if j == 0 || j == k { 0.5 } else { 1.0 };
                s += w * v * table[at];
                at += n;
                if at >= period {
                    at -= period;
                }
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
                // the coefficients past the function's own degree are rounding noise: chop
                // everything in the trailing run below ten times the noise level of the last
                // quarter, so that evaluation costs the degree, not the interpolation size
                let noise = s.coef[3 * k / 4..]
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                return Some(s.chopped(10.0 * noise));
            }
            floor = noisy;
            k *= 2;
        }
        None
    }

    /// The series without its trailing coefficients of magnitude at most `below` (at least
    /// one is kept): what they add to a value is at most their sum.
    pub fn chopped(mut self, below: f64) -> Self {
        while self.coef.len() > 1 && self.coef.last().is_some_and(|v| v.abs() <= below) {
            self.coef.pop();
        }
        self
    }

    /// The series times `k`.
    pub fn scaled(mut self, k: f64) -> Self {
        self.coef.iter_mut().for_each(|c| *c *= k);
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

    /// The series in powers of its own variable `x = 2τ − 1`, lowest first (by the recurrence
    /// `T_{k+1} = 2x T_k − T_{k−1}`). Well conditioned on `[−1, 1]` for low degrees, where
    /// powers of τ from 0 are not; a caller checks the result against the series.
    pub fn centered_monomials(&self) -> Vec<f64> {
        let n = self.coef.len();
        let mut out = vec![0.0; n];
        let (mut prev, mut cur) = (vec![0.0; n], vec![0.0; n]);
        prev[0] = 1.0;
        if n > 1 {
            cur[1] = 1.0;
        }
        out[0] += self.coef[0];
        for (k, &c) in self.coef.iter().enumerate().skip(1) {
            for (o, &t) in out.iter_mut().zip(&cur) {
                *o += c * t;
            }
            if k + 1 < n {
                let mut next = vec![0.0; n];
                for i in 0..n {
                    let shifted = if i > 0 { 2.0 * cur[i - 1] } else { 0.0 };
                    next[i] = shifted - prev[i];
                }
                prev = std::mem::replace(&mut cur, next);
            }
        }
        out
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

/// Largest power-of-two size whose cosines are kept for the process: [`Chebyshev::fit`]'s
/// sizes, 16 to 512.
const CACHED_LOG2: usize = 9;

/// `cos(π m / k)` for `m = 0..2k`: the Lobatto points' cosines (`m ≤ k`) and the transform's
/// table. Power-of-two sizes up to 512 are computed once per process (every panel of a cart
/// fit takes one of them), others each time; the values are the same either way.
fn cosines(k: usize) -> std::borrow::Cow<'static, [f64]> {
    use std::sync::OnceLock;
    static CACHE: [OnceLock<Vec<f64>>; CACHED_LOG2 + 1] =
        [const { OnceLock::new() }; CACHED_LOG2 + 1];
    let compute = |k: usize| -> Vec<f64> {
        let kf = k as f64;
        (0..2 * k)
            .map(|m| (std::f64::consts::PI * m as f64 / kf).cos())
            .collect()
    };
    let log2 = k.trailing_zeros() as usize;
    if k.is_power_of_two() && log2 <= CACHED_LOG2 {
        std::borrow::Cow::Borrowed(CACHE[log2].get_or_init(|| compute(k)))
    } else {
        std::borrow::Cow::Owned(compute(k))
    }
}

/// Two series on `τ ∈ [0, 1]` evaluated together, each value exactly as [`Chebyshev::eval`]
/// gives it: a cart's velocity and position, sampled thousands of times by a report. The
/// coefficients are stored interleaved, the shorter series padded with zeros at the top (its
/// recurrence stays at +0 through them, so its value is bit for bit its own), so that the two
/// independent recurrences run in step on one array, in the lanes of one vector register
/// where the target has them.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesPair {
    coef: Vec<[f64; 2]>,
}

impl SeriesPair {
    /// The pair `(a, b)`.
    pub fn new(a: &Chebyshev, b: &Chebyshev) -> Self {
        let n = a.coef.len().max(b.coef.len()).max(1);
        let at = |c: &[f64], k: usize| c.get(k).copied().unwrap_or(0.0);
        Self {
            coef: (0..n).map(|k| [at(&a.coef, k), at(&b.coef, k)]).collect(),
        }
    }

    /// Coefficients of the longer series.
    pub fn len(&self) -> usize {
        self.coef.len()
    }

    /// Whether both series are empty (never: a series has at least its constant term).
    pub fn is_empty(&self) -> bool {
        self.coef.is_empty()
    }

    /// The two values at `tau` (Clenshaw, as [`Chebyshev::eval`]).
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; 2] {
        let x = 2.0 * tau - 1.0;
        let (mut b1, mut b2) = ([0.0f64; 2], [0.0f64; 2]);
        for c in self.coef[1..].iter().rev() {
            let b = [
                c[0] + 2.0 * x * b1[0] - b2[0],
                c[1] + 2.0 * x * b1[1] - b2[1],
            ];
            b2 = b1;
            b1 = b;
        }
        let c0 = self.coef[0];
        [c0[0] + x * b1[0] - b2[0], c0[1] + x * b1[1] - b2[1]]
    }
}

/// Chebyshev–Lobatto interpolation at one size `k`, with its points and the linear map from
/// values to coefficients computed once: for a caller that interpolates many functions (or many
/// panels of one) at the same size, where [`Chebyshev::interpolate`] would recompute the
/// points' cosines and the transform's table each time.
#[derive(Debug, Clone, PartialEq)]
pub struct LobattoRule {
    points: Vec<f64>,
    /// `(k + 1) × (k + 1)`, column-major: coefficient `n` is row `n` times the values. By
    /// columns, a series is `k + 1` scaled columns added into the coefficients, each
    /// coefficient's sum still taken in the order of the values (the same bits as a row's
    /// dot product) but the rows' sums side by side, which vectorises.
    columns: Vec<f64>,
}

impl LobattoRule {
    /// The rule of `k + 1` points (`k ≥ 1`); each column of its map is
    /// [`Chebyshev::from_lobatto_values`] of a unit vector, so a series from the rule is that
    /// interpolation up to rounding.
    pub fn new(k: usize) -> Self {
        let k = k.max(1);
        let mut columns = vec![0.0; (k + 1) * (k + 1)];
        let table = cosines(k);
        let (kf, period) = (k as f64, 2 * k);
        // the transform of the j-th unit vector term by term: its one nonzero term is its sum
        for n in 0..=k {
            for j in 0..=k {
                let w = if j == 0 || j == k { 0.5 } else { 1.0 };
                let mut c = 2.0 * (w * table[(j * n) % period]) / kf;
                if n == 0 || n == k {
                    c *= 0.5;
                }
                columns[j * (k + 1) + n] = c;
            }
        }
        Self {
            points: Chebyshev::lobatto_points(k),
            columns,
        }
    }

    /// The points on `[0, 1]`, from τ = 1 down to τ = 0, where [`Self::series`] takes its values.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// The series of degree `k` through `vals` at [`Self::points`] (as many values as points).
    pub fn series(&self, vals: &[f64]) -> Chebyshev {
        let n = self.points.len();
        // −0.0 is the empty sum of `Iterator::sum`, which the rows' dot products were
        let mut coef = vec![-0.0; n];
        for (column, &v) in self.columns.chunks_exact(n).zip(vals) {
            for (c, m) in coef.iter_mut().zip(column) {
                *c += m * v;
            }
        }
        Chebyshev { coef }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_interpolates_as_from_lobatto_values() {
        let rule = LobattoRule::new(12);
        let f = |t: f64| (3.0 * t).sin() + t * t;
        let vals: Vec<f64> = rule.points().iter().map(|&t| f(t)).collect();
        let a = rule.series(&vals);
        let b = Chebyshev::from_lobatto_values(&vals);
        for (x, y) in a.coefficients().iter().zip(b.coefficients()) {
            assert!((x - y).abs() <= 1e-15 * (1.0 + y.abs()), "{x} vs {y}");
        }
        // each coefficient is its row's dot product with the values, bit for bit
        for (n, c) in a.coefficients().iter().enumerate() {
            let row: f64 = (0..13).map(|j| rule.columns[j * 13 + n] * vals[j]).sum();
            assert_eq!(c.to_bits(), row.to_bits(), "coefficient {n}");
        }
        // its map is the transform of each unit vector, bit for bit
        let mut unit = vec![0.0; 13];
        for j in 0..=12 {
            unit[j] = 1.0;
            let col = Chebyshev::from_lobatto_values(&unit);
            for (n, c) in col.coefficients().iter().enumerate() {
                assert_eq!(rule.columns[j * 13 + n], *c, "({n}, {j})");
            }
            unit[j] = 0.0;
        }
        for t in [0.0, 0.3, 0.77, 1.0] {
            assert!((a.eval(t) - f(t)).abs() <= 1e-6);
        }
        assert_eq!(a.chopped(1e9).coefficients().len(), 1);
    }

    /// Both values of a pair are bit for bit those of `eval`, whatever the two lengths.
    #[test]
    fn a_pair_evaluates_as_each_series() {
        let f = |t: f64| (3.0 * t).sin() + t * t;
        let a = Chebyshev::interpolate(f, 12);
        let b = a.integral().integral();
        let one = Chebyshev { coef: vec![2.5] };
        for t in [0.0, 0.13, 0.5, 0.77, 1.0] {
            for (x, y) in [(&a, &b), (&b, &a), (&a, &one), (&one, &b), (&a, &a)] {
                assert_eq!(SeriesPair::new(x, y).eval(t), [x.eval(t), y.eval(t)]);
            }
        }
    }

    #[test]
    fn reproduces_a_polynomial_and_its_calculus() {
        let p = |t: f64| 3.0 - 2.0 * t + 5.0 * t.powi(4) - t.powi(9);
        let s = Chebyshev::fit(p).expect("converges");
        let d = s.derivative();
        let i = s.integral();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            assert!((s.eval(t) - p(t)).abs() < 1e-13);
            let dp = -2.0 + 20.0 * t.powi(3) - 9.0 * t.powi(8);
            assert!((d.eval(t) - dp).abs() < 1e-11);
            let ip = 3.0 * t - t * t + t.powi(5) - t.powi(10) / 10.0;
            assert!((i.eval(t) - ip).abs() < 1e-13);
        }
    }

    #[test]
    fn centered_monomials_are_the_series() {
        let f = |t: f64| 3.0 - 2.0 * t + 5.0 * t.powi(4) - t.powi(9);
        let s = Chebyshev::interpolate(f, 9);
        let c = s.centered_monomials();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let x = 2.0 * t - 1.0;
            let v = c.iter().rev().fold(0.0, |acc, &a| acc * x + a);
            assert!((v - f(t)).abs() < 1e-13, "{t}");
        }
    }

    #[test]
    fn resolves_a_sine_series() {
        let f = |t: f64| (12.0 * std::f64::consts::PI * t).sin();
        let s = Chebyshev::fit(f).expect("converges");
        for k in 0..=50 {
            let t = k as f64 / 50.0 + 0.003;
            let t = t.min(1.0);
            assert!((s.eval(t) - f(t)).abs() < 1e-12);
        }
        assert!(Chebyshev::fit(|t: f64| if t < 0.5 { 0.0 } else { 1.0 }).is_none());
    }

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
}
