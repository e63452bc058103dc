//! The optimal-control problem and its solve by grid refinement (`docs/theory.md` (T12.20),
//! (T12.28)–(T12.30)).

use std::sync::Arc;

use sta_core::{Boundary, CartMotion, Deadline, Move, Plant};
use sta_optim::Limits;

use crate::error::OcpError;
use crate::input::Grid;
use crate::motion::{OcpReport, OcpStatus, OptimalMotion, Refinement};
use crate::segment::{Model, Shooter};
use crate::sqp::{CartSpec, Iterate, Multipliers, Solved, Sqp, SqpSettings};

/// What is minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OcpObjective {
    /// `∫ u² dt` (m²/s³), `u` the cart's acceleration, for a given duration.
    #[default]
    AccelerationEnergy,
    /// The duration `tf` itself (least time, free final time by time scaling).
    MinimumTime,
    /// `∫ F² dt` (N² s), `F` the force on a cart with a mass (`docs/theory.md` (T12.33)), for a
    /// given duration.
    ForceEnergy,
}

impl OcpObjective {
    /// The objective's name in reports: `accel-energy`, `min-time` or `force-energy`.
    pub fn name(self) -> &'static str {
        match self {
            OcpObjective::AccelerationEnergy => "accel-energy",
            OcpObjective::MinimumTime => "min-time",
            OcpObjective::ForceEnergy => "force-energy",
        }
    }
}

/// The weight of `∫u² dt` beside `∫F² dt`, relative to the squared effective mass (kg²): the
/// knots' forces do not see the input's slopes between them, and this keeps them determined
/// while moving the objective by about this fraction.
const FORCE_REGULARISATION: f64 = 1e-5;

/// The cart's accelerations at the ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EndAcceleration {
    /// The boundary's (zero for a start or end at rest): what a drive wants.
    #[default]
    Fixed,
    /// Free at both ends (the classic optimal-control problem peers solve).
    Free,
}

/// Settings of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OcpSettings {
    /// Input intervals of the first grid (at least 50 is the default's standard).
    pub intervals: usize,
    /// Largest number of input intervals the refinement may reach.
    pub max_intervals: usize,
    /// Relative change of the objective between two grids below which the refinement stops.
    pub refine_tol: f64,
    /// SQP iterations per grid.
    pub max_iterations: usize,
    /// Largest matching defect at convergence (rad, rad/s).
    pub tol_defect: f64,
    /// Tolerance of the defect integrations (relative and absolute).
    pub integration_tol: f64,
    /// The wall-time budget.
    pub deadline: Deadline,
}

impl Default for OcpSettings {
    fn default() -> Self {
        Self {
            intervals: 50,
            max_intervals: 800,
            refine_tol: 1e-4,
            max_iterations: 100,
            tol_defect: 1e-11,
            integration_tol: 1e-13,
            deadline: Deadline::none(),
        }
    }
}

/// Exact optimal control of a plant's move (`docs/theory.md` §12.3): minimise `∫u² dt` (or
/// `tf`) on the exact model, from any start state to any end state, with every limit a
/// constraint.
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{Move, Pendulum, Orientation};
/// use sta_ocp::OptimalControl;
/// let plant = Arc::new(Pendulum::new(5.0)?);
/// let m = OptimalControl::new(plant, Move::new(2.0, 5.0)?).solve()?;
/// assert!(m.report().max_defect < 1e-10);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct OptimalControl {
    pub(crate) plant: Arc<dyn Plant>,
    pub(crate) tf: f64,
    pub(crate) boundary: Boundary,
    pub(crate) limits: Limits,
    pub(crate) objective: OcpObjective,
    end_acceleration: EndAcceleration,
    pub(crate) settings: OcpSettings,
    guess: Option<Arc<dyn CartMotion>>,
    /// The guess's multipliers on the first grid, when it is a solve of the same objective
    /// on it (`docs/theory.md` (T12.41)).
    pub(crate) warm: Option<Multipliers>,
}

impl OptimalControl {
    /// The rest-to-rest move `mv` on `plant`, least `∫u² dt`, no limits.
    pub fn new(plant: Arc<dyn Plant>, mv: Move) -> Self {
        Self {
            plant,
            tf: mv.tf(),
            boundary: Boundary::rest_to_rest(&mv),
            limits: Limits::none(),
            objective: OcpObjective::AccelerationEnergy,
            end_acceleration: EndAcceleration::Fixed,
            settings: OcpSettings::default(),
            guess: None,
            warm: None,
        }
    }

