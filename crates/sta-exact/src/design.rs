//! The exact-model design problem: θ in an ansatz, the linear end conditions through the
//! generic builder, the nonlinear conditions (T5.2) — and, robust, (T5.4) — by Newton with
//! continuation (T5.3), spare freedom spent on the least acceleration energy, and the limits
//! checked on the result (`docs/theory.md` §5).

use std::sync::Arc;

use nalgebra::DVector;
use sta_core::quadrature::MAX_NODES;
use sta_core::{Ansatz, CartFigures, ConditionResidual, Deadline, Move, Pendulum, Plant};

use crate::conditions::{
    default_ansatz, default_reduced, default_tables, reduce_conditions, NodeTables, Problem, DOMAIN,
};
use crate::error::{ExactError, Failure};
use crate::extremum::max_abs_theta;
use crate::newton::{continuation, least_energy, newton, Solved, Tolerances};
use crate::protocol::{ExactProtocol, ExactReport};

/// Gauss–Legendre nodes of the conditions unless set otherwise. 48 would integrate the paper's
/// moves to a few 1e-13 m (coefficients within 5e-14 of 96 nodes'), but the cart then ends
/// several times further from rest than on 96 (θ(tf) 6e-14 rad against 1e-14 on the paper's
/// move), and 32 lead the continuation of a folding hanging move (l = 10 m, d = 5 m,
/// tf = 3 s) along the coarse rule's own branch; the check on the cart's panels refines the
/// rule where 96 do not suffice.
pub const DEFAULT_NODES: usize = 96;

/// Nodes of the robust design unless set otherwise: each evaluation there solves a dense
/// system on the nodes (T5.4), and 64 resolve e^{ω tf τ} to round-off for ω tf up to ~25.
pub const DEFAULT_ROBUST_NODES: usize = 64;

/// Largest residual on the check (the cart's panels, or the finer rule of a robust design),
/// relative to its tolerance, for the quadrature to count as converged.
const AGREE: f64 = 1e4;

/// Largest residual, relative to its tolerance, accepted as round-off when refining the
/// quadrature no longer reduces it (1e-6 m on a 1 m move).
const ROUNDOFF: f64 = 1e8;

/// Points of the grid on which |θ| and the cart limits are checked.
const CHECK_POINTS: usize = 1001;

/// An exact-model design: rest-to-rest on the nonlinear pendulum (T5.1)–(T5.3), optionally
/// robust to the length (T5.4).
///
/// ```
/// use sta_core::{CartMotion, Move, Pendulum};
/// use sta_exact::ExactDesign;
/// let p = ExactDesign::new(Pendulum::new(10.0)?, Move::new(10.0, 6.0)?).solve()?;
/// assert!((p.cart(6.0).position - 10.0).abs() < 1e-9);
/// assert!(p.report().newton_iterations > 0);
/// # Ok::<(), sta_exact::ExactError>(())
/// ```
#[derive(Clone)]
pub struct ExactDesign {
    pendulum: Pendulum,
    mv: Move,
    ansatz: Option<Arc<dyn Ansatz>>,
    robust: bool,
    theta_max: Option<f64>,
    a_max: Option<f64>,
    x_min: Option<f64>,
    x_max: Option<f64>,
    nodes: Option<usize>,
    deadline: Deadline,
}

impl std::fmt::Debug for ExactDesign {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactDesign")
            .field("pendulum", &self.pendulum)
            .field("move", &self.mv)
            .field("ansatz", &self.ansatz().name())
            .field("robust", &self.robust)
            .field("theta_max", &self.theta_max)
            .finish()
    }
}

impl ExactDesign {
    /// The exact design of `mv` on `pendulum` in the default ansatz: the paper's degree-7
    /// polynomial (θ = τ³(1−τ)³(a + bτ)), or degree 9 when robust.
    pub fn new(pendulum: Pendulum, mv: Move) -> Self {
        Self {
            pendulum,
            mv,
            ansatz: None,
            robust: false,
            theta_max: None,
            a_max: None,
            x_min: None,
            x_max: None,
            nodes: None,
            deadline: Deadline::none(),
        }
    }

