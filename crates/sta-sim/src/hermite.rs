//! Quintic Hermite interpolation over one accepted step, from the value and first two
//! derivatives at both ends (`docs/theory.md` §6). The integrator only reports step ends; this
//! recovers the trajectory between them (error O(h⁶)) for the maximum |θ|, the instant of a
//! fall and traces; [`dop853::Step::second_order`](crate::dop853::Step::second_order) hands it
//! to any caller of the stepper.

/// The quintic with `p(0) = y0, p'(0) = v0, p''(0) = a0` and the same at `h` for `y1, v1, a1`.
#[derive(Debug, Clone, Copy)]
pub struct Quintic {
    t0: f64,
    h: f64,
    c: [f64; 6],
}

impl Quintic {
    /// The zero function on `[0, 1]` (a placeholder).
    pub const ZERO: Quintic = Quintic {
        t0: 0.0,
        h: 1.0,
        c: [0.0; 6],
    };

    /// The interpolant on `[t0, t0 + h]`.
    pub fn new(t0: f64, h: f64, start: [f64; 3], end: [f64; 3]) -> Self {
        let [y0, v0, a0] = start;
        let [y1, v1, a1] = end;
        // in s = (t − t0)/h ∈ [0, 1], derivatives scale by h
        let (v0, v1, a0, a1) = (v0 * h, v1 * h, a0 * h * h, a1 * h * h);
        let c0 = y0;
        let c1 = v0;
        let c2 = 0.5 * a0;
        let c3 = 10.0 * (y1 - y0) - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
        let c4 = -15.0 * (y1 - y0) + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
        let c5 = 6.0 * (y1 - y0) - 3.0 * (v0 + v1) - 0.5 * a0 + 0.5 * a1;
        Self {
            t0,
            h,
            c: [c0, c1, c2, c3, c4, c5],
        }
    }

