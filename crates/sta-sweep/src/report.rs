//! The reports of a sweep of Θ(tf) (`sta sweep`, `sta.sweep`), of the duration of least Θ
//! (`sta optimal-tf`, `sta.optimal_tf`) and of a map over d × l (`sta map`): typed
//! `Serialize` structs built once here (`docs/theory.md` §3, (T3.2); the paper's Fig. 4), so
//! that the command line's JSON, CSV and tables and the Python dicts give the same keys.
//! Numbers that are not finite serialise as `null`.

use serde::Serialize;
use serde_json::{Map as JsonMap, Value};
use sta_sim::SimSettings;

use crate::map::Map;
use crate::optimal::{OptimalTf, TfSearch};
use crate::sweep::{Status, SweepPoint};
use crate::PlantSpec;

/// A point's status as reports give it: `ok`, `fell`, `out_of_range`, `failed: REASON`,
/// `time_budget`.
pub fn status_text(status: &Status) -> String {
    match status {
        Status::Ok => "ok".into(),
        Status::Fell => "fell".into(),
        Status::OutOfRange => "out_of_range".into(),
        Status::Failed(r) => format!("failed: {r}"),
        Status::TimeBudget => "time_budget".into(),
    }
}

/// The plants and integrator of a sweep: the design plant's entries
/// ([`PlantSpec::parameters`]: `l`, `m` for chains, `g`, `system`), the move's `d` (m), the
/// design's `ansatz`, the simulated plant's (`plant_l`, `plant_m`, `plant_g`), `rtol`, `atol`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepParams {
    /// The design plant's entries.
    #[serde(flatten)]
    pub plant: JsonMap<String, Value>,
    /// Displacement, m.
    pub d: f64,
    /// The design's label.
    pub ansatz: String,
    /// The simulated plant's entries.
    #[serde(flatten)]
    pub truth: JsonMap<String, Value>,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    pub atol: f64,
}

impl SweepParams {
    /// The entries of a sweep of a move by `d` designed as `ansatz` on `model` and simulated
    /// on `truth` with `settings`.
    pub fn new(
        model: &PlantSpec,
        truth: &PlantSpec,
        d: f64,
        ansatz: String,
        settings: &SimSettings,
    ) -> Self {
        Self {
            plant: model.parameters(""),
            d,
            ansatz,
            truth: truth.parameters("plant_"),
            rtol: settings.rtol,
            atol: settings.atol,
        }
    }
}

/// One duration of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPointReport {
    /// Duration, s.
    pub tf_s: f64,
    /// Θ, deg (`null` when undefined).
    pub fictitious_angle_deg: Option<f64>,
    /// θ_1(tf), rad.
    pub theta_final_rad: Option<f64>,
    /// θ_1'(tf), rad/s.
    pub theta_dot_final_rad_s: Option<f64>,
    /// Whether the plant fell.
    pub fell: bool,
    /// When it fell, s.
    pub fell_at_s: Option<f64>,
    /// [`status_text`].
    pub status: String,
}

impl From<&SweepPoint> for SweepPointReport {
    fn from(p: &SweepPoint) -> Self {
        Self {
            tf_s: p.tf,
            fictitious_angle_deg: p.fictitious_angle_deg,
            theta_final_rad: p.theta_final,
            theta_dot_final_rad_s: p.theta_dot_final,
            fell: p.fell(),
            fell_at_s: p.fell_at,
            status: status_text(&p.status),
        }
    }
}

/// The report of a sweep of Θ(tf): `points` and `params` (with the integrator's `method`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// Every duration, in order.
    pub points: Vec<SweepPointReport>,
    /// The inputs.
    pub params: SweepReportParams,
}

/// The inputs of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReportParams {
    /// Plants, move, design and tolerances.
    #[serde(flatten)]
    pub sweep: SweepParams,
    /// The integrator.
    pub method: &'static str,
}

impl SweepReport {
    /// The report of `points`, swept with `params` by the integrator of `settings`.
    pub fn new(points: &[SweepPoint], params: SweepParams, settings: &SimSettings) -> Self {
        Self {
            points: points.iter().map(SweepPointReport::from).collect(),
            params: SweepReportParams {
                sweep: params,
                method: settings.method.as_str(),
            },
        }
    }
}

/// A local minimum of Θ(tf).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinimumReport {
    /// Duration, s.
    pub tf_s: f64,
    /// ω tf, with ω the slowest mode's angular frequency (rad/s).
    pub omega_tf: f64,
    /// Θ there, deg.
    pub fictitious_angle_deg: Option<f64>,
}