    /// The exact design of `mv` on `plant` when the plant's angle equation is a point
    /// pendulum's ([`Plant::point_pendulum`]: a pendulum, or a single undamped rigid link, the
    /// point pendulum of length `(J + m c²)/(m c)`, `docs/theory.md` (T10.9)): the design then
    /// ends at rest on `plant` itself. Any other plant (a chain, a damped link) is refused with
    /// [`ExactError::InvalidName`]: its exact design is by shooting
    /// ([`crate::shooting::ShootingDesign`]).
    pub fn for_plant(plant: &(impl Plant + ?Sized), mv: Move) -> Result<Self, ExactError> {
        plant
            .point_pendulum()
            .map(|p| Self::new(p, mv))
            .ok_or_else(|| ExactError::InvalidName {
                name: "exact".into(),
                reason: format!(
                    "the {} ({}) is not a single undamped link, so no pendulum equation can be \
                     inverted for it: its exact design is by shooting",
                    plant.name(),
                    plant.describe()
                ),
            })
    }

    /// The design named `exact` or `exact:BASIS` (e.g. `exact:poly:9`, see [`crate::parse_name`]).
    pub fn from_name(name: &str, pendulum: Pendulum, mv: Move) -> Result<Self, ExactError> {
        let ansatz = crate::name::parse_name(name)?;
        let d = Self::new(pendulum, mv);
        Ok(match ansatz {
            Some(a) => d.with_shared_ansatz(a),
            None => d,
        })
    }

    /// θ's ansatz (its values are radians).
    pub fn with_ansatz(self, ansatz: impl Ansatz + 'static) -> Self {
        self.with_shared_ansatz(Arc::new(ansatz))
    }

    /// θ's ansatz, already shared.
    pub fn with_shared_ansatz(mut self, ansatz: Arc<dyn Ansatz>) -> Self {
        self.ansatz = Some(ansatz);
        self
    }

    /// Makes the final state insensitive to the length to first order (T5.4).
    pub fn robust(mut self, robust: bool) -> Self {
        self.robust = robust;
        self
    }

    /// Largest |θ| allowed, radians.
    pub fn theta_max(mut self, theta_max: f64) -> Self {
        self.theta_max = Some(theta_max);
        self
    }

    /// Largest |θ| allowed, degrees (the CLI's `--theta-max DEG`).
    pub fn theta_max_deg(self, deg: f64) -> Self {
        self.theta_max(deg.to_radians())
    }

    /// Largest |x0''| allowed, m/s² (checked on the result).
    pub fn a_max(mut self, a_max: f64) -> Self {
        self.a_max = Some(a_max);
        self
    }

    /// Smallest cart position allowed, m (checked on the result).
    pub fn x_min(mut self, x_min: f64) -> Self {
        self.x_min = Some(x_min);
        self
    }

    /// Largest cart position allowed, m (checked on the result).
    pub fn x_max(mut self, x_max: f64) -> Self {
        self.x_max = Some(x_max);
        self
    }

    /// A wall-time budget (default none): checked between Newton iterations and continuation
    /// steps; when it runs out the design stops with [`Failure::TimeBudget`].
    pub fn deadline(mut self, deadline: Deadline) -> Self {
        self.deadline = deadline;
        self
    }

    /// Gauss–Legendre nodes of the conditions (default [`DEFAULT_NODES`], robust
    /// [`DEFAULT_ROBUST_NODES`]); the solution is checked against the cart's panels (robust:
    /// on twice as many nodes) and refined on twice as many when they disagree.
    pub fn quadrature_nodes(mut self, nodes: usize) -> Self {
        self.nodes = Some(nodes);
        self
    }

    fn nodes(&self) -> usize {
        self.nodes.unwrap_or(if self.robust {
            DEFAULT_ROBUST_NODES
        } else {
            DEFAULT_NODES
        })
    }

    /// The design model.
    pub fn pendulum(&self) -> &Pendulum {
        &self.pendulum
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// θ's ansatz (the default when none was given).
    pub fn ansatz(&self) -> Arc<dyn Ansatz> {
        match &self.ansatz {
            Some(a) => a.clone(),
            None => default_ansatz(self.robust),
        }
    }

    fn validate(&self) -> Result<(), ExactError> {
        let check = |name: &'static str, v: Option<f64>, positive: bool| match v {
            Some(x) if !x.is_finite() => Err(ExactError::InvalidInput {
                name,
                value: x,
                reason: "must be a finite number",
            }),
            Some(x) if positive && x <= 0.0 => Err(ExactError::InvalidInput {
                name,
                value: x,
                reason: "must be positive",
            }),
            _ => Ok(()),
        };
        check("theta_max", self.theta_max, true)?;
        check("a_max", self.a_max, true)?;
        check("x_min", self.x_min, false)?;
        check("x_max", self.x_max, false)?;
        if let (Some(a), Some(b)) = (self.x_min, self.x_max) {
            if a > b {
                return Err(ExactError::InvalidInput {
                    name: "x_min",
                    value: a,
                    reason: "must not exceed x_max",
                });
            }
        }
        if let Some((name, value, reason)) =
            crate::cart_range::contradiction(self.mv.d(), self.x_min, self.x_max)
        {
            return Err(ExactError::InvalidInput {
                name,
                value,
                reason,
            });
        }
        if !(8..=MAX_NODES / 2).contains(&self.nodes()) {
            return Err(ExactError::InvalidInput {
                name: "quadrature_nodes",
                value: self.nodes() as f64,
                reason: "must be in 8..=256",
            });
        }
        Ok(())
    }

