//! Levenberg–Marquardt least squares (`docs/theory.md` (T14.5)–(T14.8)): minimise ½‖r(p)‖² by
//! steps (JᵀJ + λ diag JᵀJ) δ = −Jᵀr, λ shrunk after a step that lowers the cost and grown
//! after one that does not; the Jacobian by central differences; and the covariance of the
//! parameters at the optimum, s² (JᵀJ)⁻¹ with s² = ‖r‖²/(N − P) (T14.8).

use nalgebra::{DMatrix, DVector};

use crate::IdentifyError;

/// The most iterations.
const MAX_ITERATIONS: usize = 200;

/// A converged fit.
#[derive(Debug, Clone)]
pub struct LmFit {
    /// The parameters.
    pub p: Vec<f64>,
    /// Their covariance s² (JᵀJ)⁻¹ (T14.8).
    pub covariance: DMatrix<f64>,
    /// The residuals' standard deviation s.
    pub residual_std: f64,
    /// Iterations taken.
    pub iterations: usize,
}

/// The residuals at `p` into `r`; `false` when `p` is outside the model's domain.
pub trait Residuals {
    /// Number of residuals.
    fn count(&self) -> usize;
    /// Evaluates them.
    fn eval(&self, p: &[f64], r: &mut [f64]) -> bool;
}

fn cost(model: &dyn Residuals, p: &[f64], r: &mut [f64]) -> Option<f64> {
    (model.eval(p, r) && r.iter().all(|v| v.is_finite()))
        .then(|| r.iter().map(|v| v * v).sum::<f64>())
}

fn jacobian(model: &dyn Residuals, p: &[f64], scale: &[f64]) -> Option<DMatrix<f64>> {
    let (n, m) = (model.count(), p.len());
    let mut j = DMatrix::zeros(n, m);
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    let mut q = p.to_vec();
    for k in 0..m {
        let h = 1e-6 * p[k].abs().max(scale[k]);
        q[k] = p[k] + h;
        let up = model.eval(&q, &mut rp);
        q[k] = p[k] - h;
        let down = model.eval(&q, &mut rm);
        q[k] = p[k];
        if !(up && down) {
            return None;
        }
        for i in 0..n {
            j[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    j.iter().all(|v| v.is_finite()).then_some(j)
}

/// Fits `model` from `p0`; `scale` is each parameter's typical size (for the differences).
///
/// # Errors
/// [`IdentifyError::NoFit`] when the start is outside the model's domain, the normal
/// equations are singular at the optimum, or no step lowers the cost before the limit.
pub fn fit(model: &dyn Residuals, p0: &[f64], scale: &[f64]) -> Result<LmFit, IdentifyError> {
    let (n, m) = (model.count(), p0.len());
    if n <= m {
        return Err(IdentifyError::NoFit(format!(
            "{n} samples cannot determine {m} parameters"
        )));
    }
    let mut p = p0.to_vec();
    let mut r = vec![0.0; n];
    let mut c = cost(model, &p, &mut r)
        .ok_or_else(|| IdentifyError::NoFit("the first guess is outside the model".into()))?;
    let mut lambda = 1e-3;
    let mut trial = vec![0.0; n];
    for it in 0..MAX_ITERATIONS {
        let iterations = it + 1;
        let j = jacobian(model, &p, scale)
            .ok_or_else(|| IdentifyError::NoFit("the Jacobian is not finite".into()))?;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * DVector::from_column_slice(&r);
        // converged when the Gauss–Newton step would lower ‖r‖² by a negligible fraction
        // (T14.7): a test on the model, not on the last step, which λ can make small anywhere
        if let Some(ch) = jtj.clone().cholesky() {
            let predicted = g.dot(&ch.solve(&g));
            if predicted <= 1e-12 * c {
                return finish(model, p, r, scale, iterations);
            }
        }
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..m {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-30);
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let step = ch.solve(&(-&g));
            let q: Vec<f64> = p.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            match cost(model, &q, &mut trial) {
                Some(cq) if cq < c => {
                    p = q;
                    std::mem::swap(&mut r, &mut trial);
                    c = cq;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    break;
                }
                _ => lambda *= 4.0,
            }
        }
        if !improved {
            // no step lowers the cost: the minimum to rounding
            return finish(model, p, r, scale, iterations);
        }
    }
    Err(IdentifyError::NoFit(format!(
        "Levenberg-Marquardt did not converge in {MAX_ITERATIONS} iterations"
    )))
}

fn finish(
    model: &dyn Residuals,
    p: Vec<f64>,
    r: Vec<f64>,
    scale: &[f64],
    iterations: usize,
) -> Result<LmFit, IdentifyError> {
    let (n, m) = (r.len(), p.len());
    let j = jacobian(model, &p, scale)
        .ok_or_else(|| IdentifyError::NoFit("the Jacobian is not finite".into()))?;
    let s2 = r.iter().map(|v| v * v).sum::<f64>() / (n - m) as f64;
    let inv = (j.transpose() * &j).try_inverse().ok_or_else(|| {
        IdentifyError::NoFit("the parameters are not determined by the trace (JᵀJ singular)".into())
    })?;
    Ok(LmFit {
        p,
        covariance: inv * s2,
        residual_std: s2.sqrt(),
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = a e^{−b t} on known points: a closed-form model whose answer is known.
    struct Decay(Vec<(f64, f64)>);

    impl Residuals for Decay {
        fn count(&self) -> usize {
            self.0.len()
        }
        fn eval(&self, p: &[f64], r: &mut [f64]) -> bool {
            for (ri, (t, y)) in r.iter_mut().zip(&self.0) {
                *ri = p[0] * (-p[1] * t).exp() - y;
            }
            true
        }
    }

    #[test]
    fn recovers_an_exact_exponential_from_a_far_start() {
        let data = (0..50)
            .map(|i| {
                let t = i as f64 * 0.1;
                (t, 3.0 * (-0.7 * t).exp())
            })
            .collect();
        let f = fit(&Decay(data), &[1.0, 0.1], &[1.0, 1.0]).unwrap();
        assert!(
            (f.p[0] - 3.0).abs() < 1e-9 && (f.p[1] - 0.7).abs() < 1e-9,
            "{:?}",
            f.p
        );
        assert!(f.residual_std < 1e-9);
    }
}
