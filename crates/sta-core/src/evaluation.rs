//! Evaluating a design's cart motion without cancellation (`docs/theory.md` (T2.3), (T7.4)).
//!
//! Write `b_j = a_j tf^(2−j)` for the flat operator (T7.4) in τ. Integrated twice from rest
//! under the end conditions (T7.6), the cart position is
//!
//! ```text
//! x0(τ) = M(τ) + Σ_{j≥2} b_j y^(j−2)(τ),      M = b_0 ∫∫ y + b_1 ∫ y
//! ```
//!
//! `M` is O(d) whatever the plant and the duration; the sum is y-sized, and `y ≫ d` when the
//! move is short for the plant (ω tf ≪ 1: `y ~ d/(ω tf)²`), but it vanishes at both ends. Formed
//! as one polynomial, `x0(1) = d` would be lost in the rounding of y-sized coefficients (metres
//! for a 2 m move in a microsecond). So the two parts are evaluated apart: `M` by compensated
//! Horner (as accurate as Horner in twice the precision), and `y` in factored form
//! `y = τ^m (τ − 1)^m r(τ)`, `m = deg P + 1`, whose derivatives up to order `m − 1` vanish
//! exactly at the ends.

use crate::bases::{binomial, binomial_row, falling_factorial};

/// `a + b` as the rounded sum and its exact rounding error (Knuth's TwoSum).
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Horner's rule with the rounding error of every step carried along (Graillat, Langlois and
/// Louvet's compensated Horner): the value and its correction.
pub(crate) fn horner_compensated(p: &[f64], x: f64) -> (f64, f64) {
    let Some((&last, rest)) = p.split_last() else {
        return (0.0, 0.0);
    };
    let (mut s, mut c) = (last, 0.0);
    for &a in rest.iter().rev() {
        let prod = s * x;
        let prod_err = s.mul_add(x, -prod);
        let (sum, sum_err) = two_sum(prod, a);
        s = sum;
        c = c * x + (prod_err + sum_err);
    }
    (s, c)
}

/// `Σ a_k b_k` by a compensated dot product (Dot2).
pub(crate) fn dot_compensated(a: &[f64], b: &[f64]) -> f64 {
    let (mut s, mut c) = (0.0, 0.0);
    for (&x, &y) in a.iter().zip(b) {
        let p = x * y;
        let p_err = x.mul_add(y, -p);
        let (sum, sum_err) = two_sum(s, p);
        s = sum;
        c += p_err + sum_err;
    }
    s + c
}

/// `Σ v_k` by a compensated sum (Kahan–Babuška–Neumaier through TwoSum).
pub(crate) fn sum_compensated(v: &[f64]) -> f64 {
    let (mut s, mut c) = (0.0, 0.0);
    for &x in v {
        let (sum, err) = two_sum(s, x);
        s = sum;
        c += err;
    }
    s + c
}

/// `b − A x`, each entry by a compensated dot product (Ogita, Rump and Oishi's Dot2): as
/// accurate as in twice the precision. A projection onto the conditions needs it: a condition
/// whose terms cancel has a plain residual no smaller than the rounding of its largest term,
/// and a correction computed from that residual stops there.
pub(crate) fn residual_compensated(
    a: &nalgebra::DMatrix<f64>,
    x: &nalgebra::DVector<f64>,
    b: &nalgebra::DVector<f64>,
) -> nalgebra::DVector<f64> {
    nalgebra::DVector::from_iterator(
        a.nrows(),
        (0..a.nrows()).map(|i| {
            let (mut s, mut c) = (b[i], 0.0);
            for k in 0..a.ncols() {
                let p = -a[(i, k)] * x[k];
                let p_err = (-a[(i, k)]).mul_add(x[k], -p);
                let (sum, sum_err) = two_sum(s, p);
                s = sum;
                c += p_err + sum_err;
            }
            s + c
        }),
    )
}

