//! The figures of a tracked move (`docs/theory.md` §9, Θ of (T7.8)), one [`TrackReport`] per
//! controller, and [`Tracking`]: the three controllers of one design — open loop, feedforward +
//! TVLQR, LQR only — run on the same true plant under the same [`Trial`] ([`Comparison`]).

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use sta_core::{CartMotion, Plant};

use crate::controller::{Controller, Lqr, OpenLoop};
use crate::error::TrackError;
use crate::hoist::Rope;
use crate::observer::{Observed, ObserverSettings};
use crate::replan::Replan;
use crate::retarget::{Retarget, Switched};
use crate::sim::{simulate, simulate_force_driven, simulate_hoisting, Run, Trial};
use crate::tvlqr::{Tvlqr, TvlqrSettings};

fn sim_err(e: sta_sim::SimError) -> TrackError {
    TrackError::Integration {
        what: "exact model",
        reason: e.to_string(),
    }
}

/// The fictitious angle Θ (deg) of the plant's state `(q, q')` (T7.8): `None` when the energy
/// exceeds the measure's range or the range is not finite (never a NaN).
pub fn fictitious_angle_deg(plant: &(impl Plant + ?Sized), q: &[f64], qd: &[f64]) -> Option<f64> {
    let range = plant.excitation_range();
    let e = plant.excitation_energy(q, qd);
    if !(range.is_finite() && range > 0.0 && e.is_finite()) {
        return None;
    }
    let x = (e.max(0.0) / range).sqrt();
    (x <= 1.0).then(|| 2.0 * x.asin().to_degrees())
}

/// The figures of one controller on one run. Serialised with exactly these names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackReport {
    /// Θ at `tf`, deg (`None`: fell before `tf`, or beyond the measure's range).
    pub fictitious_angle_deg: Option<f64>,
    /// Θ at `tf + settle`, deg (`None`: fell, or beyond the measure's range).
    pub fictitious_angle_settled_deg: Option<f64>,
    /// Whether the plant fell.
    pub fell: bool,
    /// When it fell, s.
    pub fell_at_s: Option<f64>,
    /// |x0 − d| where the run ended, m.
    pub cart_final_error_m: f64,
    /// max |x0''| commanded (before the drive's saturation), m/s².
    pub peak_acceleration_m_s2: f64,
    /// max |x0''| the drive applied, m/s² (never above `--drive-a-max`).
    pub peak_applied_acceleration_m_s2: f64,
    /// max |x0'|, m/s.
    pub peak_speed_m_s: f64,
    /// min x0, m.
    pub cart_min_m: f64,
    /// max x0, m.
    pub cart_max_m: f64,
    /// max |θ_i| over the run and the links, deg.
    pub max_abs_theta_deg: f64,
    /// Fraction of the run's time with the drive saturated (the applied input differing from
    /// the command).
    pub saturated_fraction: f64,
    /// max |F| applied to the free cart, N, when the run was driven by a force
    /// ([`Tracking::force_input`]; absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_force_n: Option<f64>,
}

impl TrackReport {
    /// The names of the figures, in the order of their fields (and of [`values`](Self::values)).
    pub const FIGURES: [&'static str; 12] = [
        "fictitious_angle_deg",
        "fictitious_angle_settled_deg",
        "fell",
        "fell_at_s",
        "cart_final_error_m",
        "peak_acceleration_m_s2",
        "peak_applied_acceleration_m_s2",
        "peak_speed_m_s",
        "cart_min_m",
        "cart_max_m",
        "max_abs_theta_deg",
        "saturated_fraction",
    ];

    /// The figures as numbers in the order of [`FIGURES`](Self::FIGURES): `fell` as 1 or 0,
    /// `None` where a figure is undefined or not finite.
    pub fn values(&self) -> [Option<f64>; 12] {
        let f = |x: f64| Some(x).filter(|x| x.is_finite());
        [
            self.fictitious_angle_deg.and_then(f),
            self.fictitious_angle_settled_deg.and_then(f),
            Some(if self.fell { 1.0 } else { 0.0 }),
            self.fell_at_s.and_then(f),
            f(self.cart_final_error_m),
            f(self.peak_acceleration_m_s2),
            f(self.peak_applied_acceleration_m_s2),
            f(self.peak_speed_m_s),
            f(self.cart_min_m),
            f(self.cart_max_m),
            f(self.max_abs_theta_deg),
            f(self.saturated_fraction),
        ]
    }

