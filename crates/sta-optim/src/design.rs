//! Optimised designs for any plant: the spare freedom of a linear design spent on an objective
//! under limits (`docs/theory.md` (T4.4)–(T4.6), with the robustness conditions (T4.8),
//! (T7.7)).
//!
//! [`OptimisedDesign::solve`] drives the pieces: the conditions are reduced to free
//! coordinates and the problem assembled (`problem`), solved by cutting planes
//! (`cutting`) with Clarabel (`solver`), checked on the finished motion and
//! refined by exchange (`exchange`) until every limit holds on the check grid and,
//! for least peak acceleration, the true peak is within `peak_tolerance` of the LP's value;
//! infeasible limits are proved and named (`diagnose`).
//!
//! - least acceleration energy (T4.4), or any quadratic objective set on the
//!   [`LinearDesign`] with `with_objective`: `min cᵀQc`, a QP (without limits the closed-form
//!   null-space solution of the core);
//! - least peak acceleration (T4.5): `min s` with `−s ≤ x0''(τ_i) ≤ s` on the grid, an LP;
//! - limits (T4.6): two inequalities per grid point and limit (θ-max: per link).

use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use sta_core::objective::Objective as _;
use sta_core::{
    robustness_conditions, AccelerationEnergy, Ansatz, Kinematics, LinearDesign, LinearSystem,
    Protocol, SolveReport,
};

use crate::diagnose::track_certificate;
use crate::error::{OptimError, SolverFailure};
use crate::exchange::LimitCheck;
use crate::force::ForceEnergy;
use crate::insensitivity::{range_report, Insensitivity, ResidualCone};
use crate::limits::Limits;
use crate::measure::Samples;
use crate::objective::Objective;
use crate::problem::{Goal, Problem};
use crate::refine::{accept, refine, Parts};
use crate::report::{OptimReport, Solution};
use crate::settings::OptimSettings;

/// A linear design whose spare freedom is spent on an [`Objective`] under [`Limits`], for any
/// [`Plant`](sta_core::Plant).
///
/// ```
/// use sta_core::{bases::Bernstein, Chain, LinearDesign, Move, Orientation, Pendulum};
/// use sta_optim::{Limits, Objective, OptimisedDesign};
///
/// let base = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Bernstein::new(20)?);
/// let sol = OptimisedDesign::new(base)
///     .objective(Objective::PeakAcceleration)
///     .limits(Limits::none().with_v_max(0.9))
///     .solve()?;
/// assert!(sol.report.peaks.peak_velocity <= 0.9);
/// assert!(sol.report.peaks.peak_acceleration < 1.5); // the paper's poly7 peaks at ≈ 1.50 m/s²
///
/// // a hanging double pendulum (a crane's hook and load), every link within 3°
/// let crane = Chain::new(vec![5.0, 2.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
/// let base = LinearDesign::new(crane, Move::new(8.0, 12.0)?, Bernstein::new(24)?);
/// let sol = OptimisedDesign::new(base)
///     .limits(Limits::none().with_theta_max_deg(3.0))
///     .solve()?;
/// assert!(sol.report.peaks.peak_theta_deg.unwrap() <= 3.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct OptimisedDesign {
    design: LinearDesign,
    objective: Option<Objective>,
    limits: Limits,
    robust: bool,
    insensitivity: Option<Insensitivity>,
    settings: OptimSettings,
}

/// The objective resolved: what to minimise, its name, its matrix.
struct Resolved {
    goal: Goal,
    name: String,
    q: DMatrix<f64>,
}

impl OptimisedDesign {
    /// Optimises `design` (its plant, move, ansatz, extra conditions and objective) with no
    /// limits and default settings. The objective is the design's own (set with
    /// [`LinearDesign::with_objective`], any quadratic one), or the one set with
    /// [`OptimisedDesign::objective`], or least acceleration energy.
    pub fn new(design: LinearDesign) -> Self {
        Self {
            design,
            objective: None,
            limits: Limits::none(),
            robust: false,
            insensitivity: None,
            settings: OptimSettings::default(),
        }
    }

    /// Bounds the residual of the linear model at every sampled true plant of `spec` (T7.12):
    /// a second-order cone per sample, with any objective and limits.
    pub fn insensitive(mut self, spec: Option<Insensitivity>) -> Self {
        self.insensitivity = spec;
        self
    }

