//! The continuous-time algebraic Riccati equation (CARE) of the infinite-horizon LQR,
//! `AᵀS + SA − SBR⁻¹BᵀS + Q = 0` (`docs/theory.md` (T9.4)), solved by the matrix sign function
//! of the Hamiltonian (T9.5) — Newton's iteration with determinant scaling, the method Drake
//! uses — and checked by its residual and by the stability of the closed loop.
//!
//! ```
//! use nalgebra::DMatrix;
//! use sta_track::care::solve_care;
//! // the double integrator with Q = I, R = 1: S = [[√3, 1], [1, √3]]
//! let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
//! let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
//! let care = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1))?;
//! let r3 = 3f64.sqrt();
//! assert!((care.s[(0, 0)] - r3).abs() < 1e-12 && (care.s[(0, 1)] - 1.0).abs() < 1e-12);
//! assert!((care.gain[(0, 1)] - r3).abs() < 1e-12); // K = R⁻¹BᵀS = [1, √3]
//! # Ok::<(), sta_track::TrackError>(())
//! ```

use nalgebra::DMatrix;

use crate::error::TrackError;

/// The largest relative residual accepted from [`solve_care`].
pub const CARE_RESIDUAL_LIMIT: f64 = 1e-9;

/// Newton iterations of the sign function before giving up.
const MAX_SIGN_ITERATIONS: usize = 100;

/// The stabilising solution of the CARE.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// `S`, symmetric positive semi-definite, `n×n`.
    pub s: DMatrix<f64>,
    /// The optimal gain `K = R⁻¹BᵀS` (`m×n`): `u = −K x`.
    pub gain: DMatrix<f64>,
    /// The relative residual `‖AᵀS + SA − SBR⁻¹BᵀS + Q‖_F / (‖Q‖_F + 2‖A‖_F‖S‖_F +
    /// ‖BR⁻¹Bᵀ‖_F‖S‖_F²)`.
    pub residual: f64,
    /// Newton iterations of the sign function.
    pub iterations: usize,
    /// The largest real part of the closed loop's eigenvalues `A − BK` (negative).
    pub closed_loop_abscissa: f64,
}

/// The relative residual of `s` in the CARE with `g = BR⁻¹Bᵀ` (see [`CareSolution::residual`]).
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> f64 {
    let res = a.transpose() * s + s * a - s * g * s + q;
    let scale = q.norm() + 2.0 * a.norm() * s.norm() + g.norm() * s.norm_squared();
    if scale > 0.0 {
        res.norm() / scale
    } else {
        res.norm()
    }
}

