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
//! Only final figures are kept — per coordinate a running maximum of |q_i| between steps, the
//! fall instant, the final state — no trajectory unless a trace is asked for. Between steps each
//! integrated coordinate is the quintic Hermite interpolant of the step (from q, q', q'' at both
//! ends). In the deviation form every reported coordinate is the total `q_r(t) + η(t)` formed at
//! its own instant (η from the interpolant, q_r from the design), never an interpolant of the
//! total across a step; its maximum on a step is found on 16 samples refined by golden-section
//! search. A fall ([`Plant::fallen`]) is located by bisection on the interpolated state.

// index loops over the coordinates, as in the equations (several arrays per index)
#![allow(clippy::needless_range_loop)]

use std::any::TypeId;

use ode_solvers::{DVector, Dop853, Dopri5, System};
use serde::Serialize;
use sta_core::{
    CartMotion, Chain, ChainDynamics, Pendulum, PendulumDynamics, Plant, MAX_COORDINATES,
};

use crate::dop853;
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::hermite::Quintic;
use crate::settings::{Formulation, Method, SimSettings};

/// The angle at which a pendulum or chain link counts as fallen (|θ| = π/2, rod horizontal).
pub const FALL_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// Twice [`MAX_COORDINATES`]: the largest state `[q, q']`.
const MAX_STATE: usize = 2 * MAX_COORDINATES;

/// Integrator statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted_steps: u32,
    /// Rejected steps.
    pub rejected_steps: u32,
}

/// The figures of one coordinate (link i of a chain, cart outward).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkOutcome {
    /// q_i at the end (rad for an angle): at `tf`, or at the fall.
    pub theta_final: f64,
    /// q_i' at the end (rad/s).
    pub theta_dot_final: f64,
    /// max |q_i| over the run (rad), between steps included (up to the fall).
    pub max_abs_theta: f64,
}

/// Final figures of an exact simulation (`docs/theory.md` §3, (T7.8)).
///
/// The top-level `theta_final`, `theta_dot_final` are those of coordinate 1 (the link at the
/// cart), `max_abs_theta` the largest over all coordinates; `links` has every coordinate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// θ_1 at the end (rad): at `tf`, or at the fall.
    pub theta_final: f64,
    /// θ_1' at the end (rad/s).
    pub theta_dot_final: f64,
    /// Θ (T3.2) / (T7.8) from the final state; out of range when the excitation exceeds the
    /// measure's range. `None` when the plant fell, or when the plant has no fictitious angle
    /// ([`Plant::excitation_range`] infinite).
    pub fictitious: Option<FictitiousAngle>,
    /// max |θ_i| over the whole run and every coordinate (rad), between steps included.
    pub max_abs_theta: f64,
    /// Time at which the plant fell ([`Plant::fallen`]: some |θ_i| reached π/2 for a pendulum
    /// or chain), if it did; the run stops there.
    pub fell_at: Option<f64>,
    /// Integrator statistics (of the run whose figures are reported).
    pub stats: Stats,
    /// Every coordinate, cart outward.
    pub links: Vec<LinkOutcome>,
    /// The energy left above the rest state at the end, per unit of total mass (J/kg): ΔE of
    /// (T7.8) divided by the total mass (for the single pendulum ½ l² θ'² + g l (1 − cos θ)).
    pub excitation_energy: f64,
    /// The formulation that was integrated ([`Formulation::Auto`] resolved).
    pub formulation: Formulation,
    /// `|Θ(rtol) − Θ(rtol/100)|` in degrees, from a second run at the tighter tolerance, when
    /// [`SimSettings::error_estimate`] is set and Θ is defined in both runs; a Θ below it is at
    /// the run's accuracy floor.
    pub theta_error_estimate_deg: Option<f64>,
}

impl Outcome {
    /// Θ in degrees when defined.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }

    /// Whether the plant fell.
    pub fn fell(&self) -> bool {
        self.fell_at.is_some()
    }

    /// Whether the excitation exceeds the range of Θ.
    pub fn out_of_range(&self) -> bool {
        matches!(self.fictitious, Some(FictitiousAngle::OutOfRange { .. }))
    }
}

/// Final state of the linear model (T1.2) / (T7.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearOutcome {
    /// θ_1,lin(tf), rad.
    pub theta_final: f64,
    /// θ_1,lin'(tf), rad/s.
    pub theta_dot_final: f64,
    /// Θ of that final state (measured with the plant's exact energy (T7.8)), degrees or out of
    /// range; `None` when the plant has no fictitious angle.
    pub fictitious: Option<FictitiousAngle>,
    /// Every coordinate, cart outward (`max_abs_theta` over the run).
    pub links: Vec<LinkOutcome>,
    /// Energy above rest at tf per unit of total mass (J/kg), of the linear model's final state.
    pub excitation_energy: f64,
}

