//! Brent's bounded minimiser in one variable: parabolic steps through the best three points,
//! with golden sections where a parabola would not step inside the bracket (as `fminbound`),
//! started from a known point. It refines a bracketed local minimum: of Θ(tf) in the search
//! for the best duration (`docs/theory.md` §3) and, negated, the top of a hump of an exact
//! design's cart figure (§6), neither of which has a derivative at hand.

/// Where [`brent`] stops: once the bracket about the best point is narrower than about four
/// times `absolute + relative·|x|` (in the unit of x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// The absolute part, in the unit of x (at least `f64::MIN_POSITIVE` is used).
    pub absolute: f64,
    /// The part relative to |x|.
    pub relative: f64,
}

/// The best point [`brent`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Found {
    /// Where (in the unit of x).
    pub x: f64,
    /// `f(x)` (a NaN counted as +∞).
    pub f: f64,
    /// Evaluations of `f` the search made (the start's not counted when it was given).
    pub evaluations: usize,
}

/// Steps of one search; it converges in a few dozen.
const MAX_ITERATIONS: usize = 200;

/// The golden section's smaller share, (3 − √5)/2.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A NaN is +∞: undefined (a fall, a failed run) never wins.
#[inline]
fn clean(v: f64) -> f64 {
    if v.is_nan() {
        f64::INFINITY
    } else {
        v
    }
}

/// Minimises `f` on `[a, b]` from the known point `start = (x0, f(x0))`; a start that is not
/// strictly inside the bracket or not finite is replaced by the golden point. Values of `f` may
/// be +∞ (or NaN) where it is undefined.
pub fn brent(
    a: f64,
    b: f64,
    start: (f64, f64),
    tolerance: Tolerance,
    mut f: impl FnMut(f64) -> f64,
) -> Found {
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut evaluations = 0;
    let (x0, f0) = start;
    let (mut x, mut fx) = if x0 > a && x0 < b && f0.is_finite() {
        (x0, clean(f0))
    } else {
        let x = a + GOLDEN * (b - a);
        evaluations += 1;
        (x, clean(f(x)))
    };
    let (mut w, mut fw, mut v, mut fv) = (x, fx, x, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let absolute = tolerance.absolute.max(f64::MIN_POSITIVE);
    for _ in 0..MAX_ITERATIONS {
        let xm = 0.5 * (a + b);
        let tol1 = absolute + tolerance.relative * x.abs();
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
            let previous = e;
            if p.is_finite()
                && q.is_finite()
                && q > 0.0
                && p.abs() < (0.5 * q * previous).abs()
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
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = clean(f(u));
        evaluations += 1;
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
    Found {
        x,
        f: fx,
        evaluations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: Tolerance = Tolerance {
        absolute: 2.5e-9,
        relative: 1e-12,
    };

    #[test]
    fn finds_a_parabolas_vertex_to_tolerance() {
        let m = brent(0.0, 3.0, (1.0, 1.0), TIGHT, |x| (x - 1.234_567).powi(2));
        assert!((m.x - 1.234_567).abs() < 1e-8, "{m:?}");
        assert!(m.evaluations < 40, "{} evaluations", m.evaluations);
    }

    #[test]
    fn steps_around_an_undefined_region() {
        // undefined (a "fall") left of 0.5; the minimum at 0.7
        let f = |x: f64| {
            if x < 0.5 {
                f64::INFINITY
            } else {
                (x - 0.7).abs().powf(1.5)
            }
        };
        let m = brent(0.0, 2.0, (1.0, f(1.0)), TIGHT, f);
        assert!((m.x - 0.7).abs() < 1e-6, "{m:?}");
        let nan = brent(0.0, 2.0, (1.0, 0.09), TIGHT, |x| {
            if x < 0.5 {
                f64::NAN
            } else {
                (x - 0.7).powi(2)
            }
        });
        assert!((nan.x - 0.7).abs() < 1e-6 && nan.f.is_finite(), "{nan:?}");
    }

    #[test]
    fn a_relative_tolerance_scales_with_x() {
        // the vertex at 1e6 + 0.5: a relative 1e-10 is 1e-4 there
        let c = 1e6 + 0.5;
        let rel = Tolerance {
            absolute: 0.0,
            relative: 1e-10,
        };
        let m = brent(1e6 - 10.0, 1e6 + 10.0, (1e6, 0.25), rel, |x| {
            (x - c).powi(2)
        });
        assert!((m.x - c).abs() < 1e-3, "{m:?}");
    }
}
