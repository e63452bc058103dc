//! The reports of a tracked move as every front end renders them (`sta track` as a table, CSV
//! or JSON; Python's `sta.track` dict): typed `Serialize` structs built once, so the keys are
//! the same everywhere (`README.md`, "JSON output"; the figures are Θ of `docs/theory.md`
//! (T7.8) under the feedback of §9). A non-finite number serialises as `null`.
//!
//! The design's own `params` entries are the caller's type `D` (the design layer's, flattened),
//! so this crate need not know how a design is described.

use serde::Serialize;

use crate::montecarlo::{MonteCarloParams, MonteCarloReport};
use crate::options::TrackParams;
use crate::report::{Comparison, ExactModelTheta};

/// The `params` of a tracked move: the design's entries `D`, the options of the run
/// ([`TrackParams`]) and, for a Monte Carlo study, its settings ([`MonteCarloParams`]), all at
/// one level (a later entry of the same name wins).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackedParams<D> {
    /// The design's entries (plant, displacement, duration, ansatz, limits, …).
    #[serde(flatten)]
    pub design: D,
    /// The feedback and the errors of the run, under their command-line names.
    #[serde(flatten)]
    pub options: TrackParams,
    /// The study's settings, for a Monte Carlo.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarloParams>,
}

impl<D> TrackedParams<D> {
    /// The `params` of one run: the design's entries and the run's options.
    pub fn new(design: D, options: TrackParams) -> Self {
        Self {
            design,
            options,
            monte_carlo: None,
        }
    }

    /// The same with a Monte Carlo study's settings.
    pub fn with_monte_carlo(self, study: MonteCarloParams) -> Self {
        Self {
            monte_carlo: Some(study),
            ..self
        }
    }
}

/// One tracked run (`sta track --format json`): `open_loop`, `tracked`, `lqr_only` (each a
/// [`TrackReport`](crate::TrackReport)), `exact_model_theta_deg` (the design alone on the exact
/// models, [`ExactModelTheta`]) and `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport<P> {
    /// The three controllers' figures.
    #[serde(flatten)]
    pub comparison: Comparison,
    /// Θ at tf of the design alone on the exact models of the design's and the true plant.
    pub exact_model_theta_deg: ExactModelTheta,
    /// Everything needed to run it again.
    pub params: P,
}

/// A Monte Carlo study (`sta track --runs N --format json`): the [`MonteCarloReport`] under its
/// field names (`runs`, `seed`, `uncertainty`, `success_deg`, `x_min`, `x_max`, the rates,
/// `quantiles`) and `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyReport<P> {
    /// The study's rates and quantiles.
    #[serde(flatten)]
    pub summary: MonteCarloReport,
    /// Everything needed to run it again.
    pub params: P,
}