    /// Sets the objective for spare freedom. Setting a different one on the
    /// [`LinearDesign`] too is an [`OptimError::InvalidInput`].
    pub fn objective(mut self, objective: Objective) -> Self {
        self.objective = Some(objective);
        self
    }

    /// Sets the limits.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Adds the robustness conditions (T4.8), (T7.7) when `yes`: a pair per mode of the plant.
    pub fn robust(mut self, yes: bool) -> Self {
        self.robust = yes;
        self
    }

    /// Sets the discretisation and solver settings.
    pub fn settings(mut self, settings: OptimSettings) -> Self {
        self.settings = settings;
        self
    }

    /// The objective to minimise, from this builder's and the design's.
    fn resolve(&self, kin: &Kinematics, ansatz: &dyn Ansatz) -> Result<Resolved, OptimError> {
        let own = self.design.objective();
        if let (Some(o), Some(c)) = (self.objective, own) {
            if c.name() != o.as_str() {
                return Err(OptimError::InvalidInput {
                    name: "objective",
                    value: format!("'{o}' and '{}'", c.name()),
                    reason: "a design has one objective: set it on the LinearDesign or on the \
                             OptimisedDesign"
                        .into(),
                });
            }
        }
        Ok(match (self.objective, own) {
            (Some(Objective::PeakAcceleration), _) => Resolved {
                goal: Goal::PeakAcceleration,
                name: Objective::PeakAcceleration.as_str().into(),
                q: DMatrix::zeros(0, 0),
            },
            (Some(Objective::ForceEnergy), _) => {
                let model = self.force_model("the force-energy objective")?;
                let objective = ForceEnergy { model };
                Resolved {
                    goal: Goal::Quadratic,
                    name: objective.name(),
                    q: objective.hessian(kin, ansatz),
                }
            }
            (None, Some(c)) => Resolved {
                goal: Goal::Quadratic,
                name: c.name(),
                q: c.hessian(kin, ansatz),
            },
            _ => Resolved {
                goal: Goal::Quadratic,
                name: Objective::AccelerationEnergy.as_str().into(),
                q: AccelerationEnergy.hessian(kin, ansatz),
            },
        })
    }

    /// The plant's linear force model, or the input error that `what` needs a cart with a mass.
    fn force_model(&self, what: &str) -> Result<sta_core::CartForceModel, OptimError> {
        self.design
            .plant()
            .cart_force_model()
            .ok_or_else(|| OptimError::InvalidInput {
                name: "cart mass",
                value: "none".into(),
                reason: format!("{what} needs a plant whose cart has a mass"),
            })
    }