/// `r` with `a(τ) = τ^m (τ − 1)^m r(τ)`, when the remainders of that division (the end values
/// of `a` and its first `m − 1` derivatives) are rounding: each below `1e-7` of the largest
/// coefficient. `None` otherwise.
pub(crate) fn factor_ends(a: &[f64], m: usize) -> Option<Vec<f64>> {
    if a.len() < 2 * m + 1 {
        return None;
    }
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let small = |v: f64| v.abs() <= 1e-7 * scale;
    if !(scale > 0.0 && scale.is_finite() && a[..m].iter().all(|&v| small(v))) {
        return None;
    }
    // divide by τ^m (the remainder is a_0 + … + a_{m−1} τ^{m−1}), then m times by (τ − 1) by
    // synthetic division (each remainder is the value at τ = 1 of the quotient so far)
    let mut q = a[m..].to_vec();
    for _ in 0..m {
        let n = q.len();
        let mut out = vec![0.0; n - 1];
        let mut acc = 0.0;
        for k in (1..n).rev() {
            acc += q[k];
            out[k - 1] = acc;
        }
        if !small(acc + q[0]) {
            return None;
        }
        q = out;
    }
    Some(q)
}

/// `[∫₀¹ y, ∫₀¹ (1 − τ) y]` of `y = τ^m (τ − 1)^m r` by Gauss–Legendre (exact for the degree)
/// with compensated sums.
pub(crate) fn factored_integrals(r: &[f64], m: usize) -> [f64; 2] {
    weighted_integrals(m, |tau| horner(r, tau), r.len() + 2 * m)
}

/// `[∫ u f, ∫ (1 − τ) u f]`, `u = τ^m (τ − 1)^m`, for `f` a polynomial such that `u f` has
/// degree `degree`.
fn weighted_integrals(m: usize, f: impl Fn(f64) -> f64, degree: usize) -> [f64; 2] {
    let rule = crate::quadrature::GaussLegendre::new(degree / 2 + 2);
    let (mut s, mut c) = ([0.0; 2], [0.0; 2]);
    for (&t, &w) in rule.nodes().iter().zip(rule.weights()) {
        let u = (t * (t - 1.0)).powi(m as i32);
        let v = w * u * f(t);
        for (k, term) in [v, v * (1.0 - t)].into_iter().enumerate() {
            let (sum, err) = two_sum(s[k], term);
            s[k] = sum;
            c[k] += err;
        }
    }
    [s[0] + c[0], s[1] + c[1]]
}

/// The O(d) parts `[M(τ), b_0 ∫₀^τ y]`, `M = b_0 ∫₀^τ (τ − s) y + b_1 ∫₀^τ y`, by an
/// `nodes`-point Gauss–Legendre rule on the interval between τ and the nearer end: from 0 up
/// to τ ≤ 1/2, and from the whole integrals `ends = [∫₀¹ y, ∫₀¹ (1 − s) y]` back down from 1
/// otherwise, so that near either end only a small piece of y is integrated and nothing
/// cancels (the whole integrals are where the design's conditions put them, however large y
/// is in between).
pub(crate) fn anchored_mass(
    y: impl Fn(f64) -> f64,
    nodes: usize,
    b: [f64; 2],
    ends: [f64; 2],
    tau: f64,
) -> [f64; 2] {
    let rule = crate::quadrature::GaussLegendre::new(nodes);
    // ∫ over [lo, hi] of y and of (anchor − s) y
    let piece = |lo: f64, hi: f64, anchor: f64| {
        let h = hi - lo;
        let (mut a, mut w1) = (0.0, 0.0);
        for (&u, &w) in rule.nodes().iter().zip(rule.weights()) {
            let s = lo + h * u;
            let v = w * h * y(s);
            a += v;
            w1 += v * (anchor - s);
        }
        [a, w1]
    };
    let [b0, b1] = b;
    if tau <= 0.5 {
        let [i0, i1] = piece(0.0, tau, tau);
        [b0 * i1 + b1 * i0, b0 * i0]
    } else {
        let [j0, j1] = piece(tau, 1.0, 1.0);
        let (first, weighted) = (ends[0] - j0, ends[1] - j1);
        let second = weighted - (1.0 - tau) * first;
        [b0 * second + b1 * first, b0 * first]
    }
}