/// The sampled series of one coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct LinkTrace {
    /// θ_i(t), rad (exact model).
    pub theta: Vec<f64>,
    /// θ_i'(t), rad/s.
    pub theta_dot: Vec<f64>,
    /// θ_i,lin(t), rad (linear model).
    pub theta_linear: Vec<f64>,
    /// θ_i,lin'(t), rad/s.
    pub theta_linear_dot: Vec<f64>,
}

/// A sampled trajectory of the exact and linear models.
///
/// `theta`, `theta_dot`, `theta_linear`, `theta_linear_dot` are coordinate 1 (the only one of
/// the single pendulum); `links[i]` has coordinate `i + 1` (so `links[0]` repeats them). When the
/// plant falls the series stop at the fall.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Trace {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// θ_1(t), rad (exact model).
    pub theta: Vec<f64>,
    /// θ_1'(t), rad/s.
    pub theta_dot: Vec<f64>,
    /// θ_1,lin(t), rad (linear model).
    pub theta_linear: Vec<f64>,
    /// θ_1,lin'(t), rad/s.
    pub theta_linear_dot: Vec<f64>,
    /// Every coordinate, cart outward.
    pub links: Vec<LinkTrace>,
}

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
            n => Err(SimError::InvalidSetting {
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
        Ok(Self { settings })
    }

    /// The settings.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// The formulation a run of `motion` on `plant` integrates: [`Formulation::Auto`] resolved
    /// (deviation for a motion whose reference is exact and fits the plant, direct otherwise).
    pub fn formulation<M, P>(&self, motion: &M, plant: &P) -> Formulation
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized + 'static,
    {
        match self.settings.formulation {
            Formulation::Auto => {
                if motion.reference_is_exact()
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

    /// Simulates the exact model from rest and returns the final figures.
    pub fn simulate<M, P>(&self, motion: &M, plant: &P) -> Result<Outcome, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized + 'static,
    {
        let n = plant.coordinates();
        let zeros = [0.0; MAX_COORDINATES];
        let z = &zeros[..n.min(MAX_COORDINATES)];
        self.simulate_from(motion, plant, z, z)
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
        P: Plant + ?Sized + 'static,
    {
        let n = plant.coordinates();
        let (mut out, _) = by_size!(
            n,
            self.exact_run(motion, plant, q0, qd0, None, &self.settings)
        )?;
        if self.settings.error_estimate {
            let s = &self.settings;
            let tight = SimSettings {
                rtol: (s.rtol / 100.0).max(1e-15),
                atol: (s.atol / 100.0).max(f64::MIN_POSITIVE),
                max_steps: s.max_steps.saturating_mul(4),
                ..*s
            };
            let (fine, _) = by_size!(n, self.exact_run(motion, plant, q0, qd0, None, &tight))?;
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
        P: Plant + ?Sized + 'static,
    {
        let tf = motion.duration();
        let count = samples.max(2);
        let grid: Vec<f64> = (0..count)
            .map(|i| tf * i as f64 / (count - 1) as f64)
            .collect();
        let n = plant.coordinates();
        let zeros = [0.0; MAX_COORDINATES];
        let z = &zeros[..n.min(MAX_COORDINATES)];
        let (mut outcome, exact) = by_size!(
            n,
            self.exact_run(motion, plant, z, z, Some(&grid), &self.settings)
        )?;
        if self.settings.error_estimate {
            outcome.theta_error_estimate_deg =
                self.simulate(motion, plant)?.theta_error_estimate_deg;
        }
        let (linear, lin) = by_size!(n, self.linear_run(motion, plant, Some(&grid)))?;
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
        let first = links.first().cloned().unwrap_or_default();
        let trace = Trace {
            t: exact.t,
            theta: first.theta,
            theta_dot: first.theta_dot,
            theta_linear: first.theta_linear,
            theta_linear_dot: first.theta_linear_dot,
            links,
        };
        Ok((outcome, linear, trace))
    }

    /// Simulates the linear model (T1.2) / (T7.3) of `plant` from rest.
    pub fn simulate_linear<M, P>(&self, motion: &M, plant: &P) -> Result<LinearOutcome, SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized + 'static,
    {
        by_size!(plant.coordinates(), self.linear_run(motion, plant, None)).map(|r| r.0)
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
    ) -> Result<(Outcome, Option<Samples>), SimError>
    where
        M: CartMotion + ?Sized,
        P: Plant + ?Sized + 'static,
    {
        let n = D / 2;
        if q0.len() != n || qd0.len() != n {
            return Err(SimError::InvalidSetting {
                name: "initial state",
                value: q0.len().min(qd0.len()) as f64,
                reason: "needs one angle and one rate per coordinate of the plant",
            });
        }
        if q0.iter().chain(qd0).any(|v| !v.is_finite()) {
            return Err(SimError::InvalidSetting {
                name: "initial state",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        let formulation = self.formulation(motion, plant);
        let deviation = formulation == Formulation::Deviation;
        if deviation && motion.plant().coordinates() != n {
            return Err(SimError::InvalidSetting {
                name: "formulation",
                value: motion.plant().coordinates() as f64,
                reason: "the deviation form needs a reference with one entry per coordinate of the plant",
            });
        }
        if let Some(p) = as_pendulum(plant) {
            let kernel = p.dynamics();
            return if deviation {
                let model = PendulumModel::<M, true> { motion, kernel };
                run_exact::<D, _, _>(&model, plant, q0, qd0, grid, settings, formulation)
            } else {
                let model = PendulumModel::<M, false> { motion, kernel };
                run_exact::<D, _, _>(&model, plant, q0, qd0, grid, settings, formulation)
            };
        }
        if let Some(c) = as_chain(plant) {
            macro_rules! chain {
                ($n:literal) => {{
                    let Some(kernel) = ChainDynamics::<$n>::new(c) else {
                        unreachable!("the state size is the chain's")
                    };
                    return if deviation {
                        let model = ChainModel::<M, $n, true> { motion, kernel };
                        run_exact::<D, _, _>(&model, plant, q0, qd0, grid, settings, formulation)
                    } else {
                        let model = ChainModel::<M, $n, false> { motion, kernel };
                        run_exact::<D, _, _>(&model, plant, q0, qd0, grid, settings, formulation)
                    };
                }};
            }
            match n {
                2 => chain!(2),
                3 => chain!(3),
                _ => {}
            }
        }
        let model = Exact {
            motion,
            plant,
            deviation,
            n,
        };
        run_exact::<D, _, _>(&model, plant, q0, qd0, grid, settings, formulation)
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
        P: Plant + ?Sized + 'static,
    {
        let n = D / 2;
        let model = Linear { motion, plant, n };
        let zeros = [0.0; MAX_COORDINATES];
        let mut tracker = Tracker::new(&model, &zeros[..n], &zeros[..n], grid);
        integrate::<D, _>(&model, &mut tracker, motion.duration(), &self.settings)?;
        let (q, qd) = tracker.final_state();
        let energy = plant.excitation_energy(&q[..n], &qd[..n]);
        if !energy.is_finite() {
            return Err(SimError::NonFinite { t: tracker.last_t });
        }
        let outcome = LinearOutcome {
            theta_final: q[0],
            theta_dot_final: qd[0],
            fictitious: FictitiousAngle::of_plant(plant, &q[..n], &qd[..n]),
            links: tracker.links(&q, &qd),
            excitation_energy: energy,
        };
        Ok((outcome, tracker.samples.take()))
    }
}

/// Integrates the exact `model` of `plant` and collects the figures.
fn run_exact<const D: usize, R: Model, P: Plant + ?Sized>(
    model: &R,
    plant: &P,
    q0: &[f64],
    qd0: &[f64],
    grid: Option<&[f64]>,
    settings: &SimSettings,
    formulation: Formulation,
) -> Result<(Outcome, Option<Samples>), SimError> {
    let n = D / 2;
    let mut tracker = Tracker::new(model, q0, qd0, grid);
    let stats = integrate::<D, _>(model, &mut tracker, model.duration(), settings)?;
    let (q, qd) = tracker.final_state();
    let energy = plant.excitation_energy(&q[..n], &qd[..n]);
    if !energy.is_finite() {
        return Err(SimError::NonFinite { t: tracker.last_t });
    }
    let links = tracker.links(&q, &qd);
    let outcome = Outcome {
        theta_final: q[0],
        theta_dot_final: qd[0],
        fictitious: if tracker.fell_at.is_some() {
            None
        } else {
            FictitiousAngle::of_plant(plant, &q[..n], &qd[..n])
        },
        max_abs_theta: links.iter().map(|l| l.max_abs_theta).fold(0.0, f64::max),
        fell_at: tracker.fell_at,
        stats,
        links,
        excitation_energy: energy,
        formulation,
        theta_error_estimate_deg: None,
    };
    Ok((outcome, tracker.samples.take()))
}

/// Integrates `model` from the tracker's state to `tf` with the method of `s`, reporting every
/// accepted step to the tracker.
fn integrate<const D: usize, R: Model>(
    model: &R,
    tracker: &mut Tracker,
    tf: f64,
    s: &SimSettings,
) -> Result<Stats, SimError> {
    let fail = |tracker: &Tracker, reason: String| SimError::Integration {
        t: tracker.last_t,
        reason,
    };
    if !(tf.is_finite() && tf > 0.0) {
        return Err(SimError::InvalidSetting {
            name: "tf",
            value: tf,
            reason: "the motion's duration must be positive and finite",
        });
    }
    if s.method == Method::Dop853 {
        let settings = dop853::Settings {
            rtol: s.rtol,
            atol: s.atol,
            h_max: tf,
            max_steps: s.max_steps,
        };
        let mut y0 = [0.0; D];
        y0.copy_from_slice(&tracker.last_y[..D]);
        let result = dop853::integrate(
            |t, y: &[f64; D], dy: &mut [f64; D]| model.rhs(t, y, dy),
            0.0,
            tf,
            y0,
            &settings,
            |t, y, dy| tracker.step::<D, R>(model, t, y, dy),
        );
        if tracker.non_finite {
            return Err(SimError::NonFinite { t: tracker.last_t });
        }
        return result
            .map(|c| Stats {
                evaluations: c.evaluations,
                accepted_steps: c.accepted,
                rejected_steps: c.rejected,
            })
            .map_err(|e| fail(tracker, e.to_string()));
    }
    let mut y0 = DVector::zeros(D + 1);
    y0.as_mut_slice()[..D].copy_from_slice(&tracker.last_y[..D]);
    let upstream = Upstream::<R, D> {
        model,
        tracker: &mut *tracker,
    };
    let dop853 = s.method == Method::Dop853OdeSolvers;
    let (fac1, fac2) = if dop853 { (0.333, 6.0) } else { (0.2, 10.0) };
    macro_rules! go {
        ($solver:ident) => {{
            let mut solver = $solver::from_param(
                upstream,
                0.0,
                tf,
                tf,
                y0,
                s.rtol,
                s.atol,
                0.9,
                0.0,
                fac1,
                fac2,
                tf,
                0.0,
                s.max_steps,
                1000,
                ode_solvers::dop_shared::OutputType::Sparse,
            );
            solver.integrate().map(|st| Stats {
                evaluations: st.num_eval,
                accepted_steps: st.accepted_steps,
                rejected_steps: st.rejected_steps,
            })
        }};
    }
    let result = if dop853 { go!(Dop853) } else { go!(Dopri5) };
    if tracker.non_finite {
        return Err(SimError::NonFinite { t: tracker.last_t });
    }
    result.map_err(|e| fail(tracker, e.to_string()))
}

/// The `ode_solvers` view of a model: state `[q, q', t]`.
struct Upstream<'a, R, const D: usize> {
    model: &'a R,
    tracker: &'a mut Tracker,
}

impl<R: Model, const D: usize> System<f64, DVector<f64>> for Upstream<'_, R, D> {
    fn system(&self, _x: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let n = self.model.n();
        let (y, dy) = (y.as_slice(), dy.as_mut_slice());
        let t = y[2 * n];
        let (dq, rest) = dy.split_at_mut(n);
        dq.copy_from_slice(&y[n..2 * n]);
        self.model.accel(t, &y[..n], &y[n..2 * n], &mut rest[..n]);
        rest[n] = 1.0;
    }

    fn solout(&mut self, _x: f64, y: &DVector<f64>, dy: &DVector<f64>) -> bool {
        let n = self.model.n();
        let (y, dy) = (y.as_slice(), dy.as_slice());
        self.tracker
            .step::<D, R>(self.model, y[2 * n], &y[..2 * n], &dy[..2 * n])
    }
}

/// A right-hand side in the state `[v, v']` (`v` = q, or η in the deviation form).
trait Model {
    /// Whether [`Plant::fallen`] ends the run (the exact model; the linear one has no such
    /// limit).
    const FALLS: bool;
    /// Number of coordinates.
    fn n(&self) -> usize;
    /// The motion's duration, s.
    fn duration(&self) -> f64;
    /// `v''` at `(t, v, v')` into `out`.
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]);
    /// The first-order right-hand side `[v', v'']` of the state `y = [v, v']` of size `D = 2n`.
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        let n = D / 2;
        let (dq, dqd) = dy.split_at_mut(n);
        dq.copy_from_slice(&y[n..]);
        self.accel(t, &y[..n], &y[n..], dqd);
    }
    /// Whether `v` is a deviation from [`reference`](Model::reference).
    fn deviation(&self) -> bool;
    /// The reference `[q_r, q_r', q_r'']` per coordinate at `t` (deviation form only).
    fn reference(&self, t: f64, out: &mut [[f64; 3]]);
    /// Whether the total state has fallen.
    fn fallen(&self, q: &[f64]) -> bool;
    /// Whether a step whose largest |q_i| are `max_abs` can contain a fall (a cheap test
    /// before [`fallen`](Model::fallen) is evaluated at the step's candidates): `true` unless
    /// the model knows better.
    #[inline(always)]
    fn may_fall(&self, _max_abs: &[(f64, f64)]) -> bool {
        true
    }
}

/// The exact model, in q or in η = q − q_r.
struct Exact<'a, M: ?Sized, P: ?Sized> {
    motion: &'a M,
    plant: &'a P,
    deviation: bool,
    n: usize,
}

/// The exact model of a [`Pendulum`], with its constants precomputed and the formulation fixed
/// at compile time (`DEVIATION`): the hot path of every sweep, a right-hand side small enough to
/// be inlined into every stage, on the same two scalars as a hand-written `[θ, θ']` system.
struct PendulumModel<'a, M: ?Sized, const DEVIATION: bool> {
    motion: &'a M,
    kernel: PendulumDynamics,
}

impl<M: CartMotion + ?Sized, const DEVIATION: bool> PendulumModel<'_, M, DEVIATION> {
    /// θ'' (or η'') at `(t, v)`, out of line: inlined into the stepper's twelve stages it
    /// costs fewer instructions but more time (≈ 20 % on the Fig. 3 case: register pressure
    /// across the stages; `docs/benchmarks.md`).
    #[inline(never)]
    fn accel1(&self, t: f64, v: f64) -> f64 {
        let u = self.motion.acceleration(t);
        if DEVIATION {
            let mut r = [[0.0; 3]; 1];
            self.motion.reference(t, &mut r);
            self.kernel.deviation_acceleration(r[0], v, u)
        } else {
            self.kernel.angular_acceleration(v, u)
        }
    }
}

impl<M: CartMotion + ?Sized, const DEVIATION: bool> Model for PendulumModel<'_, M, DEVIATION> {
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        1
    }
    #[inline(always)]
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], _vd: &[f64], out: &mut [f64]) {
        out[0] = self.accel1(t, v[0]);
    }
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        // D = 2 here (the model has one coordinate); the indices are checked at compile time
        // once monomorphised
        let (v, vd) = (y[0], y[D - 1]);
        dy[0] = vd;
        dy[D - 1] = self.accel1(t, v);
    }
    #[inline(always)]
    fn deviation(&self) -> bool {
        DEVIATION
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        q[0].abs() >= FALL_ANGLE
    }
    #[inline(always)]
    fn may_fall(&self, max_abs: &[(f64, f64)]) -> bool {
        max_abs[0].1 >= FALL_ANGLE
    }
}

