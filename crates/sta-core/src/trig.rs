//! A sine and cosine for the small angles of a successful move, on the integrators' hot path
//! ((T1.1), (T6.1) of `docs/theory.md` evaluate them at every stage of every step).

use crate::lanes::{F64x2, Lanes};

/// `(sin x, cos x)`: for |x| ≤ 1/4 (the angles of a successful move) Taylor polynomials in x²
/// of degrees 13 and 14, truncation error below 1e-20 relative, evaluated by Estrin's scheme
/// so that the latency on an integrator's stage-to-stage dependency chain is a few
/// multiply–adds; for 1/4 < |x| ≤ 1/2 (the outer links of a swinging chain) the same
/// polynomials two terms longer, out of line; libm's `sin_cos` beyond.
///
/// ```
/// let (s, c) = sta_core::trig::sin_cos(0.1);
/// assert!((s - 0.1f64.sin()).abs() <= 2.0 * f64::EPSILON * 0.1);
/// assert!((c - 0.1f64.cos()).abs() <= 2.0 * f64::EPSILON);
/// ```
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SMALL {
        return wide_sin_cos(x);
    }
    small_sin_cos(x)
}

/// [`sin_cos`] for |x| > [`SMALL`]: Taylor polynomials of degrees 15 and 16 up to |x| = 1/2
/// (truncation below 2e-20 relative; within an ulp of libm, tested), libm beyond. Out of line,
/// as libm was: the small-angle path stays as short as it was.
#[inline(never)]
fn wide_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > WIDE {
        return x.sin_cos();
    }
    wide_poly(x)
}

/// The largest |x| the longer polynomials of [`wide_sin_cos`] are used for.
const WIDE: f64 = 0.5;

/// The polynomials of [`wide_sin_cos`], on one value or on lanes.
#[inline(always)]
fn wide_poly<T: Lanes>(x: T) -> (T, T) {
    let c = T::splat;
    let z = x * x;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (c(S[0]) + c(S[1]) * z)
        + z2 * (c(S[2]) + c(S[3]) * z)
        + z4 * ((c(S[4]) + c(S[5]) * z) + z2 * c(S[6]));
    let pc = (c(C[0]) + c(C[1]) * z)
        + z2 * (c(C[2]) + c(C[3]) * z)
        + z4 * ((c(C[4]) + c(C[5]) * z) + z2 * (c(C[6]) + c(C[7]) * z));
    (x + (x * z) * ps, c(1.0) + z * pc)
}

/// The sines and cosines of two angles at once (lane 0 and lane 1; the links of a double
/// pendulum): both lanes on the polynomials of [`sin_cos`] for |x| ≤ 1/4, on the longer ones
/// when the larger angle is up to 1/2 (then an angle below 1/4 may differ from [`sin_cos`]'s
/// by an ulp: both are within an ulp of libm), libm for each beyond. One branch for the pair,
/// half the arithmetic instructions of two scalar evaluations.
#[inline(always)]
pub(crate) fn sin_cos_pair(x: F64x2) -> (F64x2, F64x2) {
    let m = x.max_abs();
    if m <= SMALL {
        small_sin_cos(x)
    } else if m <= WIDE {
        wide_poly(x)
    } else {
        let [a, b] = x.to_array();
        let ((sa, ca), (sb, cb)) = (sin_cos(a), sin_cos(b));
        (F64x2::new(sa, sb), F64x2::new(ca, cb))
    }
}

