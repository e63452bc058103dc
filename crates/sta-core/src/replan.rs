//! Re-planning at control rate (`docs/theory.md` §12.2, (T12.14)–(T12.19)): a linear design's
//! conditions factored once, so that a new plan from a measured state over the remaining time,
//! or to a new target, is one back-substitution.
//!
//! The ansatz lives on the remaining interval `[t, tf]` normalised to τ ∈ [0, 1]. Every
//! condition of a move between two states is a functional in τ (a point value of `y_τ^(j)` or
//! a weighted integral of `y_τ`), so its row does not depend on the remaining time `T = tf − t`
//! at all; `T` enters only the targets, as the diagonal scaling `y_τ^(j) = T^j y^(j)` (T12.15)
//! and through the integral targets (T12.16)–(T12.17). The matrix is factored once, when the
//! re-planner is built; a re-plan forms the right-hand side from the state in O(n) and solves
//! in O(n²), without allocating.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Dyn, FullPivLU};

use crate::ansatz::Ansatz;
use crate::boundary::{end_values, integral_targets, Boundary, EndState};
use crate::builder::LinearSystem;
use crate::condition::{Condition, Functional};
use crate::design::{check_representable, LinearDesign};
use crate::error::CoreError;
use crate::movement::Move;
use crate::plant::Plant;
use crate::protocol::{Protocol, SolveReport};

/// The shortest remaining time a plan is made over, s: below it the point rows' scaling
/// `T^j` (T12.15) underflows the targets of the highest derivatives.
pub const MIN_REMAINING: f64 = 1e-6;

/// Where one condition's target comes from (T12.15)–(T12.17).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// `y_τ^(j)(0) = T^j y^(j)(t)`: the measured state's derivative `j`.
    Start(usize),
    /// `y_τ^(j)(1) = T^j y^(j)(tf)`: the target state's derivative `j`.
    End(usize),
    /// `∫₀¹ y_τ dτ` (T12.16).
    Velocity,
    /// `∫₀¹ (1 − τ) y_τ dτ` (T12.17).
    Position,
    /// A constant of the ansatz's own conditions.
    Fixed(f64),
}

/// A linear design's conditions, factored once for re-planning from any state over any
/// remaining time (`docs/theory.md` §12.2).
///
/// ```
/// use sta_core::{bases::Polynomial, Boundary, CartMotion, EndState, LinearDesign, Move, Pendulum};
/// use sta_core::Replanner;
/// let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Polynomial::paper());
/// let replanner = Replanner::new(&design)?;
/// let mut plan = replanner.plan();
/// // from a load swinging at 1° with the cart at 0.5 m, moving at 0.4 m/s, 2 s into the move
/// let state = EndState { x: 0.5, v: 0.4, a: 0.0, theta: vec![1f64.to_radians()], omega: vec![] };
/// replanner.replan(2.0, &state, &mut plan)?;
/// // the plan starts at that state's acceleration and ends at rest at d
/// assert!(plan.acceleration(&replanner, 2.0).abs() < 1e-12);
/// let protocol = plan.protocol(&replanner)?;
/// assert!((protocol.cart(4.0).position - 2.0).abs() < 1e-9);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Clone)]
pub struct Replanner {
    plant: Arc<dyn Plant>,
    ansatz: Arc<dyn Ansatz>,
    tf: f64,
    /// `a_j` of the flat operator (T7.4), SI.
    accel: Vec<f64>,
    /// `c_ij` of the coordinates (T7.5), one row per coordinate.
    coordinates: Vec<Vec<f64>>,
    /// The map (T12.2) from `(a, θ_1, ω_1, …)` to `y^(j)`, row-major `(deg P + 1)²`.
    flat_map: Vec<f64>,
    /// `y^(j)` at the target state.
    end: Vec<f64>,
    /// The target state's cart `[x, v]`, m and m/s.
    end_cart: [f64; 2],
    /// The target state's cart acceleration, m/s².
    end_a: f64,
    conditions: Vec<Condition>,
    targets: Vec<Target>,
    /// Row norms of the assembled matrix: the rows are solved scaled to unit norm.
    row_norms: Vec<f64>,
    /// Column equilibration of the row-scaled matrix.
    col_scale: Vec<f64>,
    /// The row-scaled, column-equilibrated matrix, for iterative refinement.
    equilibrated: DMatrix<f64>,
    lu: FullPivLU<f64, Dyn, Dyn>,
    condition_number: f64,
}

