//! Linear conditions on α: point values of a derivative and weighted integrals
//! (`docs/theory.md` (T4.2)).
//!
//! Every condition of an invariant-based design — the end conditions (T2.4), the cart's arrival
//! at rest (T2.5) and at `d` (T2.6), the robustness conditions (T4.8), the extra end conditions
//! of `poly:N` (T4.9) — is a linear functional `ℓ` with a target: `ℓ(α) = target`. Applied to
//! the basis it gives one row of the system `A c = b` (T4.3); how a condition reads an ansatz
//! (its row, residual and natural scale) is in [`ansatz`](crate::ansatz), beside the trait.

use std::fmt;
use std::sync::Arc;

/// The weight `w(τ)` of an integral condition `∫₀¹ w(τ) α^(j)(τ) dτ`.
#[derive(Clone)]
pub enum Weight {
    /// `w = 1`.
    One,
    /// `w = 1 − τ`.
    OneMinusTau,
    /// `w = sinh(k (1 − τ))`.
    Sinh(f64),
    /// `w = cosh(k (1 − τ))`.
    Cosh(f64),
    /// `w = sin(k (1 − τ))`.
    Sin(f64),
    /// `w = cos(k (1 − τ))`.
    Cos(f64),
    /// `w = e^{a(1 − τ)} cos(b (1 − τ))`: the real part of a damped mode's kernel (T7.7).
    DampedCos(f64, f64),
    /// `w = e^{a(1 − τ)} sin(b (1 − τ))`: the imaginary part of a damped mode's kernel (T7.7).
    DampedSin(f64, f64),
    /// A user-supplied weight (reported as `custom`).
    Custom(Arc<dyn Fn(f64) -> f64 + Send + Sync>),
}

impl Weight {
    /// Gauss–Legendre nodes this weight needs on `[0, 1]` beyond those of the basis it
    /// multiplies: its argument spans `|k|` radians, and a rule resolves about two radians of
    /// oscillation (or of exponential growth) per node, so a crane's second mode (ω tf ≈ 230)
    /// needs about 140 more than a low-degree basis; without them the robustness conditions
    /// of that mode were wrong by 2e-2 and a larger basis was found "infeasible" where a
    /// smaller one designed (T4.8), (T7.7).
    pub fn extra_quadrature_nodes(&self) -> usize {
        let span = match self {
            Weight::One | Weight::OneMinusTau | Weight::Custom(_) => 0.0,
            Weight::Sinh(k) | Weight::Cosh(k) | Weight::Sin(k) | Weight::Cos(k) => k.abs(),
            Weight::DampedCos(a, b) | Weight::DampedSin(a, b) => a.abs() + b.abs(),
        };
        if span.is_finite() && span > 0.0 {
            (0.6 * span).ceil().min(crate::quadrature::MAX_NODES as f64) as usize + 10
        } else {
            0
        }
    }

    /// `w(τ)`.
    #[inline]
    pub fn eval(&self, tau: f64) -> f64 {
        match self {
            Weight::One => 1.0,
            Weight::OneMinusTau => 1.0 - tau,
            Weight::Sinh(k) => (k * (1.0 - tau)).sinh(),
            Weight::Cosh(k) => (k * (1.0 - tau)).cosh(),
            Weight::Sin(k) => (k * (1.0 - tau)).sin(),
            Weight::Cos(k) => (k * (1.0 - tau)).cos(),
            Weight::DampedCos(a, b) => (a * (1.0 - tau)).exp() * (b * (1.0 - tau)).cos(),
            Weight::DampedSin(a, b) => (a * (1.0 - tau)).exp() * (b * (1.0 - tau)).sin(),
            Weight::Custom(f) => f(tau),
        }
    }
}

impl fmt::Debug for Weight {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Weight::One => write!(f, "1"),
            Weight::OneMinusTau => write!(f, "1-tau"),
            Weight::Sinh(k) => write!(f, "sinh({k}(1-tau))"),
            Weight::Cosh(k) => write!(f, "cosh({k}(1-tau))"),
            Weight::Sin(k) => write!(f, "sin({k}(1-tau))"),
            Weight::Cos(k) => write!(f, "cos({k}(1-tau))"),
            Weight::DampedCos(a, b) => write!(f, "exp({a}(1-tau))cos({b}(1-tau))"),
            Weight::DampedSin(a, b) => write!(f, "exp({a}(1-tau))sin({b}(1-tau))"),
            Weight::Custom(_) => write!(f, "custom"),
        }
    }
}

/// A linear functional on α (as a function of τ).
#[derive(Debug, Clone)]
pub enum Functional {
    /// `α^(order)(tau)`: a τ-derivative at a point of `[0, 1]`.
    Point {
        /// τ ∈ [0, 1].
        tau: f64,
        /// Derivative order `j`.
        order: usize,
    },
    /// `∫₀¹ w(τ) α^(order)(τ) dτ`.
    Integral {
        /// The weight `w`.
        weight: Weight,
        /// Derivative order `j`.
        order: usize,
    },
}

/// A named condition `ℓ(α) = target`.
#[derive(Debug, Clone)]
pub struct Condition {
    /// Name used in reports and errors, e.g. `alpha''(0)` or `cart_position(tf)`.
    pub name: String,
    /// The functional `ℓ`.
    pub functional: Functional,
    /// The value `ℓ(α)` must take (metres times the functional's units).
    pub target: f64,
}

impl Condition {
    /// `α^(order)(τ) = target`.
    pub fn point(name: impl Into<String>, tau: f64, order: usize, target: f64) -> Self {
        Self {
            name: name.into(),
            functional: Functional::Point { tau, order },
            target,
        }
    }

    /// `∫₀¹ w(τ) α^(order)(τ) dτ = target`.
    pub fn integral(name: impl Into<String>, weight: Weight, order: usize, target: f64) -> Self {
        Self {
            name: name.into(),
            functional: Functional::Integral { weight, order },
            target,
        }
    }

    /// `α^(j)(τb) = 0` at τb = 0 and 1 for `j` in `orders`, named `alpha^(j)(0)`, `alpha^(j)(1)`.
    pub fn vanishing_at_ends(orders: std::ops::Range<usize>) -> Vec<Self> {
        Self::vanishing_at_ends_of("alpha", orders)
    }

    /// As [`Condition::vanishing_at_ends`] for a function named `base` (`z` for a chain).
    pub fn vanishing_at_ends_of(base: &str, orders: std::ops::Range<usize>) -> Vec<Self> {
        let mut out = Vec::new();
        for end in [0.0, 1.0] {
            for j in orders.clone() {
                out.push(Self::point(
                    format!("{}({})", derivative_name(base, j), end as u8),
                    end,
                    j,
                    0.0,
                ));
            }
        }
        out
    }
}

/// `alpha`, `alpha'`, `alpha''`, `alpha'''`, then `alpha^(j)`.
pub fn derivative_name(base: &str, order: usize) -> String {
    match order {
        0..=3 => format!("{base}{}", "'".repeat(order)),
        _ => format!("{base}^({order})"),
    }
}
