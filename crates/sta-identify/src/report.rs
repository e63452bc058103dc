//! The identification's typed report and the plant file (`docs/theory.md` §14.1): what every
//! front end renders (table, CSV, JSON, Python dict), and the JSON that `--plant-file` reads.

use serde::{Deserialize, Serialize};
use sta_design::PlantSpec;

/// The `format` field of a plant file.
pub const PLANT_FILE_FORMAT: &str = "sta-plant";

/// An estimate with its standard deviation and 95 % interval (value ± 1.96 σ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Its standard deviation, from the residual variance × (JᵀJ)⁻¹.
    pub std: f64,
    /// Lower end of the 95 % interval.
    pub lo: f64,
    /// Upper end of the 95 % interval.
    pub hi: f64,
}

/// One mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModeEstimate {
    /// Undamped angular frequency ω, rad/s.
    pub omega_rad_s: Estimate,
    /// Damping ratio ζ.
    pub zeta: Estimate,
}

/// What `sta identify` found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentifyReport {
    /// The model fitted.
    pub model: String,
    /// Samples of the trace.
    pub samples: usize,
    /// The modes, slowest first.
    pub modes: Vec<ModeEstimate>,
    /// Effective length of each link, m (one link).
    pub length_m: Vec<Estimate>,
    /// Viscous joint damping of each link, N m s/rad, for the masses in `mass_kg`.
    pub damping_n_m_s_rad: Vec<Estimate>,
    /// The masses the damping is for, kg.
    pub mass_kg: Vec<f64>,
    /// Largest |θ| of the fitted swing, degrees.
    pub amplitude_deg: f64,
    /// Standard deviation of the residuals.
    pub residual_std: f64,
    /// Unit of the residuals (`rad` or `m`).
    pub residual_unit: String,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
}

/// A plant file: the plant that `--plant-file` gives to every command, and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantFile {
    /// [`PLANT_FILE_FORMAT`].
    pub format: String,
    /// Version 1.
    pub version: u32,
    /// The plant, as `--l/--m/--damping/--system` describe it.
    pub plant: PlantSpec,
    /// The identification that found it, when one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identified: Option<IdentifyReport>,
}

impl PlantFile {
    /// The current version.
    pub const VERSION: u32 = 1;

    /// A file for `plant`.
    pub fn new(plant: PlantSpec, identified: Option<IdentifyReport>) -> Self {
        Self {
            format: PLANT_FILE_FORMAT.into(),
            version: Self::VERSION,
            plant,
            identified,
        }
    }
}
