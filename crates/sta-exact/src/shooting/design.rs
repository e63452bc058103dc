//! The exact design by shooting, its settings and its driver (`docs/theory.md` §8).
//!
//! [`ShootingDesign`] takes any [`Plant`] and a [`Move`], starts from the plant's linear design
//! (T7.6), and finds the least-energy cart acceleration under which the *exact* model, started
//! at rest, ends at rest (T8.2): multiple shooting over `S` segments (T8.2), sensitivities from
//! the variational equations (T8.3), Gauss–Newton SQP with a line search (T8.4)–(T8.5),
//! continuation in `d` when the full move fails (T8.6), optionally robust to a common length
//! error (T8.7). Limits are checked on the result; everything that goes wrong is a typed
//! [`ShootingError`].

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use sta_core::{
    bases, robustness_conditions, AccelerationEnergy, Boundary, CartFigures, CartMotion, Deadline,
    LinearDesign, Move, Plant,
};

use super::continuation::{continuation, Continuation};
use super::dynamics::{Dynamics, PlantDynamics};
use super::error::{ShootingError, ShootingFailure};
use super::integrate::Tolerance;
use super::protocol::{cart_pieces, DenseAngles, ShootingProtocol, ShootingReport, ShootingStatus};
use super::robust::RobustDynamics;
use super::segments::Grid;
use super::settings::ShootingSettings;
use super::sqp::{solve, Iterate, Outcome, SqpSettings};
use super::variational::Shooter;

/// Spare coefficients of the robust design's linear start beyond its conditions, spent on the
/// least acceleration energy: the least-energy robust input is far from the polynomial that
/// the conditions alone fix (on the hanging double pendulum of `l = (1, 1)` m in 3 s the unique
/// Bernstein polynomial of degree 16 peaks at 66 m/s² and leaves Θ = 28° on the exact model;
/// with eight more coefficients the least-energy one leaves 10°).
const ROBUST_SPARE: usize = 8;

/// Most unknowns of the SQP's KKT system (T8.4), which is dense: `S (2m + 2) + 6 − m` for `S`
/// segments and a state of dimension `m`. 3000 keep its matrix at 72 MB and one factorisation
/// to seconds; a pendulum may use 499 segments, a double pendulum 299, a triple 214, a chain
/// of four links 166 (robust: half as many, about).
pub const MAX_UNKNOWNS: usize = 3000;

/// Exact-model design for any plant by multiple shooting (`docs/theory.md` §8).
///
/// ```
/// use sta_core::{Chain, Move};
/// use sta_exact::shooting::ShootingDesign;
///
/// // the inverted double pendulum that its unique linear design, poly:11, leaves at Θ ≈ 97°
/// let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?;
/// let p = ShootingDesign::new(chain, Move::new(0.2, 2.0)?).solve()?;
/// let r = p.report();
/// assert!(r.max_end_residual() < 1e-9);
/// assert!(r.max_abs_theta_deg() < 90.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct ShootingDesign {
    plant: Arc<dyn Plant>,
    mv: Move,
    settings: ShootingSettings,
    /// The start and end states (rest at 0 to rest at d unless [`ShootingDesign::between`]).
    boundary: Boundary,
}

impl std::fmt::Debug for ShootingDesign {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShootingDesign")
            .field("plant", &self.plant.describe())
            .field("move", &self.mv)
            .field("settings", &self.settings)
            .finish()
    }
}

impl ShootingDesign {
    /// The exact design of `mv` on `plant` with default settings.
    pub fn new(plant: impl Plant + 'static, mv: Move) -> Self {
        Self::shared(Arc::new(plant), mv)
    }

    /// As [`ShootingDesign::new`], for a plant already shared.
    pub fn shared(plant: Arc<dyn Plant>, mv: Move) -> Self {
        Self {
            plant,
            boundary: Boundary::rest_to_rest(&mv),
            mv,
            settings: ShootingSettings::default(),
        }
    }

    /// From `boundary.start` to `boundary.end` instead of rest at 0 to rest at d
    /// (`docs/theory.md` (T12.11)–(T12.12)): the linear design between the same states is the
    /// start, the first knot's state is the start state and the last defect is measured
    /// from the end state; continuation scales the whole boundary with `d`. Not with the
    /// robust variant (refused by [`solve`](ShootingDesign::solve)).
    ///
    /// ```
    /// use sta_core::{Boundary, Move, Orientation, Pendulum};
    /// use sta_exact::shooting::ShootingDesign;
    ///
    /// let p = Pendulum::new(5.0)?.with_orientation(Orientation::Hanging);
    /// let mv = Move::new(10.0, 8.0)?;
    /// let mut b = Boundary::rest_to_rest(&mv);
    /// b.start.theta = vec![5f64.to_radians()];
    /// b.start.omega = vec![-3f64.to_radians()];
    /// let design = ShootingDesign::new(p, mv).between(b).solve()?;
    /// assert!(design.report().max_end_residual() < 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn between(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }

