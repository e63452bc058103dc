//! The Fourier sine series `fourier:N` (`docs/theory.md` (T4.10)).
//!
//! α(τ) = Σ_{k=1..N} c_k sin(kπτ). Every term vanishes with its second derivative at both
//! ends, so the series meets α = α'' = 0 at τ = 0 and 1 by itself — the builder finds those
//! four rows identically zero and drops them — and only α'(0) = α'(1) = 0 and the two integral
//! conditions (T2.5)–(T2.6) remain: `fourier:4` has a unique solution, `fourier:N` for N > 4
//! has N − 4 coefficients of spare freedom for an objective or for more conditions.
//!
//! Everything is in closed form: the derivatives `(kπ)^j sin(kπτ + jπ/2)`, the polynomial-weight
//! integrals, and the antiderivatives of the cart position. `sin(kπτ)` is evaluated by a
//! rotation recurrence from an exactly reduced `sin(πτ)`, so the end values are exact zeros.

use std::f64::consts::PI;

use crate::ansatz::Ansatz;
use crate::condition::Weight;
use crate::error::CoreError;

/// α = Σ_{k=1..N} c_k sin(kπτ): `N` sine terms.
///
/// ```
/// use sta_core::{bases::Fourier, LinearDesign, Move, Pendulum};
/// let p = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Fourier::new(4)?).solve()?;
/// // α = α'' = 0 at both ends hold by construction
/// assert_eq!(p.report().identically_met.len(), 4);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fourier {
    terms: usize,
}

impl Fourier {
    /// Fewest terms: the four conditions a sine series does not meet by itself.
    pub const MIN_TERMS: usize = 4;
    /// Most terms accepted (the quadratures stay exact-to-rounding up to here).
    pub const MAX_TERMS: usize = 200;

    /// `fourier:N`, `N` in `MIN_TERMS..=MAX_TERMS`.
    pub fn new(terms: usize) -> Result<Self, CoreError> {
        if !(Self::MIN_TERMS..=Self::MAX_TERMS).contains(&terms) {
            return Err(CoreError::InvalidAnsatz {
                name: format!("fourier:{terms}"),
                reason: format!(
                    "the number of sine terms must be in {}..={} (a sine series meets 4 of a single \
                     pendulum's 8 move conditions by itself and needs a coefficient for each of \
                     the other 4; of a chain's 4N + 4, it meets 2N + 2 and needs 2N + 2)",
                    Self::MIN_TERMS,
                    Self::MAX_TERMS
                ),
            });
        }
        Ok(Self { terms })
    }

    /// Number of sine terms `N`.
    pub fn terms(&self) -> usize {
        self.terms
    }
}

/// `(sin πx, cos πx)`, with `x` reduced exactly to a quarter turn first: exact zeros and
/// ones at integer and half-integer `x`.
pub(crate) fn sin_cos_pi(x: f64) -> (f64, f64) {
    let q = (2.0 * x).round();
    let f = x - 0.5 * q;
    let (s, c) = (PI * f).sin_cos();
    rotate_quarters((s, c), q.rem_euclid(4.0) as u8)
}