/// The plant as a [`Pendulum`] when it is one (the same type).
fn as_pendulum<P: Plant + ?Sized + 'static>(plant: &P) -> Option<&Pendulum> {
    if TypeId::of::<P>() == TypeId::of::<Pendulum>() {
        // SAFETY: the type ids are equal, so `P` is `Pendulum`: a sized type, whose references
        // are thin pointers to a `Pendulum`.
        Some(unsafe { &*(plant as *const P as *const Pendulum) })
    } else {
        None
    }
}

/// The plant as a [`Chain`] when it is one (the same type).
fn as_chain<P: Plant + ?Sized + 'static>(plant: &P) -> Option<&Chain> {
    if TypeId::of::<P>() == TypeId::of::<Chain>() {
        // SAFETY: the type ids are equal, so `P` is `Chain`: a sized type, whose references are
        // thin pointers to a `Chain`.
        Some(unsafe { &*(plant as *const P as *const Chain) })
    } else {
        None
    }
}

/// The exact model of an `N`-link [`Chain`] (N = 2, 3), formulation fixed at compile time.
struct ChainModel<'a, M: ?Sized, const N: usize, const DEVIATION: bool> {
    motion: &'a M,
    kernel: ChainDynamics<N>,
}

impl<M: CartMotion + ?Sized, const N: usize, const DEVIATION: bool>
    ChainModel<'_, M, N, DEVIATION>
{
    /// v'' at `(t, v, v')` (v = θ, or η = θ − θ_r), out of line like the pendulum's.
    #[inline(never)]
    fn accel_n(&self, t: f64, v: &[f64; N], vd: &[f64; N]) -> [f64; N] {
        let u = self.motion.acceleration(t);
        if DEVIATION {
            let mut r = [[0.0; 3]; N];
            self.motion.reference(t, &mut r);
            let mut q = [0.0; N];
            let mut qd = [0.0; N];
            for i in 0..N {
                q[i] = r[i][0] + v[i];
                qd[i] = r[i][1] + vd[i];
            }
            let mut a = self.kernel.acceleration(&q, &qd, u);
            for i in 0..N {
                a[i] -= r[i][2];
            }
            a
        } else {
            self.kernel.acceleration(v, vd, u)
        }
    }
}

