//! Θ against tf: one design evaluated at many durations, each validated by the exact simulator
//! (`docs/theory.md` (T3.1)–(T3.2) for Θ, §6 for the simulator). Only final figures are kept.

use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;
use sta_core::{Move, Plant};
use sta_design::PlantSpec;
use sta_sim::{Outcome, Simulator};

use crate::design::Design;
use crate::error::SweepError;

/// The fixed part of a sweep: the model the motion is designed on, the plant it runs on
/// (the same by default) and the displacement.
#[derive(Clone)]
pub struct Case {
    /// The design model.
    pub model: PlantSpec,
    /// The plant simulated (differs from `model` to study a mismatch).
    pub plant: Arc<dyn Plant>,
    /// Displacement d, m.
    pub d: f64,
}

impl std::fmt::Debug for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Case")
            .field("model", &self.model)
            .field("plant", &self.plant.describe())
            .field("d", &self.d)
            .finish()
    }
}

impl Case {
    /// A move of `d` metres designed on and run on `model` (a [`PlantSpec`], or a
    /// `Pendulum`).
    pub fn new(model: impl Into<PlantSpec>, d: f64) -> Result<Self, SweepError> {
        if !d.is_finite() {
            return Err(SweepError::InvalidInput {
                name: "d",
                value: d,
                reason: "must be a finite number",
            });
        }
        let model = model.into();
        let plant = model
            .build()
            .map_err(|e| SweepError::Plant(e.to_string()))?;
        Ok(Self { model, plant, d })
    }

    /// The same case run on another plant (described, or a `Pendulum`).
    pub fn with_plant(self, plant: impl Into<PlantSpec>) -> Result<Self, SweepError> {
        let plant = plant
            .into()
            .build()
            .map_err(|e| SweepError::Plant(e.to_string()))?;
        Ok(Self { plant, ..self })
    }

    /// The same case run on any plant, such as one a user implemented.
    pub fn with_plant_model(self, plant: Arc<dyn Plant>) -> Self {
        Self { plant, ..self }
    }
}

/// How one duration fared.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The run reached tf and Θ is defined.
    Ok,
    /// |θ| reached π/2 before tf.
    Fell,
    /// The final excitation exceeds the range of Θ (`2 m g l`).
    OutOfRange,
    /// The design or the integration failed; the reason is kept.
    Failed(String),
    /// Not run: the design's time budget had run out (the sweeps then fail with
    /// [`SweepError::TimeBudget`]).
    TimeBudget,
}

/// The final figures of one run of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Duration tf, s.
    pub tf: f64,
    /// Θ in degrees, when defined.
    pub fictitious_angle_deg: Option<f64>,
    /// θ at the end (at tf, or at the fall), rad; `None` when the run failed.
    pub theta_final: Option<f64>,
    /// θ' at the end, rad/s; `None` when the run failed.
    pub theta_dot_final: Option<f64>,
    /// max |θ| over the run, rad.
    pub max_abs_theta: Option<f64>,
    /// Time of the fall, s.
    pub fell_at: Option<f64>,
    /// ΔE/(m g l) = 2 sin²(Θ/2) (T3.1): monotone in Θ and defined also out of range; +∞ for a
    /// fall or a failure. This is what the searches minimise.
    pub energy_ratio: f64,
    /// Outcome class.
    pub status: Status,
}

impl SweepPoint {
    /// Whether the pendulum fell.
    pub fn fell(&self) -> bool {
        self.status == Status::Fell
    }

    fn from_outcome(tf: f64, o: &Outcome) -> Self {
        let status = if o.fell() {
            Status::Fell
        } else if o.out_of_range() {
            Status::OutOfRange
        } else {
            Status::Ok
        };
        let energy_ratio = match (&status, o.fictitious) {
            (Status::Fell, _) | (_, None) => f64::INFINITY,
            (_, Some(f)) => f.energy_ratio(),
        };
        Self {
            tf,
            fictitious_angle_deg: o.fictitious_angle_deg(),
            theta_final: Some(o.theta_final),
            theta_dot_final: Some(o.theta_dot_final),
            max_abs_theta: Some(o.max_abs_theta),
            fell_at: o.fell_at,
            energy_ratio: if energy_ratio.is_nan() {
                f64::INFINITY
            } else {
                energy_ratio
            },
            status,
        }
    }

