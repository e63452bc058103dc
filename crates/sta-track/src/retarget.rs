//! A target changed mid-move (`sta track --retarget-at S --retarget-d D`, `docs/theory.md`
//! §12.2, "A new target mid-move"): at `S` the rest of the move is re-designed by the
//! re-planner's back-substitution (T12.18) from the planned state at `S` to rest at the new
//! target `D` over the remaining time `tf − S`, and every controller of a [`Tracking`] switches
//! to it — the open loop flies the new reference, the TVLQR tracks it with gains recomputed on
//! it (T9.3), the LQR regulates to `D`, the re-planner plans to `D` from its measured state
//! (T12.19).
//!
//! Why from the planned state and not from the measured one for the open loop and the TVLQR:
//! the new reference is then one function of time, shared by every run of a Monte Carlo, so
//! its Riccati equation is integrated once; it starts where the old reference is at `S`
//! (position, speed, acceleration and angles continuous), and the TVLQR keeps correcting the
//! deviation it had. The re-planner, which plans from its measurement at every step anyway,
//! is the controller that re-designs from the measured state.
//!
//! [`Tracking`]: crate::Tracking

use std::sync::Arc;

use sta_core::{CartMotion, CartState, EndState, LinearDesign, Plant, Protocol, Replanner};

use crate::controller::{Controller, Lqr};
use crate::error::TrackError;
use crate::replan::{core_err as replan_err, Replan};
use crate::tvlqr::{Tvlqr, TvlqrSettings};

/// A designed move followed until `at` (s), then the plan from its own state at `at` to rest at
/// a new target over the remaining time: the open loop's reference after a change of target.
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{bases, CartMotion, LinearDesign, Move, Orientation, Pendulum};
/// use sta_track::Retargeted;
/// let pendulum = Pendulum::new(5.0)?.with_orientation(Orientation::Hanging);
/// let design = LinearDesign::new(pendulum, Move::new(10.0, 8.0)?, bases::from_name("poly7")?);
/// let motion = Arc::new(design.solve()?);
/// let r = Retargeted::new(&design, motion, 3.0, 6.0)?;
/// let end = r.cart(8.0);
/// assert!((end.position - 6.0).abs() < 1e-9 && end.velocity.abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Retargeted {
    before: Arc<dyn CartMotion>,
    after: Protocol,
    at: f64,
    target: f64,
}

impl std::fmt::Debug for Retargeted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Retargeted")
            .field("before", &self.before.label())
            .field("at", &self.at)
            .field("target", &self.target)
            .finish()
    }
}

impl Retargeted {
    /// `motion` until `at` (s), then re-designed in the ansatz of `design` (a linear design of
    /// the motion's plant over the same tf whose conditions fix its ansatz, as the re-planner
    /// takes) from `motion`'s state at `at` to rest at `target` (m). Refused when `at` is not
    /// inside `(0, tf)`, `target` is not finite, or the design cannot be re-planned.
    pub fn new(
        design: &LinearDesign,
        motion: Arc<dyn CartMotion>,
        at: f64,
        target: f64,
    ) -> Result<Self, TrackError> {
        let tf = motion.duration();
        check(at, target, tf)?;
        let replanner = Replanner::new(design)
            .and_then(|r| r.with_target(target))
            .map_err(replan_err)?;
        if (replanner.tf() - tf).abs() > 1e-12 * tf {
            return Err(TrackError::InvalidInput {
                name: "retarget_at",
                value: at,
                reason: "the re-design's duration is not the motion's",
            });
        }
        let links = motion.plant().coordinates();
        let cart = motion.cart(at);
        let mut reference = vec![[0.0; 3]; links];
        motion.reference(at, &mut reference);
        let state = EndState {
            x: cart.position,
            v: cart.velocity,
            a: cart.acceleration,
            theta: reference.iter().map(|r| r[0]).collect(),
            omega: reference.iter().map(|r| r[1]).collect(),
        };
        let mut plan = replanner.plan();
        replanner
            .replan(at, &state, &mut plan)
            .map_err(replan_err)?;
        let after = plan.protocol(&replanner).map_err(replan_err)?;
        Ok(Self {
            before: motion,
            after,
            at,
            target,
        })
    }

    /// When the target changes, s.
    pub fn at(&self) -> f64 {
        self.at
    }

    /// The new target, m.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The motion flown until the change.
    pub fn before(&self) -> &Arc<dyn CartMotion> {
        &self.before
    }
}

impl CartMotion for Retargeted {
    fn duration(&self) -> f64 {
        self.before.duration()
    }

    fn cart(&self, t: f64) -> CartState {
        if t < self.at {
            self.before.cart(t)
        } else {
            self.after.cart(t - self.at)
        }
    }

