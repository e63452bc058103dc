//! One call of Clarabel on a subset of the rows (`docs/theory.md` (T4.4)–(T4.6)): the
//! objective in the scaled free coordinates, the inequalities as a nonnegative cone, and
//! Clarabel's status mapped to an outcome or a typed error.
//!
//! Only a primal-infeasibility certificate that holds on the rows (`certificate`) becomes
//! [`Outcome::Infeasible`] (which the caller may report as infeasible limits); every other status without a solution is an
//! [`OptimError::NoSolution`] whose [`SolverFailure`] says what happened in a sentence.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus,
};

use crate::error::{OptimError, SolverFailure};
use crate::problem::{Goal, Problem, Rows};

/// Gap and feasibility tolerances tried in turn on a problem with residual cones.
const CONE_TOLERANCES: [f64; 3] = [1e-7, 1e-6, 1e-5];

/// A solution of one Clarabel problem.
pub(crate) struct Solved {
    /// The scaled free coordinates (and the epigraph variable last).
    pub y: Vec<f64>,
    /// Whether Clarabel reported only reduced accuracy (`AlmostSolved`).
    pub almost: bool,
    pub status: SolverStatus,
    pub iterations: u32,
    /// The epigraph variable in m/s² (the grid peak of |x0''|), for the peak LP.
    pub peak: Option<f64>,
    pub rows: usize,
    pub variables: usize,
    /// Clarabel solves behind this one (the cutting-plane rounds, with retries).
    pub lp_solves: usize,
}

/// A solution, or a certificate that there is none.
pub(crate) enum Outcome {
    Solved(Solved),
    Infeasible,
}

/// The objective and dimensions of one problem: `½yᵀPy + qᵀy` over `nv` variables.
pub(crate) struct Objective {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    pub nv: usize,
    /// Whether the last variable is the epigraph variable of the peak LP.
    pub peak: bool,
}