/// [`anchored_mass`] of the factored `y = τ^m (τ − 1)^m r`, with a rule exact for its degree.
pub(crate) fn factored_mass(
    r: &[f64],
    m: usize,
    b: [f64; 2],
    ends: [f64; 2],
    tau: f64,
) -> [f64; 2] {
    let nodes = (r.len() + 2 * m).div_ceil(2) + 2;
    anchored_mass(
        |s| (s * (s - 1.0)).powi(m as i32) * horner(r, s),
        nodes,
        b,
        ends,
        tau,
    )
}

/// Adds `δ_0 + δ_1 τ` to `r` so that `y = τ^m (τ − 1)^m r` meets `∫ y = targets[0]` and
/// `∫ (1 − τ) y = targets[1]`: two linear conditions, solved by Cramer's rule on the
/// moments of `u = τ^m (τ − 1)^m`.
pub(crate) fn polish_integrals(r: &mut Vec<f64>, m: usize, targets: [f64; 2]) {
    let [i0, i1] = factored_integrals(r, m);
    let deg = 2 * m + 2;
    let [a00, a10] = weighted_integrals(m, |_| 1.0, deg);
    let [a01, a11] = weighted_integrals(m, |t| t, deg);
    let det = a00 * a11 - a01 * a10;
    if !(det.is_finite() && det.abs() > 0.0) {
        return;
    }
    let (e0, e1) = (targets[0] - i0, targets[1] - i1);
    let d0 = (e0 * a11 - a01 * e1) / det;
    let d1 = (a00 * e1 - a10 * e0) / det;
    if r.len() < 2 {
        r.resize(2, 0.0);
    }
    r[0] += d0;
    r[1] += d1;
}

/// `τ^m (τ − 1)^m r` in powers of τ.
pub(crate) fn expand_factored(r: &[f64], m: usize) -> Vec<f64> {
    // (τ − 1)^m = Σ_k C(m, k) τ^k (−1)^(m−k)
    let mut p = vec![0.0; r.len() + 2 * m];
    for k in 0..=m {
        let w = binomial(m, k) * if (m - k) % 2 == 1 { -1.0 } else { 1.0 };
        for (j, &rj) in r.iter().enumerate() {
            p[m + k + j] += w * rj;
        }
    }
    p
}

/// `d^k/dτ^k [τ^m (τ − 1)^m]` for `k = 0..out.len()`, by Leibniz's rule on the two factors, so
/// that every order below `m` is exactly zero at τ = 0 and τ = 1.
fn end_weight(tau: f64, m: usize, out: &mut [f64]) {
    // d^l/dτ^l τ^m and d^l/dτ^l (τ − 1)^m, each formed once: the terms below take every pair
    // of orders, and a power apiece was most of the cost of sampling a cart motion
    let k_max = out.len().min(32);
    let (mut a, mut c) = ([0.0; 32], [0.0; 32]);
    for l in 0..k_max.min(m + 1) {
        let f = falling_factorial(m, l);
        a[l] = f * tau.powi((m - l) as i32);
        c[l] = f * (tau - 1.0).powi((m - l) as i32);
    }
    for (k, o) in out.iter_mut().enumerate().take(k_max) {
        *o = leibniz(k, &a, &c);
    }
}

/// `Σ_{l=0..=k} C(k, l) f_l g_{k−l}`, summed in the order of `l` (`k < 32`).
#[inline(always)]
fn leibniz(k: usize, f: &[f64; 32], g: &[f64; 32]) -> f64 {
    binomial_row(k)
        .iter()
        .zip(&f[..=k])
        .zip(g[..=k].iter().rev())
        .map(|((b, f), g)| b * f * g)
        .sum()
}

/// `y^(k)(τ)`, `k = 0..out.len()`, of `y = τ^m (τ − 1)^m r` from the derivative polynomials
/// `r_derivs[i] = r^(i)` (Leibniz's rule).
pub(crate) fn factored_derivatives(r_derivs: &[Vec<f64>], m: usize, tau: f64, out: &mut [f64]) {
    let k_max = out.len();
    let mut u = [0.0; 32];
    let mut rv = [0.0; 32];
    end_weight(tau, m, &mut u[..k_max]);
    for (i, v) in rv.iter_mut().enumerate().take(k_max) {
        *v = r_derivs.get(i).map_or(0.0, |p| horner(p, tau));
    }
    for (k, o) in out.iter_mut().enumerate() {
        *o = leibniz(k, &u, &rv);
    }
}

