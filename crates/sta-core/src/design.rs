//! The linear invariant-based design: conditions of a rest-to-rest move (T2.4)–(T2.6), plus
//! the ansatz's own and the user's, solved by the generic builder (T4.3) with an objective for
//! any spare freedom (T4.4).

use std::sync::Arc;

use crate::ansatz::Ansatz;
use crate::builder::LinearSystem;
use crate::condition::{Condition, Weight};
use crate::error::CoreError;
use crate::kinematics::Kinematics;
use crate::movement::Move;
use crate::objective::{AccelerationEnergy, Objective};
use crate::pendulum::Pendulum;
use crate::protocol::{Protocol, SolveReport};

/// A basis with room for extra conditions, suggested when one without room is asked for more.
pub const ROOMY_BASIS: &str = "bernstein:16";

/// The eight conditions of a rest-to-rest move of `mv` designed on `pendulum`:
/// α, α', α'' vanish at τ = 0 and 1 (T2.4), the cart arrives at rest (T2.5) and at `d` (T2.6).
pub fn move_conditions(pendulum: &Pendulum, mv: &Move) -> Vec<Condition> {
    let stiffness = Kinematics::new(pendulum, mv).stiffness();
    let mut c = Condition::vanishing_at_ends(0..3);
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

/// Sets to exactly zero the coefficients that homogeneous conditions force to zero one at a
/// time — a row with target 0 whose only column not yet known to vanish is `k` forces
/// `c_k = 0` (a Bernstein basis: α(1) = c_N, then α'(1) ∝ c_N − c_{N−1}, …; monomials: α(0),
/// α'(0), α''(0)) — when the solve left them at rounding level (1e-9 of the largest). The
/// solve leaves them at ε·|c|, which for ω tf ≪ 1 (|c| ~ d/(ω tf)²) is not small against d.
fn structural_zeros(
    system: &LinearSystem,
    mut c: nalgebra::DVector<f64>,
) -> nalgebra::DVector<f64> {
    let (a, b) = (system.matrix(), system.rhs());
    let n = c.len();
    let mut zero = vec![false; n];
    loop {
        let mut changed = false;
        for i in 0..a.nrows() {
            if b[i] != 0.0 {
                continue;
            }
            let mut open = (0..n).filter(|&k| a[(i, k)] != 0.0 && !zero[k]);
            if let (Some(k), None) = (open.next(), open.next()) {
                zero[k] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let scale = c.amax();
    if zero
        .iter()
        .zip(c.iter())
        .all(|(&z, v)| !z || v.abs() <= 1e-9 * scale)
    {
        for (k, &z) in zero.iter().enumerate() {
            if z {
                c[k] = 0.0;
            }
        }
    }
    c
}

/// A linear design problem: pendulum model, move, ansatz, extra conditions, objective.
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
    pendulum: Pendulum,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    extra: Vec<Condition>,
    objective: Option<Arc<dyn Objective>>,
}

impl LinearDesign {
    /// The rest-to-rest design of `mv` on `pendulum` in `ansatz`.
    pub fn new(pendulum: Pendulum, mv: Move, ansatz: impl Ansatz + 'static) -> Self {
        Self::with_shared_ansatz(pendulum, mv, Arc::new(ansatz))
    }

    /// As [`LinearDesign::new`], for an ansatz already shared.
    pub fn with_shared_ansatz(pendulum: Pendulum, mv: Move, ansatz: Arc<dyn Ansatz>) -> Self {
        Self {
            pendulum,
            mv,
            ansatz,
            extra: Vec::new(),
            objective: None,
        }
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
    pub fn pendulum(&self) -> &Pendulum {
        &self.pendulum
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// The user's extra conditions.
    pub fn extra_conditions(&self) -> &[Condition] {
        &self.extra
    }

    /// Every condition, in order: the move's, the ansatz's, the user's.
    pub fn conditions(&self) -> Vec<Condition> {
        let mut c = move_conditions(&self.pendulum, &self.mv);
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
        // ω² = g/l and ω² tf² must be representable: 1e-308 m or tf = 1e308 s are valid
        // numbers but not designs that double precision can compute
        let (w2, s) = (self.pendulum.omega2(), self.kinematics().stiffness());
        for (name, v) in [("g/l", w2), ("ω² tf²", s.abs())] {
            if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
                return Err(CoreError::Numerical(format!(
                    "{name} = {v:e} is out of double precision's range (l = {:e} m, g = {:e} m/s^2, tf = {:e} s)",
                    self.pendulum.l(),
                    self.pendulum.g(),
                    self.mv.tf()
                )));
            }
        }
        let conditions = self.conditions();
        let system = LinearSystem::assemble(&*self.ansatz, &conditions);
        let red = system.reduce()?;
        let (c, objective) = if red.free() > 0 {
            let objective: Arc<dyn Objective> = self
                .objective
                .clone()
                .unwrap_or_else(|| Arc::new(AccelerationEnergy));
            let q = objective.hessian(&self.kinematics(), &*self.ansatz);
            let c = red.minimise(&q)?;
            let value = c.dot(&(&q * &c));
            (c, Some((objective.name(), value)))
        } else {
            (red.particular.clone(), None)
        };
        if let Err(e) = red.check_dropped(&system, &c) {
            let n = self.ansatz.len();
            let independent_asked = conditions.len() - red.identically_met.len();
            if red.free() == 0 && !self.extra.is_empty() && independent_asked > n {
                return Err(CoreError::NotEnoughFreedom {
                    ansatz: self.ansatz.name(),
                    coefficients: n,
                    conditions: independent_asked,
                    extra: self
                        .extra
                        .iter()
                        .map(|c| c.name.clone())
                        .collect::<Vec<_>>()
                        .join(", "),
                    suggestion: ROOMY_BASIS.into(),
                });
            }
            return Err(e);
        }
        if c.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::Numerical(
                "the solution has non-finite coefficients".into(),
            ));
        }
        let c = structural_zeros(&system, c);
        let report = SolveReport::new(&system, &red, &c, objective);
        let protocol = Protocol::from_coefficients(
            self.pendulum,
            self.mv,
            self.ansatz.clone(),
            c.iter().copied().collect(),
            report,
        );
        // the residuals above are those of the solve; the motion as evaluated must hold too
        crate::motion::verify_end_conditions(&protocol, self.mv.d())?;
        Ok(protocol)
    }

    fn kinematics(&self) -> Kinematics {
        Kinematics::new(&self.pendulum, &self.mv)
    }
}