    /// The figures of `run` on `plant` (the true plant) for a move to `target` (m).
    pub fn from_run(plant: &(impl Plant + ?Sized), run: &Run, target: f64) -> Self {
        let n = plant.coordinates();
        let theta = |x: &[f64]| fictitious_angle_deg(plant, &x[2..2 + n], &x[2 + n..2 + 2 * n]);
        Self {
            fictitious_angle_deg: run.state_tf.as_deref().and_then(theta),
            fictitious_angle_settled_deg: if run.fell {
                None
            } else {
                theta(&run.state_end)
            },
            fell: run.fell,
            fell_at_s: run.fell_at,
            cart_final_error_m: (run.state_end[0] - target).abs(),
            peak_acceleration_m_s2: run.peak_command,
            peak_applied_acceleration_m_s2: run.peak_applied,
            peak_speed_m_s: run.peak_speed,
            cart_min_m: run.cart_min,
            cart_max_m: run.cart_max,
            max_abs_theta_deg: run.max_abs_theta.to_degrees(),
            saturated_fraction: run.saturated_fraction(),
            peak_force_n: run.peak_force.filter(|f| f.is_finite()),
        }
    }
}

impl Comparison {
    /// The controllers' names, as serialised, in the order of
    /// [`per_controller`](Self::per_controller); `replan` follows when it was run.
    pub const CONTROLLERS: [&'static str; 3] = ["open_loop", "tracked", "lqr_only"];

    /// The re-planner's name, as serialised.
    pub const REPLAN: &'static str = "replan";

    /// The controllers' names and their reports (the re-planner last, when it was run).
    pub fn per_controller(&self) -> Vec<(&'static str, &TrackReport)> {
        let [a, b, c] = Self::CONTROLLERS;
        let mut out = vec![
            (a, &self.open_loop),
            (b, &self.tracked),
            (c, &self.lqr_only),
        ];
        out.extend(self.replan.as_ref().map(|r| (Self::REPLAN, r)));
        out
    }

    /// The name of the observed tracker's report ([`Tracking::with_observer`]).
    pub const OBSERVED: &'static str = "observed";

    /// Every report with its name: the three controllers', then the observed tracker's when
    /// the run had one.
    pub fn reports(&self) -> Vec<(&'static str, &TrackReport)> {
        let mut all = self.per_controller().to_vec();
        if let Some(o) = &self.observed {
            all.push((Self::OBSERVED, o));
        }
        all
    }
}

/// Θ at tf of the design alone on the exact model, from rest and without any of the trial's
/// errors (`docs/theory.md` (T3.2), (T7.8)), by `sta_sim`'s simulator as `sta simulate`
/// computes it: what the feedforward leaves before any feedback, on the plant it was designed
/// for and on the true plant. `None`: the plant fell, or Θ is beyond its range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExactModelTheta {
    /// Θ at tf on the exact model of the design's own plant, deg.
    pub design_plant_deg: Option<f64>,
    /// Θ at tf on the exact model of the true plant (`--plant-l`, …), deg.
    pub true_plant_deg: Option<f64>,
}

/// What the controller commands: the cart's acceleration (the default) or a force on the free
/// cart (`sta track --input force`, `docs/theory.md` §10.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Input {
    /// x0'' (m/s²), applied to a cart that follows it.
    Acceleration,
    /// F (N) on a cart with a mass, the acceleration solved from the coupled model.
    Force,
}

