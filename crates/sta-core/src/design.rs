//! The linear invariant-based design: conditions of a rest-to-rest move (T2.4)–(T2.6), (T7.6),
//! plus the ansatz's own and the user's, solved by the generic builder (T4.3) with an objective
//! for any spare freedom (T4.4), for any [`Plant`].

use std::sync::Arc;

use crate::ansatz::Ansatz;
use crate::boundary::Boundary;
use crate::builder::LinearSystem;
use crate::condition::{Condition, Functional, Weight};
use crate::error::CoreError;
use crate::kinematics::Kinematics;
use crate::movement::Move;
use crate::objective::{AccelerationEnergy, Objective};
use crate::plant::Plant;
use crate::protocol::{Protocol, SolveReport};

/// A basis with room for extra conditions, suggested when one without room is asked for more:
/// the smallest that [`roomy_basis`] names (seven coefficients beyond the single pendulum's ten
/// robust conditions).
pub const ROOMY_BASIS: &str = "bernstein:16";

/// A basis with room for `conditions` independent conditions and seven coefficients to spare for
/// the objective: [`ROOMY_BASIS`] up to ten conditions, the Bernstein basis of degree
/// `conditions + 6` beyond (a double pendulum's robust design has 16 conditions: `bernstein:22`).
///
/// ```
/// use sta_core::design::{roomy_basis, ROOMY_BASIS};
/// assert_eq!(roomy_basis(10), ROOMY_BASIS);
/// assert_eq!(roomy_basis(16), "bernstein:22");
/// assert_eq!(sta_core::bases::from_name(&roomy_basis(28))?.len(), 35);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
pub fn roomy_basis(conditions: usize) -> String {
    if conditions <= 10 {
        ROOMY_BASIS.into()
    } else {
        format!("bernstein:{}", conditions + 6)
    }
}

/// Whether `a` and `b` ask the same derivative at the same instant for the same value.
pub(crate) fn same_point_condition(a: &Condition, b: &Condition) -> bool {
    match (&a.functional, &b.functional) {
        (
            Functional::Point { tau, order },
            Functional::Point {
                tau: tau_b,
                order: order_b,
            },
        ) => tau == tau_b && order == order_b && a.target == b.target,
        _ => false,
    }
}

/// The conditions of a rest-to-rest move of `mv` designed on `plant` (T7.6): `y^(j)` vanishes
/// at τ = 0 and 1 for `j = 0..=deg P` (α, α', α'' for the single pendulum (T2.4)), the cart
/// arrives at rest (T2.5) and at `d` (T2.6).
pub fn move_conditions(plant: &(impl Plant + ?Sized), mv: &Move) -> Vec<Condition> {
    let flat = plant.flat();
    let stiffness = flat.accel[0] * mv.tf() * mv.tf();
    let mut c = Condition::vanishing_at_ends_of(flat.output, 0..flat.degree() + 1);
    c.push(Condition::integral(
        "cart_velocity(tf)",
        Weight::One,
        0,
        0.0,
    ));
    c.push(Condition::integral(
        "cart_position(tf)",
        Weight::OneMinusTau,
        0,
        mv.d() / stiffness,
    ));
    c
}

/// Rejects a plant and move whose design double precision cannot compute: the flat
/// operator's `a_0` (σω² for a pendulum, so 1e-308 m is a valid length but not a design) and
/// `|a_0| tf²` (ω² tf²) must be normal, finite numbers; a typed numerical error (exit 4 in the
/// CLI) rather than a motion that misses its ends.
pub fn check_representable(plant: &(impl Plant + ?Sized), mv: &Move) -> Result<(), CoreError> {
    let a0 = plant
        .flat()
        .accel
        .first()
        .copied()
        .unwrap_or(f64::NAN)
        .abs();
    let s = a0 * mv.tf() * mv.tf();
    for (name, v) in [("a_0 (g/l for a pendulum)", a0), ("a_0 tf² (ω² tf²)", s)] {
        if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
            return Err(CoreError::Numerical(format!(
                "{name} = {v:e} is out of double precision's range ({}, tf = {:e} s)",
                plant.describe(),
                mv.tf()
            )));
        }
    }
    Ok(())
}

