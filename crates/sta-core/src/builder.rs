//! The generic boundary-condition builder: `(ansatz, conditions) → A c = b`, solved by a
//! rank-revealing method (`docs/theory.md` (T4.3)).
//!
//! Rows are taken in the order the conditions are given. A row that vanishes (relative to the
//! largest row) is a condition the ansatz meets *identically* — a sine series meets
//! `α(0) = α''(0) = 0` by itself — and is dropped when its target is zero. A row in the span of
//! the rows already kept (modified Gram–Schmidt with re-orthogonalisation, on rows scaled to
//! unit norm) is *redundant* and dropped; both kinds are checked against the final solution and
//! reported as [`CoreError::InconsistentConditions`] when they do not hold. The kept rows are
//! solved by SVD: the minimum-norm particular solution, the null space that objectives work
//! in, and the condition number of the row-scaled system.

use nalgebra::{DMatrix, DVector, SVD};

use crate::ansatz::Ansatz;
use crate::condition::Condition;
use crate::error::CoreError;

/// Row norm, relative to the condition's natural scale, under which a row is identically zero.
const ZERO_ROW: f64 = 1e-11;
/// Rows below this fraction of the largest are checked against their natural scale.
const SMALL_ROW: f64 = 1e-6;
/// Norm of the part of a unit row outside the span of the kept rows under which it is redundant.
const DEPENDENT: f64 = 1e-11;
/// Relative residual above which a dropped condition is inconsistent.
const CONSISTENT: f64 = 1e-8;

/// Sweeps of the SVD's implicit QR iteration allowed per column before giving up. LAPACK's
/// bidiagonal QR needs at most about 6 sweeps per singular value on any finite input; nalgebra's
/// default (`max_niter = 0`) is unbounded and spins for ever on ill-scaled or non-finite input.
const SVD_SWEEPS_PER_COLUMN: usize = 75;

/// The SVD of `m` with a bounded iteration: a [`CoreError::Numerical`] naming `what` instead of
/// a hang when an entry is not finite or the iteration does not converge.
pub fn bounded_svd(
    m: DMatrix<f64>,
    what: &str,
) -> Result<SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, CoreError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::Numerical(format!(
            "{what}: the matrix has a non-finite entry"
        )));
    }
    let max_niter = SVD_SWEEPS_PER_COLUMN * m.ncols().max(m.nrows()).max(1);
    SVD::try_new(m, true, true, f64::EPSILON, max_niter).ok_or_else(|| {
        CoreError::Numerical(format!(
            "{what}: the singular value decomposition did not converge in {max_niter} iterations"
        ))
    })
}

/// `A c = b` with one named row per condition.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    a: DMatrix<f64>,
    b: DVector<f64>,
    names: Vec<String>,
    natural: Vec<f64>,
}

impl LinearSystem {
    /// Assembles `A_ik = ℓ_i(φ_k)`, `b_i = target_i`.
    pub fn assemble(ansatz: &dyn Ansatz, conditions: &[Condition]) -> Self {
        let (m, n) = (conditions.len(), ansatz.len());
        let mut a = DMatrix::zeros(m, n);
        let mut row = vec![0.0; n];
        for (i, c) in conditions.iter().enumerate() {
            c.row(ansatz, &mut row);
            for k in 0..n {
                a[(i, k)] = row[k];
            }
        }
        // A row can only be one the ansatz meets identically if it is small; only those pay
        // for the natural scale (a scan of the basis over [0, 1]). A large row is its own scale.
        let norms: Vec<f64> = (0..m).map(|i| a.row(i).norm()).collect();
        let largest = norms.iter().cloned().fold(0.0, f64::max);
        let natural = conditions
            .iter()
            .zip(&norms)
            .map(|(c, &norm)| {
                if norm > SMALL_ROW * largest {
                    norm
                } else {
                    c.natural_scale(ansatz)
                }
            })
            .collect();
        let b = DVector::from_iterator(m, conditions.iter().map(|c| c.target));
        Self {
            a,
            b,
            names: conditions.iter().map(|c| c.name.clone()).collect(),
            natural,
        }
    }

    /// The matrix `A` (one row per condition).
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// The right-hand side `b`.
    pub fn rhs(&self) -> &DVector<f64> {
        &self.b
    }

    /// Condition names, one per row.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// `A c − b`, one residual per condition.
    pub fn residuals(&self, c: &DVector<f64>) -> DVector<f64> {
        &self.a * c - &self.b
    }