    /// Replaces every setting.
    pub fn settings(mut self, settings: ShootingSettings) -> Self {
        self.settings = settings;
        self
    }

    /// The current settings.
    pub fn current_settings(&self) -> &ShootingSettings {
        &self.settings
    }

    /// Number of shooting segments (default: automatic from `ω_N tf`).
    pub fn segments(mut self, segments: usize) -> Self {
        self.settings.segments = Some(segments);
        self
    }

    /// The linear design's basis name (default: the unique polynomial of degree `2·deg P + 3`).
    pub fn linear_basis(mut self, name: &str) -> Self {
        self.settings.linear_basis = Some(name.to_string());
        self
    }

    /// Largest accepted defect, rad or rad/s (default 1e-10; once met, the defects are polished
    /// further towards the integrations' round-off, `docs/theory.md` §8.5).
    pub fn tolerance(mut self, tol_defect: f64) -> Self {
        self.settings.tol_defect = tol_defect;
        self
    }

    /// SQP iterations per solve (default 40).
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.settings.max_iterations = n;
        self
    }

    /// Tolerances of the residual integrations (default 1e-13, 1e-15).
    pub fn integration_tolerance(mut self, rtol: f64, atol: f64) -> Self {
        self.settings.rtol = rtol;
        self.settings.atol = atol;
        self
    }

    /// Continuation in `d` (default [`Continuation::Auto`]).
    pub fn continuation(mut self, continuation: Continuation) -> Self {
        self.settings.continuation = continuation;
        self
    }

    /// The robust variant (T8.7) (default off): the final state at rest and insensitive to
    /// first order to a common relative length error.
    pub fn robust(mut self, robust: bool) -> Self {
        self.settings.robust = robust;
        self
    }

    /// Largest |θ_i| on every link, degrees.
    pub fn theta_max_deg(mut self, deg: f64) -> Self {
        self.settings.theta_max = Some(deg.to_radians());
        self
    }

    /// Largest |x0''|, m/s².
    pub fn a_max(mut self, a: f64) -> Self {
        self.settings.a_max = Some(a);
        self
    }

    /// Smallest cart position, m.
    pub fn x_min(mut self, x: f64) -> Self {
        self.settings.x_min = Some(x);
        self
    }

    /// Largest cart position, m.
    pub fn x_max(mut self, x: f64) -> Self {
        self.settings.x_max = Some(x);
        self
    }

    /// A wall-time budget for the solve (default none).
    pub fn deadline(mut self, deadline: Deadline) -> Self {
        self.settings.deadline = deadline;
        self
    }

    /// The design plant.
    pub fn plant(&self) -> &Arc<dyn Plant> {
        &self.plant
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The number of segments the design will use.
    pub fn segment_count(&self) -> usize {
        let floor = self.state_dimension() / 2 + 3;
        match self.settings.segments {
            Some(s) => s,
            None => {
                let s = (self.settings.segments_per_radian * self.omega_tf()).ceil();
                // a non-finite count is beyond every bound, not the floor
                (if s.is_finite() {
                    s as usize
                } else {
                    usize::MAX
                })
                .max(floor)
            }
        }
    }

    /// The most segments this plant's SQP may use ([`MAX_UNKNOWNS`]).
    pub fn max_segments(&self) -> usize {
        let m = self.state_dimension();
        (MAX_UNKNOWNS + m - 6) / (2 * m + 2)
    }

    /// Dimension `m` of the shooting state: `(q, q')`, and robust also their sensitivities.
    fn state_dimension(&self) -> usize {
        2 * self.plant.coordinates() * if self.settings.robust { 2 } else { 1 }
    }

    fn omega_tf(&self) -> f64 {
        let omega = self
            .plant
            .flat()
            .modes
            .iter()
            .map(|m| m.omega())
            .fold(0.0, f64::max);
        omega * self.mv.tf()
    }

    /// Solves the design.
    pub fn solve(&self) -> Result<ShootingProtocol, ShootingError> {
        let st = &self.settings;
        st.validate()?;
        // before any allocation: the grid and the KKT system grow with the segments
        let (segments, limit) = (self.segment_count(), self.max_segments());
        if segments > limit {
            return Err(ShootingError::TooManySegments {
                segments,
                limit,
                omega_tf: self.omega_tf(),
            });
        }
        if let Some((name, value, reason)) =
            crate::cart_range::contradiction(self.mv.d(), st.x_min, st.x_max)
        {
            return Err(ShootingError::InvalidInput {
                name,
                value,
                reason,
            });
        }
        self.boundary.validate(self.plant.coordinates())?;
        let rest = self.boundary.is_rest_to_rest(&self.mv);
        if st.robust && !rest {
            return Err(ShootingError::InvalidInput {
                name: "robust",
                value: 1.0,
                reason: "the robust shooting design moves from rest to rest only",
            });
        }
        let flat = self.plant.flat();
        // robust: the robust linear design (T7.7), one pair of conditions per mode, so the
        // sensitivity starts small at tf and Newton only corrects the nonlinear part of it
        let basis = match &st.linear_basis {
            Some(b) => b.clone(),
            None if st.robust => format!(
                "bernstein:{}",
                2 * flat.degree() + 3 + 2 * flat.modes.len() + ROBUST_SPARE
            ),
            None if self.boundary.is_rest_to_rest(&self.mv) => {
                bases::unique_polynomial(2 * flat.degree() + 3)
            }
            // poly:N (N > 7) pins y's higher derivatives at the ends to rest: the same
            // polynomial in Bernstein form holds a boundary's end values
            None => format!("bernstein:{}", 2 * flat.degree() + 3),
        };
        let ansatz: Arc<dyn sta_core::Ansatz> = Arc::from(bases::from_name(&basis)?);
        let mut linear_design = LinearDesign::shared(self.plant.clone(), self.mv, ansatz);
        if st.robust {
            linear_design = linear_design
                .with_conditions(robustness_conditions(&*self.plant, &self.mv))
                .with_objective(AccelerationEnergy);
        }
        if !rest {
            linear_design = linear_design.with_boundary(self.boundary.clone())?;
        }
        let linear: Arc<dyn CartMotion> = Arc::new(linear_design.solve()?);
        let grid = Grid::new(&*linear, &self.boundary, segments);
        let dynamics: Box<dyn Dynamics> = if st.robust {
            Box::new(RobustDynamics::new(self.plant.clone())?)
        } else {
            Box::new(PlantDynamics::new(self.plant.clone()))
        };
        let shooter = Shooter {
            dynamics: &*dynamics,
            grid: &grid,
            tight: Tolerance {
                rtol: st.rtol,
                atol: st.atol,
                h_max: grid.h,
            },
            loose: Tolerance {
                rtol: st.sensitivity_rtol,
                atol: st.sensitivity_rtol,
                h_max: grid.h,
            },
        };
        let sqp = SqpSettings {
            tol_defect: st.tol_defect,
            tol_step: st.tol_step,
            max_iterations: st.max_iterations,
            restore_defect: st.restore_defect,
            least_norm: st.robust,
            deadline: st.deadline,
        };
        let run = Run {
            design: self,
            linear: &linear,
            grid: &grid,
            shooter: &shooter,
            basis: &basis,
        };
        let start = |lambda: f64| run.start(lambda);
        let d = self.mv.d();
        let no_solution =
            |lambda: f64, steps: usize, cause: ShootingFailure| ShootingError::NoSolution {
                d_target: d,
                d_reached: lambda * d,
                continuation_steps: steps,
                cause,
            };
        let (initial, growth) = match st.continuation {
            Continuation::Steps(n) => (1.0 / n as f64, 1.0),
            _ => (0.25, 1.5),
        };
        let mut checked = |lambda: f64, out: &Outcome| -> Result<(), ShootingFailure> {
            run.protocol(lambda, out, 0, 0)
                .map(|_| ())
                .map_err(|e| match e {
                    RunError::Limit(f) | RunError::Failure(f) => f,
                    RunError::Fatal(e) => ShootingFailure::Integration(e.to_string()),
                })
        };
        // First: the full move directly (unless continuation is forced).
        if st.continuation != Continuation::Steps(0)
            && !matches!(st.continuation, Continuation::Steps(_))
        {
            match solve(&shooter, 1.0, start(1.0), &sqp) {
                Ok(out) => match run.protocol(1.0, &out, out.iterations, 0) {
                    Ok(p) => return Ok(p),
                    Err(RunError::Fatal(e)) => return Err(e),
                    Err(RunError::Failure(cause)) => return Err(no_solution(0.0, 0, cause)),
                    Err(RunError::Limit(cause)) => {
                        if st.continuation == Continuation::Off {
                            return Err(no_solution(0.0, 0, cause));
                        }
                        // find how far the move can go within the limits
                        let path = continuation(
                            &shooter,
                            &sqp,
                            initial,
                            growth,
                            st.max_continuation_steps,
                            &start,
                            &mut checked,
                        );
                        return Err(no_solution(
                            path.lambda_reached,
                            path.steps,
                            path.cause.unwrap_or(cause),
                        ));
                    }
                },
                Err(cause) => {
                    if st.continuation == Continuation::Off
                        || matches!(cause, ShootingFailure::TimeBudget { .. })
                    {
                        return Err(no_solution(0.0, 0, cause));
                    }
                }
            }
        }
        let path = continuation(
            &shooter,
            &sqp,
            initial,
            growth,
            st.max_continuation_steps,
            &start,
            &mut checked,
        );
        match path.solution {
            Some(out) => match run.protocol(1.0, &out, path.iterations, path.steps) {
                Ok(p) => Ok(p),
                Err(RunError::Fatal(e)) => Err(e),
                Err(RunError::Limit(c)) | Err(RunError::Failure(c)) => {
                    Err(no_solution(path.lambda_reached, path.steps, c))
                }
            },
            None => Err(no_solution(
                path.lambda_reached,
                path.steps,
                path.cause.unwrap_or(ShootingFailure::Singular),
            )),
        }
    }
}