impl<M: CartMotion + ?Sized, const N: usize, const DEVIATION: bool> Model
    for ChainModel<'_, M, N, DEVIATION>
{
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        N
    }
    #[inline(always)]
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        let mut a = [0.0; N];
        let mut b = [0.0; N];
        a.copy_from_slice(&v[..N]);
        b.copy_from_slice(&vd[..N]);
        out[..N].copy_from_slice(&self.accel_n(t, &a, &b));
    }
    #[inline(always)]
    fn rhs<const D: usize>(&self, t: f64, y: &[f64; D], dy: &mut [f64; D]) {
        // D = 2N here (checked by the caller before the model is built)
        let mut v = [0.0; N];
        let mut vd = [0.0; N];
        v.copy_from_slice(&y[..N]);
        vd.copy_from_slice(&y[N..2 * N]);
        dy[..N].copy_from_slice(&vd);
        let a = self.accel_n(t, &v, &vd);
        dy[N..2 * N].copy_from_slice(&a);
    }
    #[inline(always)]
    fn deviation(&self) -> bool {
        DEVIATION
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        q[..N].iter().any(|t| t.abs() >= FALL_ANGLE)
    }
    #[inline(always)]
    fn may_fall(&self, max_abs: &[(f64, f64)]) -> bool {
        max_abs[..N].iter().any(|m| m.1 >= FALL_ANGLE)
    }
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> Model for Exact<'_, M, P> {
    const FALLS: bool = true;
    #[inline(always)]
    fn n(&self) -> usize {
        self.n
    }
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        let u = self.motion.acceleration(t);
        if !self.deviation {
            self.plant.acceleration(v, vd, u, out);
            return;
        }
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        let r = &mut r[..self.n];
        self.motion.reference(t, r);
        self.plant.deviation_acceleration(r, v, vd, u, out);
    }
    fn deviation(&self) -> bool {
        self.deviation
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.motion.reference(t, out)
    }
    fn fallen(&self, q: &[f64]) -> bool {
        self.plant.fallen(q)
    }
}