impl std::fmt::Debug for Replanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replanner")
            .field("plant", &self.plant.describe())
            .field("ansatz", &self.ansatz.name())
            .field("tf", &self.tf)
            .field("condition_number", &self.condition_number)
            .finish()
    }
}

/// A re-plan's coefficients and the buffers it is computed in ([`Replanner::plan`]): made once,
/// reused by every [`Replanner::replan`].
#[derive(Debug, Clone)]
pub struct Plan {
    coefficients: DVector<f64>,
    rhs: DVector<f64>,
    residual: DVector<f64>,
    start: Vec<f64>,
    basis: Vec<f64>,
    first: Vec<f64>,
    second: Vec<f64>,
    /// Start time `t`, s.
    t0: f64,
    /// Remaining time `T = tf − t`, s.
    remaining: f64,
    /// The start state's cart `[x, v, a]`.
    start_cart: [f64; 3],
    /// The velocity and position targets (T12.16)–(T12.17), unscaled.
    integral_targets: [f64; 2],
    /// The cart's target position, m.
    end_x: f64,
}

impl Replanner {
    /// Factors the conditions of `design`'s plant and ansatz between two states (the move's
    /// (T12.3)–(T12.5) and the ansatz's own), with the design's end state as the target (rest
    /// at d, or its boundary's end). An ansatz's own point condition on a derivative that the
    /// move already sets (`poly:11` pins `z'''` and `z''''` at the ends, which a double
    /// pendulum's move asks of z already) is left out: with a boundary the move's value is the
    /// one. The design's own extra conditions (robustness) depend on the duration and are
    /// refused, as is an ansatz the conditions do not fix uniquely.
    pub fn new(design: &LinearDesign) -> Result<Self, CoreError> {
        if !design.extra_conditions().is_empty() {
            return Err(CoreError::InvalidInput {
                name: "replan",
                value: design.extra_conditions().len() as f64,
                reason: "re-planning takes the move's conditions only (extra conditions such as \
                         robustness depend on the remaining time)",
            });
        }
        let plant = design.plant().clone();
        let mv = *design.movement();
        check_representable(&*plant, &mv)?;
        let boundary = design
            .boundary()
            .cloned()
            .unwrap_or_else(|| Boundary::rest_to_rest(&mv));
        let flat = plant.flat();
        let size = flat.degree() + 1;
        // the columns of the map (T12.2), one unit state each
        let mut flat_map = vec![0.0; size * size];
        for col in 0..size {
            let mut unit = EndState {
                theta: vec![0.0; plant.coordinates()],
                omega: vec![0.0; plant.coordinates()],
                ..EndState::default()
            };
            match col {
                0 => unit.a = 1.0,
                k if k % 2 == 1 => unit.theta[(k - 1) / 2] = 1.0,
                k => unit.omega[(k - 2) / 2] = 1.0,
            }
            let y = end_values(&*plant, &unit)?;
            for (row, v) in y.iter().enumerate() {
                flat_map[row * size + col] = *v;
            }
        }
        let end = end_values(&*plant, &boundary.end)?;
        let mut conditions = Boundary::rest_to_rest(&mv).conditions(&*plant, mv.tf())?;
        let mut targets: Vec<Target> = (0..size)
            .map(Target::Start)
            .chain((0..size).map(Target::End))
            .collect();
        targets.extend([Target::Velocity, Target::Position]);
        debug_assert_eq!(targets.len(), conditions.len());
        let sets = |c: &Condition, conditions: &[Condition]| {
            let Functional::Point { tau, order } = c.functional else {
                return false;
            };
            conditions.iter().any(|e| {
                matches!(e.functional, Functional::Point { tau: t, order: o } if t == tau && o == order)
            })
        };
        for extra in design.ansatz().extra_conditions() {
            if !sets(&extra, &conditions) {
                targets.push(Target::Fixed(extra.target));
                conditions.push(extra);
            }
        }
        let ansatz = design.ansatz().clone();
        let n = ansatz.len();
        let m = conditions.len();
        if m != n {
            return Err(CoreError::InvalidInput {
                name: "replan",
                value: n as f64,
                reason: if m > n {
                    "the ansatz has fewer coefficients than the move has conditions"
                } else {
                    "the ansatz leaves coefficients free (re-planning needs one the move's \
                     conditions fix uniquely, such as poly7 for one link or bernstein:11 for two)"
                },
            });
        }
        let system = LinearSystem::assemble(&*ansatz, &conditions);
        let a = system.matrix();
        let row_norms: Vec<f64> = (0..m).map(|i| a.row(i).norm()).collect();
        let mut equilibrated = a.clone();
        for (i, &norm) in row_norms.iter().enumerate() {
            if !(norm.is_finite() && norm > 0.0) {
                return Err(CoreError::Numerical(format!(
                    "re-planning: condition '{}' has a vanishing or non-finite row",
                    conditions[i].name
                )));
            }
            equilibrated.row_mut(i).scale_mut(1.0 / norm);
        }
        let col_scale: Vec<f64> = (0..n)
            .map(|k| {
                let v = equilibrated.column(k).amax();
                if v > 0.0 {
                    1.0 / v
                } else {
                    1.0
                }
            })
            .collect();
        for (k, s) in col_scale.iter().enumerate() {
            equilibrated.column_mut(k).scale_mut(*s);
        }
        let lu = equilibrated.clone().full_piv_lu();
        let singular = || {
            CoreError::Numerical(
                "re-planning: the move's conditions are singular in this ansatz".into(),
            )
        };
        if !lu.is_invertible() {
            return Err(singular());
        }
        let sv = crate::builder::bounded_svd(equilibrated.clone(), "re-planning")?.singular_values;
        let condition_number = sv.max() / sv.min();
        if !(condition_number.is_finite() && condition_number < 1e14) {
            return Err(singular());
        }
        Ok(Self {
            plant,
            ansatz,
            tf: mv.tf(),
            accel: flat.accel.clone(),
            coordinates: flat.coordinates.clone(),
            flat_map,
            end,
            end_cart: [boundary.end.x, boundary.end.v],
            end_a: boundary.end.a,
            conditions,
            targets,
            row_norms,
            col_scale,
            equilibrated,
            lu,
            condition_number,
        })
    }