    /// Solves the design.
    pub fn solve(&self) -> Result<Solution, OptimError> {
        let start = Instant::now();
        self.limits.validate()?;
        self.settings.validate()?;
        if self.limits.f_max.is_some() {
            self.force_model("a force limit")?;
        }
        let plant = self.design.plant().clone();
        let mv = *self.design.movement();
        let boundary = self.design.boundary().cloned();
        if let Some(b) = &boundary {
            self.check_boundary(b)?;
        } else if let Some(e) = track_certificate(&self.limits, mv.d(), &*plant) {
            return Err(e);
        }
        let design = if self.robust {
            self.design
                .clone()
                .with_conditions(robustness_conditions(&*plant, &mv))
        } else {
            self.design.clone()
        };
        let ansatz = design.ansatz().clone();
        let kin = Kinematics::new(&*plant, &mv);
        let conditions = design.conditions();
        let system = LinearSystem::assemble(&*ansatz, &conditions);
        let red = system.reduce()?;
        // a boundary's values are the right-hand sides of the move's rows (T12.13): the
        // coefficients then make a motion that starts at the start's x and v
        let target = |name: &str| {
            conditions
                .iter()
                .rev()
                .find(|c| c.name == name)
                .map_or(0.0, |c| c.target)
        };
        let targets = [target("cart_velocity(tf)"), target("cart_position(tf)")];
        let between = |p: Protocol| match &boundary {
            Some(b) => p.between(b, targets),
            None => p,
        };
        let check = LimitCheck {
            limits: &self.limits,
            settings: &self.settings,
            d: mv.d(),
        };
        let sample = |c: &[f64]| {
            let p = between(Protocol::from_coefficients(
                plant.clone(),
                mv,
                ansatz.clone(),
                c.to_vec(),
                SolveReport::default(),
            ));
            Samples::take(&p, self.settings.fine_points())
        };
        let mut report = Parts::default();
        let cones = match &self.insensitivity {
            Some(spec) => spec.cones(&kin, &*ansatz)?,
            None => Vec::new(),
        };
        let range = |c: &DVector<f64>| {
            self.insensitivity
                .as_ref()
                .map(|spec| range_report(spec, &cones, c))
        };

        if red.free() == 0 {
            // nothing to optimise: the unique design (the core names a roomy basis when extra
            // conditions do not fit), checked against the limits
            let protocol = design.solve()?;
            let samples = Samples::take(&protocol, self.settings.fine_points());
            let broken = check.broken(&samples);
            if !broken.is_empty() {
                return Err(OptimError::Infeasible {
                    detail: format!(
                        "'{}' has no freedom left after its conditions, and its unique design \
                         breaks them; a basis with room such as {} can be optimised under \
                         limits",
                        ansatz.name(),
                        design.roomy_basis()
                    ),
                    limits: broken,
                    alone: true,
                });
            }
            let c = DVector::from_column_slice(protocol.coefficients());
            if let Some(r) = range(&c) {
                if r.linear_max_deg > r.residual_max_deg {
                    return Err(OptimError::ResidualInfeasible {
                        detail: format!(
                            "'{}' has no freedom left after its conditions, and its unique \
                             design leaves {} on the linear model over the range; a basis with \
                             room such as {} can be optimised under the bound",
                            ansatz.name(),
                            deg_text(r.linear_max_deg),
                            design.roomy_basis()
                        ),
                    });
                }
                report.range = Some(r);
            }
            let report = self.report(&design, &red, &check, &samples, report, start);
            // the solve's residuals are those of the rows; the motion as evaluated must hold
            // too (the core checked a boundary's already)
            if boundary.is_none() {
                sta_core::verify_end_conditions(&protocol, mv.d())?;
            }
            return Ok(Solution { protocol, report });
        }
        red.check_dropped(&system, &red.particular)?;

        let objective = self.resolve(&kin, &*ansatz)?;
        let (c, samples) =
            if objective.goal == Goal::Quadratic && self.limits.is_empty() && cones.is_empty() {
                // the null space in variables the objective sees on one scale (large sine bases)
                let c = red.conditioned_for(&objective.q)?.minimise(&objective.q)?;
                let samples = sample(c.as_slice());
                (c, samples)
            } else {
                let problem = Problem::new(
                    kin.clone(),
                    &*ansatz,
                    &red,
                    &objective.q,
                    &self.settings,
                    mv.d(),
                )
                .with_cones(&cone_rows(&cones))
                .with_force(plant.cart_force_model());
                refine(
                    &self.limits,
                    &self.settings,
                    &problem,
                    &check,
                    &sample,
                    objective.goal,
                    &mut report,
                )?
            };
        accept(&c, &samples, &check, kin.tf, &report)?;
        if let Some(r) = range(&c) {
            // the cones are imposed with a margin of CONE_MARGIN, which covers Clarabel's reduced
            // accuracy (`AlmostSolved`, frequent on these cones); beyond ten times it the design
            // is not what was asked
            if r.linear_max_deg > r.residual_max_deg * (1.0 + 10.0 * CONE_MARGIN) {
                return Err(OptimError::NoSolution {
                    failure: SolverFailure::LostAccuracy,
                    detail: format!(
                        "the finished design leaves {} on the linear model over the range, \
                         above the bound {}",
                        deg_text(r.linear_max_deg),
                        deg_text(r.residual_max_deg)
                    ),
                });
            }
            report.range = Some(r);
        }
        let value = match objective.goal {
            Goal::Quadratic => c.dot(&(&objective.q * &c)),
            Goal::PeakAcceleration => samples.peaks().peak_acceleration,
        };
        let core_report =
            SolveReport::new(&system, &red, &c, Some((objective.name.clone(), value)));
        let protocol = between(Protocol::from_coefficients(
            plant.clone(),
            mv,
            ansatz.clone(),
            c.iter().copied().collect(),
            core_report,
        ));
        report.objective = Some((objective.name, value));
        let report = self.report(&design, &red, &check, &samples, report, start);
        match &boundary {
            None => sta_core::verify_end_conditions(&protocol, mv.d())?,
            Some(b) => verify_ends(&protocol, b)?,
        }
        Ok(Solution { protocol, report })
    }

