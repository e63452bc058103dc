//! The flat form of a chain's linear model (`docs/theory.md` (T7.4)–(T7.5), and §10.2,
//! (T10.6)–(T10.8)): `x0'' = P(D) y`, `θ = Q(D) y`, and the modes, the roots of `P`.
//!
//! Undamped, `P` is even and follows from the symmetric-definite eigenproblem of `(A, G0)`;
//! damped, `K(s) = A s² + C s − σ G0` has odd powers and `P(s) = det K(s) / det(−σ G0)` is found
//! from the same power-matching recursion that gives `Q`, its modes from `P`'s roots.

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::CoreError;
use crate::plant::{FlatModel, Mode};

/// (T7.4)–(T7.5) with `M0 = A`, `G0 = g diag(h)`, `b0 = h` (T10.3): the modes `λ_k` of `G0 v = λ M0 v` (symmetric-definite), `P(s) = Π_k (1 −
/// σ s²/λ_k)` in powers of `s`, and `Q(D)` with `(M0 D² − σ G0) Q = −b0 P`, by matching powers of
/// `D²`: `q_0 = σ G0⁻¹ b0 p_0`, `q_j = σ G0⁻¹ (M0 q_{j−1} + b0 p_j)`.
pub(super) fn flat_model(
    m0: &DMatrix<f64>,
    g0: &DMatrix<f64>,
    b0: &DVector<f64>,
    sigma: f64,
) -> Result<FlatModel, CoreError> {
    let n = m0.nrows();
    let l = m0.clone().cholesky().expect("checked").l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| CoreError::Numerical("singular mass matrix".into()))?;
    let c = &linv * g0 * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let mut lambda: Vec<f64> = c.symmetric_eigenvalues().iter().copied().collect();
    lambda.sort_by(f64::total_cmp);
    if lambda.iter().any(|&x| !(x.is_finite() && x > 0.0)) {
        return Err(CoreError::Numerical(
            "the chain's modes are not all positive".into(),
        ));
    }
    // P in powers of s² (p2[j] multiplies s^(2j)), expanded factor by factor
    let mut p2 = vec![1.0];
    for &lam in &lambda {
        let mut next = vec![0.0; p2.len() + 1];
        for (j, &c) in p2.iter().enumerate() {
            next[j] += c;
            next[j + 1] -= sigma * c / lam;
        }
        p2 = next;
    }
    let ginv: Vec<f64> = (0..n).map(|i| 1.0 / g0[(i, i)]).collect();
    let mut q: Vec<DVector<f64>> = Vec::with_capacity(n);
    for j in 0..n {
        let mut v = b0 * p2[j];
        if j > 0 {
            v += m0 * &q[j - 1];
        }
        for i in 0..n {
            v[i] *= sigma * ginv[i];
        }
        q.push(v);
    }
    let mut accel = vec![0.0; 2 * n + 1];
    for (j, &c) in p2.iter().enumerate() {
        accel[2 * j] = c;
    }
    let coordinates = (0..n)
        .map(|i| {
            let mut row = vec![0.0; 2 * n - 1];
            for (j, qj) in q.iter().enumerate() {
                row[2 * j] = qj[i];
            }
            row
        })
        .collect();
    let modes = lambda
        .iter()
        .map(|&lam| {
            let omega = lam.sqrt();
            if sigma > 0.0 {
                Mode::Unstable { omega }
            } else {
                Mode::Oscillatory { omega, zeta: 0.0 }
            }
        })
        .collect();
    Ok(FlatModel {
        accel,
        coordinates,
        modes,
        output: "z",
    })
}