/// The three controllers' figures on the same plant, errors and noise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// [`Input::Force`] when the runs were driven by a force; `None` (not serialised) for the
    /// cart's acceleration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input: Option<Input>,
    /// The design alone.
    pub open_loop: TrackReport,
    /// Feedforward + time-varying LQR, then the LQR at the target.
    pub tracked: TrackReport,
    /// The time-invariant LQR at the target from the start, no feedforward.
    pub lqr_only: TrackReport,
    /// Feedforward + TVLQR on a Kalman filter's estimate, when the run measures only the
    /// angles ([`Tracking::with_observer`]; not serialised otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observed: Option<TrackReport>,
    /// Re-planning every control step over the remaining time, then the LQR
    /// (`--controller replan`; not serialised when not run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan: Option<TrackReport>,
}

/// The three runs behind a [`Comparison`] (with trajectories when the trial records them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Runs {
    /// The design alone.
    pub open_loop: Run,
    /// Feedforward + TVLQR.
    pub tracked: Run,
    /// LQR only.
    pub lqr_only: Run,
    /// Feedforward + TVLQR on the observer's estimate, when the run has one.
    #[serde(default)]
    pub observed: Option<Run>,
    /// Re-planning, when asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replan: Option<Run>,
}

/// A design and its three controllers, built once and run on any true plant and trial.
///
/// ```
/// use std::sync::Arc;
/// use sta_core::{bases, LinearDesign, Move, Pendulum, Plant};
/// use sta_track::{Tracking, Trial, TvlqrSettings};
/// let design = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, bases::from_name("poly7")?).solve()?;
/// let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default())?;
/// let truth = Pendulum::new(10.5)?; // the pole is 5 % longer than designed for
/// let c = tracking.compare(&truth, &Trial::default())?;
/// assert!(c.open_loop.fictitious_angle_deg.unwrap() > 9.0);
/// assert!(c.tracked.fictitious_angle_settled_deg.unwrap() < 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct Tracking {
    design: Arc<dyn CartMotion>,
    open_loop: OpenLoop,
    tracked: Tvlqr,
    lqr_only: Lqr,
    /// The re-planner, when it is compared too ([`Tracking::with_replan`]).
    replan: Option<Replan>,
    /// The change of target mid-move, when there is one ([`Tracking::with_retarget`]).
    retarget: Option<Retarget>,
    target: f64,
    /// `Some(f_max)` when the controllers act on a force (`f_max`: its limit, N).
    force: Option<Option<f64>>,
    /// The observer of the fourth run, when the angles alone are measured.
    observer: Option<ObserverSettings>,
}

impl std::fmt::Debug for Tracking {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tracking")
            .field("design", &self.design.label())
            .field("tracked", &self.tracked)
            .field("target", &self.target)
            .finish()
    }
}

impl Tracking {
    /// The three controllers of `design` (the TVLQR and the regulators use the design's plant
    /// as their model and the weights of `settings`).
    pub fn new(design: Arc<dyn CartMotion>, settings: &TvlqrSettings) -> Result<Self, TrackError> {
        let tracked = Tvlqr::new(design.clone(), settings)?;
        let target = tracked.terminal().target();
        // hoisting: the regulator holds the load on the final length, as the terminal one
        let final_pendulum = tracked.rope().map(Rope::final_pendulum).transpose()?;
        let plant: &dyn Plant = match &final_pendulum {
            Some(p) => p,
            None => design.plant(),
        };
        let lqr_only = Lqr::at_rest(plant, settings.weights_value(), target)?;
        Ok(Self {
            open_loop: OpenLoop::new(design.clone()),
            design,
            tracked,
            lqr_only,
            replan: None,
            retarget: None,
            target,
            force: None,
            observer: None,
        })
    }

    /// The re-planner ([`Replan`]) compared with the other three, in the same runs.
    pub fn with_replan(mut self, replan: Replan) -> Self {
        self.replan = Some(replan);
        self
    }

