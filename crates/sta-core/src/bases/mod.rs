//! The ansatz families the framework ships, and the parser of their names.
//!
//! | name | family | equation |
//! |---|---|---|
//! | `poly7` | the paper's degree-7 polynomial | (T2.7) |
//! | `poly:N` | odd degree `N ≥ 7`, higher end derivatives vanish | (T4.9) |
//!
//! Other families register here as they are added; a user type needs no registration (any
//! `impl Ansatz` can be designed with directly).

mod polynomial;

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

/// Binomial coefficient `C(n, k)` as a float.
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// `(p r)^(order)` by the Leibniz rule, from the derivatives `p(j)`, `r(j)` of two factors.
pub fn product_derivative(p: impl Fn(usize) -> f64, r: impl Fn(usize) -> f64, order: usize) -> f64 {
    (0..=order)
        .map(|j| binomial(order, j) * p(j) * r(order - j))
        .sum()
}

/// Builds an ansatz from its CLI name: `poly7`, `poly:N`.
///
/// ```
/// let a = sta_core::bases::from_name("poly:9")?;
/// assert_eq!(a.len(), 10);
/// assert!(sta_core::bases::from_name("poly:8").is_err());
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
        let a = arg.ok_or_else(|| bad("expects a size, e.g. poly:9"))?;
        a.trim()
            .parse::<usize>()
            .map_err(|_| bad("the size must be a non-negative integer"))
    };
    match family {
        "poly7" if arg.is_none() => Ok(Box::new(Polynomial::paper())),
        "poly" => Ok(Box::new(Polynomial::new(parse_n(arg)?)?)),
        _ => Err(bad(&format!("unknown family; known: {}", KNOWN.join(", ")))),
    }
}

/// The names [`from_name`] accepts, for help texts.
pub const KNOWN: &[&str] = &["poly7", "poly:N (odd N >= 7)"];
