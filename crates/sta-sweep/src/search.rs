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

/// Brent's bounded minimiser on `[a, b]` started from a known point `(x0, f0)` inside it.
/// Stops when the bracket around the best point is narrower than `xtol`. Returns the best point
/// and the number of evaluations.
pub fn brent(
    a: f64,
    b: f64,
    x0: f64,
    f0: f64,
    xtol: f64,
    mut f: impl FnMut(f64) -> f64,
) -> (Minimum, usize) {
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut evals = 0;
    // start from the known point if it is strictly inside, else from the golden point
    let (mut x, mut fx) = if x0 > a && x0 < b && f0.is_finite() {
        (x0, clean(f0))
    } else {
        let x = a + CGOLD * (b - a);
        evals += 1;
        (x, clean(f(x)))
    };
    let (mut w, mut fw, mut v, mut fv) = (x, fx, x, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let tol = (0.25 * xtol).max(f64::MIN_POSITIVE);
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        let tol1 = tol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let q0 = (x - v) * (fx - fw);
            let mut p = (x - v) * q0 - (x - w) * r;
            let mut q = 2.0 * (q0 - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            if p.is_finite()
                && q.is_finite()
                && q > 0.0
                && p.abs() < (0.5 * q * etemp).abs()
                && p > q * (a - x)
                && p < q * (b - x)
            {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = clean(f(u));
        evals += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (Minimum { x, f: fx }, evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_a_parabola_vertex_to_tolerance() {
        let (m, n) = brent(0.0, 3.0, 1.0, 1.0 + 0.0, 1e-8, |x| (x - 1.234_567).powi(2));
        assert!((m.x - 1.234_567).abs() < 1e-8, "{m:?}");
        assert!(n < 40, "{n} evaluations");
    }

    #[test]
    fn brent_handles_infinite_regions() {
        // undefined (a "fall") left of 0.5; minimum at 0.7
        let f = |x: f64| {
            if x < 0.5 {
                f64::INFINITY
            } else {
                (x - 0.7).abs().powf(1.5)
            }
        };
        let (m, _) = brent(0.0, 2.0, 1.0, f(1.0), 1e-7, f);
        assert!((m.x - 0.7).abs() < 1e-6, "{m:?}");
    }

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