    /// From `boundary.start` to `boundary.end` instead of rest to rest.
    pub fn boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }

    /// Every limit as a constraint; `f_max` (N) bounds the force at every knot and needs a
    /// plant with a cart mass.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// What to minimise; for [`OcpObjective::MinimumTime`] the move's `tf` is the first guess.
    pub fn objective(mut self, objective: OcpObjective) -> Self {
        self.objective = objective;
        self
    }

    /// Whether the end acceleration is the boundary's or free.
    pub fn end_acceleration(mut self, end: EndAcceleration) -> Self {
        self.end_acceleration = end;
        self
    }

    /// The same problem over `tf` seconds instead (a guess of another duration is stretched
    /// to it).
    pub(crate) fn duration(mut self, tf: f64) -> Self {
        self.tf = tf;
        self
    }

    /// The solve's settings.
    pub fn settings(mut self, settings: OcpSettings) -> Self {
        self.settings = settings;
        self
    }

    /// The wall-time budget.
    pub fn deadline(mut self, deadline: Deadline) -> Self {
        self.settings.deadline = deadline;
        self
    }

    /// A first guess (the linear design of the same move, say): its cart acceleration and its
    /// angles at the knots start the iteration. Its duration is taken as the first `tf` of a
    /// least-time solve; a fixed duration stretches it along the same path in `τ = t/tf`
    /// (`docs/theory.md` (T12.40)).
    pub fn guess(mut self, guess: Arc<dyn CartMotion>) -> Self {
        self.guess = Some(guess);
        self
    }

    pub(crate) fn check(&self) -> Result<(), OcpError> {
        let bad = |s: &str| Err(OcpError::InvalidInput(s.into()));
        let n = self.plant.coordinates();
        self.boundary
            .validate(n)
            .map_err(|e| OcpError::InvalidInput(e.to_string()))?;
        self.limits
            .validate()
            .map_err(|e| OcpError::InvalidInput(e.to_string()))?;
        let cart_mass = self.plant.cart_force_model().is_some();
        if self.limits.f_max.is_some() && !cart_mass {
            return bad("--f-max needs a cart with a mass (--cart-mass)");
        }
        if self.objective == OcpObjective::ForceEnergy && !cart_mass {
            return bad("the force energy ∫F² dt needs a cart with a mass (--cart-mass)");
        }
        let s = &self.settings;
        if !(self.tf.is_finite() && self.tf > 0.0) {
            return bad("tf must be positive and finite");
        }
        if s.intervals < 2 || s.max_intervals < s.intervals || s.max_intervals > 100_000 {
            return bad("the grid needs 2 ≤ intervals ≤ max_intervals ≤ 100000");
        }
        if !(s.refine_tol > 0.0 && s.tol_defect > 0.0 && s.integration_tol > 0.0) {
            return bad("the tolerances must be positive");
        }
        if self.objective == OcpObjective::MinimumTime
            && self.limits.a_max.is_none()
            && self.limits.v_max.is_none()
            && self.limits.j_max.is_none()
        {
            return bad("the least time needs a limit on the cart (--a-max, --v-max or --j-max)");
        }
        if let Some(a) = self.limits.a_max {
            if self.boundary.start.a.abs() > a || self.boundary.end.a.abs() > a {
                return Err(OcpError::Infeasible(
                    "the boundary's cart acceleration exceeds a_max".into(),
                ));
            }
        }
        Ok(())
    }

    fn cart_spec(&self) -> CartSpec {
        let (b, l) = (&self.boundary, &self.limits);
        CartSpec {
            x_start: b.start.x,
            v_start: b.start.v,
            a_start: match self.end_acceleration {
                EndAcceleration::Fixed => Some(b.start.a),
                EndAcceleration::Free => None,
            },
            x_end: b.end.x,
            v_end: b.end.v,
            a_end: match self.end_acceleration {
                EndAcceleration::Fixed => Some(b.end.a),
                EndAcceleration::Free => None,
            },
            v_max: l.v_max,
            a_max: l.a_max,
            j_max: l.j_max,
            x_min: l.x_min,
            x_max: l.x_max,
            theta_max: l.theta_max_deg.map(f64::to_radians),
            f_max: l.f_max,
        }
    }

    fn state(&self, end: bool) -> Vec<f64> {
        let n = self.plant.coordinates();
        let e = if end {
            &self.boundary.end
        } else {
            &self.boundary.start
        };
        (0..n)
            .map(|i| e.theta(i))
            .chain((0..n).map(|i| e.omega(i)))
            .collect()
    }

    /// The first iterate on `grid`: the guess's input and angles, or a zero input and the
    /// boundary states joined linearly.
    fn first_iterate(&self, grid: Grid) -> Iterate {
        let n = self.plant.coordinates();
        let m = 2 * n;
        let (start, end) = (self.state(false), self.state(true));
        let mm = grid.intervals;
        let guess_tf = self.guess.as_ref().map_or(self.tf, |g| g.duration());
        // a fixed duration keeps its own: a guess of another is stretched to it along the
        // same path in τ (accelerations by stretch², jerks by stretch³, rates by stretch)
        let (tf, stretch) = match self.objective {
            OcpObjective::MinimumTime => (guess_tf, 1.0),
            _ => (self.tf, guess_tf / self.tf),
        };
        let mut c = vec![0.0; grid.coefficients()];
        let mut s = vec![0.0; (mm + 1) * m];
        let mut r = vec![[0.0; 3]; n];
        for k in 0..=mm {
            let tau = grid.knot(k);
            match &self.guess {
                Some(g) => {
                    let cart = g.cart(tau * guess_tf);
                    c[2 * k] = cart.acceleration * stretch * stretch;
                    c[2 * k + 1] = grid.h() * tf * cart.jerk * stretch.powi(3);
                    g.reference(tau * guess_tf, &mut r);
                    for i in 0..n {
                        s[k * m + i] = r[i][0];
                        s[k * m + n + i] = r[i][1] * stretch;
                    }
                }
                None => {
                    for i in 0..m {
                        s[k * m + i] = (1.0 - tau) * start[i] + tau * end[i];
                    }
                }
            }
        }
        s[..m].copy_from_slice(&start);
        s[mm * m..].copy_from_slice(&end);
        if self.end_acceleration == EndAcceleration::Fixed {
            c[0] = self.boundary.start.a;
            c[2 * mm] = self.boundary.end.a;
        }
        Iterate { c, s, t: tf }
    }

    /// The SQP on `grid`; `intermediate`: a grid the refinement will compare with a finer
    /// one, solved until its objective settles (1000 times below `refine_tol`).
    fn sqp<'a>(&self, plant: &'a dyn Plant, grid: Grid, intermediate: bool) -> Sqp<'a> {
        let s = &self.settings;
        let shooter = Shooter {
            model: Model {
                plant,
                n: plant.coordinates(),
            },
            grid,
            tight: s.integration_tol,
            loose: (s.integration_tol * 1e4).min(1e-8),
        };
        let free_time = self.objective == OcpObjective::MinimumTime;
        Sqp::new(
            shooter,
            self.cart_spec(),
            SqpSettings {
                max_iterations: s.max_iterations,
                tol_defect: s.tol_defect,
                tol_step: 1e-7,
                deadline: s.deadline,
                free_time,
                t_min: 1e-3 * self.tf,
                force_energy: (self.objective == OcpObjective::ForceEnergy).then(|| {
                    let mass = plant.cart_force_model().map_or(1.0, |f| f.mass);
                    FORCE_REGULARISATION * mass * mass
                }),
                curvature: true,
                loose: intermediate.then_some(1e-3 * s.refine_tol),
            },
        )
    }

    /// Solves the problem: the first grid from the guess, then the grid doubled (warm started
    /// from the coarser solution, which the finer grid holds exactly, and its multipliers) until
    /// the objective changes by less than `refine_tol` relative. A grid that may not be the
    /// last stops once its objective has settled far below `refine_tol`; the one that ends
    /// the refinement is solved on to the full tolerances.
    pub fn solve(&self) -> Result<OptimalMotion, OcpError> {
        self.check()?;
        let plant = &*self.plant;
        let m = 2 * plant.coordinates();
        let s = &self.settings;
        let refines = |grid: Grid| 2 * grid.intervals <= s.max_intervals;
        let mut grid = Grid {
            intervals: s.intervals,
        };
        let mut history = Vec::new();
        let mut total = 0;
        let mut sqp = self.sqp(plant, grid, refines(grid));
        let warm = (self.warm.clone()).filter(|mu| mu.defects.len() == grid.intervals * m);
        let mut solved: Solved = sqp.solve(self.first_iterate(grid), warm)?;
        let mut value = solved.objective;
        total += solved.iterations;
        history.push(Refinement {
            intervals: grid.intervals,
            objective: value,
            iterations: solved.iterations,
        });
        let mut status = OcpStatus::GridLimit;
        while refines(grid) {
            let fine = Grid {
                intervals: 2 * grid.intervals,
            };
            let coarse = &solved.iterate;
            let c = grid.refine(&coarse.c);
            let fine_sqp = self.sqp(plant, fine, refines(fine));
            let mut states = vec![0.0; (fine.intervals + 1) * m];
            for j in 0..grid.intervals {
                let at = &coarse.s[j * m..(j + 1) * m];
                states[2 * j * m..(2 * j + 1) * m].copy_from_slice(at);
                let mid = fine_sqp
                    .shooter
                    .end(&c, coarse.t, 2 * j, at, None)
                    .unwrap_or_else(|| at.to_vec());
                states[(2 * j + 1) * m..(2 * j + 2) * m].copy_from_slice(&mid);
            }
            states[2 * grid.intervals * m..].copy_from_slice(&coarse.s[grid.intervals * m..]);
            let multipliers = solved.multipliers.as_ref().map(|mu| mu.refined(m));
            let start = Iterate {
                c,
                s: states,
                t: coarse.t,
            };
            let next = fine_sqp.solve(start, multipliers)?;
            let change =
                (next.objective - value).abs() / next.objective.abs().max(f64::MIN_POSITIVE);
            total += next.iterations;
            history.push(Refinement {
                intervals: fine.intervals,
                objective: next.objective,
                iterations: next.iterations,
            });
            solved = next;
            grid = fine;
            sqp = fine_sqp;
            value = solved.objective;
            if change < s.refine_tol {
                status = OcpStatus::Converged;
                break;
            }
        }
        if sqp.settings.loose.is_some() {
            // the last grid was solved as an intermediate one: on to the full tolerances
            sqp.settings.loose = None;
            let multipliers = solved.multipliers.take();
            let before = solved.iterations;
            solved = sqp.solve(solved.iterate, multipliers)?;
            solved.iterations += before;
            total += solved.iterations - before;
            value = solved.objective;
            let last = history.last_mut().expect("the first grid is recorded");
            last.iterations = solved.iterations;
            last.objective = value;
        }
        Ok(self.motion(&sqp, solved, value, total, history, status))
    }

    fn motion(
        &self,
        sqp: &Sqp<'_>,
        solved: Solved,
        value: f64,
        iterations: usize,
        refinements: Vec<Refinement>,
        status: OcpStatus,
    ) -> OptimalMotion {
        let plant = &*self.plant;
        let n = plant.coordinates();
        let m = 2 * n;
        let grid = sqp.shooter.grid;
        let w = &solved.iterate;
        let mut angles = Vec::new();
        for j in 0..grid.intervals {
            // the iterate integrated once more, recording every step for the designed angles
            let _ = sqp
                .shooter
                .end(&w.c, w.t, j, &w.s[j * m..(j + 1) * m], Some(&mut angles));
        }
        let (first, second) = (&sqp.first, &sqp.second);
        let b = &self.boundary;
        let dot = |r: &[f64]| r.iter().zip(&w.c).map(|(a, c)| a * c).sum::<f64>();
        let knots = (0..=grid.intervals)
            .map(|k| {
                let tau = grid.knot(k);
                (
                    b.start.x + b.start.v * w.t * tau + w.t * w.t * dot(&second[k]),
                    b.start.v + w.t * dot(&first[k]),
                )
            })
            .collect();
        let mut max_theta = vec![0.0_f64; n];
        for (_, pieces) in &angles {
            for (i, q) in pieces.iter().enumerate() {
                max_theta[i] = max_theta[i].max(q.max_abs().1.to_degrees());
            }
        }
        let label = match self.objective {
            OcpObjective::AccelerationEnergy => "optimal",
            OcpObjective::MinimumTime => "optimal (least time)",
            OcpObjective::ForceEnergy => "optimal (least force energy)",
        };
        let mut motion = OptimalMotion {
            plant: self.plant.clone(),
            grid,
            c: w.c.clone(),
            tf: w.t,
            x_start: b.start.x,
            v_start: b.start.v,
            knots,
            angles,
            report: OcpReport {
                status,
                objective_name: self.objective.name(),
                objective: value,
                acceleration_energy: w.t * grid.energy(&w.c),
                tf: w.t,
                intervals: grid.intervals,
                iterations,
                refinements,
                max_defect: solved.max_defect,
                max_limit_violation: 0.0,
                free_end_acceleration: self.end_acceleration == EndAcceleration::Free,
                max_theta_deg: max_theta.clone(),
                starts: Vec::new(),
            },
            label: label.into(),
            multipliers: solved.multipliers.clone(),
        };
        motion.report.max_limit_violation =
            crate::check::violation(&motion, &self.limits, &max_theta);
        motion
    }
}