    /// Solves the design.
    pub fn solve(&self) -> Result<ExactProtocol, ExactError> {
        self.validate()?;
        let ansatz = self.ansatz();
        let needed = if self.robust { 4 } else { 2 };
        // the default ansatz's linear conditions and tables on the nodes depend on nothing
        // but `robust`: made once per process, they were most of a design's cost after the
        // cart's integrals
        let default = self.ansatz.is_none();
        let owned;
        let reduced = match default.then(|| default_reduced(self.robust)).flatten() {
            Some(r) => r,
            None => {
                owned = reduce_conditions(&*ansatz, needed)?;
                &owned
            }
        };
        let (conditions, dropped, system, red) = (&reduced.0, &reduced.1, &reduced.2, &reduced.3);
        if red.free() < needed {
            return Err(ExactError::NotEnoughFreedom {
                ansatz: ansatz.name(),
                free: red.free(),
                needed,
                what: if self.robust {
                    "robust exact design"
                } else {
                    "exact design"
                },
                suggestion: if self.robust {
                    "exact:poly:9 with --robust"
                } else {
                    "exact:poly7"
                },
            });
        }
        let (p, d) = (&self.pendulum, self.mv.d());
        let build = |nodes: usize| {
            let tables = match default {
                true => default_tables(self.robust, nodes, &*ansatz, red),
                false => Arc::new(NodeTables::new(
                    &*ansatz,
                    &red.particular,
                    &red.null_space,
                    nodes,
                )),
            };
            Problem::on(tables, p.sigma(), p.g(), p.l(), self.mv.tf(), self.robust)
        };
        let tol = Tolerances {
            deadline: self.deadline,
            ..Tolerances::new(d)
        };
        let mut nodes = self.nodes();
        let mut problem = build(nodes);
        let theta_max = self.theta_max.unwrap_or(f64::INFINITY);
        let theta_of = |z: &[f64]| {
            let c = &red.particular + &red.null_space * DVector::from_column_slice(z);
            c.iter().copied().collect::<Vec<f64>>()
        };
        let accept = |s: &Solved| -> Result<(), Failure> {
            if theta_max.is_finite() {
                let m = max_abs_theta(&*ansatz, &theta_of(&s.z)).max(s.eval.max_theta);
                if m > theta_max {
                    return Err(Failure::ThetaMax {
                        limit_deg: theta_max.to_degrees(),
                        needed_deg: m.to_degrees(),
                    });
                }
            }
            Ok(())
        };
        let no_solution = |d_reached: f64, steps: usize, cause: Failure| ExactError::NoSolution {
            d_target: d,
            d_reached,
            continuation_steps: steps,
            cause,
        };
        let cont = continuation(&problem, d, &tol, &accept)
            .map_err(|s| no_solution(s.d_reached, s.steps, s.cause))?;
        let (mut iterations, steps) = (cont.iterations, cont.steps);
        let mut solved = cont.solved;
        let mut objective = None;
        if problem.m > needed {
            let (s, it, value) = least_energy(&problem, solved, d, &tol);
            solved = s;
            iterations += it;
            objective = Some(("accel-energy".to_string(), value));
        }
        // Quadrature check. A plain design's is the cart's own panels (T12.7), built anyway
        // for its samples: their series of x0'' converge to round-off, so the end velocity and
        // position they give are an independent quadrature of the conditions (T5.2), and the
        // report's residuals are those of the motion a user samples. A robust design's is the
        // conditions on twice the nodes, which its sensitivity conditions (T5.4) need: they
        // must hold to their tolerance there (a sensitivity left at the floor of the cart's
        // conditions is a design that is not robust: the short hanging pendulum of
        // l = 0.0196 m in 37 ms stopped at 27 times it). Either way the solve is refined on
        // twice the nodes when they disagree; a gap that no longer shrinks with the nodes is
        // round-off in the basis (monomials of high degree), accepted when small and shown in
        // the report.
        let mut prev_gap = f64::INFINITY;
        let (mut protocol, r, max_theta) = loop {
            let coefficients = theta_of(&solved.z);
            if coefficients.iter().any(|v| !v.is_finite()) {
                return Err(ExactError::Numerical(
                    "the solution has non-finite coefficients".into(),
                ));
            }
            let max_theta = max_abs_theta(&*ansatz, &coefficients).max(solved.eval.max_theta);
            if max_theta >= DOMAIN {
                return Err(no_solution(
                    0.0,
                    steps,
                    Failure::AngleLimit {
                        max_theta_deg: max_theta.to_degrees(),
                    },
                ));
            }
            if max_theta > theta_max {
                return Err(no_solution(
                    0.0,
                    steps,
                    Failure::ThetaMax {
                        limit_deg: theta_max.to_degrees(),
                        needed_deg: max_theta.to_degrees(),
                    },
                ));
            }
            let (protocol, check) = if self.robust {
                let fine = build(2 * nodes).eval(&solved.z, d, false).map(|e| e.r);
                (None, fine)
            } else {
                let protocol = ExactProtocol::new(
                    self.pendulum,
                    self.mv,
                    ansatz.clone(),
                    coefficients,
                    false,
                    ExactReport::default(),
                );
                let r = protocol.end_residuals();
                (Some(protocol), Ok(r))
            };
            let (gap, robust_gap) = match &check {
                Ok(r) => (
                    tol_relative(&tol, r),
                    r.iter()
                        .zip(&tol.tol)
                        .skip(2)
                        .map(|(v, t)| v.abs() / t)
                        .fold(0.0, f64::max),
                ),
                Err(_) => (f64::INFINITY, f64::INFINITY),
            };
            let stalled = gap > 0.25 * prev_gap;
            let last = 2 * nodes > MAX_NODES / 2;
            let accepted =
                robust_gap <= 1.0 && (gap <= AGREE || (gap <= ROUNDOFF && (stalled || last)));
            if accepted {
                let r = check.map_err(|_| {
                    ExactError::Numerical("lost the domain on the fine rule".into())
                })?;
                break (protocol, r, max_theta);
            }
            if last || (robust_gap > 1.0 && stalled) {
                if robust_gap > 1.0 {
                    return Err(ExactError::Numerical(format!(
                        "the robustness conditions are met only to {robust_gap:.1e} times their \
                         tolerance on {} quadrature nodes (dtheta(tf)/dl, dtheta'(tf)/dl)",
                        2 * nodes
                    )));
                }
                return Err(ExactError::Numerical(format!(
                    "the conditions do not converge in the quadrature nodes (residual {gap:.1e} \
                     times its tolerance on {})",
                    match self.robust {
                        true => format!("{} nodes", 2 * nodes),
                        false => format!("the cart's panels after {nodes} nodes"),
                    }
                )));
            }
            prev_gap = gap;
            nodes *= 2;
            problem = build(nodes);
            let s = newton(&problem, &solved.z, d, &tol).map_err(|f| {
                ExactError::Numerical(format!(
                    "Newton failed when refining the quadrature to {nodes} nodes: {}",
                    f.cause
                ))
            })?;
            iterations += s.iterations;
            solved = s;
        };
        let coefficients = theta_of(&solved.z);
        red.check_dropped(system, &DVector::from_column_slice(&coefficients))?;
        let tf = self.mv.tf();
        let mut residuals: Vec<ConditionResidual> = conditions
            .iter()
            .map(|cond| ConditionResidual {
                name: cond.name.clone(),
                target: cond.target,
                residual: cond.residual(&*ansatz, &coefficients),
            })
            .collect();
        residuals.push(ConditionResidual {
            name: "cart_velocity(tf)".into(),
            target: 0.0,
            residual: r[0] / tf,
        });
        residuals.push(ConditionResidual {
            name: "cart_position(tf)".into(),
            target: d,
            residual: r[1],
        });
        if self.robust {
            residuals.push(ConditionResidual {
                name: "dtheta(tf)/dl".into(),
                target: 0.0,
                residual: r[2] / p.l(),
            });
            residuals.push(ConditionResidual {
                name: "dtheta'(tf)/dl".into(),
                target: 0.0,
                residual: r[3] / (p.l() * tf),
            });
        }
        let names = system.names();
        let report = ExactReport {
            newton_iterations: iterations,
            continuation_steps: steps,
            failed_continuation_steps: cont.failed_steps,
            conditions: residuals,
            identically_met: red
                .identically_met
                .iter()
                .map(|&i| names[i].clone())
                .collect(),
            dropped_conditions: dropped.clone(),
            free_coefficients: red.free(),
            quadrature_nodes: if self.robust { 2 * nodes } else { nodes },
            max_theta_deg: max_theta.to_degrees(),
            objective: objective.as_ref().map(|o| o.0.clone()),
            objective_value: objective.map(|o| o.1),
        };
        let protocol = match protocol.take() {
            Some(mut p) => {
                p.set_report(report);
                p
            }
            None => ExactProtocol::new(
                self.pendulum,
                self.mv,
                ansatz,
                coefficients,
                self.robust,
                report,
            ),
        };
        let (accel_scale, speed_scale) = protocol.end_scales();
        sta_core::verify_end_conditions_at_scales(
            &protocol,
            self.mv.d(),
            accel_scale,
            speed_scale,
        )?;
        self.check_limits(&protocol)?;
        Ok(protocol)
    }

