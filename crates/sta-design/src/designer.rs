//! From a description to a motion: [`Designer`] routes a [`DesignChoice`] by the registry of
//! design methods (`crate::methods`: the closed-form linear design (T2.4)–(T2.6), (T7.6), the
//! optimiser (§4), the exact-model designs of §5 and §8), [`Designer::outcome`] says how the
//! design ended as a [`DesignStatus`], and [`design`] is the one call for a whole
//! [`DesignSpec`].

use sta_core::{Boundary, Deadline, EndState, Move, Plant};

use crate::choice::{DesignChoice, DesignSpec};
use crate::designed::Designed;
use crate::error::DesignError;
use crate::methods::{self, DesignJob, DesignMethod};
use crate::outcome::DesignOutcome;
use crate::plant::PlantSpec;

#[cfg(doc)]
use crate::outcome::DesignStatus;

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
    /// The wall-time budget shared by every design this designer makes.
    deadline: Deadline,
    /// The design methods ([`methods::registry`]), made for this designer so that they keep
    /// what they learn across its moves.
    methods: Vec<Box<dyn DesignMethod>>,
    /// The start and end states of every move [`Designer::design`] makes, when not rest to
    /// rest ([`Designer::with_ends`]).
    ends: Option<(EndState, EndState)>,
}

impl std::fmt::Debug for Designer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Designer")
            .field("choice", &self.choice)
            .finish()
    }
}

impl Designer {
    /// Checks the names and the options the chosen method takes: every method of the
    /// registry that takes the choice refuses what it cannot honour.
    pub fn new(choice: DesignChoice) -> Result<Self, DesignError> {
        let methods = methods::registry();
        let mut taken = false;
        for m in methods.iter().filter(|m| m.takes(&choice)) {
            m.check(&choice)?;
            taken = true;
        }
        if !taken {
            return Err(DesignError::Input(format!(
                "no design method takes '{}'",
                choice.ansatz.as_deref().unwrap_or("the default design")
            )));
        }
        choice.limits.validate()?;
        if let Some(spec) = &choice.insensitive {
            spec.validate()?;
        }
        Ok(Self {
            choice,
            deadline: Deadline::none(),
            methods,
            ends: None,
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

    /// With the states every move of [`Designer::design`] starts from and ends in
    /// (`docs/theory.md` §12.1): `start` as given (its `x` where the cart starts), `end` with
    /// its `x` replaced by the move's `d` (where the cart arrives), so that a sweep over moves
    /// keeps the same swinging start or cruising arrival. Rest states change nothing.
    pub fn with_ends(mut self, start: EndState, end: EndState) -> Self {
        self.ends = Some((start, end));
        self
    }

    /// The boundary [`Designer::design`] gives `mv`: rest to rest, or the states of
    /// [`Designer::with_ends`] with the end at `d`.
    pub fn boundary_for(&self, mv: &Move) -> Boundary {
        match &self.ends {
            Some((start, end)) => Boundary {
                start: start.clone(),
                end: EndState {
                    x: mv.d(),
                    ..end.clone()
                },
            },
            None => Boundary::rest_to_rest(mv),
        }
    }

    /// The wall-time budget ([`Deadline::none`] unless set).
    pub fn deadline(&self) -> Deadline {
        self.deadline
    }

    /// A label for reports and legends: the ansatz (the plant's default when none was named),
    /// `(robust)` when robust.
    pub fn label(&self, plant: &PlantSpec) -> String {
        if self.choice.for_plant(plant).hoist.is_some() {
            // the hoisting designs' own labels (`crate::hoist::HoistPath::label`)
            return crate::hoist::HoistPath::from_name(self.choice.ansatz.as_deref())
                .map_or_else(|_| "hoist".into(), |p| p.label());
        }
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

    /// Designs `mv` on `plant` (rest at 0 to rest at `d`, or between the states of
    /// [`Designer::with_ends`]): [`Designer::outcome`] as a `Result`, every status but solved
    /// an error.
    pub fn design(&self, plant: &PlantSpec, mv: Move) -> Result<Designed, DesignError> {
        self.outcome(plant, mv, &self.boundary_for(&mv))?
            .into_result()
    }

    /// Designs `mv` on `plant` from `boundary.start` to `boundary.end` (`docs/theory.md` §12):
    /// [`Designer::outcome`] as a `Result`; a design that cannot start or end elsewhere says so
    /// (exit 2).
    pub fn design_between(
        &self,
        plant: &PlantSpec,
        mv: Move,
        boundary: &Boundary,
    ) -> Result<Designed, DesignError> {
        self.outcome(plant, mv, boundary)?.into_result()
    }

    /// How the design of `mv` on `plant` from `boundary.start` to `boundary.end` ended: solved
    /// with its design, or infeasible (with the certificate's sentence), no solution found,
    /// a numerical failure or the time budget run out ([`DesignStatus`]). The error is for
    /// input that cannot be designed as given (a value, a name, an option, a boundary).
    pub fn outcome(
        &self,
        plant: &PlantSpec,
        mv: Move,
        boundary: &Boundary,
    ) -> Result<DesignOutcome, DesignError> {
        DesignOutcome::from_result(self.route(plant, mv, boundary))
    }

    /// The first method of the registry that takes `choice` and applies to `model`.
    fn method_for(&self, choice: &DesignChoice, model: &dyn Plant) -> Option<&dyn DesignMethod> {
        self.methods
            .iter()
            .find(|m| m.takes(choice) && m.applies(model))
            .map(|m| &**m)
    }

    /// The design by the first method of the registry that takes the choice and applies to
    /// the built plant.
    fn route(
        &self,
        plant: &PlantSpec,
        mv: Move,
        boundary: &Boundary,
    ) -> Result<Designed, DesignError> {
        if self.deadline.expired() {
            return Err(DesignError::TimeBudget {
                seconds: self.deadline.seconds().unwrap_or(0.0),
            });
        }
        boundary.validate(plant.links())?;
        let model = plant.build()?;
        let choice = self.choice.for_plant(plant);
        let method = self.method_for(&choice, &*model).ok_or_else(|| {
            DesignError::Input(format!(
                "no design method makes the {} design of this {}",
                self.label(plant),
                plant.noun()
            ))
        })?;
        method.design(&DesignJob {
            choice: &choice,
            plant,
            model,
            mv,
            boundary,
            deadline: self.deadline,
            label: self.label(plant),
        })
    }

    /// Rejects, once and before a sweep, a choice that no move on `plant` could meet: a basis
    /// without room for the robustness conditions, an option the method does not take. Errors
    /// that depend on the move (a limit infeasible at some tf) stay with each move.
    pub fn check_structure(&self, plant: &PlantSpec) -> Result<(), DesignError> {
        let model = plant.build()?;
        let choice = self.choice.for_plant(plant);
        if self
            .method_for(&choice, &*model)
            .is_some_and(|m| !m.checked_by_a_trial())
        {
            return Ok(());
        }
        // a move of the plant's own time scale: three periods of its slowest mode
        let omega = model
            .flat()
            .modes
            .first()
            .map_or(1.0, |m| m.omega())
            .max(f64::MIN_POSITIVE);
        let tf = (3.0 / omega).max(1e-3);
        // a status (infeasible at this move, no solution) is the move's; only an input error
        // is the choice's
        let mv = Move::new(0.1, tf)?;
        self.outcome(plant, mv, &Boundary::rest_to_rest(&mv))
            .map(|_| ())
    }
}
