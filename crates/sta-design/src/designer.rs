//! From a description to a motion: [`Designer`] routes a [`DesignChoice`] to the method that
//! makes it — the closed-form linear design (T2.4)–(T2.6), (T7.6), the optimiser (§4) or the
//! exact-model design (§5) — and [`design`] is the one call for a whole [`DesignSpec`].

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use sta_core::{
    bases, Ansatz, Boundary, Deadline, LinearDesign, Move, Plant, Protocol, SolveReport,
};
use sta_exact::shooting::ShootingDesign;
use sta_exact::ExactDesign;
use sta_optim::{DesignRequest, Objective};

use crate::choice::{DesignChoice, DesignSpec};
use crate::designed::Designed;
use crate::error::DesignError;
use crate::insensitive::{check_exact, InsensitivitySpec};
use crate::plant::PlantSpec;

/// The design of `spec`: the one function from a description to a motion.
///
/// ```
/// use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
/// use sta_optim::{Limits, Objective};
/// let choice = DesignChoice::named("bernstein:20")
///     .objective(Objective::PeakAcceleration)
///     .limits(Limits::none().with_v_max(2.0));
/// let d = design(&DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0).with_choice(choice))?;
/// let figures = d.figures();
/// assert!(matches!(figures.method, sta_design::report::MethodFigures::Linear { optimiser: Some(_), .. }));
/// # Ok::<(), sta_design::DesignError>(())
/// ```
pub fn design(spec: &DesignSpec) -> Result<Designed, DesignError> {
    let designer = Designer::new(spec.choice.clone())?;
    let mv = Move::new(spec.d, spec.tf)?;
    match &spec.boundary {
        Some(boundary) => designer.design_between(&spec.plant, mv, boundary),
        None => designer.design(&spec.plant, mv),
    }
}

/// A design choice made ready for many moves and plants (a sweep, a map, a search): names
/// are parsed once, and a closed-form design whose conditions fix every coefficient is solved
/// once per degree of the plant's flat operator and scaled — its solution is linear in the
/// one target that depends on the move, `d/(a_0 tf²)` (T2.6), (T7.6).
pub struct Designer {
    choice: DesignChoice,
    exact: bool,
    /// The wall-time budget shared by every design this designer makes.
    deadline: Deadline,
    /// `(flat degree, ansatz name)` → the parsed ansatz, and the coefficients for a unit
    /// target with their report when the conditions fix them.
    unit: Mutex<UnitCache>,
}

impl std::fmt::Debug for Designer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Designer")
            .field("choice", &self.choice)
            .finish()
    }
}

impl Designer {
    /// Checks the names and the options the chosen method takes.
    pub fn new(choice: DesignChoice) -> Result<Self, DesignError> {
        let exact = choice
            .ansatz
            .as_deref()
            .is_some_and(|n| sta_exact::is_exact_name(n) || n == SHOOTING);
        if exact {
            if choice.ansatz.as_deref() != Some(SHOOTING) {
                sta_exact::parse_name(choice.ansatz.as_deref().unwrap_or("exact"))?;
            }
            let l = &choice.limits;
            if choice.objective == Some(Objective::PeakAcceleration)
                || l.v_max.is_some()
                || l.j_max.is_some()
            {
                return Err(DesignError::Input(
                    "the exact design takes --robust, --theta-max, --a-max, --x-min and --x-max only"
                        .into(),
                ));
            }
            if choice.insensitive.is_some() {
                return Err(DesignError::Input(
                    "--insensitive bounds the residual of a linear design over a range: give an \
                     optimised basis such as --ansatz bernstein:24 (the exact design takes \
                     --robust)"
                        .into(),
                ));
            }
        } else if let Some(name) = &choice.ansatz {
            bases::from_name(name)?;
        }
        choice.limits.validate()?;
        if let Some(spec) = &choice.insensitive {
            spec.validate()?;
        }
        Ok(Self {
            choice,
            exact,
            deadline: Deadline::none(),
            unit: Mutex::new(HashMap::new()),
        })
    }

    /// The paper's design: the closed-form `poly7` of a single pendulum (the unique
    /// polynomial design of any plant when its default is asked for, see [`Designer::default_design`]).
    pub fn paper() -> Self {
        Self::named("poly7").expect("poly7 is a valid name")
    }

