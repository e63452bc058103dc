//! The reports every front end renders: a design (`sta design --format json`, `Protocol.report`
//! in Python), a simulation (`sta simulate`, `sta.simulate`) and the `params` of a tracked move
//! (`sta track`; its figures and the report around them are `sta_track`'s). Each is a typed `Serialize` struct built once
//! here; the command line's table, CSV and JSON and the Python dicts are renderings of the same
//! value, so they give the same keys (`README.md`, "JSON output"; the figures are those of
//! `docs/theory.md` §3, §4, §5, §7 and §10).
//!
//! Numbers that are not finite serialise as `null`. A chain's per-link figures are under
//! `links` (cart outward); the top-level `theta_final_rad`, `theta_dot_final_rad_s` are link 1's
//! and `max_abs_theta_deg` is the largest over every link.

mod design;
mod simulation;

pub use design::{
    checked_design_report, design_report, BasisCoefficients, DesignFigures, DesignReport,
    MethodFigures,
};
pub use simulation::{
    simulation_report, IntegratorReport, LengthSensitivity, LinearReport, LinkReport, ModeReport,
    SimulationReport,
};

use serde::Serialize;
use serde_json::{Map, Value};
use sta_core::{CartFigures, CartMotion};
use sta_optim::Limits;
use sta_sim::{FictitiousAngle, SimSettings};

use crate::choice::DesignSpec;
use crate::error::DesignError;
use crate::plant::PlantSpec;

/// A number as JSON: itself when finite, `null` otherwise.
pub fn finite_or_null(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// Θ in degrees: `None` when undefined or out of range (a `null` in JSON).
pub fn angle_deg(f: Option<FictitiousAngle>) -> Option<f64> {
    f.and_then(|f| f.degrees())
}

/// The cart figures under the keys `cart_final_m`, `cart_final_velocity_m_s`,
/// `peak_velocity_m_s` (m/s), `peak_acceleration_m_s2` (m/s²), `peak_jerk_m_s3` (m/s³),
/// `cart_min_m`, `cart_max_m` (m); flattened into the reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CartReport {
    /// Cart position at tf, m.
    pub cart_final_m: f64,
    /// Cart velocity at tf, m/s.
    pub cart_final_velocity_m_s: f64,
    /// max |x0'|, m/s.
    pub peak_velocity_m_s: f64,
    /// max |x0''|, m/s².
    pub peak_acceleration_m_s2: f64,
    /// max |x0'''|, m/s³.
    pub peak_jerk_m_s3: f64,
    /// Lowest cart position, m.
    pub cart_min_m: f64,
    /// Highest cart position, m.
    pub cart_max_m: f64,
}

impl From<&CartFigures> for CartReport {
    fn from(f: &CartFigures) -> Self {
        Self {
            cart_final_m: f.final_position,
            cart_final_velocity_m_s: f.final_velocity,
            peak_velocity_m_s: f.peak_velocity,
            peak_acceleration_m_s2: f.peak_acceleration,
            peak_jerk_m_s3: f.peak_jerk,
            cart_min_m: f.min_position,
            cart_max_m: f.max_position,
        }
    }
}

/// The cart figures of `motion`, or a numerical error (exit 4) when one cannot be computed in
/// double precision: a figure that overflows is an error, never a null in a report.
pub fn measured(motion: &dyn CartMotion) -> Result<CartFigures, DesignError> {
    let f = motion.cart_figures();
    let all = [
        ("peak velocity", f.peak_velocity),
        ("peak acceleration", f.peak_acceleration),
        ("peak jerk", f.peak_jerk),
        ("lowest cart position", f.min_position),
        ("highest cart position", f.max_position),
        ("final cart position", f.final_position),
        ("final cart velocity", f.final_velocity),
    ];
    match all.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => Err(DesignError::Numerical(format!(
            "the {name} of the cart cannot be computed in double precision ({v:e})"
        ))),
        None => Ok(f),
    }
}

/// A per-link list as JSON: a number for one link, a list for a chain.
pub fn per_link(v: &[f64]) -> Value {
    match v {
        [x] => finite_or_null(*x),
        _ => Value::Array(v.iter().map(|x| finite_or_null(*x)).collect()),
    }
}

