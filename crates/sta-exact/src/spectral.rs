//! Spectral integration on Gauss–Legendre nodes, for the variational equation of the robust
//! exact design (`docs/theory.md` (T5.4)).
//!
//! With nodes τ_i of an `n`-point rule on `[0, 1]`, the matrix `S2` maps the values of a
//! function at the nodes to the values of its double integral from zero,
//! `(S2 f)_i = ∫₀^{τ_i} (τ_i − s) f(s) ds`, exactly for polynomials of degree `< n`
//! (Lagrange interpolation through the nodes, barycentric weights of Gauss–Legendre points,
//! the inner integrals by the same rule scaled to `[0, τ_i]`). A linear equation
//! `u'' = K(τ) u + f(τ)` with `u(0) = u'(0) = 0` becomes `(I − S2 diag K) u = S2 f`, a dense
//! solve whose accuracy is spectral in `n` for smooth `K` and `f`. Matrices are cached per `n`.

use std::sync::{Arc, OnceLock};

use nalgebra::DMatrix;
use sta_core::quadrature::{GaussLegendre, MAX_NODES};

static CACHE: [OnceLock<Arc<DMatrix<f64>>>; MAX_NODES + 1] =
    [const { OnceLock::new() }; MAX_NODES + 1];

/// The double-integration matrix `S2` of the `n`-node Gauss–Legendre rule (cached).
pub fn double_integration(n: usize) -> Arc<DMatrix<f64>> {
    let n = n.clamp(1, MAX_NODES);
    CACHE[n].get_or_init(|| Arc::new(compute(n))).clone()
}

fn compute(n: usize) -> DMatrix<f64> {
    let rule = GaussLegendre::new(n);
    let (x, w) = (rule.nodes(), rule.weights());
    // barycentric weights of Gauss–Legendre points: (−1)^j sqrt(x_j (1 − x_j) w_j)
    let lam: Vec<f64> = (0..n)
        .map(|j| {
            let s = (x[j] * (1.0 - x[j]) * w[j]).sqrt();
            if j % 2 == 0 {
                s
            } else {
                -s
            }
        })
        .collect();
    let mut s2 = DMatrix::zeros(n, n);
    let mut ell = vec![0.0; n];
    for i in 0..n {
        let ti = x[i];
        for q in 0..n {
            let p = ti * x[q];
            lagrange(x, &lam, p, &mut ell);
            let wq = w[q] * (1.0 - x[q]) * ti * ti;
            for j in 0..n {
                s2[(i, j)] += wq * ell[j];
            }
        }
    }
    s2
}

/// All Lagrange basis polynomials through `x` at `p` (barycentric formula of the second kind).
fn lagrange(x: &[f64], lam: &[f64], p: f64, out: &mut [f64]) {
    if let Some(k) = x.iter().position(|&xk| xk == p) {
        out.iter_mut().for_each(|v| *v = 0.0);
        out[k] = 1.0;
        return;
    }
    let mut den = 0.0;
    for j in 0..x.len() {
        let t = lam[j] / (p - x[j]);
        out[j] = t;
        den += t;
    }
    out.iter_mut().for_each(|v| *v /= den);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integral_of_polynomials_is_exact() {
        let n = 24;
        let s2 = double_integration(n);
        let x = GaussLegendre::new(n).nodes().to_vec();
        for k in [0i32, 1, 5, 17, 23] {
            for i in 0..n {
                let v: f64 = (0..n).map(|j| s2[(i, j)] * x[j].powi(k)).sum();
                let exact = x[i].powi(k + 2) / ((k + 1) * (k + 2)) as f64;
                assert!((v - exact).abs() < 1e-14, "k={k} i={i}: {v} vs {exact}");
            }
        }
    }

    #[test]
    fn solves_an_exponential_growth() {
        // u'' = 64 u + 1, u(0) = u'(0) = 0: u = (cosh 8τ − 1)/64
        let n = 64;
        let s2 = double_integration(n);
        let x = GaussLegendre::new(n).nodes();
        let m = DMatrix::identity(n, n) - &*s2 * 64.0;
        let rhs = &*s2 * nalgebra::DVector::from_element(n, 1.0);
        let u = m.lu().solve(&rhs).unwrap();
        for i in 0..n {
            let exact = ((8.0 * x[i]).cosh() - 1.0) / 64.0;
            assert!((u[i] - exact).abs() < 1e-12 * exact.max(1e-3), "{i}");
        }
    }
}