    /// The same conditions with the cart's target at `x` (m) instead: a new target mid-move
    /// (the end state's velocity, acceleration and angles are kept). No refactoring: the target
    /// enters the right-hand side only.
    pub fn with_target(mut self, x: f64) -> Result<Self, CoreError> {
        self.end_cart[0] = crate::error::finite("target", x)?;
        Ok(self)
    }

    /// The cart's target position, m.
    pub fn target(&self) -> f64 {
        self.end_cart[0]
    }

    /// The end of the move, s.
    pub fn tf(&self) -> f64 {
        self.tf
    }

    /// The plant planned for.
    pub fn plant(&self) -> &Arc<dyn Plant> {
        &self.plant
    }

    /// The ansatz on the remaining interval.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// `σ_max/σ_min` of the factored, equilibrated matrix (the same for every re-plan).
    pub fn condition_number(&self) -> f64 {
        self.condition_number
    }

    /// Buffers for [`Replanner::replan`], sized for this ansatz.
    pub fn plan(&self) -> Plan {
        let n = self.ansatz.len();
        Plan {
            coefficients: DVector::zeros(n),
            rhs: DVector::zeros(n),
            residual: DVector::zeros(n),
            start: vec![0.0; self.end.len()],
            basis: vec![0.0; n],
            first: vec![0.0; n],
            second: vec![0.0; n],
            t0: 0.0,
            remaining: self.tf,
            start_cart: [0.0; 3],
            integral_targets: [0.0; 2],
            end_x: self.end_cart[0],
        }
    }