    /// Every controller switched at `retarget`'s time to its new target
    /// ([`Retarget`], `docs/theory.md` §12.2): the open loop to the re-designed reference, the
    /// TVLQR to its gains along it, the LQR to the new target and the re-planner, when
    /// compared, to plans that end there. The figures (the cart's final error) are then
    /// measured against the new target. Not with an observer (the filter's model is the
    /// tracker's along one reference).
    pub fn with_retarget(mut self, retarget: Retarget) -> Result<Self, TrackError> {
        if self.observer.is_some() {
            return Err(observed_retarget(retarget.at()));
        }
        let retarget = match &self.replan {
            Some(r) => retarget.with_replan(r)?,
            None => retarget,
        };
        self.retarget = Some(retarget);
        Ok(self)
    }

    /// The change of target, when there is one.
    pub fn retarget(&self) -> Option<&Retarget> {
        self.retarget.as_ref()
    }

    /// Where the cart should end, m: the new target after a change, the design's d otherwise.
    pub fn final_target(&self) -> f64 {
        self.retarget.as_ref().map_or(self.target, Retarget::target)
    }

    /// The re-planner, when it is compared.
    pub fn replanner(&self) -> Option<&Replan> {
        self.replan.as_ref()
    }

    /// The same controllers acting on a force on the free cart (`sta track --input force`,
    /// `docs/theory.md` §10.3): each command is turned into a force by the exact inverse
    /// dynamics (T10.20) of the design's plant at the measured state — the designed force on
    /// the reference — clipped to `±f_max` (N) when given, and the true plant's cart moves under
    /// it ([`simulate_force_driven`]). [`TrackError::NoCartMass`] when the design's plant has
    /// no cart mass.
    pub fn force_input(mut self, f_max: Option<f64>) -> Result<Self, TrackError> {
        if self.tracked.rope().is_some() {
            return Err(TrackError::Hoisting(
                "--input force is not available: the trolley is driven by its acceleration",
            ));
        }
        if self.design.plant().cart_force_model().is_none() {
            return Err(TrackError::NoCartMass);
        }
        if let Some(f) = f_max {
            crate::error::positive("drive_f_max", f)?;
        }
        self.force = Some(f_max);
        Ok(self)
    }

    /// A fourth run beside the three: the tracker fed by a Kalman filter that measures the
    /// cart's position and speed and the angles, not the rates (`sta track --measure angle`,
    /// `docs/theory.md` §14.4). It needs a sampled trial.
    pub fn with_observer(mut self, settings: ObserverSettings) -> Self {
        self.observer = Some(settings);
        self
    }

    /// The observer's settings, when the runs include the observed tracker.
    pub fn observer(&self) -> Option<&ObserverSettings> {
        self.observer.as_ref()
    }

    /// What the controllers command.
    pub fn input(&self) -> Input {
        if self.force.is_some() {
            Input::Force
        } else {
            Input::Acceleration
        }
    }

    /// The design.
    pub fn design(&self) -> &Arc<dyn CartMotion> {
        &self.design
    }

    /// The tracker.
    pub fn tracker(&self) -> &Tvlqr {
        &self.tracked
    }

    /// The baseline regulator.
    pub fn regulator(&self) -> &Lqr {
        &self.lqr_only
    }

