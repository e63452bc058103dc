//! One-dimensional global minimisation by scan and refine, as Θ(tf) needs
//! (`docs/theory.md` §3, "Two mechanisms": Θ(tf) can have several local minima and regions
//! where the pendulum falls).
//!
//! The function is sampled on a grid; every grid point lower than its left neighbour and not
//! higher than its right one (ends included) brackets a local minimum, which Brent's method
//! (parabolic steps with golden-section fallback, as in `fminbound`) refines to an absolute
//! tolerance in x. Non-finite values (a fall, an excitation out of range, a failed run) count
//! as +∞ and never bracket a minimum.

/// A local minimum found by [`scan_minimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// Abscissa of the minimum.
    pub x: f64,
    /// Function value there.
    pub f: f64,
}

/// Result of [`scan_minimize`]: every local minimum, lowest first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Minima {
    /// Local minima sorted by value (the first is the global one); empty when the function is
    /// nowhere finite on the grid.
    pub minima: Vec<Minimum>,
    /// Function evaluations spent (scan and refinement).
    pub evaluations: usize,
}

impl Minima {
    /// The global minimum, if any finite value was seen.
    pub fn global(&self) -> Option<Minimum> {
        self.minima.first().copied()
    }
}

/// Minimises `f` over the sorted grid `xs` (at least 2 points) by scanning, then refining each
/// bracket with Brent's method to `xtol` in x. `f` returns `+∞` (or NaN) where undefined.
/// Only interior samples start a minimum: the lowest value at an end of the range is not a
/// minimum of `f` (it may keep falling beyond), so it is not listed.
///
/// ```
/// use sta_sweep::search::scan_minimize;
/// // two wells, the right one deeper
/// let f = |x: f64| (x * x - 1.0).powi(2) - 0.3 * x;
/// let xs: Vec<f64> = (0..=40).map(|i| -2.0 + 0.1 * i as f64).collect();
/// let m = scan_minimize(&xs, 1e-9, |x| f(x));
/// assert_eq!(m.minima.len(), 2);
/// assert!(m.global().unwrap().x > 0.9);
/// ```
pub fn scan_minimize(xs: &[f64], xtol: f64, mut f: impl FnMut(f64) -> f64) -> Minima {
    let fs: Vec<f64> = xs.iter().map(|&x| clean(f(x))).collect();
    let mut out = refine_scan(xs, &fs, xtol, &mut f);
    out.evaluations += xs.len();
    out
}

/// As [`scan_minimize`] with the scan already done: `fs[i] = f(xs[i])` (e.g. computed in
/// parallel); only the refinement calls `f`.
pub fn refine_scan(xs: &[f64], fs: &[f64], xtol: f64, mut f: impl FnMut(f64) -> f64) -> Minima {
    assert_eq!(xs.len(), fs.len(), "one value per grid point");
    let n = xs.len();
    let fs: Vec<f64> = fs.iter().map(|&v| clean(v)).collect();
    let mut minima = Vec::new();
    let mut evaluations = 0;
    if n == 1 {
        if fs[0].is_finite() {
            minima.push(Minimum { x: xs[0], f: fs[0] });
        }
        return Minima {
            minima,
            evaluations,
        };
    }
    for i in 0..n {
        // the ends of the range are not minima: f may keep falling beyond them
        if !fs[i].is_finite() || i == 0 || i + 1 == n {
            continue;
        }
        let left_lower = i > 0 && fs[i - 1] <= fs[i];
        let right_lower = i + 1 < n && fs[i + 1] < fs[i];
        if left_lower || right_lower {
            continue;
        }
        let a = xs[i.saturating_sub(1)];
        let b = xs[(i + 1).min(n - 1)];
        let (m, evals) = brent(a, b, xs[i], fs[i], xtol, &mut f);
        evaluations += evals;
        // keep the better of the refined point and the scan sample (a noisy f can fool Brent)
        let best = if m.f <= fs[i] {
            m
        } else {
            Minimum { x: xs[i], f: fs[i] }
        };
        minima.push(best);
    }
    minima.sort_by(|p, q| p.f.total_cmp(&q.f));
    Minima {
        minima,
        evaluations,
    }
}

#[inline]
fn clean(v: f64) -> f64 {
    if v.is_nan() {
        f64::INFINITY
    } else {
        v
    }
}

/// Brent's search of `[a, b]` from `(x0, f0)` to `xtol` in x (a quarter of it absolute, as
/// `fminbound`'s stopping rule counts), with the number of evaluations.
fn brent(
    a: f64,
    b: f64,
    x0: f64,
    f0: f64,
    xtol: f64,
    f: impl FnMut(f64) -> f64,
) -> (Minimum, usize) {
    let tolerance = sta_core::brent::Tolerance {
        absolute: 0.25 * xtol,
        relative: 1e-12,
    };
    let found = sta_core::brent::brent(a, b, (x0, f0), tolerance, f);
    (
        Minimum {
            x: found.x,
            f: found.f,
        },
        found.evaluations,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scan_finds_the_global_of_two_minima_and_lists_both() {
        // local minimum near x = 1 (value 0.5), global near x = 4 (value 0.1), fall beyond 6
        let f = |x: f64| {
            if x > 6.0 {
                f64::NAN
            } else {
                (0.5 + (x - 1.0).powi(2)).min(0.1 + 0.5 * (x - 4.0).powi(2))
            }
        };
        let xs: Vec<f64> = (0..=16).map(|i| 0.5 * i as f64).collect();
        let m = scan_minimize(&xs, 1e-6, f);
        assert_eq!(m.minima.len(), 2, "{m:?}");
        assert!((m.minima[0].x - 4.0).abs() < 1e-6);
        assert!((m.minima[1].x - 1.0).abs() < 1e-6);
        assert!((m.minima[0].f - 0.1).abs() < 1e-12);
    }

    #[test]
    fn an_end_of_the_range_is_not_a_minimum() {
        // f keeps falling beyond the range: its lowest sample is no minimum of f
        let xs: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        let m = scan_minimize(&xs, 1e-6, |x| x + 1.0);
        assert!(m.minima.is_empty(), "{m:?}");
        let m = scan_minimize(&xs, 1e-6, |x| -x);
        assert!(m.minima.is_empty(), "{m:?}");
        let none = scan_minimize(&xs, 1e-6, |_| f64::INFINITY);
        assert!(none.global().is_none());
    }
}