    /// The plant's own unique polynomial design ([`PlantSpec::default_ansatz`]).
    pub fn default_design() -> Self {
        Self::new(DesignChoice::default()).expect("the default choice is valid")
    }

    /// The plain design in the ansatz (or exact design) `name`.
    pub fn named(name: &str) -> Result<Self, DesignError> {
        Self::new(DesignChoice::named(name))
    }

    /// The choice.
    pub fn choice(&self) -> &DesignChoice {
        &self.choice
    }

    /// With a wall-time budget for every design it makes from now on (a sweep's designs share
    /// it): the exact designs' iterations stop when it runs out, naming what they reached, and
    /// a design asked for after it is refused ([`DesignError::TimeBudget`], exit 4).
    pub fn with_deadline(mut self, deadline: Deadline) -> Self {
        self.deadline = deadline;
        self
    }

    /// The wall-time budget ([`Deadline::none`] unless set).
    pub fn deadline(&self) -> Deadline {
        self.deadline
    }

    /// A label for reports and legends: the ansatz (the plant's default when none was named),
    /// `(robust)` when robust.
    pub fn label(&self, plant: &PlantSpec) -> String {
        let mut name = self.choice.ansatz_for(plant);
        if self.choice.robust {
            name.push_str(" (robust)");
        }
        if let Some(s) = &self.choice.insensitive {
            name.push_str(&format!(
                " (Θ ≤ {}° over {})",
                s.residual_max_deg,
                s.describe()
            ));
        }
        name
    }

    /// Designs `mv` on `plant`.
    pub fn design(&self, plant: &PlantSpec, mv: Move) -> Result<Designed, DesignError> {
        if self.deadline.expired() {
            return Err(DesignError::TimeBudget {
                seconds: self.deadline.seconds().unwrap_or(0.0),
            });
        }
        let model = plant.build()?;
        if self.exact {
            return self.exact(plant, model, mv);
        }
        let name = self.choice.ansatz_for(plant);
        if !self.choice.optimised() {
            return Ok(Designed::linear(self.closed_form(model, mv, &name)?, None));
        }
        let mut req = DesignRequest::shared(model, mv, name)
            .with_limits(self.choice.limits)
            .with_robust(self.choice.robust);
        if let Some(o) = self.choice.objective {
            req = req.with_objective(o);
        }
        let sol = match &self.choice.insensitive {
            Some(spec) => insensitive_solve(&req, spec, plant)?,
            None => req.solve()?,
        };
        Ok(Designed::linear(sol.protocol, Some(sol.report)))
    }

    /// Designs `mv` on `plant` from `boundary.start` to `boundary.end` (`docs/theory.md` §12):
    /// the rest-to-rest boundary of `mv` is [`Designer::design`]; a closed-form linear design
    /// takes any boundary ([`LinearDesign::with_boundary`]); a design that cannot start or end
    /// elsewhere says so (exit 2).
    pub fn design_between(
        &self,
        plant: &PlantSpec,
        mv: Move,
        boundary: &Boundary,
    ) -> Result<Designed, DesignError> {
        boundary.validate(plant.links())?;
        if boundary.is_rest_to_rest(&mv) {
            return self.design(plant, mv);
        }
        if !self.exact && !self.choice.optimised() {
            let ansatz: Arc<dyn Ansatz> = bases::from_name(&self.choice.ansatz_for(plant))?.into();
            let design = LinearDesign::shared(plant.build()?, mv, ansatz);
            let protocol = design.with_boundary(boundary.clone())?.solve()?;
            return Ok(Designed::linear(protocol, None));
        }
        Err(DesignError::Input(format!(
            "the {} design moves from rest at 0 to rest at d only",
            self.label(plant)
        )))
    }