    /// Splits the rows into independent, identically met and redundant ones, and factorises the
    /// independent ones. Fails only on non-finite entries.
    pub fn reduce(&self) -> Result<Reduction, CoreError> {
        if self.a.iter().chain(self.b.iter()).any(|v| !v.is_finite()) {
            let bad = (0..self.a.nrows())
                .find(|&i| !self.b[i].is_finite() || self.a.row(i).iter().any(|v| !v.is_finite()))
                .map(|i| self.names[i].clone())
                .unwrap_or_default();
            return Err(CoreError::Numerical(format!(
                "condition '{bad}' has a non-finite row"
            )));
        }
        let (m, n) = self.a.shape();
        let norms: Vec<f64> = (0..m).map(|i| self.a.row(i).norm()).collect();
        let mut basis: Vec<DVector<f64>> = Vec::new();
        let (mut kept, mut identically_met, mut redundant) = (Vec::new(), Vec::new(), Vec::new());
        for (i, &norm) in norms.iter().enumerate() {
            if norm <= ZERO_ROW * self.natural[i] || norm == 0.0 {
                identically_met.push(i);
                continue;
            }
            let u = self.a.row(i).transpose() / norm;
            let mut v = u.clone();
            for _ in 0..2 {
                for q in &basis {
                    let p = q.dot(&v);
                    v.axpy(-p, q, 1.0);
                }
            }
            let r = v.norm();
            if r < DEPENDENT || basis.len() == n {
                redundant.push(i);
            } else {
                basis.push(v / r);
                kept.push(i);
            }
        }
        let r = kept.len();
        let mut scaled = DMatrix::zeros(r, n);
        let mut rhs = DVector::zeros(r);
        for (j, &i) in kept.iter().enumerate() {
            scaled.row_mut(j).copy_from(&(self.a.row(i) / norms[i]));
            rhs[j] = self.b[i] / norms[i];
        }
        if r == n && n > 0 {
            if let Some((particular, pinv, condition_number)) = Self::solve_square(&scaled, &rhs) {
                return Ok(Reduction {
                    kept,
                    identically_met,
                    redundant,
                    particular,
                    null_space: DMatrix::zeros(n, 0),
                    condition_number,
                    n,
                    scaled,
                    scaled_rhs: rhs,
                    pinv,
                });
            }
        }
        let (particular, null_space, condition_number, pinv) = factorise(&scaled, &rhs)?;
        Ok(Reduction {
            kept,
            identically_met,
            redundant,
            particular,
            null_space,
            condition_number,
            n,
            scaled,
            scaled_rhs: rhs,
            pinv,
        })
    }
}

impl LinearSystem {
    /// The unique solution of the kept rows: LU with full pivoting on the column-equilibrated
    /// matrix (the monomial end-derivative entries k!/(k−j)! span many orders of magnitude),
    /// two steps of iterative refinement (the exact design's integral conditions and the
    /// e^{ω tf} amplification of the inverted case reward every last digit), the condition
    /// number from the singular values alone. `None` when the matrix is numerically singular.
    fn solve_square(
        scaled: &DMatrix<f64>,
        rhs: &DVector<f64>,
    ) -> Option<(DVector<f64>, DMatrix<f64>, f64)> {
        let n = scaled.ncols();
        let colscale: Vec<f64> = (0..n)
            .map(|k| {
                let m = scaled.column(k).amax();
                if m > 0.0 {
                    1.0 / m
                } else {
                    1.0
                }
            })
            .collect();
        let mut eq = scaled.clone();
        for (k, s) in colscale.iter().enumerate() {
            eq.column_mut(k).scale_mut(*s);
        }
        let lu = eq.clone().full_piv_lu();
        let mut y = lu.solve(rhs)?;
        for _ in 0..2 {
            let res = rhs - &eq * &y;
            y += lu.solve(&res)?;
        }
        let c = DVector::from_iterator(n, y.iter().zip(&colscale).map(|(a, s)| a * s));
        if !c.iter().all(|v| v.is_finite()) {
            return None;
        }
        // (scaled)⁻¹ = D (eq)⁻¹, for projections and the condition number
        let mut pinv = lu.try_inverse()?;
        for (k, s) in colscale.iter().enumerate() {
            pinv.row_mut(k).scale_mut(*s);
        }
        let kappa = spectral_norm(scaled) * spectral_norm(&pinv);
        kappa.is_finite().then_some((c, pinv, kappa))
    }
}