    fn failed(tf: f64, reason: String) -> Self {
        Self {
            tf,
            fictitious_angle_deg: None,
            theta_final: None,
            theta_dot_final: None,
            max_abs_theta: None,
            fell_at: None,
            energy_ratio: f64::INFINITY,
            status: Status::Failed(reason),
        }
    }
}

/// Designs the move of `case` in duration `tf` and simulates it. Never fails: a design or
/// integration failure is recorded in the point's [`Status`].
pub fn evaluate(design: &dyn Design, case: &Case, tf: f64, sim: &Simulator) -> SweepPoint {
    if design.deadline().expired() {
        return SweepPoint {
            status: Status::TimeBudget,
            ..SweepPoint::failed(tf, String::new())
        };
    }
    let mv = match Move::new(case.d, tf) {
        Ok(m) => m,
        Err(e) => return SweepPoint::failed(tf, e.to_string()),
    };
    let motion = match design.motion(&case.model, mv) {
        Ok(m) => m,
        Err(e) => return SweepPoint::failed(tf, e),
    };
    match sim.simulate(&*motion, &*case.plant) {
        Ok(o) => SweepPoint::from_outcome(tf, &o),
        Err(e) => SweepPoint::failed(tf, e.to_string()),
    }
}

/// [`SweepError::TimeBudget`] when any of `points` was not run for want of time.
pub(crate) fn check_budget<'a>(
    design: &dyn Design,
    points: impl IntoIterator<Item = &'a SweepPoint>,
) -> Result<(), SweepError> {
    let (mut done, mut skipped) = (0, 0);
    for p in points {
        if p.status == Status::TimeBudget {
            skipped += 1;
        } else {
            done += 1;
        }
    }
    if skipped == 0 {
        return Ok(());
    }
    Err(SweepError::TimeBudget {
        seconds: design.deadline().seconds().unwrap_or(0.0),
        done,
        total: done + skipped,
    })
}

pub(crate) fn check_durations(tfs: &[f64]) -> Result<(), SweepError> {
    if tfs.is_empty() {
        return Err(SweepError::InvalidRange {
            name: "tf".into(),
            spec: "[]".into(),
            reason: "no durations given".into(),
        });
    }
    for &tf in tfs {
        if !(tf.is_finite() && tf > 0.0) {
            return Err(SweepError::InvalidInput {
                name: "tf",
                value: tf,
                reason: "durations must be positive finite numbers",
            });
        }
    }
    Ok(())
}

/// Θ(tf) (and θ(tf), θ'(tf), the fall) for every duration in `tfs`, in order; the runs are
/// spread over rayon's pool.
///
/// ```
/// use sta_sim::{SimSettings, Simulator};
/// use sta_sweep::{sweep_tf, Case, Designer, PlantSpec};
/// let case = Case::new(PlantSpec::pendulum(10.0), 2.0)?;
/// let sim = Simulator::new(SimSettings::default())?;
/// let pts = sweep_tf(&Designer::paper(), &case, &[0.5, 6.0], &sim)?;
/// assert!(pts[0].fell());                                  // far too fast
/// assert!((pts[1].fictitious_angle_deg.unwrap() - 0.3811).abs() < 1e-3); // the paper's Fig. 3
/// // a crane's hook and load, hanging, in its own unique design
/// let crane = Case::new(PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging(), 2.0)?;
/// let pts = sweep_tf(&Designer::default_design(), &crane, &[3.0], &sim)?;
/// assert!(pts[0].fictitious_angle_deg.unwrap() < 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn sweep_tf(
    design: &dyn Design,
    case: &Case,
    tfs: &[f64],
    sim: &Simulator,
) -> Result<Vec<SweepPoint>, SweepError> {
    check_durations(tfs)?;
    let points: Vec<SweepPoint> = tfs
        .par_iter()
        .map(|&tf| evaluate(design, case, tf, sim))
        .collect();
    check_budget(design, &points)?;
    Ok(points)
}