    fn acceleration(&self, t: f64) -> f64 {
        if t < self.at {
            self.before.acceleration(t)
        } else {
            self.after.acceleration(t - self.at)
        }
    }

    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        if t < self.at {
            self.before.reference(t, out)
        } else {
            self.after.reference(t - self.at, out)
        }
    }

    fn plant(&self) -> &dyn Plant {
        self.before.plant()
    }

    fn label(&self) -> String {
        format!(
            "{}, retargeted at {} s to {} m",
            self.before.label(),
            sta_core::number_text(self.at),
            sta_core::number_text(self.target)
        )
    }
}

/// The controllers a [`Tracking`](crate::Tracking) switches to at the change of target.
#[derive(Debug, Clone)]
pub struct Retarget {
    reference: Arc<Retargeted>,
    tracked: Tvlqr,
    lqr: Lqr,
    settings: TvlqrSettings,
    replan: Option<Replan>,
}

impl Retarget {
    /// The change of target of `motion` at `at` (s) to `target` (m), re-designed in the
    /// ansatz of `design` ([`Retargeted::new`]), with the TVLQR along the new reference and
    /// the LQR at the new target of `settings`' weights.
    pub fn new(
        design: &LinearDesign,
        motion: Arc<dyn CartMotion>,
        at: f64,
        target: f64,
        settings: &TvlqrSettings,
    ) -> Result<Self, TrackError> {
        let reference = Arc::new(Retargeted::new(design, motion, at, target)?);
        let tracked = Tvlqr::new(reference.clone(), settings)?;
        let lqr = Lqr::at_rest(reference.plant(), settings.weights_value(), target)?;
        Ok(Self {
            reference,
            tracked,
            lqr,
            settings: settings.clone(),
            replan: None,
        })
    }

    /// The same, with the re-planner `replan` aiming at the new target after the change.
    pub(crate) fn with_replan(mut self, replan: &Replan) -> Result<Self, TrackError> {
        self.replan = Some(
            replan
                .fresh()
                .with_target(self.target(), self.settings.weights_value())?,
        );
        Ok(self)
    }

    /// When the target changes, s.
    pub fn at(&self) -> f64 {
        self.reference.at
    }

    /// The new target, m.
    pub fn target(&self) -> f64 {
        self.reference.target
    }

    /// The open loop's reference: the design, then the re-design.
    pub fn reference(&self) -> &Arc<Retargeted> {
        &self.reference
    }

    /// The TVLQR along the new reference (its gains after the change are the ones it uses).
    pub fn tracker(&self) -> &Tvlqr {
        &self.tracked
    }

    /// The LQR at the new target.
    pub fn regulator(&self) -> &Lqr {
        &self.lqr
    }

    /// `replan` (the run's re-planner until the change) aiming at the new target, with plans
    /// of its own.
    pub(crate) fn replan_after(&self, replan: &Replan) -> Result<Replan, TrackError> {
        match &self.replan {
            Some(r) => Ok(r.fresh()),
            None => replan
                .fresh()
                .with_target(self.target(), self.settings.weights_value()),
        }
    }
}

/// One controller until `at` and another from then on: what a run flies when its target
/// changes. Each decides at its own samples; a sample taken before `at` is held (or followed)
/// by the controller that took it.
pub struct Switched<A, B> {
    /// The controller until the change.
    pub before: A,
    /// The controller from the change on.
    pub after: B,
    /// When the controllers change, s.
    pub at: f64,
}

impl<A: Controller, B: Controller> Controller for Switched<A, B> {
    fn name(&self) -> String {
        self.before.name()
    }

    fn control(&self, t: f64, x: &[f64]) -> f64 {
        if t < self.at {
            self.before.control(t, x)
        } else {
            self.after.control(t, x)
        }
    }

    fn feedback(&self) -> bool {
        self.before.feedback() || self.after.feedback()
    }

    fn prescribed_cart(&self, t: f64) -> Option<[f64; 3]> {
        if t < self.at {
            self.before.prescribed_cart(t)
        } else {
            self.after.prescribed_cart(t)
        }
    }

    fn rate_hz(&self) -> Option<f64> {
        self.before.rate_hz().or_else(|| self.after.rate_hz())
    }

    fn between_samples(&self, sampled_at: f64, u: f64, t: f64) -> f64 {
        if sampled_at < self.at {
            self.before.between_samples(sampled_at, u, t)
        } else {
            self.after.between_samples(sampled_at, u, t)
        }
    }
}

/// `at` inside `(0, tf)` and `target` finite.
fn check(at: f64, target: f64, tf: f64) -> Result<(), TrackError> {
    if !(at.is_finite() && at > 0.0 && at < tf) {
        return Err(TrackError::InvalidInput {
            name: "retarget_at",
            value: at,
            reason: "the target changes during the move: give a time inside (0, tf)",
        });
    }
    if !target.is_finite() {
        return Err(TrackError::InvalidInput {
            name: "retarget_d",
            value: target,
            reason: "must be a finite position",
        });
    }
    Ok(())
}