    /// Plans from `state` (the cart's x, v, a and each link's angle and rate, SI) at time `t`
    /// (s) over the remaining time `[t, tf]` to the target, into `plan` (T12.18): the targets
    /// (T12.15)–(T12.17) from the state, then the factored solve with two steps of iterative
    /// refinement (T12.19). Allocates nothing. An error when `t` leaves less than
    /// [`MIN_REMAINING`] or a value is not finite.
    pub fn replan(&self, t: f64, state: &EndState, plan: &mut Plan) -> Result<(), CoreError> {
        let remaining = self.tf - t;
        if !(remaining >= MIN_REMAINING && t.is_finite()) {
            return Err(CoreError::InvalidInput {
                name: "t",
                value: t,
                reason: "leaves no time to re-plan over before tf",
            });
        }
        let size = self.end.len();
        let links = (size - 1) / 2;
        for (out, m) in plan.start.iter_mut().zip(self.flat_map.chunks_exact(size)) {
            let mut y = m[0] * state.a;
            for i in 0..links {
                y += m[1 + 2 * i] * state.theta(i) + m[2 + 2 * i] * state.omega(i);
            }
            *out = y;
        }
        let integrals = integral_targets(
            &self.accel,
            &plan.start,
            &self.end,
            [state.x, state.v],
            self.end_cart,
            remaining,
        );
        for (i, target) in self.targets.iter().enumerate() {
            let b = match *target {
                Target::Start(j) => plan.start[j] * remaining.powi(j as i32),
                Target::End(j) => self.end[j] * remaining.powi(j as i32),
                Target::Velocity => integrals[0],
                Target::Position => integrals[1],
                Target::Fixed(v) => v,
            };
            plan.rhs[i] = b / self.row_norms[i];
        }
        if !plan.rhs.iter().all(|v| v.is_finite()) {
            return Err(CoreError::InvalidInput {
                name: "state",
                value: f64::NAN,
                reason: "has a value that is not finite",
            });
        }
        let y = &mut plan.coefficients;
        y.copy_from(&plan.rhs);
        self.lu.solve_mut(y);
        for _ in 0..2 {
            plan.residual.copy_from(&plan.rhs);
            plan.residual.gemv(-1.0, &self.equilibrated, y, 1.0);
            self.lu.solve_mut(&mut plan.residual);
            *y += &plan.residual;
        }
        for (c, s) in y.iter_mut().zip(&self.col_scale) {
            *c *= s;
        }
        plan.t0 = t;
        plan.remaining = remaining;
        plan.start_cart = [state.x, state.v, state.a];
        plan.integral_targets = integrals;
        plan.end_x = self.end_cart[0];
        Ok(())
    }
}

impl Plan {
    /// The plan's coefficients in the ansatz on `[t, tf]` normalised to τ ∈ [0, 1].
    pub fn coefficients(&self) -> &[f64] {
        self.coefficients.as_slice()
    }

    /// The start of the plan, s.
    pub fn start_time(&self) -> f64 {
        self.t0
    }

    /// The time it plans over, `tf − t`, s.
    pub fn remaining(&self) -> f64 {
        self.remaining
    }

    /// The planned cart acceleration x0'' (m/s²) at time `s` (s, clamped to the plan's
    /// interval), `Σ_j a_j T^{−j} y_τ^(j)` (T7.4), (T12.15). Allocates nothing.
    pub fn acceleration(&mut self, replanner: &Replanner, s: f64) -> f64 {
        let tau = ((s - self.t0) / self.remaining).clamp(0.0, 1.0);
        let mut total = 0.0;
        for (j, &aj) in replanner.accel.iter().enumerate() {
            if aj == 0.0 {
                continue;
            }
            replanner.ansatz.basis(tau, j, &mut self.basis);
            let y: f64 = self
                .basis
                .iter()
                .zip(self.coefficients.iter())
                .map(|(p, c)| p * c)
                .sum();
            total += aj * y / self.remaining.powi(j as i32);
        }
        total
    }

    /// `Σ c_k φ_k^(order)(τ)`, through the plan's basis buffer.
    fn output(&mut self, replanner: &Replanner, tau: f64, order: usize) -> f64 {
        replanner.ansatz.basis(tau, order, &mut self.basis);
        self.basis
            .iter()
            .zip(self.coefficients.iter())
            .map(|(p, c)| p * c)
            .sum()
    }

