//! The ansatz families the framework ships, and the parser of their names.
//!
//! | name | family | equation |
//! |---|---|---|
//! | `poly7` | the paper's degree-7 polynomial | (T2.7) |
//! | `poly:N` | odd degree `N ≥ 7`, higher end derivatives vanish | (T4.9) |
//! | `fourier:N` | `N ≥ 4` sine terms, meets α = α'' = 0 at the ends by itself | (T4.10) |
//! | `bernstein:N` | degree `7 ≤ N ≤ 100` in the Bernstein basis, for optimisation | (T4.11) |
//!
//! Other families register here as they are added; a user type needs no registration (any
//! `impl Ansatz` can be designed with directly).

mod bernstein;
mod fourier;
mod polynomial;

pub use bernstein::Bernstein;
pub use fourier::Fourier;
pub use polynomial::Polynomial;

use crate::ansatz::Ansatz;
use crate::error::CoreError;

/// `d^j/dx^j x^k` at `x`: `k!/(k−j)! x^(k−j)`, zero for `j > k`.
#[inline]
pub fn monomial_derivative(k: usize, j: usize, x: f64) -> f64 {
    if j > k {
        return 0.0;
    }
    falling_factorial(k, j) * x.powi((k - j) as i32)
}

/// `k (k−1) ⋯ (k−j+1)`.
#[inline]
pub fn falling_factorial(k: usize, j: usize) -> f64 {
    (0..j).map(|i| (k - i) as f64).product()
}

/// Binomial coefficient `C(n, k)` as a float (exact while it is below 2⁵³).
#[inline]
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    if n < PASCAL.len() {
        return PASCAL[n][k];
    }
    let k = k.min(n - k);
    // every partial product is C(n, i + 1)·(i + 1), so each division is exact
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// `C(n, k)` for `n ≤ 32` by Pascal's rule in integers: the Leibniz sums of the cart's
/// derivatives read one per term, thousands of times per motion sampled.
const PASCAL: [[f64; 33]; 33] = pascal();

/// `[C(n, 0), …, C(n, n)]` for `n ≤ 32`, the values of [`binomial`].
#[inline]
pub(crate) fn binomial_row(n: usize) -> &'static [f64] {
    &PASCAL[n][..=n]
}

const fn pascal() -> [[f64; 33]; 33] {
    let mut int = [[0u64; 33]; 33];
    let mut out = [[0.0; 33]; 33];
    let mut n = 0;
    while n < 33 {
        int[n][0] = 1;
        let mut k = 1;
        while k <= n {
            int[n][k] = int[n - 1][k - 1] + int[n - 1][k];
            k += 1;
        }
        k = 0;
        while k <= n {
            out[n][k] = int[n][k] as f64;
            k += 1;
        }
        n += 1;
    }
    out
}

/// `(p r)^(order)` by the Leibniz rule, from the derivatives `p(j)`, `r(j)` of two factors.
pub fn product_derivative(p: impl Fn(usize) -> f64, r: impl Fn(usize) -> f64, order: usize) -> f64 {
    (0..=order)
        .map(|j| binomial(order, j) * p(j) * r(order - j))
        .sum()
}

/// The name of the polynomial of `degree` with no conditions of its own beyond the move's:
/// `poly:N` up to [`Polynomial::MAX_DEGREE`], the same polynomial in the Bernstein basis
/// beyond (monomials of degree 19 and more are too ill-conditioned). With `N = 4n + 3` for an
/// n-link plant it is the unique design (T7.9).
///
/// ```
/// use sta_core::bases::unique_polynomial;
/// assert_eq!(unique_polynomial(15), "poly:15");
/// assert_eq!(unique_polynomial(19), "bernstein:19");
/// ```
pub fn unique_polynomial(degree: usize) -> String {
    if degree <= Polynomial::MAX_DEGREE {
        format!("poly:{degree}")
    } else {
        format!("bernstein:{degree}")
    }
}

/// Builds an ansatz from its CLI name: `poly7`, `poly:N`, `fourier:N`, `bernstein:N`.
///
/// ```
/// let a = sta_core::bases::from_name("poly:9")?;
/// assert_eq!(a.len(), 10);
/// assert!(sta_core::bases::from_name("poly:8").is_err());
/// assert_eq!(sta_core::bases::from_name("fourier:8")?.len(), 8);
/// assert_eq!(sta_core::bases::from_name(sta_core::design::ROOMY_BASIS)?.len(), 17);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
pub fn from_name(name: &str) -> Result<Box<dyn Ansatz>, CoreError> {
    let bad = |reason: &str| CoreError::InvalidAnsatz {
        name: name.to_string(),
        reason: reason.to_string(),
    };
    let (family, arg) = match name.split_once(':') {
        Some((f, a)) => (f, Some(a)),
        None => (name, None),
    };
    let parse_n = |arg: Option<&str>| -> Result<usize, CoreError> {
        let a = arg.ok_or_else(|| bad(&format!("expects a size, e.g. {family}:9")))?;
        a.trim()
            .parse::<usize>()
            .map_err(|_| bad("the size must be a non-negative integer"))
    };
    match family {
        "poly7" if arg.is_none() => Ok(Box::new(Polynomial::paper())),
        "poly" => Ok(Box::new(Polynomial::new(parse_n(arg)?)?)),
        "fourier" => Ok(Box::new(Fourier::new(parse_n(arg)?)?)),
        "bernstein" => Ok(Box::new(Bernstein::new(parse_n(arg)?)?)),
        _ => Err(bad(&format!("unknown family; known: {}", KNOWN.join(", ")))),
    }
}

