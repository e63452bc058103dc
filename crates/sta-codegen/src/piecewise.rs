//! The cart's motion as a piecewise polynomial (`docs/theory.md` (T14.20)–(T14.24)): on piece
//! k, with u = (t − t_k)/(t_{k+1} − t_k) ∈ [0, 1], x(t) = Σ_j c_kj u^j (Horner), and v, a from
//! the same polynomial's derivatives, their coefficients scaled by 1/h_k and 1/h_k² once here
//! so that the generated code only evaluates.
//!
//! A linear design's x0 is one polynomial in τ = t/tf (T14.20): one piece, its monomials. Any
//! other motion (an exact inversion, a shooting design) is fitted by quintic Hermite pieces from
//! x, v, a at the knots (T14.21)–(T14.22), each piece split in two until the fit matches the
//! library's evaluation at interior check points to [`FIT_TOLERANCE`] relative (T14.23); a
//! separate dense check over the whole move is what the header reports (T14.24).

use sta_core::CartMotion;

use crate::CodegenError;

/// The largest error allowed against the library's evaluation, relative to the largest
/// magnitude of the same quantity (x, v or a) over the move (T14.23).
pub const FIT_TOLERANCE: f64 = 1e-12;

/// The most pieces a fit may have.
pub const MAX_PIECES: usize = 1 << 16;

/// Check points per piece while refining.
const PIECE_CHECKS: usize = 8;

/// Points of the final dense check over the whole move.
const DENSE_CHECKS: usize = 8191;

/// A piecewise polynomial for x, v and a, with the motion's values outside [0, tf].
#[derive(Debug, Clone, PartialEq)]
pub struct Piecewise {
    /// t_0 = 0 < t_1 < … < t_n = tf, s.
    pub knots: Vec<f64>,
    /// Polynomial degree of x on every piece (≥ 2); v's and a's tables have their own widths.
    pub degree: usize,
    /// Per piece, x's coefficients in u, ascending, m.
    pub x: Vec<Vec<f64>>,
    /// Per piece, v's coefficients in u (already divided by h_k), m/s.
    pub v: Vec<Vec<f64>>,
    /// Per piece, a's coefficients in u (already divided by h_k²), m/s².
    pub a: Vec<Vec<f64>>,
    /// (x, v, a) before the move (t < 0), SI.
    pub before: [f64; 3],
    /// (x, v, a) after the move (t > tf), SI.
    pub after: [f64; 3],
}

/// A fit and how well it matches.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The polynomial.
    pub piecewise: Piecewise,
    /// Whether it is the design's own monomials (one piece) rather than a Hermite fit.
    pub monomial: bool,
    /// The dense check's largest error of x, v and a, relative to each one's largest
    /// magnitude over the move.
    pub max_error: [f64; 3],
    /// Points of the dense check.
    pub checked: usize,
}

fn horner(c: &[f64], u: f64) -> f64 {
    // the generated code's loop, operation for operation
    let mut r = c[c.len() - 1];
    for &ck in c[..c.len() - 1].iter().rev() {
        r = r * u + ck;
    }
    r
}