/// `(sin(φ + qπ/2), cos(φ + qπ/2))` from `(sin φ, cos φ)`.
#[inline]
fn rotate_quarters((s, c): (f64, f64), q: u8) -> (f64, f64) {
    match q % 4 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

impl Ansatz for Fourier {
    fn name(&self) -> String {
        format!("fourier:{}", self.terms)
    }

    fn len(&self) -> usize {
        self.terms
    }

    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        // e^{ikπτ} by repeated rotation: error grows like k ε, and stays exact at τ ∈ {0, ½, 1}
        let (s1, c1) = sin_cos_pi(tau);
        let (mut s, mut c) = (s1, c1);
        let q = (order % 4) as u8;
        for (k, o) in out.iter_mut().enumerate().take(self.terms) {
            let a = (k + 1) as f64 * PI;
            *o = a.powi(order as i32) * rotate_quarters((s, c), q).0;
            let (sn, cn) = (s * c1 + c * s1, c * c1 - s * s1);
            s = sn;
            c = cn;
        }
    }

    fn integrals(&self, weight: &Weight, order: usize, out: &mut [f64]) {
        // φ^(j) = a^j sin(aτ + p), p = jπ/2, a = kπ:
        // ∫₀¹ sin(aτ + p) = (cos p − cos(a + p))/a,
        // ∫₀¹ (1 − τ) sin(aτ + p) = cos p / a − (sin(a + p) − sin p)/a².
        match weight {
            Weight::One | Weight::OneMinusTau => {
                let q = (order % 4) as u8;
                let (sp, cp) = rotate_quarters((0.0, 1.0), q);
                for (k, o) in out.iter_mut().enumerate().take(self.terms) {
                    let m = (k + 1) as f64;
                    let a = m * PI;
                    let (sap, cap) = rotate_quarters(sin_cos_pi(m), q);
                    let v = match weight {
                        Weight::One => (cp - cap) / a,
                        _ => cp / a - (sap - sp) / (a * a),
                    };
                    *o = a.powi(order as i32) * v;
                }
            }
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
        // products of two terms oscillate up to 2Nπ; this many nodes resolve them to rounding
        (2 * self.terms + 48).min(crate::quadrature::MAX_NODES)
    }

    fn antiderivatives(&self, tau: f64, first: &mut [f64], second: &mut [f64]) {
        // ∫₀^τ sin(as) ds = (1 − cos aτ)/a, ∫₀^τ (τ − s) sin(as) ds = τ/a − sin(aτ)/a²
        let (s1, c1) = sin_cos_pi(tau);
        let (mut s, mut c) = (s1, c1);
        for k in 0..self.terms {
            let a = (k + 1) as f64 * PI;
            first[k] = (1.0 - c) / a;
            second[k] = tau / a - s / (a * a);
            let (sn, cn) = (s * c1 + c * s1, c * c1 - s * s1);
            s = sn;
            c = cn;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::GaussLegendre;

    #[test]
    fn sin_cos_pi_is_exact_at_quarter_points() {
        assert_eq!(sin_cos_pi(1.0), (0.0, -1.0));
        assert_eq!(sin_cos_pi(0.5), (1.0, 0.0));
        assert_eq!(sin_cos_pi(7.0).0, 0.0);
        assert_eq!(sin_cos_pi(-1.5), (1.0, 0.0));
        for x in [0.1, 0.37, 1.9, -2.3, 12.25] {
            let (s, c) = sin_cos_pi(x);
            assert!((s - (PI * x).sin()).abs() < 1e-14);
            assert!((c - (PI * x).cos()).abs() < 1e-14);
        }
    }

    #[test]
    fn basis_matches_direct_evaluation() {
        let f = Fourier::new(40).unwrap();
        let mut out = vec![0.0; 40];
        for order in 0..5 {
            for &t in &[0.0, 0.13, 0.5, 0.77, 1.0] {
                f.basis(t, order, &mut out);
                for (k, v) in out.iter().enumerate() {
                    let a = (k + 1) as f64 * PI;
                    let direct = a.powi(order as i32) * (a * t + order as f64 * PI / 2.0).sin();
                    let tol = 1e-12 * a.powi(order as i32);
                    assert!(
                        (v - direct).abs() < tol,
                        "k={k} j={order} t={t}: {v} vs {direct}"
                    );
                }
            }
        }
        // the four conditions met by construction are exact zeros
        for (t, j) in [(0.0, 0), (1.0, 0), (0.0, 2), (1.0, 2)] {
            f.basis(t, j, &mut out);
            assert!(out.iter().all(|&v| v == 0.0), "alpha^({j})({t})");
        }
    }

    #[test]
    fn closed_forms_match_quadrature() {
        let f = Fourier::new(12).unwrap();
        let rule = GaussLegendre::new(200);
        let (mut a, mut b) = (vec![0.0; 12], vec![0.0; 12]);
        for w in [Weight::One, Weight::OneMinusTau] {
            for order in 0..4 {
                f.integrals(&w, order, &mut a);
                crate::ansatz::quadrature_integrals(&f, &w, order, 200, &mut b);
                for k in 0..12 {
                    let scale = ((k + 1) as f64 * PI).powi(order as i32);
                    assert!((a[k] - b[k]).abs() < 1e-13 * scale, "{w:?} j={order} k={k}");
                }
            }
        }
        let (mut first, mut second) = (vec![0.0; 12], vec![0.0; 12]);
        let tau = 0.63;
        f.antiderivatives(tau, &mut first, &mut second);
        for k in 0..12 {
            let a = (k + 1) as f64 * PI;
            let i1 = rule.integrate(|u| tau * (a * tau * u).sin());
            let i2 = rule.integrate(|u| tau * tau * (1.0 - u) * (a * tau * u).sin());
            assert!((first[k] - i1).abs() < 1e-14 && (second[k] - i2).abs() < 1e-14);
        }
    }

    #[test]
    fn size_is_checked() {
        assert!(Fourier::new(3).is_err());
        assert!(Fourier::new(201).is_err());
        assert_eq!(Fourier::new(8).unwrap().name(), "fourier:8");
    }
}