    fn check_limits(&self, protocol: &ExactProtocol) -> Result<(), ExactError> {
        if self.a_max.is_none() && self.x_min.is_none() && self.x_max.is_none() {
            return Ok(());
        }
        let f = CartFigures::measure(protocol, CHECK_POINTS);
        if let Some(a) = self.a_max {
            if f.peak_acceleration > a {
                return Err(ExactError::LimitNotMet {
                    name: "a_max",
                    limit: a,
                    value: f.peak_acceleration,
                });
            }
        }
        if let Some(x) = self.x_min {
            if f.min_position < x {
                return Err(ExactError::LimitNotMet {
                    name: "x_min",
                    limit: x,
                    value: f.min_position,
                });
            }
        }
        if let Some(x) = self.x_max {
            if f.max_position > x {
                return Err(ExactError::LimitNotMet {
                    name: "x_max",
                    limit: x,
                    value: f.max_position,
                });
            }
        }
        Ok(())
    }
}

fn tol_relative(tol: &Tolerances, r: &[f64]) -> f64 {
    r.iter()
        .zip(&tol.tol)
        .map(|(v, t)| v.abs() / t)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::bases::Polynomial;
    use sta_core::LinearDesign;

    /// From θ = 0 the first Newton step solves the linearised conditions: the paper's linear
    /// design, θ = α/l, in the same basis.
    #[test]
    fn first_newton_step_is_the_linear_design() {
        let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
        let a = Polynomial::paper();
        let (_, _, _, red) = reduce_conditions(&a, 2).unwrap();
        let problem = Problem::new(
            &a,
            &red.particular,
            &red.null_space,
            64,
            1.0,
            9.81,
            10.0,
            6.0,
            false,
        );
        let tol = Tolerances {
            max_iterations: 1,
            floor: f64::INFINITY,
            ..Tolerances::new(2.0)
        };
        let s = newton(&problem, &[0.0, 0.0], 2.0, &tol).ok().unwrap();
        let c = &red.null_space * DVector::from_column_slice(&s.z);
        let lin = LinearDesign::new(pendulum, mv, Polynomial::paper())
            .solve()
            .unwrap();
        for (k, (x, y)) in c.iter().zip(lin.coefficients()).enumerate() {
            assert!(
                (x - y / 10.0).abs() < 1e-12 * (1.0 + y.abs()),
                "c_{k}: {x} vs {}",
                y / 10.0
            );
        }
    }

    #[test]
    fn robust_needs_room() {
        let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
        let e = ExactDesign::new(pendulum, mv)
            .with_ansatz(Polynomial::paper())
            .robust(true)
            .solve()
            .unwrap_err();
        assert!(
            matches!(
                e,
                ExactError::NotEnoughFreedom {
                    free: 2,
                    needed: 4,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn bad_options_are_errors() {
        let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
        for d in [
            ExactDesign::new(pendulum, mv).theta_max(-1.0),
            ExactDesign::new(pendulum, mv).theta_max(f64::NAN),
            ExactDesign::new(pendulum, mv).a_max(0.0),
            ExactDesign::new(pendulum, mv).x_min(1.0).x_max(0.0),
            ExactDesign::new(pendulum, mv).quadrature_nodes(2),
        ] {
            assert!(matches!(d.solve(), Err(ExactError::InvalidInput { .. })));
        }
    }

    #[test]
    fn zero_move_is_the_rest_state() {
        let (pendulum, mv) = (Pendulum::new(10.0).unwrap(), Move::new(0.0, 6.0).unwrap());
        let p = ExactDesign::new(pendulum, mv).solve().unwrap();
        assert!(p.coefficients().iter().all(|c| *c == 0.0));
    }
}