/// Horner's rule.
#[inline]
pub(crate) fn horner(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// The O(d) part `M = b_0 ∫∫ y + b_1 ∫ y` (τ-integrals from 0) of the cart position, in powers
/// of τ, from `y`'s.
pub(crate) fn mass_monomials(y: &[f64], b: &[f64]) -> Vec<f64> {
    let mut p = vec![0.0; y.len() + 2];
    for (k, &a) in y.iter().enumerate() {
        p[k + 2] += b[0] * a / ((k + 1) as f64 * (k + 2) as f64);
        if let Some(&b1) = b.get(1) {
            p[k + 1] += b1 * a / (k + 1) as f64;
        }
    }
    p
}

/// The cart state in τ-units from the O(d) parts and `y`'s derivatives: returns
/// `(x0, tf x0', tf² x0'', tf³ x0''')`. `mass = (M, M', correction of M, correction of M')`,
/// `dy[k] = y^(k)(τ)` for `k = 0..=deg P + 1`.
pub(crate) fn cart_from_parts(b: &[f64], mass: [f64; 4], dy: &[f64]) -> [f64; 4] {
    // the y-sized parts: each vanishes at the ends
    let (mut pos, mut vel, mut acc, mut jerk) = (0.0, 0.0, 0.0, 0.0);
    for (j, &bj) in b.iter().enumerate() {
        if bj == 0.0 {
            continue;
        }
        if j >= 2 {
            pos += bj * dy[j - 2];
        }
        if j >= 1 {
            vel += bj * dy[j - 1];
        }
        acc += bj * dy[j];
        jerk += bj * dy[j + 1];
    }
    let add = |m: f64, c: f64, v: f64| {
        let (s, e) = two_sum(m, v);
        s + (e + c)
    };
    [
        add(mass[0], mass[2], pos),
        add(mass[1], mass[3], vel),
        acc,
        jerk,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factoring_recovers_the_quotient_and_its_derivatives_vanish_at_the_ends() {
        for m in [3usize, 5, 7] {
            let r = vec![1.5, -2.0, 0.25, 3.0];
            let a = expand_factored(&r, m);
            let back = factor_ends(&a, m).unwrap();
            for (x, y) in back.iter().zip(&r) {
                assert!((x - y).abs() < 1e-12 * (1.0 + y.abs()));
            }
            let mut derivs = vec![back.clone()];
            for _ in 0..m + 2 {
                let d = derivs
                    .last()
                    .unwrap()
                    .iter()
                    .enumerate()
                    .skip(1)
                    .map(|(k, c)| k as f64 * c)
                    .collect();
                derivs.push(d);
            }
            let mut out = vec![0.0; m + 1];
            for tau in [0.0, 1.0] {
                factored_derivatives(&derivs, m, tau, &mut out);
                assert!(out[..m].iter().all(|&v| v == 0.0), "{m} {tau}: {out:?}");
            }
            // inside, against Horner on the expanded polynomial's derivatives
            factored_derivatives(&derivs, m, 0.3, &mut out);
            let mut p = a.clone();
            for (k, &o) in out.iter().enumerate() {
                let want = horner(&p, 0.3);
                assert!((o - want).abs() < 1e-11 * (1.0 + want.abs()), "m={m} k={k}");
                p = p
                    .iter()
                    .enumerate()
                    .skip(1)
                    .map(|(i, c)| i as f64 * c)
                    .collect();
            }
        }
        // not factorable: a polynomial that does not vanish at the ends
        assert!(factor_ends(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], 3).is_none());
    }

    #[test]
    fn compensated_horner_is_twice_as_precise() {
        // (x − 1)^7 expanded, near its root: plain Horner loses everything
        let p = expand_factored(&[1.0], 0);
        assert_eq!(p, vec![1.0]);
        let c: Vec<f64> = (0..=7)
            .map(|k| binomial(7, k) * if (7 - k) % 2 == 1 { -1.0 } else { 1.0 })
            .collect();
        let x = 1.0 + 1e-3;
        let (s, e) = horner_compensated(&c, x);
        let want = 1e-21;
        assert!(((s + e) - want).abs() < 1e-6 * want, "{}", s + e);
    }
}