    /// Rejects, once and before a sweep, a choice that no move on `plant` could meet: a basis
    /// without room for the robustness conditions, an option the method does not take. Errors
    /// that depend on the move (a limit infeasible at some tf) stay with each move.
    pub fn check_structure(&self, plant: &PlantSpec) -> Result<(), DesignError> {
        // a move of the plant's own time scale: three periods of its slowest mode
        let omega = plant
            .build()?
            .flat()
            .modes
            .first()
            .map_or(1.0, |m| m.omega())
            .max(f64::MIN_POSITIVE);
        let tf = (3.0 / omega).max(1e-3);
        match self.design(plant, Move::new(0.1, tf)?) {
            Err(DesignError::Optim(sta_optim::OptimError::Infeasible { .. })) => Ok(()),
            Err(e) if e.is_input_error() => Err(e),
            _ => Ok(()),
        }
    }

    /// The closed-form design, scaled from the unit solution when that is unique.
    fn closed_form(
        &self,
        model: Arc<dyn Plant>,
        mv: Move,
        name: &str,
    ) -> Result<Protocol, DesignError> {
        sta_core::check_representable(&*model, &mv)?;
        let flat = model.flat();
        let key = (flat.degree(), name.to_string());
        let cached = self
            .unit
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
            .cloned();
        let (ansatz, unit) = match cached {
            Some(c) => c,
            None => {
                // solved outside the lock, so that parallel sweeps do not wait on each other
                let ansatz: Arc<dyn Ansatz> = bases::from_name(name)?.into();
                let entry = (ansatz.clone(), unit_solution(&model, ansatz));
                self.unit
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .entry(key)
                    .or_insert(entry)
                    .clone()
            }
        };
        let Some((coefficients, report)) = unit else {
            return Ok(LinearDesign::shared(model, mv, ansatz).solve()?);
        };
        let k = mv.d() / (flat.accel[0] * mv.tf() * mv.tf());
        let mut report = report;
        for c in &mut report.conditions {
            c.target *= k;
            c.residual *= k;
        }
        let protocol = Protocol::from_coefficients(
            model,
            mv,
            ansatz,
            coefficients.iter().map(|c| k * c).collect(),
            report,
        );
        sta_core::verify_end_conditions(&protocol, mv.d())?;
        Ok(protocol)
    }

    fn exact(
        &self,
        plant: &PlantSpec,
        model: Arc<dyn Plant>,
        mv: Move,
    ) -> Result<Designed, DesignError> {
        let name = self.choice.ansatz.as_deref().unwrap_or("exact");
        // the Newton design inverts one point pendulum's angle equation (T5.1): it is made on
        // the point pendulum the built plant says it is, and every other plant is shot
        let pendulum = match model.point_pendulum() {
            Some(p) if name != SHOOTING => p,
            _ => return self.shooting(plant, model, mv, name),
        };
        let l = &self.choice.limits;
        let mut d = ExactDesign::from_name(name, pendulum, mv)?
            .robust(self.choice.robust)
            .deadline(self.deadline);
        if let Some(t) = l.theta_max_deg {
            d = d.theta_max_deg(t);
        }
        if let Some(a) = l.a_max {
            d = d.a_max(a);
        }
        if let Some(x) = l.x_min {
            d = d.x_min(x);
        }
        if let Some(x) = l.x_max {
            d = d.x_max(x);
        }
        Ok(Designed::exact(d.solve()?))
    }

    /// The exact design by multiple shooting (`docs/theory.md` §8): every chain, and the single
    /// pendulum when asked for by [`SHOOTING`].
    fn shooting(
        &self,
        plant: &PlantSpec,
        model: Arc<dyn Plant>,
        mv: Move,
        name: &str,
    ) -> Result<Designed, DesignError> {
        if name != "exact" && name != SHOOTING {
            return Err(DesignError::Input(format!(
                "'{name}': the exact design of this {} is by shooting, named 'exact' or \
                 '{SHOOTING}' (no basis is chosen for it)",
                plant.noun()
            )));
        }
        let l = &self.choice.limits;
        // robust: the final state also insensitive to a common length error (T8.7)
        let mut d = ShootingDesign::shared(model, mv)
            .robust(self.choice.robust)
            .deadline(self.deadline);
        if let Some(t) = l.theta_max_deg {
            d = d.theta_max_deg(t);
        }
        if let Some(a) = l.a_max {
            d = d.a_max(a);
        }
        if let Some(x) = l.x_min {
            d = d.x_min(x);
        }
        if let Some(x) = l.x_max {
            d = d.x_max(x);
        }
        Ok(Designed::shooting(d.solve()?))
    }
}