    /// p(t).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        self.c.iter().rev().fold(0.0, |acc, &a| acc * s + a)
    }

    /// p'(t).
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        let c = &self.c;
        (c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])))) / self.h
    }

    /// `(t, |p(t)|)` at the largest |p| on the step.
    ///
    /// An interior maximum of |p| is a root of p'; p' (a quartic) is sampled at five points and
    /// a bracketed sign change is refined by safeguarded Newton iteration (bisection whenever a
    /// Newton step leaves the bracket). Steps without one — almost all of them — cost five
    /// evaluations of the quartic, in the unit variable s = (t − t₀)/h, without divisions.
    pub fn max_abs(&self) -> (f64, f64) {
        const N: usize = 4;
        let c = &self.c;
        let t1 = self.t0 + self.h;
        let (a0, a1) = (c[0].abs(), self.poly(1.0).abs());
        let (mut best_t, mut best) = if a1 >= a0 { (t1, a1) } else { (self.t0, a0) };
        let mut prev_s = 0.0;
        let mut prev_r = self.slope(0.0);
        for i in 1..=N {
            let s = i as f64 / N as f64;
            let r = self.slope(s);
            if r == 0.0 && i < N {
                let v = self.poly(s).abs();
                if v > best {
                    best = v;
                    best_t = self.t0 + self.h * s;
                }
            } else if prev_r * r < 0.0 {
                let sm = self.slope_root(prev_s, s, prev_r);
                let v = self.poly(sm).abs();
                if v > best {
                    best = v;
                    best_t = self.t0 + self.h * sm;
                }
            }
            prev_s = s;
            prev_r = r;
        }
        (best_t, best)
    }

    /// A bound on |p| over the step that [`max_abs`](Self::max_abs) cannot exceed:
    /// Σ|c_k| (|p(s)| ≤ Σ|c_k| sᵏ for s ∈ [0, 1]) raised by 1e-12 of itself, far above the
    /// rounding of this sum and of `max_abs`'s own evaluations (≈ 1e-15 of it). A dozen
    /// instructions, against the five slope samples of `max_abs`: a step whose bound stays
    /// below the running maximum cannot raise it.
    #[inline]
    pub fn bound(&self) -> f64 {
        let c = &self.c;
        let sum =
            ((c[0].abs() + c[1].abs()) + (c[2].abs() + c[3].abs())) + (c[4].abs() + c[5].abs());
        sum * (1.0 + 1e-12)
    }

    /// p in the unit variable s.
    #[inline]
    fn poly(&self, s: f64) -> f64 {
        let c = &self.c;
        c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
    }

    /// dp/ds.
    #[inline]
    fn slope(&self, s: f64) -> f64 {
        let c = &self.c;
        c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])))
    }

    /// d²p/ds².
    #[inline]
    fn curvature(&self, s: f64) -> f64 {
        let c = &self.c;
        2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]))
    }

    /// The root of dp/ds in `[a, b]`, where it changes sign (`ra` its value at `a`).
    fn slope_root(&self, mut a: f64, mut b: f64, ra: f64) -> f64 {
        let mut x = 0.5 * (a + b);
        for _ in 0..100 {
            let r = self.slope(x);
            if r == 0.0 {
                return x;
            }
            if r * ra > 0.0 {
                a = x;
            } else {
                b = x;
            }
            let d = self.curvature(x);
            let newton = x - r / d;
            let next = if d != 0.0 && newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
                return next;
            }
            x = next;
        }
        x
    }

    /// The first `t` in the step where |p| reaches `level`, if it does (bisection).
    pub fn first_crossing(&self, level: f64) -> Option<f64> {
        const N: usize = 24;
        let mut prev = self.t0;
        for i in 1..=N {
            let t = self.t0 + self.h * i as f64 / N as f64;
            if self.value(t).abs() >= level {
                let (mut a, mut b) = (prev, t);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if self.value(m).abs() >= level {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                return Some(b);
            }
            prev = t;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_quintic_exactly() {
        let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t.powi(3) - 0.2 * t.powi(5);
        let v = |t: f64| -2.0 + 1.5 * t * t - t.powi(4);
        let a = |t: f64| 3.0 * t - 4.0 * t.powi(3);
        let (t0, h) = (0.3, 0.7);
        let q = Quintic::new(
            t0,
            h,
            [p(t0), v(t0), a(t0)],
            [p(t0 + h), v(t0 + h), a(t0 + h)],
        );
        for i in 0..=10 {
            let t = t0 + h * i as f64 / 10.0;
            assert!((q.value(t) - p(t)).abs() < 1e-13);
            assert!((q.rate(t) - v(t)).abs() < 1e-12);
        }
    }

    #[test]
    fn the_bound_is_above_the_maximum() {
        for k in 0..200 {
            let x = k as f64 * 0.37;
            let start = [x.sin(), 3.0 * x.cos(), -2.0 * (1.3 * x).sin()];
            let end = [(x + 0.4).sin(), 2.5 * (x - 0.2).cos(), (0.7 * x).cos()];
            let q = Quintic::new(0.1 * x, 0.05 + 0.01 * x, start, end);
            let b = q.bound();
            assert!(q.max_abs().1 <= b, "{x}: {:?} vs {b}", q.max_abs());
            // and close to it for a short step
            let fine = (0..=1000)
                .map(|i| q.value(q.t0 + q.h * i as f64 / 1000.0).abs())
                .fold(0.0, f64::max);
            assert!(fine <= b);
        }
    }

    #[test]
    fn finds_an_interior_maximum() {
        // sin on [0, π]: max 1 at π/2
        let (t0, h) = (0.0, std::f64::consts::PI);
        let q = Quintic::new(t0, h, [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]);
        let (t, m) = q.max_abs();
        assert!((t - h / 2.0).abs() < 1e-6);
        assert!((m - 1.0).abs() < 2e-2); // interpolation error of one long step

        // a monotone step: the larger end
        let q = Quintic::new(0.0, 1.0, [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]);
        assert_eq!(q.max_abs(), (1.0, 1.0));
    }
}
