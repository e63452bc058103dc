//! Optimised designs of a motion affine in the coefficients of an ansatz, with rows of its own
//! (`docs/theory.md` (T4.4)–(T4.6) on any such map; the hoisting crane's trolley (T11.22),
//! (T11.24)–(T11.26)).
//!
//! A plant's design reaches the cart through its flat form, `x0^(q) = r_q·c` (T7.4). Other
//! motions are affine in their coefficients with rows that are not the flat form's: the
//! hoisting crane's trolley `x0^(q) = x0_a1^(q) + r_q(τ)·c` varies in time through the rope's
//! length (T11.22). An [`AffineMap`] gives those rows and offsets, and [`AffineDesign`] spends
//! the freedom its conditions leave on the same objectives under the same [`Limits`] as
//! [`OptimisedDesign`](crate::OptimisedDesign), through the same machinery: the problem's
//! assembly, cutting planes, the exchange check on the fine grid, the infeasibility diagnosis
//! naming the limit.

use std::time::Instant;

use nalgebra::DVector;
use sta_core::objective::Quadratic;
use sta_core::{Ansatz, CartMotion, CartQuantity, LinearSystem, Reduction};

use crate::error::OptimError;
use crate::exchange::LimitCheck;
use crate::limits::Limits;
use crate::measure::Samples;
use crate::objective::Objective;
use crate::problem::{Goal, Problem};
use crate::refine::{accept, refine, Parts};
use crate::report::OptimReport;
use crate::settings::OptimSettings;

/// A motion affine in the coefficients `c` of an ansatz: every bounded quantity at τ = t/tf is
/// `r(τ)·c + o(τ)`, SI units.
pub trait AffineMap {
    /// The ansatz whose coefficients the map takes.
    fn ansatz(&self) -> &dyn Ansatz;

    /// The move's duration `tf`, s.
    fn duration(&self) -> f64;

    /// The move's distance `d`, m (the scale of the track limits).
    fn distance(&self) -> f64;

    /// Writes the row `r` of the cart's `quantity` at τ into `out` (length `ansatz().len()`)
    /// and returns its offset `o(τ)` (m/s^k).
    fn cart_row(&self, quantity: CartQuantity, tau: f64, out: &mut [f64]) -> f64;

    /// Coordinates of the model that a θ-max limit bounds (0: none, and the limit is refused).
    fn coordinates(&self) -> usize {
        0
    }

    /// Writes the row of coordinate `i` at τ (rad per coefficient unit) into `out` and returns
    /// its offset (rad).
    fn coordinate_row(&self, i: usize, tau: f64, out: &mut [f64]) -> f64 {
        let _ = (i, tau);
        out.iter_mut().for_each(|v| *v = 0.0);
        0.0
    }

    /// The motion of coefficients `c`, whose cart and coordinates the finished design is
    /// checked on; its reference holds [`Self::coordinates`] coordinates.
    fn motion(&self, c: &[f64]) -> Box<dyn CartMotion>;

    /// The designed output at τ of the motion of `c` (reported as its peak).
    fn output(&self, c: &[f64], tau: f64) -> f64;
}

/// The coefficients an [`AffineDesign`] found and how.
#[derive(Debug, Clone)]
pub struct AffineSolution {
    /// The ansatz's coefficients.
    pub coefficients: Vec<f64>,
    /// Objective, limits, true peaks, solver figures (as for a plant's design).
    pub report: OptimReport,
}

/// The freedom of an [`AffineMap`]'s conditions spent on an objective under limits.
///
/// The objectives: [`Objective::AccelerationEnergy`], the quadratic `cᵀQc + 2bᵀc + e` given
/// (a QP), and [`Objective::PeakAcceleration`] (an LP in epigraph form on the map's
/// acceleration rows); [`Objective::ForceEnergy`] and a force limit need a plant's force model
/// and are refused, as θ-max is for a map without coordinates.
pub struct AffineDesign<'a> {
    map: &'a dyn AffineMap,
    system: &'a LinearSystem,
    red: &'a Reduction,
    energy: &'a Quadratic,
    objective: Objective,
    limits: Limits,
    settings: OptimSettings,
}

impl<'a> AffineDesign<'a> {
    /// The design of `map` whose admissible coefficients are those of `red` (the reduction of
    /// `system`, the conditions), with `energy` the acceleration energy as a quadratic in c
    /// (m²/s³); least acceleration energy, no limits, default settings.
    pub fn new(
        map: &'a dyn AffineMap,
        system: &'a LinearSystem,
        red: &'a Reduction,
        energy: &'a Quadratic,
    ) -> Self {
        Self {
            map,
            system,
            red,
            energy,
            objective: Objective::AccelerationEnergy,
            limits: Limits::none(),
            settings: OptimSettings::default(),
        }
    }