/// Designs again with a tightened linear bound at most this many times when the exact model
/// exceeds the asked one (T7.13).
const TIGHTENINGS: usize = 4;

/// The design of `req` under the residual bound `spec` over its range, checked on the exact
/// model at every sample: while the exact model's largest residual exceeds the asked bound,
/// the linear bound is tightened by their ratio (with 2 % to spare) and the design made again
/// (T7.13); what is still exceeded after [`TIGHTENINGS`] rounds, or when a tighter bound
/// cannot be met, is a warning in the report.
fn insensitive_solve(
    req: &DesignRequest,
    spec: &InsensitivitySpec,
    plant: &PlantSpec,
) -> Result<sta_optim::Solution, DesignError> {
    let asked = spec.residual_max_deg;
    let tf = req.movement.tf();
    let mut bound = asked;
    let mut best: Option<sta_optim::Solution> = None;
    for round in 0..=TIGHTENINGS {
        let attempt = req
            .clone()
            .with_insensitivity(Some(spec.build(plant, tf, bound)?))
            .solve();
        let mut sol = match (attempt, best.take()) {
            (Ok(s), _) => s,
            (Err(e), None) => return Err(e.into()),
            // a tighter bound cannot be met: the last design stands, with its warning
            (Err(_), Some(prev)) => {
                best = Some(prev);
                break;
            }
        };
        let range = sol.report.range.as_mut().ok_or_else(|| {
            DesignError::Numerical("the optimiser returned no residual report".into())
        })?;
        check_exact(range, &sol.protocol, spec, plant)?;
        range.residual_max_deg = asked;
        range.linear_bound_deg = bound;
        let exact = range.exact_max_deg.unwrap_or(f64::INFINITY);
        best = Some(sol);
        if exact <= asked || !exact.is_finite() || round == TIGHTENINGS {
            break;
        }
        bound *= 0.98 * asked / exact;
    }
    let mut sol = best.ok_or_else(|| DesignError::Numerical("no design was made".into()))?;
    if let Some(r) = &sol.report.range {
        if r.exact_met() != Some(true) {
            let worst = match r.exact_max_deg {
                Some(v) if v.is_finite() => format!("{v:.4}°"),
                _ => "more than the measure's range (or a fall)".into(),
            };
            sol.report.warnings.push(format!(
                "the exact model leaves {worst} at {} ratio {} over {}, above the asked {asked}° \
                 (the linear model, bounded by {:.4}°, is only an approximation here): a longer \
                 move, a smaller range, or feedback (sta track) holds it",
                spec.parameter,
                r.exact_worst_ratio
                    .map_or("-".into(), |x| format!("{x:.4}")),
                spec.describe(),
                r.linear_bound_deg,
            ));
        }
    }
    Ok(sol)
}

/// The name of the exact design by shooting, for a single pendulum as a second method beside
/// the inversion (for chains `exact` is shooting already).
pub const SHOOTING: &str = "exact-shooting";

/// `(flat degree, ansatz name)` → the parsed ansatz and its unit solution, if unique.
type UnitCache = HashMap<(usize, String), (Arc<dyn Ansatz>, Option<UnitSolution>)>;

/// Coefficients for a unit target, and the report of their solve.
type UnitSolution = (Vec<f64>, SolveReport);

/// The coefficients for the unit target `d/(a_0 tf²) = 1`, when the conditions fix them (no
/// objective took part); `None` otherwise.
fn unit_solution(
    model: &Arc<dyn Plant>,
    ansatz: Arc<dyn Ansatz>,
) -> Option<(Vec<f64>, SolveReport)> {
    let flat = model.flat();
    // a move with d = a_0 tf², tf = 1: the target of (T7.6) is 1
    let mv = Move::new(flat.accel[0], 1.0).ok()?;
    let p = LinearDesign::shared(model.clone(), mv, ansatz)
        .solve()
        .ok()?;
    if p.report().objective.is_some() {
        return None;
    }
    Some((p.coefficients().to_vec(), p.report().clone()))
}
