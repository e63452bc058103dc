//! Polynomials of degree `N` in the Bernstein basis, `bernstein:N` (`docs/theory.md` (T4.11)).
//!
//! α(τ) = Σ_{k=0..N} c_k B_{k,N}(τ), `B_{k,N} = C(N,k) τ^k (1 − τ)^(N−k)`: `N + 1`
//! coefficients. The basis is a partition of unity with non-negative members, so a coefficient
//! is of the size of α and evaluation (de Casteljau's triangle) is stable at any degree — the
//! high-degree polynomial for optimisation, where monomials are hopeless. The end conditions
//! are local: α^(j)(0) involves `c_0..c_j` only, so (T2.4) fixes `c_0 = c_1 = c_2 = 0` and
//! `c_{N−2} = c_{N−1} = c_N = 0`. `bernstein:7` spans the same space as the paper's `poly7`,
//! and `bernstein:N` contains every polynomial design of degree ≤ N.
//!
//! Derivatives: `B_{k,N}^(j) = N!/(N−j)! Σ_i (−1)^(j−i) C(j,i) B_{k−i,N−j}`; antiderivatives:
//! `∫₀^τ B_{k,N} = (1/(N+1)) Σ_{i>k} B_{i,N+1}(τ)`; integrals: `∫₀¹ B_{k,N} = 1/(N+1)`.

use crate::ansatz::{with_buffer, Ansatz};
use crate::bases::falling_factorial;
use crate::condition::Weight;
use crate::error::CoreError;

/// α = Σ_{k=0..N} c_k B_{k,N}(τ): degree `N`, `N + 1` coefficients.
///
/// ```
/// use sta_core::{bases::Bernstein, LinearDesign, Move, Pendulum};
/// // the paper's space in another basis: the same unique design
/// let p = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Bernstein::new(7)?).solve()?;
/// assert_eq!(p.report().rank, 8);
/// assert!(p.report().condition_number < 1e3);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bernstein {
    degree: usize,
}

impl Bernstein {
    /// Lowest degree: eight coefficients for the eight move conditions.
    pub const MIN_DEGREE: usize = 7;
    /// Highest degree accepted.
    pub const MAX_DEGREE: usize = 100;

    /// `bernstein:N`, `N` in `MIN_DEGREE..=MAX_DEGREE`.
    pub fn new(degree: usize) -> Result<Self, CoreError> {
        if !(Self::MIN_DEGREE..=Self::MAX_DEGREE).contains(&degree) {
            return Err(CoreError::InvalidAnsatz {
                name: format!("bernstein:{degree}"),
                reason: format!(
                    "the degree must be in {}..={} (degree 7 has the 8 coefficients a single \
                     pendulum's move conditions need; a chain of N links needs degree 4N + 3)",
                    Self::MIN_DEGREE,
                    Self::MAX_DEGREE
                ),
            });
        }
        Ok(Self { degree })
    }

    /// Degree `N`.
    pub fn degree(&self) -> usize {
        self.degree
    }
}

/// `B_{k,m}(τ)` for k = 0..=m into `out[..=m]` (de Casteljau's triangle, no binomials).
fn bernstein_values(m: usize, tau: f64, out: &mut [f64]) {
    let u = 1.0 - tau;
    out[0] = 1.0;
    for j in 1..=m {
        out[j] = tau * out[j - 1];
        for k in (1..j).rev() {
            out[k] = u * out[k] + tau * out[k - 1];
        }
        out[0] *= u;
    }
}

impl Ansatz for Bernstein {
    fn name(&self) -> String {
        format!("bernstein:{}", self.degree)
    }