impl Problem<'_> {
    /// The objective of `goal` (`None`: feasibility only) in the scaled coordinates.
    pub(crate) fn objective(&self, goal: Option<Goal>) -> Objective {
        let free = self.red.free();
        let peak = goal == Some(Goal::PeakAcceleration);
        let nv = free + usize::from(peak);
        let (p, q) = match goal {
            Some(Goal::Quadratic) => {
                let n = &self.red.null_space;
                let cp = &self.red.particular;
                let mut e = cp.dot(&(self.q * cp));
                let mut qcp = self.q * cp;
                if let Some((b, e0)) = self.linear {
                    // cᵀQc + 2bᵀc + e at c_p, and its gradient's part Q c_p + b
                    e += 2.0 * b.dot(cp) + e0;
                    qcp += b;
                }
                let e_ref = if e > 0.0 { e } else { 1.0 };
                let h = n.transpose() * self.q * n * (2.0 * self.c_ref * self.c_ref / e_ref);
                let g = n.transpose() * qcp * (2.0 * self.c_ref / e_ref);
                let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
                // upper triangle (Clarabel reads a lower-triangular P wrongly)
                for j in 0..free {
                    for i in 0..=j {
                        let v = 0.5 * (h[(i, j)] + h[(j, i)]);
                        if v != 0.0 {
                            pr.push(i);
                            pc.push(j);
                            pv.push(v);
                        }
                    }
                }
                (
                    CscMatrix::new_from_triplets(nv, nv, pr, pc, pv),
                    g.iter().copied().collect::<Vec<_>>(),
                )
            }
            Some(Goal::PeakAcceleration) => {
                let mut q = vec![0.0; nv];
                q[free] = 1.0;
                (CscMatrix::zeros((nv, nv)), q)
            }
            None => (CscMatrix::zeros((nv, nv)), vec![0.0; nv]),
        };
        Objective { p, q, nv, peak }
    }

    /// Solves the problem on the rows `subset`; when Clarabel stalls without iterative
    /// refinement, once more with it. Returns the outcome and the Clarabel solves it took.
    pub(crate) fn solve_rows(
        &self,
        rows: &Rows,
        subset: &[usize],
        objective: &Objective,
        a_ref: f64,
    ) -> Result<(Outcome, usize), OptimError> {
        let refine = self.settings.iterative_refinement;
        let tol = self.settings.tolerance;
        if !self.cones.is_empty() {
            return self.solve_with_cones(rows, subset, objective, a_ref);
        }
        match self.clarabel(rows, subset, objective, a_ref, refine, tol) {
            Err(OptimError::NoSolution { .. }) if !refine => self
                .clarabel(rows, subset, objective, a_ref, true, tol)
                .map(|o| (o, 2)),
            other => other.map(|o| (o, 1)),
        }
    }

    /// [`Self::solve_rows`] for a problem with residual cones, on which the interior-point
    /// method often stops short of 1e-8 for lack of progress (it stalls on many nearly
    /// parallel cones, at rounding-level changes of the data): at the tolerances
    /// [`CONE_TOLERANCES`] in turn (none looser than the settings' own), until one solves
    /// or certifies. The cones carry a margin, and the finished design is checked against
    /// them.
    fn solve_with_cones(
        &self,
        rows: &Rows,
        subset: &[usize],
        objective: &Objective,
        a_ref: f64,
    ) -> Result<(Outcome, usize), OptimError> {
        let refine = self.settings.iterative_refinement;
        let mut last = None;
        for (k, tol) in CONE_TOLERANCES.iter().enumerate() {
            let tol = tol.max(self.settings.tolerance);
            match self.clarabel(rows, subset, objective, a_ref, refine, tol) {
                Err(e @ OptimError::NoSolution { .. }) => last = Some(e),
                other => return other.map(|o| (o, k + 1)),
            }
        }
        Err(last.unwrap_or(OptimError::NoSolution {
            failure: SolverFailure::Other,
            detail: String::new(),
        }))
    }

    fn clarabel(
        &self,
        rows: &Rows,
        subset: &[usize],
        objective: &Objective,
        a_ref: f64,
        refine: bool,
        tol: f64,
    ) -> Result<Outcome, OptimError> {
        let free = rows.free;
        let nv = objective.nv;
        let m = subset.len();
        let cap = m * nv;
        let (mut ri, mut ci, mut vals) = (
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
        );
        let mut b = Vec::with_capacity(m);
        for (k, &i) in subset.iter().enumerate() {
            let row = rows.row(i);
            let big = row.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (j, v) in row.iter().enumerate() {
                if v.abs() > 1e-14 * big && *v != 0.0 {
                    ri.push(k);
                    ci.push(j);
                    vals.push(*v);
                }
            }
            if rows.with_s[i] {
                ri.push(k);
                ci.push(free);
                vals.push(-1.0);
            }
            b.push(rows.h[i]);
        }
        // each cone: a zero row (its radius, 1 after scaling) then its rows, `s = b − A y`
        let mut cones = Vec::new();
        if m > 0 {
            cones.push(NonnegativeConeT(m));
        }
        let mut next = m;
        for cone in &self.cones {
            b.push(1.0);
            next += 1;
            for i in 0..cone.a.nrows() {
                for j in 0..free {
                    let v = cone.a[(i, j)];
                    if v != 0.0 {
                        ri.push(next);
                        ci.push(j);
                        vals.push(v);
                    }
                }
                b.push(cone.b[i]);
                next += 1;
            }
            cones.push(SecondOrderConeT(cone.a.nrows() + 1));
        }
        let a = CscMatrix::new_from_triplets(next, nv, ri, ci, vals);
        let fail = |failure, detail: String| OptimError::NoSolution { failure, detail };
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.settings.max_iter)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .iterative_refinement_enable(refine)
            .build()
            .map_err(|e| fail(SolverFailure::Setup, e.to_string()))?;
        let mut solver = DefaultSolver::new(&objective.p, &objective.q, &a, &b, &cones, settings)
            .map_err(|e| fail(SolverFailure::Setup, format!("{e}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let y = sol.x.clone();
                if y.iter().any(|v| !v.is_finite()) {
                    return Err(fail(SolverFailure::NonFinite, String::new()));
                }
                Ok(Outcome::Solved(Solved {
                    peak: objective.peak.then(|| y[free] * a_ref),
                    y,
                    almost: sol.status == SolverStatus::AlmostSolved,
                    status: sol.status,
                    iterations: sol.iterations,
                    rows: m,
                    variables: nv,
                    lp_solves: 1,
                }))
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                if crate::certificate::certifies_infeasible(rows, subset, &sol.z) {
                    Ok(Outcome::Infeasible)
                } else {
                    Err(fail(SolverFailure::UnverifiedCertificate, String::new()))
                }
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => Err(fail(
                SolverFailure::Unbounded,
                "this should not happen for these objectives".into(),
            )),
            SolverStatus::MaxIterations | SolverStatus::MaxTime => Err(fail(
                SolverFailure::IterationLimit,
                format!("{} iterations", sol.iterations),
            )),
            SolverStatus::NumericalError | SolverStatus::InsufficientProgress => {
                Err(fail(SolverFailure::LostAccuracy, String::new()))
            }
            _ => Err(fail(SolverFailure::Other, String::new())),
        }
    }
}