enum RunError {
    Limit(ShootingFailure),
    Failure(ShootingFailure),
    Fatal(ShootingError),
}

/// Everything one solve shares.
struct Run<'a> {
    design: &'a ShootingDesign,
    linear: &'a Arc<dyn CartMotion>,
    grid: &'a Grid,
    shooter: &'a Shooter<'a>,
    basis: &'a str,
}

impl Run<'_> {
    /// The linear design's states on the knots, scaled to `λ d` (T8.2's starting point).
    ///
    /// Robust (T8.7): the sensitivities `(r, r')` on the knots are propagated segment by
    /// segment along the linear design, each segment started from the design's `(q, q')` at
    /// its knot and the `(r, r')` carried from the previous one, so the start matches in `r`
    /// up to the model error of the linear design's angles (zeros there would leave defects of
    /// the size of `r` itself, and a first Newton step far from the solution).
    fn start(&self, lambda: f64) -> Iterate {
        let m = self.shooter.dynamics.dim();
        let n = self.design.plant.coordinates();
        let segs = self.grid.segments;
        let mut s = vec![0.0; (segs + 1) * m];
        let mut r = vec![[0.0; 3]; n];
        // the first knot is the start state and the last the end state (T12.12), scaled
        // with the move by the continuation
        let b = &self.design.boundary;
        for i in 0..n {
            s[i] = lambda * b.start.theta(i);
            s[n + i] = lambda * b.start.omega(i);
            s[segs * m + i] = lambda * b.end.theta(i);
            s[segs * m + n + i] = lambda * b.end.omega(i);
        }
        for j in 1..segs {
            self.linear.reference(self.grid.knot(j), &mut r);
            for i in 0..n {
                s[j * m + i] = lambda * r[i][0];
                s[j * m + n + i] = lambda * r[i][1];
            }
        }
        let c = vec![0.0; self.grid.coefficients()];
        if m > 2 * n {
            let mut end = vec![0.0; m];
            for j in 0..segs - 1 {
                let (head, tail) = s.split_at_mut((j + 1) * m);
                if self
                    .shooter
                    .end(lambda, &c, j, &head[j * m..], &mut end, None)
                    .is_err()
                {
                    // a fall on the way: the remaining sensitivities stay at zero
                    break;
                }
                tail[2 * n..m].copy_from_slice(&end[2 * n..m]);
            }
        }
        Iterate { c, s }
    }

    /// The protocol of a solution at `λ`, with the limits checked.
    fn protocol(
        &self,
        lambda: f64,
        out: &Outcome,
        iterations: usize,
        steps: usize,
    ) -> Result<ShootingProtocol, RunError> {
        let st = &self.design.settings;
        let plant = &self.design.plant;
        let n = plant.coordinates();
        let m = self.shooter.dynamics.dim();
        let grid = self.grid;
        let segs = grid.segments;
        let dense_shooter = Shooter {
            dynamics: self.shooter.dynamics,
            grid,
            tight: Tolerance {
                h_max: grid.h / 8.0,
                ..self.shooter.tight
            },
            loose: self.shooter.loose,
        };
        let w = &out.iterate;
        let mut dense = DenseAngles {
            n,
            ..Default::default()
        };
        let mut record = Vec::new();
        let mut end = vec![0.0; m];
        let mut acc = vec![0.0; n];
        let mut peak = vec![0.0_f64; n];
        for j in 0..segs {
            record.clear();
            dense_shooter
                .end(
                    lambda,
                    &w.c,
                    j,
                    &w.s[j * m..(j + 1) * m],
                    &mut end,
                    Some(&mut record),
                )
                .map_err(|e| {
                    RunError::Failure(match e {
                        super::integrate::Stop::Predicate(time) => ShootingFailure::Fell { time },
                        super::integrate::Stop::Failed(r) => ShootingFailure::Integration(r),
                    })
                })?;
            let first = dense.times.len();
            for (t, x, dx) in &record {
                // q'' of the recorded step is the model's own: x' = (q', q'', ...)
                acc.copy_from_slice(&dx[n..2 * n]);
                dense.times.push(*t);
                for i in 0..n {
                    dense.values.extend_from_slice(&[x[i], x[n + i], acc[i]]);
                    peak[i] = peak[i].max(x[i].abs());
                }
            }
            dense.ranges.push((first, dense.times.len()));
        }
        let last = &out.defects[(segs - 1) * m..segs * m];
        let mv = self
            .design
            .mv
            .with_distance(lambda * self.design.mv.d())
            .map_err(|e| RunError::Fatal(e.into()))?;
        let report = ShootingReport {
            status: if out.optimal {
                ShootingStatus::Solved
            } else {
                ShootingStatus::Feasible
            },
            newton_iterations: iterations,
            continuation_steps: steps,
            shooting_segments: segs,
            end_residuals: last[..2 * n].to_vec(),
            robust_residuals: last[2 * n..].to_vec(),
            max_defect: out.max_defect,
            optimality: out.optimality.is_finite().then_some(out.optimality),
            max_theta_deg: peak.iter().map(|p| p.to_degrees()).collect(),
            objective: grid.objective(lambda, &w.c) * grid.energy_lin.max(f64::MIN_POSITIVE),
            linear_objective: lambda * lambda * grid.energy_lin,
            linear_basis: self.basis.to_string(),
            robust: st.robust,
        };
        if report.objective.is_nan() {
            return Err(RunError::Fatal(ShootingError::NoSolution {
                d_target: self.design.mv.d(),
                d_reached: 0.0,
                continuation_steps: steps,
                cause: ShootingFailure::Integration("non-finite objective".into()),
            }));
        }
        let protocol = ShootingProtocol {
            between: !self.design.boundary.is_rest_to_rest(&self.design.mv),
            plant: plant.clone(),
            mv,
            linear: grid.cart.clone().map(|s| s.scaled(lambda)),
            h: grid.h,
            pieces: cart_pieces(&w.c, segs, grid.h),
            dense,
            report,
            label: if st.robust {
                "exact-shooting-robust".into()
            } else {
                "exact-shooting".into()
            },
        };
        if let Some(limit) = st.theta_max {
            let needed = protocol.report.max_abs_theta_deg();
            if needed > limit.to_degrees() {
                return Err(RunError::Limit(ShootingFailure::Limit {
                    name: "theta_max",
                    limit: limit.to_degrees(),
                    value: needed,
                }));
            }
        }
        if st.a_max.is_some() || st.x_min.is_some() || st.x_max.is_some() {
            let fig = CartFigures::measure(&protocol, CartFigures::DEFAULT_POINTS);
            if let Some(a) = st.a_max {
                if fig.peak_acceleration > a {
                    return Err(RunError::Limit(ShootingFailure::Limit {
                        name: "a_max",
                        limit: a,
                        value: fig.peak_acceleration,
                    }));
                }
            }
            if let Some(x) = st.x_min {
                if fig.min_position < x {
                    return Err(RunError::Limit(ShootingFailure::Limit {
                        name: "x_min",
                        limit: x,
                        value: fig.min_position,
                    }));
                }
            }
            if let Some(x) = st.x_max {
                if fig.max_position > x {
                    return Err(RunError::Limit(ShootingFailure::Limit {
                        name: "x_max",
                        limit: x,
                        value: fig.max_position,
                    }));
                }
            }
        }
        Ok(protocol)
    }
}