    /// Sets the objective.
    pub fn objective(mut self, objective: Objective) -> Self {
        self.objective = objective;
        self
    }

    /// Sets the limits.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Sets the discretisation and solver settings.
    pub fn settings(mut self, settings: OptimSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Refuses what an affine map does not take, by name.
    fn check(&self) -> Result<(), OptimError> {
        self.limits.validate()?;
        self.settings.validate()?;
        let refuse = |name: &'static str, reason: &str| OptimError::InvalidInput {
            name,
            value: "given".into(),
            reason: reason.into(),
        };
        if self.objective == Objective::ForceEnergy {
            return Err(refuse(
                "objective",
                "force-energy needs a plant whose cart has a mass",
            ));
        }
        if self.limits.f_max.is_some() {
            return Err(refuse(
                "f_max",
                "a force limit needs a plant whose cart has a mass",
            ));
        }
        if self.limits.theta_max_deg.is_some() && self.map.coordinates() == 0 {
            return Err(refuse("theta_max", "this motion has no angle to bound"));
        }
        Ok(())
    }

    /// Solves the design: the coefficients that minimise the objective under the limits, or
    /// [`OptimError::Infeasible`] naming the limits no admissible c meets.
    pub fn solve(&self) -> Result<AffineSolution, OptimError> {
        let start = Instant::now();
        self.check()?;
        let (map, red) = (self.map, self.red);
        let check = LimitCheck {
            limits: &self.limits,
            settings: &self.settings,
            d: map.distance(),
        };
        let sample = |c: &[f64]| {
            let motion = map.motion(c);
            Samples::of_motion(
                &*motion,
                &|tau| map.output(c, tau),
                None,
                self.settings.fine_points(),
            )
        };
        let mut parts = Parts::default();
        let q = &self.energy.q;
        if red.free() == 0 {
            // nothing to optimise: the one admissible c, checked against the limits
            let c = red.particular.clone();
            let samples = sample(c.as_slice());
            let broken = check.broken(&samples);
            if !broken.is_empty() {
                return Err(OptimError::Infeasible {
                    detail: format!(
                        "'{}' has no freedom left after its conditions, and its unique design \
                         breaks them; a basis with room such as bernstein:16 can be optimised \
                         under limits",
                        map.ansatz().name()
                    ),
                    limits: broken,
                    alone: true,
                });
            }
            return Ok(self.solution(c, &samples, parts, start));
        }
        red.check_dropped(self.system, &red.particular)?;
        // the conditions are homogeneous (c_p = 0): the coefficients' scale is the
        // unconstrained minimiser's
        let free = red
            .conditioned_for(q)
            .and_then(|r| r.minimise_affine(q, Some(&self.energy.b)))
            .map_or(0.0, |c| c.amax());
        let problem = Problem::affine(
            map,
            red,
            (q, &self.energy.b, self.energy.e),
            &self.settings,
            free,
        );
        let goal = match self.objective {
            Objective::PeakAcceleration => Goal::PeakAcceleration,
            _ => Goal::Quadratic,
        };
        let (c, samples) = refine(
            &self.limits,
            &self.settings,
            &problem,
            &check,
            &sample,
            goal,
            &mut parts,
        )?;
        accept(&c, &samples, &check, map.duration(), &parts)?;
        let value = match goal {
            Goal::Quadratic => self.energy.value(&c),
            Goal::PeakAcceleration => samples.peaks().peak_acceleration,
        };
        parts.objective = Some((self.objective.as_str().into(), value));
        Ok(self.solution(c, &samples, parts, start))
    }

    fn solution(
        &self,
        c: DVector<f64>,
        samples: &Samples,
        parts: Parts,
        start: Instant,
    ) -> AffineSolution {
        let (objective, objective_value) = parts.objective.unzip();
        let motion = self.map.motion(c.as_slice());
        let check = LimitCheck {
            limits: &self.limits,
            settings: &self.settings,
            d: self.map.distance(),
        };
        let report = OptimReport {
            ansatz: self.map.ansatz().name(),
            objective,
            objective_value,
            robust: false,
            limits: self.limits,
            active_limits: check.active(samples),
            coefficients: self.map.ansatz().len(),
            rank: self.red.rank(),
            free: self.red.free(),
            condition_number: self.red.condition_number,
            grid_points: self.settings.grid_points + parts.extra_points,
            grid_peak_acceleration: parts.grid_peak,
            plant: motion.plant().describe(),
            peaks: samples.peaks(),
            solver: parts.solver,
            warnings: parts.warnings,
            range: None,
            design_time_s: start.elapsed().as_secs_f64(),
        };
        AffineSolution {
            coefficients: c.iter().copied().collect(),
            report,
        }
    }
}