/// Solves `AᵀS + SA − SBR⁻¹BᵀS + Q = 0` for the stabilising `S` (`A` n×n, `B` n×m, `Q` n×n
/// symmetric positive semi-definite, `R` m×m symmetric positive definite).
///
/// Method (T9.5): the Hamiltonian `H = [[A, −G], [−Q, −Aᵀ]]`, `G = BR⁻¹Bᵀ`, has `n` eigenvalues in
/// each half-plane when a stabilising solution exists; its sign `W = sign(H)` comes from
/// Newton's iteration `Z ← (Z/c + c Z⁻¹)/2` with `c = |det Z|^{1/2n}`, and the stable invariant
/// subspace `[I; S]` satisfies `(W + I)[I; S] = 0`, solved for `S` in the least-squares sense
/// from `[W12; W22 + I] S = −[W11 + I; W21]`. The result is symmetrised, its residual must stay
/// below [`CARE_RESIDUAL_LIMIT`] ([`TrackError::RiccatiResidual`]) and `A − BK` must be stable
/// ([`TrackError::NoStabilisingSolution`]).
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, TrackError> {
    let n = a.nrows();
    let m = b.ncols();
    if n == 0 || a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(TrackError::Dimension(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?}",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    let all = a.iter().chain(b.iter()).chain(q.iter()).chain(r.iter());
    if all.into_iter().any(|v| !v.is_finite()) {
        return Err(TrackError::InvalidInput {
            name: "A, B, Q, R",
            value: f64::NAN,
            reason: "every entry must be finite",
        });
    }
    let r_sym = (r + r.transpose()) * 0.5;
    let chol = r_sym.cholesky().ok_or(TrackError::InvalidInput {
        name: "R",
        value: r[(0, 0)],
        reason: "must be positive definite",
    })?;
    let g = b * chol.solve(&b.transpose());
    let g = (&g + g.transpose()) * 0.5;
    let q = (q + q.transpose()) * 0.5;

    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));

    let mut z = h;
    let mut iterations = 0;
    loop {
        iterations += 1;
        let lu = z.clone().lu();
        let log_det: f64 = lu.u().diagonal().iter().map(|d| d.abs().ln()).sum();
        let inverse = lu
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()));
        let Some(inverse) = inverse.filter(|_| log_det.is_finite()) else {
            return Err(TrackError::NoStabilisingSolution(
                "the Hamiltonian has an eigenvalue on the imaginary axis (singular iterate)".into(),
            ));
        };
        let c = (log_det / (2 * n) as f64).exp();
        let next = (&z / c + inverse * c) * 0.5;
        let change = (&next - &z).lp_norm(1);
        let size = next.lp_norm(1);
        z = next;
        if change <= 1e-13 * size {
            break;
        }
        if iterations >= MAX_SIGN_ITERATIONS || !change.is_finite() {
            return Err(TrackError::NoStabilisingSolution(format!(
                "the sign iteration did not converge in {iterations} steps"
            )));
        }
    }
    let id = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &id));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &id)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let s = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| TrackError::NoStabilisingSolution(e.to_string()))?;
    let s = (&s + s.transpose()) * 0.5;
    let residual = care_residual(a, &g, &q, &s);
    if residual.is_nan() || residual > CARE_RESIDUAL_LIMIT {
        return Err(TrackError::RiccatiResidual {
            residual: if residual.is_finite() {
                residual
            } else {
                f64::MAX
            },
            limit: CARE_RESIDUAL_LIMIT,
        });
    }
    let gain = chol.solve(&(b.transpose() * &s));
    let closed = a - b * &gain;
    let abscissa = closed
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if abscissa.is_nan() || abscissa >= 0.0 {
        return Err(TrackError::NoStabilisingSolution(format!(
            "the closed loop is not stable (largest real part {abscissa})"
        )));
    }
    Ok(CareSolution {
        s,
        gain,
        residual,
        iterations,
        closed_loop_abscissa: abscissa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_case_has_its_closed_form() {
        // a s·2 − s² b²/r + q = 0: s = r (a + √(a² + b² q / r)) / b²
        for (a, b, q, r) in [
            (1.0, 1.0, 1.0, 1.0),
            (-2.0, 0.5, 3.0, 0.1),
            (5.0, 2.0, 0.0, 1.0),
        ] {
            let m = |v: f64| DMatrix::from_element(1, 1, v);
            let c = solve_care(&m(a), &m(b), &m(q), &m(r)).unwrap();
            let want = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
            assert!(
                (c.s[(0, 0)] - want).abs() < 1e-12 * want.abs().max(1.0),
                "{a} {b} {q} {r}"
            );
            assert!(c.residual < 1e-14);
        }
    }

    #[test]
    fn unstabilisable_is_an_error() {
        // an unstable mode the input cannot reach
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let r = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1));
        assert!(r.is_err(), "{r:?}");
        let bad = solve_care(&a, &b, &DMatrix::identity(3, 3), &DMatrix::identity(1, 1));
        assert!(matches!(bad, Err(TrackError::Dimension(_))));
        let neg_r = solve_care(
            &a,
            &b,
            &DMatrix::identity(2, 2),
            &(-DMatrix::identity(1, 1)),
        );
        assert!(matches!(neg_r, Err(TrackError::InvalidInput { .. })));
    }
}