impl Piecewise {
    /// Duration tf, s.
    pub fn duration(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// Number of pieces.
    pub fn pieces(&self) -> usize {
        self.knots.len() - 1
    }

    /// (x, v, a) at `t` (s), as the generated double-precision code computes it: the values
    /// before the move for t < 0 (or NaN), after it for t > tf.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        // NaN as well as t < 0: the start state
        if t.is_nan() || t < 0.0 {
            return self.before;
        }
        if t > self.duration() {
            return self.after;
        }
        let (mut lo, mut hi) = (0, self.pieces());
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if t >= self.knots[mid] {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let u = (t - self.knots[lo]) / (self.knots[lo + 1] - self.knots[lo]);
        [
            horner(&self.x[lo], u),
            horner(&self.v[lo], u),
            horner(&self.a[lo], u),
        ]
    }

    /// One piece on [t0, t1] with its own tables of x, v and a in u.
    fn push_tables(&mut self, t1: f64, [x, v, a]: [Vec<f64>; 3]) {
        self.knots.push(t1);
        self.x.push(x);
        self.v.push(v);
        self.a.push(a);
    }

    /// One piece on [t0, t1] from x's coefficients in u: v's and a's follow.
    fn push(&mut self, t1: f64, x: Vec<f64>) {
        let h = t1 - self.duration();
        let v: Vec<f64> = (1..x.len()).map(|j| j as f64 * x[j] / h).collect();
        let a: Vec<f64> = (2..x.len())
            .map(|j| (j * (j - 1)) as f64 * x[j] / (h * h))
            .collect();
        self.knots.push(t1);
        self.x.push(x);
        self.v.push(v);
        self.a.push(a);
    }

    fn empty(degree: usize, before: [f64; 3], after: [f64; 3]) -> Self {
        Self {
            knots: vec![0.0],
            degree,
            x: Vec::new(),
            v: Vec::new(),
            a: Vec::new(),
            before,
            after,
        }
    }
}

fn state(motion: &dyn CartMotion, t: f64) -> Result<[f64; 3], CodegenError> {
    let [x, v, a, _] = state4(motion, t)?;
    Ok([x, v, a])
}

/// (x, v, a, jerk) at `t`.
fn state4(motion: &dyn CartMotion, t: f64) -> Result<[f64; 4], CodegenError> {
    let c = motion.cart(t);
    let s = [c.position, c.velocity, c.acceleration, c.jerk];
    if s.iter().all(|v| v.is_finite()) {
        Ok(s)
    } else {
        Err(CodegenError::NotFinite(t))
    }
}

/// The cubic Hermite piece on [t0, t0 + h] matching a value and its derivative at both ends
/// (T14.22), as coefficients in u.
fn hermite3(h: f64, s0: [f64; 2], s1: [f64; 2]) -> Vec<f64> {
    let (d, p0, p1) = (s1[0] - s0[0], h * s0[1], h * s1[1]);
    vec![s0[0], p0, 3.0 * d - 2.0 * p0 - p1, -2.0 * d + p0 + p1]
}

/// Each quantity its own Hermite piece from the library's derivatives (T14.22): x quintic from
/// (x, v, a), v quintic from (v, a, jerk), a cubic from (a, jerk) — not a differentiated once
/// x is fitted, whose coefficients divided by h² would lose the digits (T14.23) needs.
fn pieces(h: f64, s0: [f64; 4], s1: [f64; 4]) -> [Vec<f64>; 3] {
    [
        hermite(h, [s0[0], s0[1], s0[2]], [s1[0], s1[1], s1[2]]),
        hermite(h, [s0[1], s0[2], s0[3]], [s1[1], s1[2], s1[3]]),
        hermite3(h, [s0[2], s0[3]], [s1[2], s1[3]]),
    ]
}

/// The quintic Hermite piece on [t0, t0 + h] matching x, v, a at both ends (T14.22), as x's
/// coefficients in u.
fn hermite(h: f64, s0: [f64; 3], s1: [f64; 3]) -> Vec<f64> {
    let [x0, v0, a0] = s0;
    let [x1, v1, a1] = s1;
    let (dx, p0, p1, q0, q1) = (x1 - x0, h * v0, h * v1, h * h * a0, h * h * a1);
    vec![
        x0,
        p0,
        0.5 * q0,
        10.0 * dx - 6.0 * p0 - 4.0 * p1 - 1.5 * q0 + 0.5 * q1,
        -15.0 * dx + 8.0 * p0 + 7.0 * p1 + 1.5 * q0 - q1,
        6.0 * dx - 3.0 * p0 - 3.0 * p1 - 0.5 * q0 + 0.5 * q1,
    ]
}

/// The largest relative error of `p` against the motion at `instants`.
fn worst(
    p: &Piecewise,
    motion: &dyn CartMotion,
    scale: [f64; 3],
    instants: impl Iterator<Item = f64>,
) -> Result<[f64; 3], CodegenError> {
    let mut e = [0.0f64; 3];
    for t in instants {
        let (want, got) = (state(motion, t)?, p.eval(t));
        for q in 0..3 {
            e[q] = e[q].max((got[q] - want[q]).abs() / scale[q]);
        }
    }
    Ok(e)
}

/// Fits `motion` (T14.20)–(T14.24): its own monomials `cart_monomials` (x0 in powers of τ,
/// m) when given and within [`FIT_TOLERANCE`] on the dense check, else quintic Hermite pieces
/// refined until every piece is.
///
/// # Errors
/// [`CodegenError::NotFinite`] when the motion is not finite where it is evaluated,
/// [`CodegenError::NoFit`] when [`MAX_PIECES`] pieces do not reach the tolerance.
pub fn fit(motion: &dyn CartMotion, cart_monomials: Option<&[f64]>) -> Result<Fit, CodegenError> {
    let tf = motion.duration();
    if !(tf.is_finite() && tf > 0.0) {
        return Err(CodegenError::NotFinite(tf));
    }
    let before = state(motion, -tf)?;
    let after = state(motion, 2.0 * tf)?;
    // the check points avoid the knots (where a Hermite fit is exact by construction)
    let dense = || (0..DENSE_CHECKS).map(move |i| tf * (i as f64 + 0.382) / DENSE_CHECKS as f64);
    let mut scale = [f64::MIN_POSITIVE; 3];
    for t in dense().chain([0.0, tf]) {
        let s = state(motion, t)?;
        for q in 0..3 {
            scale[q] = scale[q].max(s[q].abs());
        }
    }
    let ok = |e: [f64; 3]| e.iter().all(|&e| e <= FIT_TOLERANCE);

    if let Some(m) = cart_monomials.filter(|m| !m.is_empty()) {
        let mut c = m.to_vec();
        c.resize(c.len().max(3), 0.0);
        let mut p = Piecewise::empty(c.len() - 1, before, after);
        p.push(tf, c);
        let e = worst(&p, motion, scale, dense())?;
        if ok(e) {
            return Ok(Fit {
                piecewise: p,
                monomial: true,
                max_error: e,
                checked: DENSE_CHECKS,
            });
        }
    }

    let mut knots: Vec<f64> = (0..=8).map(|i| tf * i as f64 / 8.0).collect();
    let mut reached = f64::INFINITY;
    loop {
        let mut p = Piecewise::empty(5, before, after);
        let mut refined = vec![0.0];
        let mut split = false;
        let mut s0 = state4(motion, 0.0)?;
        for &t1 in &knots[1..] {
            let t0 = p.duration();
            let s1 = state4(motion, t1)?;
            let mut one = Piecewise::empty(5, before, after);
            one.knots[0] = t0;
            one.push_tables(t1, pieces(t1 - t0, s0, s1));
            let h = t1 - t0;
            let checks = (0..PIECE_CHECKS).map(|i| t0 + h * (i as f64 + 0.5) / PIECE_CHECKS as f64);
            let e = worst(&one, motion, scale, checks)?;
            if !ok(e) {
                let mid = t0 + 0.5 * h;
                if !(mid > t0 && mid < t1) {
                    return Err(CodegenError::NoFit {
                        pieces: knots.len() - 1,
                        tolerance: FIT_TOLERANCE,
                        reached: e.iter().fold(0.0, |a: f64, &b| a.max(b)),
                    });
                }
                refined.push(mid);
                split = true;
            }
            refined.push(t1);
            let tables = [
                one.x.pop().unwrap_or_default(),
                one.v.pop().unwrap_or_default(),
                one.a.pop().unwrap_or_default(),
            ];
            p.push_tables(t1, tables);
            s0 = s1;
        }
        if !split {
            let e = worst(&p, motion, scale, dense())?;
            if ok(e) {
                return Ok(Fit {
                    piecewise: p,
                    monomial: false,
                    max_error: e,
                    checked: DENSE_CHECKS,
                });
            }
            // the dense check found what the piece checks missed: split every piece once
            reached = e.iter().fold(0.0, |a: f64, &b| a.max(b));
            refined = knots
                .windows(2)
                .flat_map(|w| [0.5 * (w[0] + w[1]), w[1]])
                .collect();
            refined.insert(0, 0.0);
        }
        if refined.len() - 1 > MAX_PIECES {
            return Err(CodegenError::NoFit {
                pieces: MAX_PIECES,
                tolerance: FIT_TOLERANCE,
                reached: reached.min(1.0),
            });
        }
        knots = refined;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_quintic_exactly() {
        // x = u^5 on [0, h]: x, v, a at the ends determine it
        let h = 2.0;
        let f = |t: f64| {
            let u = t / h;
            [u.powi(5), 5.0 * u.powi(4) / h, 20.0 * u.powi(3) / (h * h)]
        };
        let c = hermite(h, f(0.0), f(h));
        for (j, cj) in c.iter().enumerate() {
            let want = if j == 5 { 1.0 } else { 0.0 };
            assert!((cj - want).abs() < 1e-14, "c{j} = {cj}");
        }
    }
}