/// The names [`from_name`] accepts, for help texts.
pub const KNOWN: &[&str] = &[
    "poly7",
    "poly:N (odd N >= 7)",
    "fourier:N (4 <= N <= 200 sine terms)",
    "bernstein:N (degree 7 <= N <= 100)",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Kinematics, LinearDesign, Move, Pendulum};
    use proptest::prelude::*;

    #[test]
    fn pascals_table_is_the_product_formula_to_the_bit() {
        for n in 0..PASCAL.len() {
            let mut row_sum = 0.0;
            for k in 0..=n + 1 {
                let kk = k.min(n.saturating_sub(k));
                let product = if k > n {
                    0.0
                } else {
                    (0..kk).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
                };
                assert_eq!(binomial(n, k).to_bits(), product.to_bits(), "C({n}, {k})");
                row_sum += binomial(n, k);
            }
            assert_eq!(row_sum, 2f64.powi(n as i32));
        }
        // beyond the table, the product formula (C(40, 20) is an exact integer)
        assert_eq!(binomial(40, 20), 137_846_528_820.0);
    }

    /// Coefficients of the Fig. 3 design (l = 10, d = 2, tf = 6) divided by `d/S`, `S = σω²tf²`:
    /// the dimensionless shape, which does not depend on the move (exact integers for `poly:N`).
    fn shape(name: &str) -> String {
        let (pend, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
        let unit = mv.d() / Kinematics::new(&pend, &mv).stiffness();
        let p = LinearDesign::with_shared_ansatz(pend, mv, from_name(name).unwrap().into())
            .solve()
            .unwrap();
        let c = p
            .output_monomials()
            .unwrap_or(p.coefficients())
            .iter()
            .map(|c| {
                // 9 significant digits (the solves are good to ~1e-11); rounding noise is zero
                let v = c / unit;
                if v.abs() < 1e-9 {
                    "0".to_string()
                } else {
                    format!("{v:.8e}")
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        format!(
            "{name} ({})\n{c}",
            p.report().objective.as_deref().unwrap_or("unique")
        )
    }

    #[test]
    fn snapshot_polynomial_shapes() {
        insta::assert_snapshot!("poly9", shape("poly:9"));
        insta::assert_snapshot!("poly11", shape("poly:11"));
    }

    #[test]
    fn snapshot_fourier_coefficients() {
        insta::assert_snapshot!("fourier4", shape("fourier:4"));
        insta::assert_snapshot!("fourier8", shape("fourier:8"));
    }

    #[test]
    fn names_round_trip_and_reject_garbage() {
        for name in [
            "poly7",
            "poly:9",
            "fourier:4",
            "fourier:40",
            "bernstein:7",
            "bernstein:40",
        ] {
            assert_eq!(from_name(name).unwrap().name(), name);
        }
        for bad in [
            "fourier",
            "fourier:x",
            "fourier:2",
            "bernstein:6",
            "bernstein:101",
            "chebyshev:5",
        ] {
            assert!(
                matches!(from_name(bad), Err(CoreError::InvalidAnsatz { .. })),
                "{bad}"
            );
        }
    }

    proptest! {
        #[test]
        fn bernstein_is_a_partition_of_unity_with_consistent_derivatives(
            n in 7usize..=60, tau in 0.0f64..=1.0, order in 0usize..3,
        ) {
            let b = Bernstein::new(n).unwrap();
            let mut v = vec![0.0; n + 1];
            b.basis(tau, 0, &mut v);
            prop_assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-13);
            prop_assert!(v.iter().all(|&x| x >= 0.0));
            // derivative of order j+1 against a central difference of order j
            let h = 1e-6;
            let (lo, hi) = ((tau - h).max(0.0), (tau + h).min(1.0));
            let (mut a, mut c, mut d) = (vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1]);
            b.basis(lo, order, &mut a);
            b.basis(hi, order, &mut c);
            b.basis(tau, order + 1, &mut d);
            let scale = falling_factorial(n, order + 1);
            for k in 0..=n {
                let fd = (c[k] - a[k]) / (hi - lo);
                prop_assert!((fd - d[k]).abs() < 1e-4 * scale, "k={} fd={} d={}", k, fd, d[k]);
            }
        }

        #[test]
        fn fourier_designs_meet_every_condition(n in 4usize..=40, d in -5.0f64..5.0, tf in 1.0f64..12.0) {
            let (pend, mv) = (Pendulum::new(10.0).unwrap(), Move::new(d, tf).unwrap());
            let p = LinearDesign::new(pend, mv, Fourier::new(n).unwrap()).solve().unwrap();
            prop_assert_eq!(p.report().identically_met.len(), 4);
            prop_assert_eq!(p.report().rank, 4);
            prop_assert!(p.report().max_relative_residual(1e-3) < 1e-9);
        }
    }
}
