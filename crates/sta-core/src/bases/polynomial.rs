//! Monomial polynomials: the paper's degree-7 α (T2.7) and the `poly:N` family (T4.9).
//!
//! `poly:N` (odd `N ≥ 7`) has the `N + 1` monomials `τ^k`, k = 0..N, and asks α^(j) = 0 at both
//! ends for j = 0..(N−3)/2; with the two integral conditions (T2.5)–(T2.6) that is `N + 1`
//! conditions, a unique solution. `N = 7` is the paper's protocol; `N = 9` also makes the cart
//! jerk vanish at the ends. Monomials are ill-conditioned at high degree, hence the cap
//! [`Polynomial::MAX_DEGREE`]: use a Bernstein or Legendre basis beyond it.

use crate::ansatz::Ansatz;
use crate::condition::{Condition, Weight};
use crate::error::CoreError;

/// α = Σ_{k=0..N} c_k τ^k with the end conditions of `poly:N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Polynomial {
    degree: usize,
    paper: bool,
}

impl Polynomial {
    /// Highest degree accepted (monomial conditioning grows like 10^(N/2)).
    pub const MAX_DEGREE: usize = 15;

    /// The paper's degree-7 protocol (`poly7`).
    pub fn paper() -> Self {
        Self {
            degree: 7,
            paper: true,
        }
    }

    /// `poly:N`, odd `N` in `7..=MAX_DEGREE`.
    pub fn new(degree: usize) -> Result<Self, CoreError> {
        let name = format!("poly:{degree}");
        if degree < 7 {
            return Err(CoreError::InvalidAnsatz {
                name,
                reason:
                    "the degree must be at least 7 (a single pendulum's unique design; a chain \
                         of N links needs 4N + 3)"
                        .into(),
            });
        }
        if degree % 2 == 0 {
            return Err(CoreError::InvalidAnsatz {
                name,
                reason: "the degree must be odd".into(),
            });
        }
        if degree > Self::MAX_DEGREE {
            return Err(CoreError::InvalidAnsatz {
                name,
                reason: format!(
                    "monomials beyond degree {} are too ill-conditioned; use a Bernstein basis",
                    Self::MAX_DEGREE
                ),
            });
        }
        Ok(Self {
            degree,
            paper: false,
        })
    }

    /// Degree `N`.
    pub fn degree(&self) -> usize {
        self.degree
    }
}

impl Ansatz for Polynomial {
    fn name(&self) -> String {
        if self.paper {
            "poly7".into()
        } else {
            format!("poly:{}", self.degree)
        }
    }

    fn len(&self) -> usize {
        self.degree + 1
    }

    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        // k!/(k−j)! τ^(k−j) with the power and the falling factorial carried from k − 1
        let n = self.len();
        out[..n.min(order)].iter_mut().for_each(|o| *o = 0.0);
        if order >= n {
            return;
        }
        let mut power = 1.0;
        let mut factor = crate::bases::falling_factorial(order, order);
        for (k, o) in out.iter_mut().enumerate().take(n).skip(order) {
            if k > order {
                power *= tau;
                factor = factor * k as f64 / (k - order) as f64;
            }
            *o = factor * power;
        }
    }

    fn integrals(&self, weight: &Weight, order: usize, out: &mut [f64]) {
        // Closed forms for the polynomial weights: ∫₀¹ τ^m = 1/(m+1), ∫₀¹ (1−τ) τ^m = 1/((m+1)(m+2)).
        let denominator = match weight {
            Weight::One => |m: f64| m + 1.0,
            Weight::OneMinusTau => |m: f64| (m + 1.0) * (m + 2.0),
            _ => {
                let nodes = self.quadrature_nodes();
                return crate::ansatz::quadrature_integrals(self, weight, order, nodes, out);
            }
        };
        for (k, o) in out.iter_mut().enumerate().take(self.len()) {
            *o = if order > k {
                0.0
            } else {
                crate::bases::falling_factorial(k, order) / denominator((k - order) as f64)
            };
        }
    }

    fn quadrature_nodes(&self) -> usize {
        // exact for the polynomial weights; ample for the smooth robustness kernels
        (self.degree + 2) / 2 + 48
    }

    fn antiderivatives(&self, tau: f64, first: &mut [f64], second: &mut [f64]) {
        for k in 0..self.len() {
            let kf = k as f64;
            first[k] = tau.powi(k as i32 + 1) / (kf + 1.0);
            second[k] = tau.powi(k as i32 + 2) / ((kf + 1.0) * (kf + 2.0));
        }
    }

    fn extra_conditions(&self) -> Vec<Condition> {
        Condition::vanishing_at_ends(3..(self.degree - 3) / 2 + 1)
    }

    fn monomial_coefficients(&self, c: &[f64]) -> Option<Vec<f64>> {
        Some(c[..self.len()].to_vec())
    }
}
