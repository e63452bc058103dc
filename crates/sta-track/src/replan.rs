//! The receding-horizon re-planner (`docs/theory.md` §12.2, (T12.18)–(T12.19)): at every
//! control step a new plan from the measured state over the remaining time to the target, by
//! [`sta_core::Replanner`]'s back-substitution, which the drive follows until the next step —
//! a flat-output model-predictive controller to compare with the TVLQR (§9).
//!
//! The cart's acceleration is the one state the sensors do not give: a plan starts from the
//! acceleration the drive is applying, the previous plan's at this instant (the design's at
//! the first step), so that the command is continuous and, on the design's own state, every
//! plan is the rest of the design and the run is the open loop's.

use std::sync::{Arc, Mutex};

use sta_core::{CartMotion, EndState, LinearDesign, Plan, Plant, Replanner};

use crate::controller::{Controller, Lqr};
use crate::error::TrackError;
use crate::model::{PlantScales, Weights};
use crate::options::DEFAULT_SAMPLED_RATE_HZ;

/// Why a re-planner failed to build, in the words of its refusal.
pub(crate) fn core_err(e: sta_core::CoreError) -> TrackError {
    match e {
        sta_core::CoreError::InvalidInput { reason, .. } => TrackError::NotReplannable(reason),
        other => TrackError::Core(other),
    }
}

/// The remaining time under which the re-planner hands over to the LQR at the target, s:
/// one time constant `1/ω` of the slowest mode, or the last tenth of the move when that is
/// longer, and at most half of it. Why: a plan over the remaining time `T` reaches the target
/// exactly, so its gains grow like `T^{−j}` (T12.15) — and, for an inverted link, its
/// conditions like `e^{ωT}`' inverse — as `T` shrinks; over less than a time constant a
/// small measured error asks for a large acceleration, which the LQR, whose gains are
/// bounded, does not.
pub fn handover_time(plant: &(impl Plant + ?Sized), tf: f64) -> f64 {
    let omega = PlantScales::of(plant).omega;
    (1.0 / omega).max(0.1 * tf).min(0.5 * tf)
}

/// The state a run's re-plans share: the latest plan and the measured state's buffer.
#[derive(Debug)]
struct Latest {
    plan: Plan,
    planned: bool,
    measured: EndState,
    /// The last plan's state at a sample after the handover, in the tracking layout.
    reference: Vec<f64>,
    /// The LQR's correction `−K (x − x_plan)` at the last sample after the handover, m/s².
    correction: f64,
}

/// Re-planning every control step over the remaining time, then the LQR at the target
/// (a [`Controller`]; `sta track --controller replan`).
///
/// At the samples `t_k` it plans from the measured `(x0, x0', q, q')` with the acceleration
/// the drive is applying, and between samples it commands that plan's acceleration
/// ([`Controller::between_samples`]), so the drive follows a trajectory, not a held value.
/// From [`handover_time`] before tf it stops re-planning and hands over to the LQR: the last
/// plan's acceleration with the time-invariant gain at the target acting on the deviation
/// from that plan's state, and after tf the LQR holding the target. Without
/// a rate in the trial it runs at [`DEFAULT_SAMPLED_RATE_HZ`]. A run's plans are its own:
/// [`Replan::fresh`] gives each run (each thread of a Monte Carlo) its own.
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{bases::Polynomial, CartMotion, LinearDesign, Move, Pendulum};
/// use sta_track::{Controller, Replan, Weights};
/// let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Polynomial::paper());
/// let motion = design.solve()?;
/// let replan = Replan::new(&design, Arc::new(motion.clone()), &Weights::default())?;
/// // on the design's own state the command is the design's
/// let c = motion.cart(1.0);
/// let u = replan.control(1.0, &[c.position, c.velocity, 0.0, 0.0]);
/// assert!(u.is_finite());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Replan {
    replanner: Arc<Replanner>,
    motion: Arc<dyn CartMotion>,
    terminal: Lqr,
    handover: f64,
    tf: f64,
    links: usize,
    latest: Mutex<Latest>,
}

impl std::fmt::Debug for Replan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replan")
            .field("replanner", &self.replanner)
            .field("handover", &self.handover)
            .finish()
    }
}

impl Clone for Replan {
    /// The same controller with plans of its own ([`Replan::fresh`]).
    fn clone(&self) -> Self {
        self.fresh()
    }
}

impl Replan {
    /// The re-planner of `design` (its plant, move and ansatz; `motion` is the solved design),
    /// with the LQR of `weights` at the design's target after the handover. Refused when the
    /// re-planner cannot reproduce the design from its own start (a design with spare
    /// freedom, extra conditions or an exact model): re-planning would then fly another move.
    pub fn new(
        design: &LinearDesign,
        motion: Arc<dyn CartMotion>,
        weights: &Weights,
    ) -> Result<Self, TrackError> {
        let replanner = Replanner::new(design).map_err(core_err)?;
        let tf = motion.duration();
        let plant = design.plant();
        let links = plant.coordinates();
        let terminal = Lqr::at_rest(&**plant, weights, replanner.target())?;
        let latest = Mutex::new(Latest {
            plan: replanner.plan(),
            planned: false,
            measured: EndState::default(),
            reference: Vec::new(),
            correction: 0.0,
        });
        let out = Self {
            replanner: Arc::new(replanner),
            handover: tf - handover_time(&**plant, tf),
            tf,
            terminal,
            links,
            latest,
            motion,
        }
        .fresh();
        out.check_reproduces()?;
        Ok(out)
    }