/// A linear design problem: plant model, move, ansatz, extra conditions, objective.
///
/// ```
/// use sta_core::{bases::Polynomial, CartMotion, LinearDesign, Move, Pendulum};
/// let p = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
/// let end = p.cart(6.0);
/// assert!((end.position - 2.0).abs() < 1e-12 && end.velocity == 0.0);
/// // the paper's slow-limit peak speed (315/128) d/tf is reached at tf/2 as ω tf grows; here
/// // it is modified by the α term only slightly
/// assert!(p.cart(3.0).velocity > 0.0);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Clone)]
pub struct LinearDesign {
    plant: Arc<dyn Plant>,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    extra: Vec<Condition>,
    objective: Option<Arc<dyn Objective>>,
    /// A start and end other than rest at 0 and rest at d, with the move's conditions for it.
    boundary: Option<(Boundary, Vec<Condition>)>,
}

impl LinearDesign {
    /// The rest-to-rest design of `mv` on `plant` (a [`Pendulum`](crate::Pendulum), a
    /// [`Chain`](crate::Chain), any [`Plant`]) in `ansatz`.
    pub fn new(plant: impl Plant + 'static, mv: Move, ansatz: impl Ansatz + 'static) -> Self {
        Self::shared(Arc::new(plant), mv, Arc::new(ansatz))
    }

    /// As [`LinearDesign::new`], for an ansatz already shared.
    pub fn with_shared_ansatz(
        plant: impl Plant + 'static,
        mv: Move,
        ansatz: Arc<dyn Ansatz>,
    ) -> Self {
        Self::shared(Arc::new(plant), mv, ansatz)
    }

    /// As [`LinearDesign::new`], for a plant and an ansatz already shared.
    pub fn shared(plant: Arc<dyn Plant>, mv: Move, ansatz: Arc<dyn Ansatz>) -> Self {
        Self {
            plant,
            mv,
            ansatz,
            extra: Vec::new(),
            objective: None,
            boundary: None,
        }
    }

    /// From `boundary.start` to `boundary.end` instead of rest at 0 to rest at d
    /// (`docs/theory.md` §12.1): the move's conditions keep their functionals and take the
    /// boundary's targets ([`Boundary::conditions`]); the motion starts at `start.x` with
    /// `start.v`. An error when the plant's state at an end does not fix its flat output.
    pub fn with_boundary(mut self, boundary: Boundary) -> Result<Self, CoreError> {
        boundary.validate(self.plant.coordinates())?;
        let conditions = boundary.conditions(&*self.plant, self.mv.tf())?;
        self.boundary = Some((boundary, conditions));
        Ok(self)
    }

    /// The start and end states, when not rest to rest.
    pub fn boundary(&self) -> Option<&Boundary> {
        self.boundary.as_ref().map(|b| &b.0)
    }

    /// Adds a condition (e.g. a robustness condition (T4.8)).
    pub fn with_condition(mut self, condition: Condition) -> Self {
        self.extra.push(condition);
        self
    }

    /// Adds conditions.
    pub fn with_conditions(mut self, conditions: impl IntoIterator<Item = Condition>) -> Self {
        self.extra.extend(conditions);
        self
    }

    /// Sets the objective for spare freedom (default: [`AccelerationEnergy`]).
    pub fn with_objective(mut self, objective: impl Objective + 'static) -> Self {
        self.objective = Some(Arc::new(objective));
        self
    }