/// `(particular, null_space, condition_number, pinv)` of [`factorise`].
type Factors = (DVector<f64>, DMatrix<f64>, f64, DMatrix<f64>);

/// The minimum-norm solution of the unit-norm rows `scaled · c = rhs` (one step of iterative
/// refinement), an orthonormal basis of their null space, `σ_max/σ_min` and the pseudo-inverse,
/// by a square SVD (the rows padded with zeros, so that V is complete and holds the null space).
fn factorise(scaled: &DMatrix<f64>, rhs: &DVector<f64>) -> Result<Factors, CoreError> {
    let (r, n) = scaled.shape();
    // Square SVD (kept rows padded with zeros) so that V is complete and holds the null space.
    let mut square = DMatrix::zeros(n.max(r), n);
    square.view_mut((0, 0), (r, n)).copy_from(scaled);
    let svd = bounded_svd(square, "reducing the conditions")?;
    let (Some(v_t), Some(u)) = (svd.v_t.as_ref(), svd.u.as_ref()) else {
        return Err(CoreError::Numerical("SVD without its vectors".into()));
    };
    let v = v_t.transpose();
    let sv = &svd.singular_values;
    let smax = sv.iter().cloned().fold(0.0, f64::max);
    let mut order: Vec<usize> = (0..sv.len()).collect();
    order.sort_by(|&a, &b| {
        sv[b]
            .partial_cmp(&sv[a])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let range: Vec<usize> = order[..r].to_vec();
    let null: Vec<usize> = order[r..].to_vec();
    let smin = range.iter().map(|&j| sv[j]).fold(f64::INFINITY, f64::min);
    // particular (minimum-norm) solution: V Σ⁻¹ Uᵀ b over the range
    let mut padded_rhs = DVector::zeros(n.max(r));
    padded_rhs.rows_mut(0, r).copy_from(rhs);
    let mut particular = DVector::zeros(n);
    for &j in &range {
        let coef = u.column(j).dot(&padded_rhs) / sv[j];
        particular.axpy(coef, &v.column(j), 1.0);
    }
    // one step of iterative refinement: the integral conditions of the exact design and the
    // e^{ω tf} amplification of the inverted case reward every last digit
    let res = rhs - scaled * &particular;
    padded_rhs.rows_mut(0, r).copy_from(&res);
    for &j in &range {
        let coef = u.column(j).dot(&padded_rhs) / sv[j];
        particular.axpy(coef, &v.column(j), 1.0);
    }
    let mut null_space = DMatrix::zeros(n, null.len());
    for (c, &j) in null.iter().enumerate() {
        null_space.set_column(c, &v.column(j));
    }
    let condition_number = if r == 0 { 1.0 } else { smax / smin };
    // pseudo-inverse of the kept, scaled rows: V_r Σ_r⁻¹ U_rᵀ (n × r), for projections
    let mut pinv = DMatrix::zeros(n, r);
    for &j in &range {
        let uj = u.column(j).rows(0, r).into_owned();
        pinv.ger(1.0 / sv[j], &v.column(j), &uj, 1.0);
    }
    Ok((particular, null_space, condition_number, pinv))
}

/// `‖M‖₂ = σ_max(M)` by power iteration on `MᵀM` (to about 1e-6 relative, ample for a
/// condition number; much cheaper than an SVD for the small square systems of unique designs).
fn spectral_norm(m: &DMatrix<f64>) -> f64 {
    let n = m.ncols();
    // a start vector with no special structure, so it is not orthogonal to the top singular vector
    let mut v = DVector::from_iterator(n, (0..n).map(|i| 1.0 + 0.1 * ((i * 7 + 3) % 11) as f64));
    let mut sigma = 0.0;
    for _ in 0..60 {
        let w = m.tr_mul(&(m * &v));
        let norm = w.norm();
        if norm == 0.0 || !norm.is_finite() {
            return norm;
        }
        let next = norm.sqrt() / v.norm().sqrt();
        v = w / norm;
        if (next - sigma).abs() <= 1e-7 * next {
            return next;
        }
        sigma = next;
    }
    sigma
}

/// The result of [`LinearSystem::reduce`].
#[derive(Debug, Clone)]
pub struct Reduction {
    /// Rows kept as independent, in order.
    pub kept: Vec<usize>,
    /// Rows that vanish for this ansatz.
    pub identically_met: Vec<usize>,
    /// Rows in the span of the kept ones.
    pub redundant: Vec<usize>,
    /// Minimum-norm solution of the kept rows.
    pub particular: DVector<f64>,
    /// A basis of the null space of the kept rows (`n × free`): orthonormal from
    /// [`LinearSystem::reduce`], scaled to an objective by [`Reduction::conditioned_for`].
    pub null_space: DMatrix<f64>,
    /// `σ_max/σ_min` of the kept rows scaled to unit norm.
    pub condition_number: f64,
    n: usize,
    scaled: DMatrix<f64>,
    scaled_rhs: DVector<f64>,
    pinv: DMatrix<f64>,
}

impl Reduction {
    /// Number of independent conditions.
    pub fn rank(&self) -> usize {
        self.kept.len()
    }

    /// Coefficients left free by the conditions.
    pub fn free(&self) -> usize {
        self.n - self.kept.len()
    }

    /// The same reduction with its particular solution and null space computed in the
    /// variables `y_k = c_k / sqrt(Q_kk)` that give the objective `cᵀ Q c` a unit diagonal, and
    /// expressed back in `c` (`null_space` is then a basis of the null space, no longer
    /// orthonormal). The kept rows, the condition number and the projection are unchanged.
    ///
    /// Why: an objective's entries can span many orders of magnitude across the basis (the
    /// acceleration of `sin(kπτ)` through a chain's flat operator grows like `k^{4N}`: 1e27 from
    /// the first to the 200th term of a triple pendulum), and in an orthonormal null space that
    /// mixes every term the minimiser's system inherits that range, whose small directions —
    /// the low terms that carry the move — the SVD then truncates. In the scaled variables the
    /// objective is well conditioned, and the null space follows it.
    pub fn conditioned_for(&self, q: &DMatrix<f64>) -> Result<Reduction, CoreError> {
        let n = self.n;
        if self.free() == 0 || q.shape() != (n, n) {
            return Ok(self.clone());
        }
        let diag: Vec<f64> = (0..n).map(|k| q[(k, k)]).collect();
        let largest = diag
            .iter()
            .filter(|d| d.is_finite())
            .cloned()
            .fold(0.0, f64::max);
        if largest <= 0.0 {
            return Ok(self.clone());
        }
        // a coefficient the objective does not see keeps the scale of the largest one
        let scale: Vec<f64> = diag
            .iter()
            .map(|&d| {
                if d.is_finite() && d > 1e-300 * largest {
                    (largest / d).sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        let r = self.kept.len();
        let mut rows = self.scaled.clone();
        let mut rhs = self.scaled_rhs.clone();
        for (k, s) in scale.iter().enumerate() {
            rows.column_mut(k).scale_mut(*s);
        }
        for i in 0..r {
            let norm = rows.row(i).norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Ok(self.clone());
            }
            rows.row_mut(i).scale_mut(1.0 / norm);
            rhs[i] /= norm;
        }
        let (particular, null_space, _, _) = factorise(&rows, &rhs)?;
        let mut out = self.clone();
        out.particular =
            DVector::from_iterator(n, particular.iter().zip(&scale).map(|(y, s)| y * s));
        out.null_space = null_space;
        for (k, s) in scale.iter().enumerate() {
            out.null_space.row_mut(k).scale_mut(*s);
        }
        Ok(out)
    }

    /// Minimises `cᵀ Q c` over `c = c_p + N z`: `(NᵀQN) z = −NᵀQ c_p`, solved by SVD so that a
    /// direction the objective does not see gets the minimum-norm choice.
    pub fn minimise(&self, q: &DMatrix<f64>) -> Result<DVector<f64>, CoreError> {
        self.minimise_affine(q, None)
    }

    /// Minimises `cᵀ Q c + 2 bᵀ c` over `c = c_p + N z` (`b` of length n; `None` is
    /// [`minimise`](Self::minimise)): `(NᵀQN) z = −Nᵀ(Q c_p + b)`. The linear term is an
    /// objective on a quantity `r·c + f` with a part `f` no coefficient carries (the
    /// hoisting crane's trolley beside its load path `d·a1`, `docs/theory.md` (T11.23)).
    pub fn minimise_affine(
        &self,
        q: &DMatrix<f64>,
        b: Option<&DVector<f64>>,
    ) -> Result<DVector<f64>, CoreError> {
        if self.free() == 0 {
            return Ok(self.particular.clone());
        }
        let nq = q * &self.null_space;
        let h = self.null_space.transpose() * &nq;
        let mut g = -(nq.transpose() * &self.particular);
        if let Some(b) = b {
            g -= self.null_space.transpose() * b;
        }
        // symmetric diagonal scaling D H D (D = diag(h_ii)^-1/2): the objective's entries can
        // span hundreds of orders of magnitude (ω² tf² from 1e-300 to 1e300), which the SVD's
        // shifted QR iteration does not converge on
        let dscale: Vec<f64> = h
            .diagonal()
            .iter()
            .map(|&d| {
                if d > 0.0 && d.is_finite() {
                    1.0 / d.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        let mut hs = h.clone();
        for i in 0..hs.nrows() {
            for j in 0..hs.ncols() {
                hs[(i, j)] *= dscale[i] * dscale[j];
            }
        }
        let gs = DVector::from_iterator(g.len(), g.iter().zip(&dscale).map(|(a, s)| a * s));
        let hmax = hs.diagonal().iter().cloned().fold(0.0, f64::max);
        let y = bounded_svd(hs, "minimising the objective")?
            .solve(&gs, 1e-13 * hmax.max(f64::MIN_POSITIVE))
            .map_err(|e| CoreError::Numerical(e.to_string()))?;
        let z = DVector::from_iterator(y.len(), y.iter().zip(&dscale).map(|(a, s)| a * s));
        let c = self.project(&(&self.particular + &self.null_space * z));
        if c.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::Numerical(
                "the objective's minimiser is not finite".into(),
            ));
        }
        Ok(c)
    }

    /// The nearest point to `c` (least-squares correction) on which the kept rows hold:
    /// two steps of `c ← c + A_r⁺ (b_r − A_r c)` on the row-scaled kept rows. Removes the
    /// rounding a large null-space component `N z` leaves in the conditions.
    pub fn project(&self, c: &DVector<f64>) -> DVector<f64> {
        let mut c = c.clone();
        if self.kept.is_empty() || c.len() != self.n {
            return c;
        }
        for _ in 0..2 {
            let res = crate::evaluation::residual_compensated(&self.scaled, &c, &self.scaled_rhs);
            c += &self.pinv * res;
        }
        c
    }

    /// Checks that the dropped rows hold at `c`; returns the first that does not, with the kept
    /// rows it depends on.
    pub fn check_dropped(&self, system: &LinearSystem, c: &DVector<f64>) -> Result<(), CoreError> {
        let res = system.residuals(c);
        let a = system.matrix();
        for &i in self.identically_met.iter().chain(&self.redundant) {
            // the size of the terms the residual is summed from, which bounds its rounding:
            // ‖a_i‖ ‖c‖ can exceed it by orders of magnitude (a robust kernel's row, largest on
            // the low powers, against a design's coefficients, largest on the high ones), and
            // would pass as rounding a condition missed by far
            let terms: f64 = a
                .row(i)
                .iter()
                .zip(c.iter())
                .map(|(x, y)| (x * y).abs())
                .sum();
            let scale = system.rhs()[i].abs() + terms;
            if res[i].abs() > CONSISTENT * scale.max(f64::MIN_POSITIVE)
                || (scale == 0.0 && res[i] != 0.0)
            {
                return Err(CoreError::InconsistentConditions {
                    condition: system.names()[i].clone(),
                    conflicts_with: self.depends_on(system, i),
                    residual: res[i],
                });
            }
        }
        Ok(())
    }

    /// The kept rows that row `i` is a combination of (empty for a vanishing row).
    fn depends_on(&self, system: &LinearSystem, i: usize) -> Vec<String> {
        let a = system.matrix();
        if self.identically_met.contains(&i) || self.kept.is_empty() {
            return vec!["the ansatz itself (its row vanishes)".into()];
        }
        let n = a.ncols();
        let mut kt = DMatrix::zeros(n, self.kept.len());
        for (j, &k) in self.kept.iter().enumerate() {
            kt.set_column(j, &(a.row(k).transpose() / a.row(k).norm()));
        }
        let target = a.row(i).transpose() / a.row(i).norm();
        match bounded_svd(kt, "naming the conflicting conditions")
            .map_err(|e| e.to_string())
            .and_then(|svd| svd.solve(&target, 1e-12).map_err(str::to_string))
        {
            Ok(y) => self
                .kept
                .iter()
                .zip(y.iter())
                .filter(|(_, w)| w.abs() > 1e-8)
                .map(|(&k, _)| system.names()[k].clone())
                .collect(),
            Err(_) => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod bounded_svd_tests;
