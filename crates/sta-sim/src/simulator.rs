//! The exact simulator for any [`Plant`]: its equations of motion driven by a prescribed cart
//! motion — the single pendulum (T1.1), the N-link chain (T7.1), any user plant — integrated by
//! an adaptive Runge–Kutta method (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5), directly
//! in the coordinates q or in the deviation η = q − q_r from the design's reference (T6.1); the
//! linear model (T1.2) / (T7.3) for comparison; and the figures (`docs/theory.md` §3, §6, (T7.8)).
//!
//! [`Method::Dop853`] runs the crate's own DOP853 ([`crate::dop853`]) on the state `[q, q']` of
//! fixed size `2n` (one monomorphised copy per number of coordinates n ≤
//! [`MAX_COORDINATES`]), time as the independent variable. [`Method::Dopri5`] and
//! [`Method::Dop853OdeSolvers`] run `ode_solvers` 0.6.2 on a dynamic-size state with time carried
//! as its last component (`t' = 1`) rather than read from the solver's abscissa: its DOP853
//! evaluates the twelfth stage at the wrong time for a right-hand side that depends on `t` (the
//! regression test `dop853_time_dependence_upstream` shows it).
//!
//! Only final figures are kept, no trajectory unless a trace is asked for: the tracker
//! (`tracker.rs`) watches every accepted step; the models (`models.rs`) are the right-hand sides;
//! `run.rs` integrates one of them. The generic entry points hand the motion and the plant to
//! bodies on trait objects ([`sta_core::AsCartMotion`], [`sta_core::AsPlant`]), so the
//! integrators are compiled here once rather than for every caller's types.

use sta_core::{Boundary, CartMotion, Kernel, Plant, MAX_COORDINATES};

use crate::ends::Ends;
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::force::{self, ForceOf, StepLog};
use crate::force_law::DesignedForce;
use crate::hoist::Models;
use crate::models::{ChainModel, Exact, Linear, PendulumModel};
use crate::outcome::{LinearOutcome, LinkTrace, Outcome, Trace};
use crate::run::{growth_rate, integrate, run_exact, How};
use crate::settings::{ErrorControl, Formulation, SimSettings};
use crate::tracker::{Samples, Tracker};

/// Validates any [`CartMotion`] on any [`Plant`].
///
/// ```
/// use sta_core::{bases::Polynomial, Chain, LinearDesign, Move, Orientation, Pendulum};
/// use sta_sim::{SimSettings, Simulator};
///
/// let pendulum = Pendulum::new(10.0)?;
/// let protocol = LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
/// let sim = Simulator::new(SimSettings::default().rtol(1e-12))?;
/// let out = sim.simulate(&protocol, &pendulum)?;
/// let theta = out.fictitious_angle_deg().unwrap();
/// assert!((theta - 0.381099).abs() < 1e-5); // the paper's Fig. 3 case
///
/// // a hanging double pendulum (crane hook and load) under its unique design, through `dyn Plant`
/// let crane = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
/// let mv = Move::new(2.0, 3.0)?;
/// let design = LinearDesign::new(crane.clone(), mv, Polynomial::new(11)?).solve()?;
/// let plant: &dyn sta_core::Plant = &crane;
/// let out = sim.simulate(&design, plant)?;
/// assert_eq!(out.links.len(), 2);
/// assert!((out.fictitious_angle_deg().unwrap() - 0.27).abs() < 0.01);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulator {
    settings: SimSettings,
    /// The start every run begins at and the end it is judged against (rest by default).
    ends: Ends,
}

/// Calls `$self.$f::<N, 2N>($args)` for the plant's number of coordinates `$n` (1..=8).
macro_rules! by_size {
    ($n:expr, $self:ident . $f:ident ( $($arg:expr),* )) => {
        match $n {
            1 => $self.$f::<2, _, _>($($arg),*),
            2 => $self.$f::<4, _, _>($($arg),*),
            3 => $self.$f::<6, _, _>($($arg),*),
            4 => $self.$f::<8, _, _>($($arg),*),
            5 => $self.$f::<10, _, _>($($arg),*),
            6 => $self.$f::<12, _, _>($($arg),*),
            7 => $self.$f::<14, _, _>($($arg),*),
            8 => $self.$f::<16, _, _>($($arg),*),
            n => Err(SimError::InvalidInput {
                name: "coordinates",
                value: n as f64,
                reason: "a plant needs 1 to 8 coordinates",
            }),
        }
    };
}