    /// The design model.
    pub fn plant(&self) -> &Arc<dyn Plant> {
        &self.plant
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// The objective set with [`LinearDesign::with_objective`], if any (the default is
    /// [`AccelerationEnergy`]).
    pub fn objective(&self) -> Option<&Arc<dyn Objective>> {
        self.objective.as_ref()
    }

    /// The user's extra conditions.
    pub fn extra_conditions(&self) -> &[Condition] {
        &self.extra
    }

    /// A basis with room for this design's conditions ([`roomy_basis`]): those of the move and
    /// the user's, since a Bernstein basis has none of its own and meets none identically.
    pub fn roomy_basis(&self) -> String {
        roomy_basis(move_conditions(&*self.plant, &self.mv).len() + self.extra.len())
    }

    /// Every condition, in order: the move's, the ansatz's, the user's.
    pub fn conditions(&self) -> Vec<Condition> {
        let mut c = match &self.boundary {
            Some((_, conditions)) => conditions.clone(),
            None => move_conditions(&*self.plant, &self.mv),
        };
        c.extend(self.ansatz.extra_conditions());
        c.extend(self.extra.iter().cloned());
        c
    }

    /// The linear system `A c = b` of all conditions.
    pub fn system(&self) -> LinearSystem {
        LinearSystem::assemble(&*self.ansatz, &self.conditions())
    }

    /// Solves the design: unique when the conditions fix every coefficient, otherwise the
    /// minimiser of the objective among the solutions.
    pub fn solve(&self) -> Result<Protocol, CoreError> {
        check_representable(&*self.plant, &self.mv)?;
        let conditions = self.conditions();
        let system = LinearSystem::assemble(&*self.ansatz, &conditions);
        let red = system.reduce()?;
        let (c, objective) = if red.free() > 0 {
            let objective: Arc<dyn Objective> = self
                .objective
                .clone()
                .unwrap_or_else(|| Arc::new(AccelerationEnergy));
            let q = objective.hessian(&self.kinematics(), &*self.ansatz);
            let c = red.conditioned_for(&q)?.minimise(&q)?;
            let value = c.dot(&(&q * &c));
            (c, Some((objective.name(), value)))
        } else {
            (red.particular.clone(), None)
        };
        if let Err(e) = red.check_dropped(&system, &c) {
            let n = self.ansatz.len();
            // an ansatz's own point conditions may repeat the move's (poly:11 pins α''' and
            // α'''' at the ends, which a double pendulum's move asks of z already): a repeat is
            // not another independent condition
            let repeats = conditions
                .iter()
                .enumerate()
                .filter(|(i, c)| conditions[..*i].iter().any(|e| same_point_condition(e, c)))
                .count();
            let independent_asked = conditions.len() - red.identically_met.len() - repeats;
            if red.free() == 0 && independent_asked > n {
                // the conditions that do not fit: the user's, or those of the move beyond the
                // ansatz's size (a chain's move has 4N + 4; a basis sized for a single
                // pendulum's eight has no room for them)
                let extra: Vec<String> = if self.extra.is_empty() {
                    conditions[n..].iter().map(|c| c.name.clone()).collect()
                } else {
                    self.extra.iter().map(|c| c.name.clone()).collect()
                };
                return Err(CoreError::NotEnoughFreedom {
                    ansatz: self.ansatz.name(),
                    coefficients: n,
                    conditions: independent_asked,
                    extra: extra.join(", "),
                    suggestion: self.roomy_basis(),
                });
            }
            return Err(e);
        }
        if c.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::Numerical(
                "the solution has non-finite coefficients".into(),
            ));
        }
        let report = SolveReport::new(&system, &red, &c, objective);
        let protocol = Protocol::from_coefficients(
            self.plant.clone(),
            self.mv,
            self.ansatz.clone(),
            c.iter().copied().collect(),
            report,
        );
        // the residuals above are those of the solve; the motion as evaluated must hold too
        match &self.boundary {
            None => {
                crate::motion::verify_end_conditions(&protocol, self.mv.d())?;
                Ok(protocol)
            }
            Some((b, _)) => {
                let target = |name: &str| {
                    conditions
                        .iter()
                        .rev()
                        .find(|c| c.name == name)
                        .map_or(0.0, |c| c.target)
                };
                let targets = [target("cart_velocity(tf)"), target("cart_position(tf)")];
                let protocol = protocol.between(b, targets);
                verify_boundary(&protocol, b)?;
                Ok(protocol)
            }
        }
    }

    /// The linear kinematics of this design's plant and move.
    fn kinematics(&self) -> Kinematics {
        Kinematics::new(&*self.plant, &self.mv)
    }
}

/// Checks that the motion as evaluated reaches `b.end`'s cart position and velocity, to the
/// move's own scales (the solve's residuals are those of the conditions, not of the motion).
fn verify_boundary(motion: &Protocol, b: &Boundary) -> Result<(), CoreError> {
    use crate::motion::CartMotion;
    let tf = motion.duration();
    let before = motion.cart(f64::from_bits(tf.to_bits() - 1));
    let scale_x = b.displacement().abs() + b.start.v.abs() * tf + b.end.v.abs() * tf;
    let scale_v = b.start.v.abs() + b.end.v.abs() + scale_x / tf;
    let checks = [
        (
            "x0(tf)",
            before.position,
            b.end.x,
            scale_x.max(b.end.x.abs()),
        ),
        ("x0'(tf)", before.velocity, b.end.v, scale_v),
    ];
    for (name, got, want, scale) in checks {
        let within = (got - want).abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE);
        if !within {
            return Err(CoreError::Numerical(format!(
                "the design misses its end state: {name} = {got:e} instead of {want:e}"
            )));
        }
    }
    Ok(())
}