/// (T10.7): the damped flat form. Matching powers of `D` in `K(D) Q(D) = −b0 P(D)` gives
/// `q_k = σ G0⁻¹ (A q_{k−2} + C q_{k−1} + b0 p_k)` for `k = 0..2N−2` (`p_0 = 1`), each `q_k`
/// affine in the unknown `p_1..p_2N`; the two remaining powers, `A q_{2N−3} + C q_{2N−2} +
/// b0 p_{2N−1} = 0` and `A q_{2N−2} + b0 p_{2N} = 0`, are `2N` linear equations for them. Their
/// solution is `P = det K / det(−σ G0)` (the unique polynomial solution of that degree), and the
/// linear model then holds identically to rounding, which the rest-to-rest designs rely on.
pub(super) fn damped_flat_model(
    m0: &DMatrix<f64>,
    c0: &DMatrix<f64>,
    g0: &DMatrix<f64>,
    b0: &DVector<f64>,
    sigma: f64,
) -> Result<FlatModel, CoreError> {
    let n = m0.nrows();
    let width = 2 * n + 1;
    // column j of each q_k multiplies p_j (p_0 = 1)
    let mut q: Vec<DMatrix<f64>> = Vec::with_capacity(2 * n - 1);
    for k in 0..=2 * n - 2 {
        let mut v = DMatrix::zeros(n, width);
        v.column_mut(k).copy_from(b0);
        if k >= 1 {
            v += c0 * &q[k - 1];
        }
        if k >= 2 {
            v += m0 * &q[k - 2];
        }
        for i in 0..n {
            v.row_mut(i).scale_mut(sigma / g0[(i, i)]);
        }
        q.push(v);
    }
    let mut closure = DMatrix::zeros(2 * n, width);
    let mut odd = c0 * &q[2 * n - 2];
    if n >= 2 {
        odd += m0 * &q[2 * n - 3];
    }
    let mut even = m0 * &q[2 * n - 2];
    for i in 0..n {
        odd[(i, 2 * n - 1)] += b0[i];
        even[(i, 2 * n)] += b0[i];
    }
    closure.rows_mut(0, n).copy_from(&odd);
    closure.rows_mut(n, n).copy_from(&even);
    let unknowns = closure.columns(1, 2 * n).into_owned();
    let rhs = -closure.column(0).into_owned();
    let p = unknowns
        .full_piv_lu()
        .solve(&rhs)
        .filter(|p| p.iter().all(|x| x.is_finite()))
        .ok_or_else(|| {
            CoreError::Numerical("the damped chain's flat form has no solution".into())
        })?;
    let mut accel = Vec::with_capacity(width);
    accel.push(1.0);
    accel.extend(p.iter().copied());
    let coefficients = DVector::from_column_slice(&accel);
    let coordinates = (0..n)
        .map(|i| {
            q.iter()
                .map(|qk| qk.row(i).dot(&coefficients.transpose()))
                .collect()
        })
        .collect();
    let modes = modes_of(&accel)?;
    Ok(FlatModel {
        accel,
        coordinates,
        modes,
        output: "z",
    })
}

/// The modes of `P(s) = Σ_j p_j s^j` (T10.8), slowest first: each complex pair is
/// [`Mode::Oscillatory`] (`ω = |s|`, `ζ = −Re s/|s|`), the real roots pair up as [`Mode::Real`]
/// (a positive root with a negative one while both remain, as `±ω` of an undamped inverted
/// mode move apart under damping). The roots are the companion matrix's eigenvalues, polished by
/// Newton's method on `P`.
fn modes_of(p: &[f64]) -> Result<Vec<Mode>, CoreError> {
    let degree = p.len() - 1;
    let lead = p[degree];
    if !(lead.is_finite() && lead != 0.0) {
        return Err(CoreError::Numerical(
            "the damped chain's characteristic polynomial has no leading term".into(),
        ));
    }
    let companion = DMatrix::from_fn(degree, degree, |i, j| {
        if i == 0 {
            -p[degree - 1 - j] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let value = |s: Complex<f64>| {
        let (mut v, mut d) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        for &c in p.iter().rev() {
            d = d * s + v;
            v = v * s + c;
        }
        (v, d)
    };
    let mut complex = Vec::new();
    let (mut positive, mut negative) = (Vec::new(), Vec::new());
    for mut s in companion.complex_eigenvalues().iter().copied() {
        for _ in 0..4 {
            let (v, d) = value(s);
            if d.norm() == 0.0 {
                break;
            }
            let next = s - v / d;
            if value(next).0.norm() < v.norm() {
                s = next;
            } else {
                break;
            }
        }
        if !(s.re.is_finite() && s.im.is_finite()) || s.norm() == 0.0 {
            return Err(CoreError::Numerical(
                "the damped chain's modes are not all finite and non-zero".into(),
            ));
        }
        if s.im.abs() > 1e-7 * s.norm() {
            if s.im > 0.0 {
                complex.push(s);
            }
        } else if s.re > 0.0 {
            positive.push(s.re);
        } else {
            negative.push(s.re);
        }
    }
    if (positive.len() + negative.len()) % 2 != 0 {
        return Err(CoreError::Numerical(
            "the damped chain's real modes do not pair up".into(),
        ));
    }
    positive.sort_by(f64::total_cmp);
    negative.sort_by(|a, b| b.total_cmp(a));
    let mut modes: Vec<Mode> = complex
        .iter()
        .map(|s| Mode::Oscillatory {
            omega: s.norm(),
            zeta: -s.re / s.norm(),
        })
        .collect();
    let pairs = positive.len().min(negative.len());
    for k in 0..pairs {
        modes.push(Mode::Real {
            roots: [positive[k], negative[k]],
        });
    }
    for rest in [&positive[pairs..], &negative[pairs..]] {
        for two in rest.chunks(2) {
            modes.push(Mode::Real {
                roots: [two[0].max(two[1]), two[0].min(two[1])],
            });
        }
    }
    modes.sort_by(|a, b| a.omega().total_cmp(&b.omega()));
    Ok(modes)
}