/// The Taylor coefficients of sin x = x + x·Σ S_k x^(2k+2) and cos x = 1 + Σ C_k x^(2k+2).
const S: [f64; 7] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
const C: [f64; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// [`sin_cos`] of every entry, into `(sines, cosines)`, to the bit the same values: when all
/// the angles are small (a successful move) the polynomials run on all of them side by side,
/// which the compiler turns into packed arithmetic (one branch for the lot instead of one per
/// angle: a chain's right-hand side takes the sine and cosine of every link).
///
/// ```
/// let (s, c) = sta_core::trig::sin_cos_array(&[0.1, -0.2, 0.7]);
/// for (i, x) in [0.1f64, -0.2, 0.7].into_iter().enumerate() {
///     assert_eq!((s[i], c[i]), sta_core::trig::sin_cos(x));
/// }
/// ```
#[inline(always)]
pub fn sin_cos_array<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (mut s, mut c) = ([0.0; N], [0.0; N]);
    let all_small = x.iter().all(|v| v.abs() <= SMALL);
    for ((s, c), &x) in s.iter_mut().zip(c.iter_mut()).zip(x) {
        (*s, *c) = if all_small {
            small_sin_cos(x)
        } else {
            sin_cos(x)
        };
    }
    (s, c)
}

/// The largest |x| [`small_sin_cos`] is used for (its truncation error below 1e-20 relative).
const SMALL: f64 = 0.25;

/// The Taylor polynomials of [`sin_cos`], for |x| ≤ [`SMALL`], on one value or on lanes.
#[inline(always)]
fn small_sin_cos<T: Lanes>(x: T) -> (T, T) {
    let c = T::splat;
    let z = x * x;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (c(S[0]) + c(S[1]) * z) + z2 * (c(S[2]) + c(S[3]) * z) + z4 * (c(S[4]) + c(S[5]) * z);
    let pc = (c(C[0]) + c(C[1]) * z)
        + z2 * (c(C[2]) + c(C[3]) * z)
        + z4 * ((c(C[4]) + c(C[5]) * z) + z2 * c(C[6]));
    (x + (x * z) * ps, c(1.0) + z * pc)
}

#[cfg(test)]
mod tests {
    #[test]
    fn agrees_with_libm_to_an_ulp_or_two() {
        for k in -1000..=1000 {
            let x = 0.3 * k as f64 / 1000.0;
            let (s, c) = super::sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs().max(1e-300),
                "{x}"
            );
            assert!((c - c0).abs() <= 2.0 * f64::EPSILON, "{x}");
        }
    }

    #[test]
    fn pairs_are_within_an_ulp_of_libm_and_the_same_as_sin_cos_when_small() {
        use crate::lanes::F64x2;
        let ulp = |v: f64| f64::from_bits(v.abs().to_bits() + 1) - v.abs();
        for k in -400..=400 {
            for j in [-0.7, -0.3, -0.1, 0.0, 0.05, 0.2, 0.45, 0.6] {
                let (a, b) = (0.6 * k as f64 / 400.0, j);
                let (s, c) = super::sin_cos_pair(F64x2::new(a, b));
                let (s, c) = (s.to_array(), c.to_array());
                for (i, x) in [a, b].into_iter().enumerate() {
                    let (s0, c0) = x.sin_cos();
                    assert!((s[i] - s0).abs() <= ulp(s0), "sin {x} beside {a}, {b}");
                    assert!((c[i] - c0).abs() <= ulp(c0), "cos {x} beside {a}, {b}");
                    if a.abs().max(b.abs()) <= 0.25 || x.abs() > 0.5 {
                        assert_eq!((s[i], c[i]), super::sin_cos(x));
                    }
                }
            }
        }
    }

    #[test]
    fn the_longer_polynomials_are_within_an_ulp_of_libm() {
        let ulp = |v: f64| f64::from_bits(v.abs().to_bits() + 1) - v.abs();
        for k in 0..=100_000 {
            let x = 0.25 + 0.3 * k as f64 / 100_000.0;
            for x in [x, -x] {
                let (s, c) = super::sin_cos(x);
                let (s0, c0) = x.sin_cos();
                assert!((s - s0).abs() <= ulp(s0), "sin {x}: {s} vs {s0}");
                assert!((c - c0).abs() <= ulp(c0), "cos {x}: {c} vs {c0}");
            }
        }
    }
}