/// The report of the duration of least Θ: `tf_opt_s`, `omega_tf_opt`,
/// `fictitious_angle_deg` (`null` when every duration falls or is out of range),
/// `tf_opt_at_range_end`, `local_minima`, `simulations` and `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalTfReport {
    /// The duration of least Θ, s.
    pub tf_opt_s: Option<f64>,
    /// ω tf there.
    pub omega_tf_opt: Option<f64>,
    /// The least Θ, deg.
    pub fictitious_angle_deg: Option<f64>,
    /// Whether the least Θ is at an end of the range (not a minimum).
    pub tf_opt_at_range_end: bool,
    /// Every local minimum, least Θ first.
    pub local_minima: Vec<MinimumReport>,
    /// Simulations run.
    pub simulations: usize,
    /// The inputs.
    pub params: OptimalTfParams,
}

/// The inputs of a search for the duration of least Θ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalTfParams {
    /// Plants, move, design and tolerances.
    #[serde(flatten)]
    pub sweep: SweepParams,
    /// Shortest duration searched, s.
    pub tf_min_s: f64,
    /// Longest duration searched, s.
    pub tf_max_s: f64,
    /// Durations scanned.
    pub scan_points: usize,
    /// Tolerance of the refinement, s.
    pub xtol_s: f64,
}

impl OptimalTfReport {
    /// The report of `r`, searched over `search` with `params`; `omega` (rad/s) is the slowest
    /// mode's angular frequency.
    pub fn new(r: &OptimalTf, omega: f64, search: &TfSearch, params: SweepParams) -> Self {
        Self {
            tf_opt_s: r.tf_opt,
            omega_tf_opt: r.tf_opt.map(|t| t * omega),
            fictitious_angle_deg: r.theta,
            tf_opt_at_range_end: r.at_range_end,
            local_minima: r
                .local_minima
                .iter()
                .map(|m| MinimumReport {
                    tf_s: m.tf,
                    omega_tf: m.tf * omega,
                    fictitious_angle_deg: m.theta,
                })
                .collect(),
            simulations: r.evaluations,
            params: OptimalTfParams {
                sweep: params,
                tf_min_s: search.grid.start(),
                tf_max_s: search.grid.end(),
                scan_points: search.grid.points(),
                xtol_s: search.xtol,
            },
        }
    }
}

/// One cell of a map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCellReport {
    /// Displacement, m.
    pub d: f64,
    /// Length (or length scale), m.
    pub l: f64,
    /// The duration of least Θ, s.
    pub tf_opt_s: Option<f64>,
    /// ω tf there.
    pub omega_tf_opt: Option<f64>,
    /// The least Θ, deg.
    pub fictitious_angle_deg: Option<f64>,
    /// Local minima found.
    pub local_minima: usize,
    /// Why there is no valid tf, when there is none.
    pub note: Option<String>,
}

/// The inputs of a map: the grids as given, `l_scale` for a chain scaled by a common factor,
/// the plant's `g` and `system`, the design's `ansatz`, the search's range in ω tf, its
/// `scan_points` and `xtol_s`, and the integrator's tolerances.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapParams {
    /// The displacements, as given.
    pub d: String,
    /// The lengths, as given.
    pub l: String,
    /// The scale factors of a chain's lengths, as given.
    pub l_scale: Option<String>,
    /// Gravity, m/s².
    pub g: f64,
    /// `hanging` or `inverted`.
    pub system: &'static str,
    /// The design's label.
    pub ansatz: String,
    /// Least ω tf searched.
    pub omega_tf_min: f64,
    /// Largest ω tf searched.
    pub omega_tf_max: f64,
    /// Durations scanned per cell.
    pub scan_points: usize,
    /// Tolerance of the refinement, s.
    pub xtol_s: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    pub atol: f64,
}

/// The report of a map: `cells` (l fastest), `simulations`, `seconds` (wall time) and
/// `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapReport {
    /// Every cell.
    pub cells: Vec<MapCellReport>,
    /// Simulations run.
    pub simulations: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// The inputs.
    pub params: MapParams,
}

impl MapReport {
    /// The report of `map`, `omega` (rad/s) giving each cell's slowest angular frequency from
    /// its length.
    pub fn new(map: &Map, omega: impl Fn(f64) -> f64, seconds: f64, params: MapParams) -> Self {
        Self {
            cells: map
                .cells
                .iter()
                .map(|c| MapCellReport {
                    d: c.d,
                    l: c.l,
                    tf_opt_s: c.tf_opt,
                    omega_tf_opt: c.tf_opt.map(|t| t * omega(c.l)),
                    fictitious_angle_deg: c.theta,
                    local_minima: c.local_minima,
                    note: c.note.clone(),
                })
                .collect(),
            simulations: map.evaluations,
            seconds,
            params,
        }
    }
}