/// The linear model (T1.2) / (T7.3) in q.
struct Linear<'a, M: ?Sized, P: ?Sized> {
    motion: &'a M,
    plant: &'a P,
    n: usize,
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> Model for Linear<'_, M, P> {
    const FALLS: bool = false;
    #[inline(always)]
    fn n(&self) -> usize {
        self.n
    }
    fn duration(&self) -> f64 {
        self.motion.duration()
    }
    #[inline(always)]
    fn accel(&self, t: f64, v: &[f64], vd: &[f64], out: &mut [f64]) {
        self.plant
            .linear_acceleration(v, vd, self.motion.acceleration(t), out);
    }
    fn deviation(&self) -> bool {
        false
    }
    fn reference(&self, _t: f64, _out: &mut [[f64; 3]]) {}
    fn fallen(&self, _q: &[f64]) -> bool {
        false
    }
}

/// Sampled series of one run: times and, per coordinate, q and q'.
#[derive(Debug, Default)]
struct Samples {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
}

/// One accepted step as the tracker evaluates it: the interpolant of each integrated
/// coordinate, and the reference in the deviation form.
struct StepView<'a, R> {
    model: &'a R,
    n: usize,
    q: [Quintic; MAX_COORDINATES],
}

impl<R: Model> StepView<'_, R> {
    /// The total state `(q, q')` at `t` (the reference added at `t` in the deviation form).
    #[inline]
    fn state(&self, t: f64, q: &mut [f64; MAX_COORDINATES], qd: &mut [f64; MAX_COORDINATES]) {
        for i in 0..self.n {
            q[i] = self.q[i].value(t);
            qd[i] = self.q[i].rate(t);
        }
        if self.model.deviation() {
            let mut r = [[0.0; 3]; MAX_COORDINATES];
            self.model.reference(t, &mut r[..self.n]);
            for i in 0..self.n {
                q[i] += r[i][0];
                qd[i] += r[i][1];
            }
        }
    }

    /// `(t, |q_i(t)|)` at the largest |q_i| on `[t0, t1]`, for every coordinate.
    fn maxima(&self, t0: f64, t1: f64, out: &mut [(f64, f64); MAX_COORDINATES]) {
        let n = self.n;
        if !self.model.deviation() {
            for (o, q) in out.iter_mut().zip(&self.q).take(n) {
                *o = q.max_abs();
            }
            return;
        }
        // the total is not a quintic: sample it, then refine the best sample of each
        // coordinate by golden-section search on its neighbouring intervals (one at an end of
        // the step: the maximum may lie just inside)
        const K: usize = 16;
        let mut v = [[0.0; MAX_COORDINATES]; K + 1];
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        let h = t1 - t0;
        let at = |j: usize| {
            if j == K {
                t1
            } else {
                t0 + h * j as f64 / K as f64
            }
        };
        for (j, row) in v.iter_mut().enumerate() {
            let t = at(j);
            self.model.reference(t, &mut r[..n]);
            for i in 0..n {
                row[i] = (r[i][0] + self.q[i].value(t)).abs();
            }
        }
        for i in 0..n {
            let mut best = 0;
            for j in 1..=K {
                if v[j][i] > v[best][i] {
                    best = j;
                }
            }
            out[i] = (at(best), v[best][i]);
            if h <= 0.0 {
                continue;
            }
            let f = |t: f64| {
                let mut r = [[0.0; 3]; MAX_COORDINATES];
                self.model.reference(t, &mut r[..n]);
                (r[i][0] + self.q[i].value(t)).abs()
            };
            const G: f64 = 0.618_033_988_749_894_9;
            let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(K)));
            let (mut c, mut d) = (b - G * (b - a), a + G * (b - a));
            let (mut fc, mut fd) = (f(c), f(d));
            for _ in 0..40 {
                if fc >= fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - G * (b - a);
                    fc = f(c);
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + G * (b - a);
                    fd = f(d);
                }
                if b - a <= 1e-13 * t1.abs().max(h) {
                    break;
                }
            }
            for (t, fv) in [(c, fc), (d, fd)] {
                if fv > out[i].1 {
                    out[i] = (t, fv);
                }
            }
        }
    }

    /// Whether the total state has fallen at `t`.
    fn fallen_at(&self, t: f64) -> bool {
        let (mut q, mut qd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        self.state(t, &mut q, &mut qd);
        self.model.fallen(&q[..self.n])
    }

    /// The first instant in `[t0, t_hit]` at which the state has fallen, given that it has at
    /// `t_hit`: the first of 24 samples that has, refined by bisection.
    fn first_fall(&self, t0: f64, t_hit: f64) -> f64 {
        const N: usize = 24;
        let mut prev = t0;
        let mut hit = t_hit;
        for i in 1..=N {
            let t = t0 + (t_hit - t0) * i as f64 / N as f64;
            if self.fallen_at(t) {
                hit = t;
                break;
            }
            prev = t;
        }
        let (mut a, mut b) = (prev, hit);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if self.fallen_at(m) {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }
}

/// The running figures of one integration.
struct Tracker {
    n: usize,
    detect_fall: bool,
    /// Last accepted time, integrated state `[v, v']` and its derivative `[v', v'']`.
    last_t: f64,
    last_y: [f64; MAX_STATE],
    last_f: [f64; MAX_STATE],
    max_abs: [f64; MAX_COORDINATES],
    fell_at: Option<f64>,
    fall_q: [f64; MAX_COORDINATES],
    fall_qd: [f64; MAX_COORDINATES],
    /// Total state at `last_t`.
    end_q: [f64; MAX_COORDINATES],
    end_qd: [f64; MAX_COORDINATES],
    non_finite: bool,
    grid: Option<Vec<f64>>,
    next_sample: usize,
    samples: Option<Samples>,
}

impl Tracker {
    fn new<R: Model>(model: &R, q0: &[f64], qd0: &[f64], grid: Option<&[f64]>) -> Self {
        let n = model.n();
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        if model.deviation() {
            model.reference(0.0, &mut r[..n]);
        }
        let mut y = [0.0; MAX_STATE];
        for i in 0..n {
            y[i] = q0[i] - r[i][0];
            y[n + i] = qd0[i] - r[i][1];
        }
        let mut f = [0.0; MAX_STATE];
        f[..n].copy_from_slice(&y[n..2 * n]);
        let (v, rest) = y.split_at(n);
        model.accel(0.0, v, &rest[..n], &mut f[n..2 * n]);
        let mut end_q = [0.0; MAX_COORDINATES];
        let mut end_qd = [0.0; MAX_COORDINATES];
        end_q[..n].copy_from_slice(q0);
        end_qd[..n].copy_from_slice(qd0);
        let mut max_abs = [0.0; MAX_COORDINATES];
        for i in 0..n {
            max_abs[i] = q0[i].abs();
        }
        let mut tracker = Self {
            n,
            detect_fall: R::FALLS,
            last_t: 0.0,
            last_y: y,
            last_f: f,
            max_abs,
            fell_at: None,
            fall_q: [0.0; MAX_COORDINATES],
            fall_qd: [0.0; MAX_COORDINATES],
            end_q,
            end_qd,
            non_finite: false,
            grid: grid.map(<[f64]>::to_vec),
            next_sample: 0,
            samples: grid.map(|g| Samples {
                t: Vec::with_capacity(g.len()),
                q: vec![Vec::with_capacity(g.len()); n],
                qd: vec![Vec::with_capacity(g.len()); n],
            }),
        };
        if let (Some(g), Some(s)) = (&tracker.grid, &mut tracker.samples) {
            if g.first() == Some(&0.0) {
                s.t.push(0.0);
                for i in 0..n {
                    s.q[i].push(q0[i]);
                    s.qd[i].push(qd0[i]);
                }
                tracker.next_sample = 1;
            }
        }
        tracker
    }

    /// The total state at the end: at the fall, or at the last accepted step.
    fn final_state(&self) -> ([f64; MAX_COORDINATES], [f64; MAX_COORDINATES]) {
        match self.fell_at {
            Some(_) => (self.fall_q, self.fall_qd),
            None => (self.end_q, self.end_qd),
        }
    }

    fn links(&self, q: &[f64], qd: &[f64]) -> Vec<LinkOutcome> {
        (0..self.n)
            .map(|i| LinkOutcome {
                theta_final: q[i],
                theta_dot_final: qd[i],
                max_abs_theta: self.max_abs[i],
            })
            .collect()
    }

    /// Called after every accepted step with `(t, [v, v'], [v', v''])`: interpolate, track,
    /// sample; `true` stops the run.
    #[inline]
    fn step<const D: usize, R: Model>(&mut self, model: &R, t: f64, y: &[f64], f: &[f64]) -> bool {
        let n = D / 2;
        let (y, f) = (&y[..D], &f[..D]);
        if !(t.is_finite()
            && y[..2 * n].iter().all(|v| v.is_finite())
            && f[n..2 * n].iter().all(|v| v.is_finite()))
        {
            self.non_finite = true;
            return true;
        }
        let t0 = self.last_t;
        let h = t - t0;
        let mut stop = false;
        if h > 0.0 {
            let mut q = [Quintic::ZERO; MAX_COORDINATES];
            for (i, qi) in q.iter_mut().enumerate().take(n) {
                *qi = Quintic::new(
                    t0,
                    h,
                    [self.last_y[i], self.last_y[n + i], self.last_f[n + i]],
                    [y[i], y[n + i], f[n + i]],
                );
            }
            let view = StepView { model, n, q };
            let mut maxima = [(0.0, 0.0); MAX_COORDINATES];
            view.maxima(t0, t, &mut maxima);
            // a fall: at some coordinate's largest excursion on the step, or at its end
            let mut t_hit = None;
            if self.detect_fall && model.may_fall(&maxima[..n]) {
                let mut candidates = [0.0; MAX_COORDINATES + 1];
                for i in 0..n {
                    candidates[i] = maxima[i].0;
                }
                candidates[n] = t;
                for &tc in &candidates[..=n] {
                    let earlier = match t_hit {
                        Some(th) => tc < th,
                        None => true,
                    };
                    if earlier && view.fallen_at(tc) {
                        t_hit = Some(tc);
                    }
                }
            }
            let t_stop = t_hit.map(|th| view.first_fall(t0, th));
            if let (Some(grid), Some(samples)) = (&self.grid, &mut self.samples) {
                let (mut sq, mut sqd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                while self.next_sample < grid.len() && grid[self.next_sample] <= t {
                    let ts = grid[self.next_sample];
                    if t_stop.is_some_and(|tc| ts > tc) {
                        break;
                    }
                    view.state(ts, &mut sq, &mut sqd);
                    samples.t.push(ts);
                    for i in 0..n {
                        samples.q[i].push(sq[i]);
                        samples.qd[i].push(sqd[i]);
                    }
                    self.next_sample += 1;
                }
            }
            if let Some(tc) = t_stop {
                let (mut fq, mut fqd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                view.state(tc, &mut fq, &mut fqd);
                for i in 0..n {
                    let before = if maxima[i].0 <= tc { maxima[i].1 } else { 0.0 };
                    self.max_abs[i] = self.max_abs[i].max(before).max(fq[i].abs());
                }
                self.fell_at = Some(tc);
                self.fall_q = fq;
                self.fall_qd = fqd;
                stop = true;
            } else {
                for (m, x) in self.max_abs.iter_mut().zip(&maxima).take(n) {
                    *m = m.max(x.1);
                }
            }
        }
        self.last_t = t;
        self.last_y[..D].copy_from_slice(y);
        self.last_f[..D].copy_from_slice(f);
        self.end_q[..n].copy_from_slice(&y[..n]);
        self.end_qd[..n].copy_from_slice(&y[n..]);
        if model.deviation() {
            let mut r = [[0.0; 3]; MAX_COORDINATES];
            model.reference(t, &mut r[..n]);
            for (i, ri) in r.iter().enumerate().take(n) {
                self.end_q[i] += ri[0];
                self.end_qd[i] += ri[1];
            }
        }
        stop
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dedicated_kernels_are_chosen_by_type_only() {
        let p = Pendulum::new(2.5).unwrap();
        assert!(as_pendulum(&p).is_some());
        let dynamic: &dyn Plant = &p;
        assert!(as_pendulum(dynamic).is_none() && as_chain(&p).is_none());
        let c = Chain::new(vec![1.0, 0.7], vec![1.0, 0.4]).unwrap();
        assert!(as_chain(&c).is_some());
        let dynamic: &dyn Plant = &c;
        assert!(as_chain(dynamic).is_none() && as_pendulum(&c).is_none());
    }
}