impl Simulator {
    /// A simulator with checked settings.
    pub fn new(settings: SimSettings) -> Result<Self, SimError> {
        settings.validate()?;
        Ok(Self {
            settings,
            ends: Ends::default(),
        })
    }

    /// The same simulator with every run (exact, linear, trace, force) started at
    /// `boundary.start`'s link angles and rates and judged against `boundary.end`
    /// (`docs/theory.md` (T12.8)–(T12.9)): [`Outcome::end_state_error`] and
    /// [`LinearOutcome::end_state_error`] are reported, and Θ and the excitation are measured
    /// of the final state's deviation from the end state. The cart's own start (x, v, a) is
    /// the motion's: a design between the boundary's states starts there.
    ///
    /// ```
    /// use sta_core::{bases::Polynomial, Boundary, LinearDesign, Move, Pendulum};
    /// use sta_sim::{SimSettings, Simulator};
    ///
    /// let pendulum = Pendulum::new(5.0)?.with_orientation(sta_core::Orientation::Hanging);
    /// let mv = Move::new(10.0, 8.0)?;
    /// let mut b = Boundary::rest_to_rest(&mv);
    /// b.start.theta = vec![5f64.to_radians()];
    /// b.start.omega = vec![-3f64.to_radians()];
    /// let design = LinearDesign::new(pendulum, mv, Polynomial::paper()).with_boundary(b.clone())?.solve()?;
    /// let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-15))?.between(&b)?;
    /// let lin = sim.simulate_linear(&design, &pendulum)?;
    /// assert!(lin.end_state_error.unwrap().max_link() < 1e-10);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn between(mut self, boundary: &Boundary) -> Result<Self, SimError> {
        self.ends = Ends::of(boundary)?;
        Ok(self)
    }

    /// The start state's link angles and rates for a plant of `n` coordinates (rad, rad/s).
    fn start(&self, n: usize) -> Result<(&[f64], &[f64]), SimError> {
        if !self.ends.fits(n) {
            return Err(SimError::InvalidInput {
                name: "boundary",
                value: n as f64,
                reason: "gives more link angles or rates than the plant has coordinates",
            });
        }
        let n = n.min(MAX_COORDINATES);
        Ok((&self.ends.q0[..n], &self.ends.qd0[..n]))
    }

    /// The settings.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// The formulation a run of `motion` on `plant` integrates: [`Formulation::Auto`] resolved
    /// (deviation for a motion whose reference is exact, evaluated from a formula and fits the
    /// plant; direct otherwise).
    pub fn formulation<M, P>(&self, motion: &M, plant: &P) -> Formulation
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        match self.settings.formulation {
            Formulation::Auto => {
                if motion.reference_is_exact()
                    && !motion.reference_is_sampled()
                    && motion.plant().coordinates() == plant.coordinates()
                {
                    Formulation::Deviation
                } else {
                    Formulation::Direct
                }
            }
            f => f,
        }
    }

    /// What the tolerances of a run of `motion` on `plant` bound: [`ErrorControl::Auto`]
    /// resolved (the final state for an exact-model design in the direct form, each step
    /// otherwise).
    pub fn error_control<M, P>(&self, motion: &M, plant: &P) -> ErrorControl
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        match self.settings.error_control {
            ErrorControl::Auto => {
                if motion.reference_is_exact()
                    && self.formulation(motion, plant) == Formulation::Direct
                {
                    ErrorControl::Final
                } else {
                    ErrorControl::Step
                }
            }
            c => c,
        }
    }

    /// Simulates the exact model from the start state (rest unless
    /// [`between`](Simulator::between) gave one) and returns the final figures.
    pub fn simulate<M, P>(&self, motion: &M, plant: &P) -> Result<Outcome, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        let (q0, qd0) = self.start(plant.coordinates())?;
        self.simulate_from(motion, plant, q0, qd0)
    }

    /// Simulates the exact model from `q(0) = q0`, `q'(0) = qd0` (one entry per coordinate;
    /// rad, rad/s for angles).
    pub fn simulate_from<M, P>(
        &self,
        motion: &M,
        plant: &P,
        q0: &[f64],
        qd0: &[f64],
    ) -> Result<Outcome, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        self.simulate_from_dyn(motion.as_cart_motion(), plant.as_plant(), q0, qd0)
    }

    /// [`simulate_from`](Simulator::simulate_from) on trait objects: the one compiled body.
    fn simulate_from_dyn(
        &self,
        motion: &dyn CartMotion,
        plant: &dyn Plant,
        q0: &[f64],
        qd0: &[f64],
    ) -> Result<Outcome, SimError> {
        if let Some(rope) = motion.rope() {
            return self
                .hoisting(motion, rope, plant, (q0, qd0), &[], Models::Exact)
                .map(|r| r.0);
        }
        let n = plant.coordinates();
        let (mut out, _, _) = by_size!(
            n,
            self.exact_run(motion, plant, q0, qd0, None, &self.settings)
        )?;
        if self.settings.error_estimate {
            let s = &self.settings;
            let tight = SimSettings {
                rtol: (s.rtol / 100.0).max(1e-15),
                // the tighter run may go below MIN_ATOL, not beyond what it can reach
                atol: (s.atol / 100.0).max(crate::settings::MIN_ATOL / 100.0),
                max_steps: s.max_steps.saturating_mul(4),
                ..*s
            };
            let (fine, _, _) = by_size!(n, self.exact_run(motion, plant, q0, qd0, None, &tight))?;
            out.theta_error_estimate_deg =
                match (out.fictitious_angle_deg(), fine.fictitious_angle_deg()) {
                    (Some(a), Some(b)) => Some((a - b).abs()),
                    _ => None,
                };
        }
        Ok(out)
    }

    /// Simulates the exact and the linear model from rest and samples both at `samples ≥ 2`
    /// evenly spaced instants of `[0, tf]` (interpolated within each step, error O(h⁶)).
    pub fn trace<M, P>(
        &self,
        motion: &M,
        plant: &P,
        samples: usize,
    ) -> Result<(Outcome, LinearOutcome, Trace), SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        let tf = motion.duration();
        let count = samples.max(2);
        let grid: Vec<f64> = (0..count)
            .map(|i| tf * i as f64 / (count - 1) as f64)
            .collect();
        self.trace_at(motion, plant, &grid)
    }

    /// As [`trace`](Simulator::trace), sampled at the given `instants` (s, increasing, in
    /// `[0, tf]`: a drive's time grid, whose last step may be short).
    pub fn trace_at<M, P>(
        &self,
        motion: &M,
        plant: &P,
        instants: &[f64],
    ) -> Result<(Outcome, LinearOutcome, Trace), SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        self.trace_at_dyn(motion.as_cart_motion(), plant.as_plant(), instants)
    }

    /// [`trace_at`](Simulator::trace_at) on trait objects: the one compiled body.
    fn trace_at_dyn(
        &self,
        motion: &dyn CartMotion,
        plant: &dyn Plant,
        instants: &[f64],
    ) -> Result<(Outcome, LinearOutcome, Trace), SimError> {
        let tf = motion.duration();
        let increasing = instants.windows(2).all(|w| w[0] < w[1]);
        let within = instants.first().is_some_and(|&t| t >= 0.0)
            && instants.last().is_some_and(|&t| t <= tf);
        if !(increasing && within) {
            return Err(SimError::InvalidInput {
                name: "trace instants",
                value: instants.len() as f64,
                reason: "must increase within [0, tf]",
            });
        }
        let grid = instants;
        if let Some(rope) = motion.rope() {
            return self.hoisting(motion, rope, plant, (&[], &[]), grid, Models::Both);
        }
        let n = plant.coordinates();
        let (q0, qd0) = self.start(n)?;
        let (mut outcome, exact, _) = by_size!(
            n,
            self.exact_run(motion, plant, q0, qd0, Some(grid), &self.settings)
        )?;
        if self.settings.error_estimate {
            outcome.theta_error_estimate_deg =
                self.simulate(motion, plant)?.theta_error_estimate_deg;
        }
        let (linear, lin) = by_size!(n, self.linear_run(motion, plant, Some(grid)))?;
        let (exact, lin) = (exact.unwrap_or_default(), lin.unwrap_or_default());
        let len = exact.t.len();
        let links: Vec<LinkTrace> = (0..n)
            .map(|i| LinkTrace {
                theta: exact.q[i].clone(),
                theta_dot: exact.qd[i].clone(),
                theta_linear: lin.q[i].iter().take(len).copied().collect(),
                theta_linear_dot: lin.qd[i].iter().take(len).copied().collect(),
            })
            .collect();
        let (force_n, force_linear_n) = if plant.cart_force_model().is_some() {
            let series = |of: ForceOf, len: usize, q: &[Vec<f64>], qd: &[Vec<f64>]| {
                (0..len)
                    .map(|j| {
                        let (mut a, mut b) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                        for i in 0..n {
                            a[i] = q[i][j];
                            b[i] = qd[i][j];
                        }
                        force::force_at(plant, motion, of, exact.t[j], &a[..n], &b[..n]).0
                    })
                    .collect::<Vec<f64>>()
            };
            let of = ForceOf::Exact { deviation: false };
            let len_lin = lin.t.len().min(len);
            (
                series(of, len, &exact.q, &exact.qd),
                series(ForceOf::Linear, len_lin, &lin.q, &lin.qd),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        let first = links.first().cloned().unwrap_or_default();
        let trace = Trace {
            force_n,
            force_linear_n,
            t: exact.t,
            theta: first.theta,
            theta_dot: first.theta_dot,
            theta_linear: first.theta_linear,
            theta_linear_dot: first.theta_linear_dot,
            links,
        };
        Ok((outcome, linear, trace))
    }

    /// The force that realises `motion` on `plant`'s exact model (T10.20), as a function of
    /// time on the exact run's dense output ([`DesignedForce`]): the input of
    /// [`simulate_force_driven`](Simulator::simulate_force_driven) and the `f_n` series of an
    /// export. [`SimError::NoCartMass`] when the plant's cart has no mass.
    pub fn designed_force<'a, M, P>(
        &self,
        motion: &'a M,
        plant: &'a P,
    ) -> Result<DesignedForce<'a, M, P>, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        if motion.rope().is_some() {
            return Err(SimError::Hoisting {
                what: "has no cart with a mass to drive by a force",
            });
        }
        if plant.cart_force_model().is_none() {
            return Err(SimError::NoCartMass);
        }
        let (outcome, log) = self.force_log(motion.as_cart_motion(), plant.as_plant())?;
        Ok(DesignedForce {
            motion,
            plant,
            log,
            deviation: outcome.formulation == Formulation::Deviation,
            duration: outcome.fell_at.unwrap_or(motion.duration()),
        })
    }

    /// Simulates the linear model (T1.2) / (T7.3) of `plant` from the start state (rest unless
    /// [`between`](Simulator::between) gave one; the linear model's coordinates start at the
    /// angles themselves, q = θ).
    pub fn simulate_linear<M, P>(&self, motion: &M, plant: &P) -> Result<LinearOutcome, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        self.simulate_linear_dyn(motion.as_cart_motion(), plant.as_plant())
    }

    /// The exact run from the start state with its log of the steps (for the force), on trait
    /// objects.
    fn force_log(
        &self,
        motion: &dyn CartMotion,
        plant: &dyn Plant,
    ) -> Result<(Outcome, StepLog), SimError> {
        let n = plant.coordinates();
        let (q0, qd0) = self.start(n)?;
        let (outcome, _, log) = by_size!(
            n,
            self.exact_run(motion, plant, q0, qd0, None, &self.settings)
        )?;
        Ok((outcome, log.ok_or(SimError::NoCartMass)?))
    }

    /// [`simulate_linear`](Simulator::simulate_linear) on trait objects: the one compiled body.
    fn simulate_linear_dyn(
        &self,
        motion: &dyn CartMotion,
        plant: &dyn Plant,
    ) -> Result<LinearOutcome, SimError> {
        if let Some(rope) = motion.rope() {
            return self
                .hoisting(motion, rope, plant, (&[], &[]), &[], Models::Linear)
                .map(|r| r.1);
        }
        by_size!(plant.coordinates(), self.linear_run(motion, plant, None)).map(|r| r.0)
    }

    /// A hoisting move (`docs/theory.md` §11.1): the crane with the rope's length prescribed
    /// (`crate::hoist`), from rest only, sampled at `instants`, on the `models` asked for.
    fn hoisting(
        &self,
        motion: &dyn CartMotion,
        rope: &sta_core::HoistProfile,
        plant: &dyn Plant,
        (q0, qd0): (&[f64], &[f64]),
        instants: &[f64],
        models: Models,
    ) -> Result<(Outcome, LinearOutcome, Trace), SimError> {
        if q0.iter().chain(qd0).any(|&v| v != 0.0) {
            return Err(SimError::Hoisting {
                what: "starts from rest only",
            });
        }
        crate::hoist::simulator_run(motion, rope, plant, &self.settings, instants, models)
    }

    /// One exact run on the state of size `D = 2n`.
    fn exact_run<const D: usize, M, P>(
        &self,
        motion: &M,
        plant: &P,
        q0: &[f64],
        qd0: &[f64],
        grid: Option<&[f64]>,
        settings: &SimSettings,
    ) -> Result<(Outcome, Option<Samples>, Option<StepLog>), SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        let n = D / 2;
        if q0.len() != n || qd0.len() != n {
            return Err(SimError::InvalidInput {
                name: "initial state",
                value: q0.len().min(qd0.len()) as f64,
                reason: "needs one angle and one rate per coordinate of the plant",
            });
        }
        if q0.iter().chain(qd0).any(|v| !v.is_finite()) {
            return Err(SimError::InvalidInput {
                name: "initial state",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        let formulation = self.formulation(motion, plant);
        let deviation = formulation == Formulation::Deviation;
        let error_control = self.error_control(motion, plant);
        let how = How {
            formulation,
            error_control,
            growth: match error_control {
                ErrorControl::Final => growth_rate(plant),
                _ => 0.0,
            },
        };
        if deviation && motion.plant().coordinates() != n {
            return Err(SimError::ReferenceMismatch {
                reference: motion.plant().coordinates(),
                plant: n,
            });
        }
        let ends = &self.ends;
        macro_rules! compiled {
            ($model:ident, $kernel:expr $(, $n:literal)?) => {{
                let kernel = $kernel;
                return if deviation {
                    let model = $model::<M, $($n,)? true> { motion, kernel };
                    run_exact::<D, _, _, _>(&model, motion, plant, q0, qd0, grid, settings, how, ends)
                } else {
                    let model = $model::<M, $($n,)? false> { motion, kernel };
                    run_exact::<D, _, _, _>(&model, motion, plant, q0, qd0, grid, settings, how, ends)
                };
            }};
        }
        match plant.kernel() {
            Some(Kernel::Pendulum(k)) if n == 1 => compiled!(PendulumModel, k),
            Some(Kernel::Chain2(k)) if n == 2 => compiled!(ChainModel, k, 2),
            Some(Kernel::Chain3(k)) if n == 3 => compiled!(ChainModel, k, 3),
            _ => {}
        }
        let model = Exact {
            motion,
            plant,
            deviation,
            n,
        };
        run_exact::<D, _, _, _>(&model, motion, plant, q0, qd0, grid, settings, how, ends)
    }

    /// One linear run on the state of size `D = 2n`.
    fn linear_run<const D: usize, M, P>(
        &self,
        motion: &M,
        plant: &P,
        grid: Option<&[f64]>,
    ) -> Result<(LinearOutcome, Option<Samples>), SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized,
    {
        let n = D / 2;
        let model = Linear { motion, plant, n };
        let (q0, qd0) = self.start(n)?;
        let mut tracker = Tracker::new(&model, q0, qd0, grid);
        if plant.cart_force_model().is_some() {
            tracker.log = Some(StepLog::new(n));
        }
        integrate::<D, _>(&model, &mut tracker, motion.duration(), &self.settings, 0.0)?;
        let (q, qd) = tracker.final_state();
        let (dq, dqd) = self.ends.relative(&q[..n], &qd[..n]);
        let energy = plant.excitation_energy(&dq[..n], &dqd[..n]);
        if !energy.is_finite() {
            return Err(SimError::NonFinite { t: tracker.last_t });
        }
        let outcome = LinearOutcome {
            theta_final: q[0],
            theta_dot_final: qd[0],
            end_state_error: self.ends.error(motion, &q[..n], &qd[..n]),
            fictitious: FictitiousAngle::of_plant(plant, &dq[..n], &dqd[..n]),
            links: tracker.links(&q, &qd),
            excitation_energy: energy,
            force: tracker.log.as_ref().and_then(|log| {
                force::figures(plant, motion, ForceOf::Linear, log, motion.duration())
            }),
        };
        Ok((outcome, tracker.samples.take()))
    }
}