    /// The same controller with plans of its own (none made yet), for another run.
    pub fn fresh(&self) -> Self {
        Self {
            replanner: self.replanner.clone(),
            motion: self.motion.clone(),
            terminal: self.terminal.clone(),
            handover: self.handover,
            tf: self.tf,
            links: self.links,
            latest: Mutex::new(Latest {
                plan: self.replanner.plan(),
                planned: false,
                measured: EndState {
                    theta: vec![0.0; self.links],
                    omega: vec![0.0; self.links],
                    ..EndState::default()
                },
                reference: vec![0.0; 2 + 2 * self.links],
                correction: 0.0,
            }),
        }
    }

    /// The same controller aiming at `target` (m) instead: every plan ends there, and so does
    /// the LQR after the handover.
    pub fn with_target(self, target: f64, weights: &Weights) -> Result<Self, TrackError> {
        let replanner = (*self.replanner)
            .clone()
            .with_target(target)
            .map_err(core_err)?;
        let terminal = Lqr::at_rest(&**replanner.plant(), weights, target)?;
        Ok(Self {
            replanner: Arc::new(replanner),
            terminal,
            ..self
        }
        .fresh())
    }

    /// The time from which the LQR holds the target, s.
    pub fn handover(&self) -> f64 {
        self.handover
    }

    /// The factored conditions.
    pub fn replanner(&self) -> &Replanner {
        &self.replanner
    }

    /// The plan from the design's own start must be the design, or the controller would not
    /// fly the move it is compared on.
    fn check_reproduces(&self) -> Result<(), TrackError> {
        let tf = self.motion.duration();
        let mut plan = self.replanner.plan();
        let start = self.design_state(0.0);
        self.replanner
            .replan(0.0, &start, &mut plan)
            .map_err(core_err)?;
        let samples = 64;
        let (mut gap, mut peak) = (0.0f64, 0.0f64);
        for k in 0..=samples {
            let t = tf * k as f64 / samples as f64;
            let a = self.motion.acceleration(t);
            peak = peak.max(a.abs());
            gap = gap.max((plan.acceleration(&self.replanner, t) - a).abs());
        }
        if gap <= 1e-8 * peak.max(f64::MIN_POSITIVE) {
            Ok(())
        } else {
            Err(TrackError::NotReplannable(
                "it re-plans the plain linear design of the ansatz (no robustness, limits, \
                 objective or exact model), and this design is another move",
            ))
        }
    }

    /// The design's `(x0, x0', x0'', q, q')` at `t`.
    fn design_state(&self, t: f64) -> EndState {
        let cart = self.motion.cart(t);
        let mut reference = vec![[0.0; 3]; self.links];
        self.motion.reference(t, &mut reference);
        EndState {
            x: cart.position,
            v: cart.velocity,
            a: cart.acceleration,
            theta: reference.iter().map(|r| r[0]).collect(),
            omega: reference.iter().map(|r| r[1]).collect(),
        }
    }
}

impl Controller for Replan {
    fn name(&self) -> String {
        "replan".into()
    }

    fn control(&self, t: f64, x: &[f64]) -> f64 {
        if t >= self.tf || x.len() < 2 + 2 * self.links {
            return self.terminal.feedback_at_rest(x);
        }
        let Ok(mut latest) = self.latest.lock() else {
            return self.terminal.feedback_at_rest(x);
        };
        let latest = &mut *latest;
        if t >= self.handover {
            if !latest.planned {
                return self.terminal.feedback_at_rest(x);
            }
            // the last plan, followed under the LQR's gain on the deviation from it
            let a = latest.plan.state(&self.replanner, t, &mut latest.reference);
            latest.correction = -self
                .terminal
                .gain()
                .iter()
                .zip(x.iter().zip(&latest.reference))
                .map(|(k, (xj, rj))| k * (xj - rj))
                .sum::<f64>();
            return a + latest.correction;
        }
        let n = self.links;
        // the acceleration being applied: the running plan's, or the design's at a run's start
        let a = if latest.planned && t > latest.plan.start_time() {
            latest.plan.acceleration(&self.replanner, t)
        } else {
            self.motion.acceleration(t.max(0.0))
        };
        let m = &mut latest.measured;
        (m.x, m.v, m.a) = (x[0], x[1], a);
        m.theta[..n].copy_from_slice(&x[2..2 + n]);
        m.omega[..n].copy_from_slice(&x[2 + n..2 + 2 * n]);
        match self.replanner.replan(t.max(0.0), m, &mut latest.plan) {
            Ok(()) => {
                latest.planned = true;
                a
            }
            Err(_) => {
                latest.planned = false;
                self.terminal.feedback_at_rest(x)
            }
        }
    }

    fn rate_hz(&self) -> Option<f64> {
        Some(DEFAULT_SAMPLED_RATE_HZ)
    }

    fn between_samples(&self, sampled_at: f64, u: f64, t: f64) -> f64 {
        if sampled_at >= self.tf {
            return u;
        }
        match self.latest.lock() {
            Ok(mut latest) if latest.planned => {
                let latest = &mut *latest;
                if sampled_at >= self.handover {
                    // the plan's feedforward as it goes, the correction held
                    latest.plan.acceleration(&self.replanner, t) + latest.correction
                } else if latest.plan.start_time() == sampled_at.max(0.0) {
                    latest.plan.acceleration(&self.replanner, t)
                } else {
                    u
                }
            }
            _ => u,
        }
    }
}