    /// The cart's target d, m.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The three runs on `true_plant` under `trial`.
    pub fn runs(
        &self,
        true_plant: &(impl Plant + ?Sized),
        trial: &Trial,
    ) -> Result<Runs, TrackError> {
        let (n, n_design) = (true_plant.coordinates(), self.design.plant().coordinates());
        if n != n_design {
            return Err(TrackError::Dimension(format!(
                "the true plant has {n} coordinates, the design's {n_design}"
            )));
        }
        let tf = self.design.duration();
        let target = self.final_target();
        let rope = self.true_rope(true_plant)?;
        if rope.is_some() && (self.observer.is_some() || self.replan.is_some()) {
            return Err(TrackError::Hoisting(
                "the observer and the re-planner are not available: they model the crane at \
                 a constant length (the TVLQR tracks the hoisting crane)",
            ));
        }
        if rope.is_some() && self.retarget.is_some() {
            return Err(TrackError::Hoisting(
                "a new target mid-move is not available: its re-design is the constant-length \
                 one (the hoisting move's load path is unique)",
            ));
        }
        let run = |c: &dyn Controller| match (self.force, &rope) {
            (_, Some(r)) => simulate_hoisting(true_plant, r, c, tf, target, trial),
            (None, None) => simulate(true_plant, c, tf, target, trial),
            (Some(f_max), None) => {
                simulate_force_driven(true_plant, self.design.plant(), f_max, c, tf, target, trial)
            }
        };
        if let Some(rt) = &self.retarget {
            if self.observer.is_some() {
                return Err(observed_retarget(rt.at()));
            }
            let at = rt.at();
            return Ok(Runs {
                open_loop: run(&OpenLoop::new(rt.reference().clone()))?,
                tracked: run(&Switched {
                    before: &self.tracked,
                    after: rt.tracker(),
                    at,
                })?,
                lqr_only: run(&Switched {
                    before: &self.lqr_only,
                    after: rt.regulator(),
                    at,
                })?,
                observed: None,
                replan: match &self.replan {
                    Some(r) => Some(run(&Switched {
                        before: r.fresh(),
                        after: rt.replan_after(r)?,
                        at,
                    })?),
                    None => None,
                },
            });
        }
        Ok(Runs {
            open_loop: run(&self.open_loop)?,
            tracked: run(&self.tracked)?,
            lqr_only: run(&self.lqr_only)?,
            observed: match &self.observer {
                Some(settings) => Some(run(&Observed::new(&self.tracked, settings, trial)?)?),
                None => None,
            },
            // plans of its own: runs of a Monte Carlo share this tracking across threads
            replan: match &self.replan {
                Some(r) => Some(run(&r.fresh())?),
                None => None,
            },
        })
    }

    /// The rope of a hoisting design with the load of `true_plant` (T11.17); `None` when the
    /// design does not hoist.
    fn true_rope(&self, true_plant: &(impl Plant + ?Sized)) -> Result<Option<Rope>, TrackError> {
        self.tracked
            .rope()
            .map(|r| r.for_plant(true_plant))
            .transpose()
    }

    /// Θ of the design alone on the exact models of its own plant (`design_plant`, the
    /// design's [`CartMotion::plant`] as an owned plant) and of `true_plant`
    /// ([`ExactModelTheta`]).
    pub fn exact_model_theta(
        &self,
        design_plant: &(dyn Plant + 'static),
        true_plant: &(dyn Plant + 'static),
    ) -> Result<ExactModelTheta, TrackError> {
        let sim = sta_sim::Simulator::new(sta_sim::SimSettings::default()).map_err(sim_err)?;
        let theta = |p: &(dyn Plant + 'static)| -> Result<Option<f64>, TrackError> {
            Ok(sim
                .simulate(&*self.design, p)
                .map_err(sim_err)?
                .fictitious_angle_deg())
        };
        Ok(ExactModelTheta {
            design_plant_deg: theta(design_plant)?,
            true_plant_deg: theta(true_plant)?,
        })
    }

    /// The three reports on `true_plant` under `trial`.
    pub fn compare(
        &self,
        true_plant: &(impl Plant + ?Sized),
        trial: &Trial,
    ) -> Result<Comparison, TrackError> {
        let runs = self.runs(true_plant, trial)?;
        // with hoisting Θ is the swing on the final length (T11.11)
        let final_pendulum = self
            .true_rope(true_plant)?
            .map(|r| r.final_pendulum())
            .transpose()?;
        let target = self.final_target();
        let report = |r: &Run| match &final_pendulum {
            Some(p) => TrackReport::from_run(p, r, target),
            None => TrackReport::from_run(true_plant, r, target),
        };
        Ok(Comparison {
            input: self.force.map(|_| Input::Force),
            open_loop: report(&runs.open_loop),
            tracked: report(&runs.tracked),
            lqr_only: report(&runs.lqr_only),
            observed: runs.observed.as_ref().map(report),
            replan: runs.replan.as_ref().map(report),
        })
    }
}

fn observed_retarget(at: f64) -> TrackError {
    TrackError::InvalidInput {
        name: "retarget_at",
        value: at,
        reason: "a change of target is not available with the angles alone measured \
                 (measure angle): the filter's model follows one reference",
    }
}