    /// Refuses what a design between two states does not take yet: the limits and the
    /// bounds whose rows assume a start at rest at 0 (the cart's velocity and position, the
    /// force with its friction term, robustness, a residual bound over a range).
    fn check_boundary(&self, b: &sta_core::Boundary) -> Result<(), OptimError> {
        let refused = [
            ("v_max", self.limits.v_max.is_some()),
            ("x_min", self.limits.x_min.is_some()),
            ("x_max", self.limits.x_max.is_some()),
            ("f_max", self.limits.f_max.is_some()),
            ("robust", self.robust),
            ("insensitive", self.insensitivity.is_some()),
        ];
        match refused.iter().find(|(_, given)| *given) {
            Some((name, _)) if !b.is_rest_to_rest(self.design.movement()) => {
                Err(OptimError::InvalidInput {
                    name,
                    value: "given".into(),
                    reason: "a design between two states takes the acceleration, jerk and angle \
                             limits and the objectives only"
                        .into(),
                })
            }
            _ => Ok(()),
        }
    }

    fn report(
        &self,
        design: &LinearDesign,
        red: &sta_core::Reduction,
        check: &LimitCheck<'_>,
        samples: &Samples,
        parts: Parts,
        start: Instant,
    ) -> OptimReport {
        let (objective, objective_value) = parts.objective.unzip();
        OptimReport {
            ansatz: design.ansatz().name(),
            objective,
            objective_value,
            robust: self.robust,
            limits: self.limits,
            active_limits: check.active(samples),
            coefficients: design.ansatz().len(),
            rank: red.rank(),
            free: red.free(),
            condition_number: red.condition_number,
            grid_points: self.settings.grid_points + parts.extra_points,
            grid_peak_acceleration: parts.grid_peak,
            plant: design.plant().describe(),
            peaks: samples.peaks(),
            solver: parts.solver,
            warnings: parts.warnings,
            range: parts.range,
            design_time_s: start.elapsed().as_secs_f64(),
        }
    }
}

/// The relative margin by which a residual bound's cones are tightened, so that solver
/// tolerance cannot break them (1e-4 of the bound: a tenth of a millidegree for 1°).
const CONE_MARGIN: f64 = 1e-4;

/// The cones of a residual bound as the problem takes them: rows and radius, tightened by
/// [`CONE_MARGIN`].
fn cone_rows(cones: &[ResidualCone]) -> Vec<(&DMatrix<f64>, f64)> {
    cones
        .iter()
        .map(|k| (&k.w, k.radius * (1.0 - CONE_MARGIN)))
        .collect()
}

/// An angle in degrees for a message.
fn deg_text(deg: f64) -> String {
    if deg.is_finite() {
        format!("{deg:.4}°")
    } else {
        "more than the measure's range".into()
    }
}

/// Checks that the motion as evaluated reaches `b.end`'s cart position and velocity, to
/// 1e-9 of the move's scales (the solve's residuals are those of the rows).
fn verify_ends(motion: &Protocol, b: &sta_core::Boundary) -> Result<(), OptimError> {
    use sta_core::CartMotion;
    let tf = motion.duration();
    let end = motion.cart(f64::from_bits(tf.to_bits() - 1));
    let scale_x = b.displacement().abs() + (b.start.v.abs() + b.end.v.abs()) * tf;
    let scale_v = b.start.v.abs() + b.end.v.abs() + scale_x / tf;
    for (name, value, target, scale) in [
        ("x0(tf)", end.position, b.end.x, scale_x.max(b.end.x.abs())),
        ("x0'(tf)", end.velocity, b.end.v, scale_v),
    ] {
        // NaN is not within the tolerance either
        let within = (value - target).abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE);
        if !within {
            return Err(OptimError::Core(sta_core::CoreError::Numerical(format!(
                "the optimised motion ends at {name} = {value:e}, not {target:e}"
            ))));
        }
    }
    Ok(())
}