    fn len(&self) -> usize {
        self.degree + 1
    }

    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        let n = self.degree;
        let out = &mut out[..n + 1];
        if order > n {
            out.iter_mut().for_each(|v| *v = 0.0);
            return;
        }
        let m = n - order;
        bernstein_values(m, tau, out);
        // apply the backward difference b_k ← b_{k−1} − b_k `order` times, growing the length
        for len in m + 1..=n {
            // current values live in out[..len]; the new ones in out[..=len]
            out[len] = out[len - 1];
            for k in (1..len).rev() {
                out[k] = out[k - 1] - out[k];
            }
            out[0] = -out[0];
        }
        if order > 0 {
            let f = falling_factorial(n, order);
            out.iter_mut().for_each(|v| *v *= f);
        }
    }

    fn integrals(&self, weight: &Weight, order: usize, out: &mut [f64]) {
        let n = self.degree;
        let nf = n as f64;
        match (weight, order) {
            // ∫₀¹ B_{k,N} = 1/(N+1); (1 − τ) B_{k,N} = (N+1−k)/(N+1) B_{k,N+1}
            (Weight::One, 0) => out[..=n].iter_mut().for_each(|v| *v = 1.0 / (nf + 1.0)),
            (Weight::OneMinusTau, 0) => {
                for (k, v) in out[..=n].iter_mut().enumerate() {
                    *v = (nf + 1.0 - k as f64) / ((nf + 1.0) * (nf + 2.0));
                }
            }
            // ∫ φ^(j) = [φ^(j−1)]₀¹, ∫ (1 − τ) φ^(j) = −φ^(j−1)(0) + ∫ φ^(j−1)
            (Weight::One, j) => with_buffer(n + 1, |at0| {
                self.basis(1.0, j - 1, out);
                self.basis(0.0, j - 1, at0);
                out[..=n].iter_mut().zip(at0).for_each(|(v, a)| *v -= *a);
            }),
            (Weight::OneMinusTau, j) => with_buffer(n + 1, |at0| {
                self.integrals(&Weight::One, j - 1, out);
                self.basis(0.0, j - 1, at0);
                out[..=n].iter_mut().zip(at0).for_each(|(v, a)| *v -= *a);
            }),
            _ => crate::ansatz::quadrature_integrals(
                self,
                weight,
                order,
                self.quadrature_nodes(),
                out,
            ),
        }
    }

    fn quadrature_nodes(&self) -> usize {
        // exact for the polynomial weights; ample for the smooth robustness kernels
        (self.degree + 2) / 2 + 48
    }

    fn antiderivatives(&self, tau: f64, first: &mut [f64], second: &mut [f64]) {
        let n = self.degree;
        let nf = n as f64;
        with_buffer(n + 3, |b| {
            // first_k = (1/(N+1)) Σ_{i=k+1}^{N+1} B_{i,N+1}
            bernstein_values(n + 1, tau, b);
            let mut acc = 0.0;
            for k in (0..=n).rev() {
                acc += b[k + 1];
                first[k] = acc / (nf + 1.0);
            }
            // second_k = (1/((N+1)(N+2))) Σ_{i=k+1}^{N+1} S_i, S_i = Σ_{m=i+1}^{N+2} B_{m,N+2}
            bernstein_values(n + 2, tau, b);
            let mut s = 0.0; // S_i, built from i = N+1 down
            let mut acc = 0.0;
            for k in (0..=n).rev() {
                let i = k + 1;
                s += b[i + 1];
                acc += s;
                second[k] = acc / ((nf + 1.0) * (nf + 2.0));
            }
        });
    }

    fn eval(&self, c: &[f64], tau: f64, order: usize) -> f64 {
        // differences of the coefficients, then de Casteljau on the derivative's control points
        let n = self.degree;
        if order > n {
            return 0.0;
        }
        with_buffer(n + 1, |b| {
            b.copy_from_slice(&c[..=n]);
            for len in (n + 1 - order..=n).rev() {
                for k in 0..len {
                    b[k] = b[k + 1] - b[k];
                }
            }
            let m = n - order;
            let u = 1.0 - tau;
            for r in (1..=m).rev() {
                for k in 0..r {
                    b[k] = u * b[k] + tau * b[k + 1];
                }
            }
            b[0] * falling_factorial(n, order)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bases::{binomial, monomial_derivative, product_derivative};
    use crate::quadrature::GaussLegendre;

    fn direct(n: usize, k: usize, order: usize, t: f64) -> f64 {
        binomial(n, k)
            * product_derivative(
                |j| monomial_derivative(k, j, t),
                |j| monomial_derivative(n - k, j, 1.0 - t) * if j % 2 == 1 { -1.0 } else { 1.0 },
                order,
            )
    }

    #[test]
    fn basis_matches_the_product_rule() {
        let b = Bernstein::new(12).unwrap();
        let mut out = vec![0.0; 13];
        for order in 0..6 {
            for &t in &[0.0, 0.21, 0.5, 0.9, 1.0] {
                b.basis(t, order, &mut out);
                for (k, v) in out.iter().enumerate() {
                    let d = direct(12, k, order, t);
                    let tol = 1e-12 * falling_factorial(12, order) * binomial(12, 6);
                    assert!((v - d).abs() < tol, "k={k} j={order} t={t}: {v} vs {d}");
                }
            }
        }
        b.basis(0.3, 13, &mut out);
        assert!(out.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn eval_matches_basis_dot() {
        let b = Bernstein::new(20).unwrap();
        let c: Vec<f64> = (0..21).map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0).collect();
        let mut out = vec![0.0; 21];
        for order in 0..4 {
            for &t in &[0.0, 0.33, 0.8, 1.0] {
                b.basis(t, order, &mut out);
                let dot: f64 = out.iter().zip(&c).map(|(a, b)| a * b).sum();
                let e = b.eval(&c, t, order);
                assert!((dot - e).abs() < 1e-9 * (1.0 + dot.abs()), "{dot} {e}");
            }
        }
    }

    #[test]
    fn integrals_and_antiderivatives_match_quadrature() {
        let b = Bernstein::new(15).unwrap();
        let (mut a, mut q) = (vec![0.0; 16], vec![0.0; 16]);
        for w in [Weight::One, Weight::OneMinusTau] {
            for order in 0..4 {
                b.integrals(&w, order, &mut a);
                crate::ansatz::quadrature_integrals(&b, &w, order, 40, &mut q);
                for k in 0..16 {
                    assert!(
                        (a[k] - q[k]).abs() < 1e-12 * (1.0 + q[k].abs()),
                        "{w:?} {order} {k}"
                    );
                }
            }
        }
        let rule = GaussLegendre::new(40);
        let (mut first, mut second) = (vec![0.0; 16], vec![0.0; 16]);
        let mut buf = vec![0.0; 16];
        let tau = 0.71;
        b.antiderivatives(tau, &mut first, &mut second);
        let (mut i1, mut i2) = (vec![0.0; 16], vec![0.0; 16]);
        for (&u, &w) in rule.nodes().iter().zip(rule.weights()) {
            b.basis(tau * u, 0, &mut buf);
            for k in 0..16 {
                i1[k] += w * tau * buf[k];
                i2[k] += w * tau * tau * (1.0 - u) * buf[k];
            }
        }
        for k in 0..16 {
            assert!((first[k] - i1[k]).abs() < 1e-15 && (second[k] - i2[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn high_degree_is_well_conditioned() {
        use crate::{LinearDesign, Move, Pendulum};
        for n in [16usize, 40, 60] {
            let p = LinearDesign::new(
                Pendulum::new(10.0).unwrap(),
                Move::new(2.0, 6.0).unwrap(),
                Bernstein::new(n).unwrap(),
            )
            .solve()
            .unwrap();
            let r = p.report();
            assert_eq!(r.rank, 8);
            assert!(r.condition_number < 1e4, "N={n}: {}", r.condition_number);
            // rows of α'' carry N(N−1): rounding-level residuals relative to that
            assert!(
                r.max_relative_residual(1e-3) < 1e-8,
                "N={n}: {:?}",
                r.conditions
            );
        }
    }
}