    /// The planned state at time `s` (s, clamped to the plan's interval) into `x`, in the
    /// tracking layout `(x0, x0', q_1 … q_n, q_1' … q_n')` (SI), by (T12.6) from the plan's
    /// start; returns the planned x0'' (m/s²). Allocates only through the ansatz's
    /// antiderivatives (Gauss–Legendre by default).
    pub fn state(&mut self, replanner: &Replanner, s: f64, x: &mut [f64]) -> f64 {
        let big_t = self.remaining;
        let tau = ((s - self.t0) / big_t).clamp(0.0, 1.0);
        let a = &replanner.accel;
        replanner
            .ansatz
            .antiderivatives(tau, &mut self.first, &mut self.second);
        let dot = |v: &[f64], c: &DVector<f64>| -> f64 {
            v.iter().zip(c.iter()).map(|(p, q)| p * q).sum()
        };
        let (i1, i2) = (
            dot(&self.first, &self.coefficients),
            dot(&self.second, &self.coefficients),
        );
        let [x0, v0, _] = self.start_cart;
        let mut v = v0 + a[0] * big_t * i1;
        let mut pos = x0 + v0 * big_t * tau + a[0] * big_t * big_t * i2;
        if a.len() > 1 && a[1] != 0.0 {
            let y0 = self.output(replanner, 0.0, 0);
            let y = self.output(replanner, tau, 0);
            v += a[1] * (y - y0);
            pos += a[1] * big_t * (i1 - tau * y0);
        }
        for (j, &aj) in a.iter().enumerate().skip(2) {
            if aj == 0.0 {
                continue;
            }
            let scale = big_t.powi(2 - j as i32);
            let (lo, lo0) = (
                self.output(replanner, tau, j - 2),
                self.output(replanner, 0.0, j - 2),
            );
            let (hi, hi0) = (
                self.output(replanner, tau, j - 1),
                self.output(replanner, 0.0, j - 1),
            );
            v += aj * scale * (hi - hi0) / big_t;
            pos += aj * scale * (lo - lo0 - tau * hi0);
        }
        let links = replanner.coordinates.len();
        if x.len() >= 2 + 2 * links {
            x[0] = pos;
            x[1] = v;
            for (i, row) in replanner.coordinates.iter().enumerate() {
                let (mut q, mut qd) = (0.0, 0.0);
                for (j, &c) in row.iter().enumerate() {
                    if c != 0.0 {
                        q += c * self.output(replanner, tau, j) / big_t.powi(j as i32);
                        qd += c * self.output(replanner, tau, j + 1) / big_t.powi(j as i32 + 1);
                    }
                }
                x[2 + i] = q;
                x[2 + links + i] = qd;
            }
        }
        self.acceleration(replanner, s)
    }

    /// The plan as a [`Protocol`] over its remaining time (its t = 0 is the plan's start),
    /// from the plan's start state to the target, with the residual of every condition.
    /// Allocates: for reports and plots, not for the control loop.
    pub fn protocol(&self, replanner: &Replanner) -> Result<Protocol, CoreError> {
        let mv = Move::new(self.end_x - self.start_cart[0], self.remaining)?;
        let mut conditions = replanner.conditions.clone();
        for (c, target) in conditions.iter_mut().zip(&replanner.targets) {
            c.target = match *target {
                Target::Start(j) => self.start[j] * self.remaining.powi(j as i32),
                Target::End(j) => replanner.end[j] * self.remaining.powi(j as i32),
                Target::Velocity => self.integral_targets[0],
                Target::Position => self.integral_targets[1],
                Target::Fixed(v) => v,
            };
        }
        let system = LinearSystem::assemble(&*replanner.ansatz, &conditions);
        let reduction = system.reduce()?;
        let report = SolveReport::new(&system, &reduction, &self.coefficients, None);
        let boundary = Boundary {
            start: EndState {
                x: self.start_cart[0],
                v: self.start_cart[1],
                a: self.start_cart[2],
                ..EndState::default()
            },
            end: EndState {
                x: self.end_x,
                v: replanner.end_cart[1],
                a: replanner.end_a,
                ..EndState::default()
            },
        };
        let protocol = Protocol::from_coefficients(
            replanner.plant.clone(),
            mv,
            replanner.ansatz.clone(),
            self.coefficients.iter().copied().collect(),
            report,
        );
        Ok(protocol.between(&boundary, self.integral_targets))
    }
}