/// The `params` of a design description: the plant's entries
/// ([`PlantSpec::parameters`]: `l`, `m` for chains, `g`, `system`), `d` (m), `tf` (s), `ansatz`
/// (the name used, the plant's default when none was given), `objective`, `limits`, `robust`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignParams {
    /// The design plant's entries.
    #[serde(flatten)]
    pub plant: Map<String, Value>,
    /// Displacement, m.
    pub d: f64,
    /// Duration, s (`None`, and left out, where the duration is the answer: `sta min-time`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tf: Option<f64>,
    /// The ansatz name used.
    pub ansatz: String,
    /// The objective asked for, if any.
    pub objective: Option<&'static str>,
    /// The limits asked for.
    pub limits: Limits,
    /// Whether robustness was asked for.
    pub robust: bool,
    /// The hoist, when the rope's length changes (`docs/theory.md` §11.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hoist: Option<crate::hoist::HoistChoice>,
    /// The start and end states, when not rest to rest (`docs/theory.md` §12.1); left out of
    /// JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundary: Option<sta_core::Boundary>,
}

/// The [`DesignParams`] of `spec`.
pub fn design_params(spec: &DesignSpec) -> DesignParams {
    DesignParams {
        plant: spec.plant.parameters(""),
        d: spec.d,
        tf: Some(spec.tf),
        ansatz: spec.choice.ansatz_for(&spec.plant),
        objective: spec.choice.objective.map(|o| o.as_str()),
        limits: spec.choice.limits,
        robust: spec.choice.robust,
        hoist: spec.choice.for_plant(&spec.plant).hoist,
        boundary: spec.boundary.clone(),
    }
}

/// The `params` entries of a simulation: the simulated plant (its
/// [`PlantSpec::parameters`] prefixed `plant_`), the integrator's `method`, `rtol` and `atol`,
/// `high_accuracy` (asked for), and `deviation_formulation` (whether the deviation from the
/// designed angle was integrated).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationParams {
    /// The simulated plant's entries (`plant_l`, `plant_m` for chains, `plant_g`).
    #[serde(flatten)]
    pub plant: Map<String, Value>,
    /// The integrator.
    pub method: &'static str,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Whether high accuracy was asked for.
    pub high_accuracy: bool,
    /// Whether the deviation from the designed angles was integrated.
    pub deviation_formulation: bool,
}

/// The [`SimulationParams`] of a run of `plant` with `settings`.
pub fn simulation_params(
    settings: &SimSettings,
    plant: &PlantSpec,
    high_accuracy: bool,
    deviation: bool,
) -> SimulationParams {
    SimulationParams {
        plant: plant.parameters("plant_"),
        method: settings.method.as_str(),
        rtol: settings.rtol,
        atol: settings.atol,
        high_accuracy,
        deviation_formulation: deviation,
    }
}

/// The `params` of a report: the design's, and the simulation's when the report is of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Params {
    /// The design description's entries.
    #[serde(flatten)]
    pub design: DesignParams,
    /// The run's entries, for a simulation.
    #[serde(flatten)]
    pub simulation: Option<SimulationParams>,
}

impl From<DesignParams> for Params {
    fn from(design: DesignParams) -> Self {
        Self {
            design,
            simulation: None,
        }
    }
}

/// The `params` of a simulation: the design's and the run's entries.
pub fn with_params(design: DesignParams, simulation: SimulationParams) -> Params {
    Params {
        design,
        simulation: Some(simulation),
    }
}

/// The true plant of a tracked move: `plant_l` and `plant_m` (lists, one entry per link, for
/// a single pendulum too) and `plant_g`, beside the design's [`DesignParams`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackParams {
    /// The design description's entries.
    #[serde(flatten)]
    pub design: DesignParams,
    /// Lengths of the true plant, m.
    pub plant_l: Vec<f64>,
    /// Masses of the true plant, kg.
    pub plant_m: Vec<f64>,
    /// Gravity of the true plant, m/s².
    pub plant_g: f64,
}

/// The design's `params` of a tracked move (`sta track --format json`, `sta.track`), which
/// the tracking reports flatten beside their own entries (`sta_track::TrackedParams`).
pub fn track_params(spec: &DesignSpec, truth: &PlantSpec) -> TrackParams {
    TrackParams {
        design: design_params(spec),
        plant_l: truth.stored("l").to_vec(),
        plant_m: truth.values("m").unwrap_or_default(),
        plant_g: truth.g,
    }
}

#[cfg(test)]
mod tests;
