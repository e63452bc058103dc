//! Where a command's design comes from: the command line (`--l --d --tf` and the design choice
//! of `design.rs`) or a design file written by `sta design --save` (`--load FILE.json`).
//!
//! A design file stores the description of the design — pendulum, move, ansatz, objective,
//! limits, robustness — with a format version, and the coefficients it produced. Loading
//! re-derives the design from the description through the same code as the command line and
//! checks that the coefficients agree, so a file reproduces exactly the protocol that was saved
//! (and a file edited by hand, or one from a version that designs differently, is refused).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde::{Deserialize, Serialize};
use sta_core::Pendulum;
use sta_optim::Limits;
use thiserror::Error;

use crate::args::{ModelArgs, MoveArgs, SystemArg};
use crate::design::{DesignChoice, Designed, ObjectiveArg};
use crate::error::CliError;

/// The `format` field of a design file.
pub const FORMAT: &str = "sta-design";
/// The version of the design-file format this build reads and writes.
pub const VERSION: u32 = 1;
/// Largest relative difference between saved and re-derived coefficients (of the largest one).
const COEFFICIENT_RTOL: f64 = 1e-9;

/// A design file that cannot be used.
#[derive(Debug, Error)]
pub enum DesignFileError {
    /// The file cannot be read.
    #[error("cannot read design file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a design file of this format.
    #[error("{path} is not a valid sta design file: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The description no longer produces the saved coefficients.
    #[error(
        "{path} does not reproduce its design: coefficient {index} is {saved:e} in the file and \
         {derived:e} re-derived (the file was edited or written by a version that designs \
         differently; save it again)"
    )]
    Mismatch {
        /// The file.
        path: String,
        /// The first coefficient that differs.
        index: usize,
        /// Its saved value.
        saved: f64,
        /// Its re-derived value.
        derived: f64,
    },
}

/// The description of a design: everything needed to derive it again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Description {
    /// Pendulum length, m.
    pub l: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// `inverted` or `hanging`.
    pub system: String,
    /// Displacement, m.
    pub d: f64,
    /// Duration, s.
    pub tf: f64,
    /// Ansatz name as `--ansatz` takes it.
    pub ansatz: String,
    /// `accel-energy`, `peak-accel`, or none.
    pub objective: Option<String>,
    /// First-order insensitivity to the length.
    pub robust: bool,
    /// The limits.
    pub limits: Limits,
}

/// A design file: `{"format": "sta-design", "version": 1, "description": …, …}`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The version of sta that wrote it (for information).
    pub written_by: String,
    /// What to design.
    pub description: Description,
    /// The design's label (ansatz name).
    pub label: String,
    /// The coefficients in the ansatz's basis, to verify the re-derived design.
    pub basis_coefficients: Vec<f64>,
}

/// A design resolved to the command line's types.
pub struct Resolved {
    /// The model.
    pub model: ModelArgs,
    /// The move.
    pub mv: MoveArgs,
    /// The design choice.
    pub choice: DesignChoice,
}

impl Resolved {
    /// The validated design pendulum.
    pub fn pendulum(&self) -> Result<Pendulum, CliError> {
        self.model.pendulum()
    }

    /// Solves the design.
    pub fn design(&self) -> Result<Designed, CliError> {
        self.choice
            .design(self.model.pendulum()?, self.mv.movement()?)
    }
}

/// The design given on the command line, or `--load FILE`.
#[derive(Debug, Clone, Args)]
pub struct DesignSource {
    /// Take the design from a file written by `sta design --save` instead of the options.
    #[arg(long, value_name = "FILE", conflicts_with_all = [
        "l", "d", "tf", "g", "system", "ansatz", "objective", "robust",
        "v_max", "a_max", "j_max", "x_min", "x_max", "theta_max",
    ])]
    pub load: Option<PathBuf>,
    /// Pendulum length l, m (required without --load).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "load")]
    pub l: Option<f64>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    pub g: f64,
    /// Orientation of the pendulum.
    #[arg(long, value_enum, default_value_t = SystemArg::Inverted)]
    pub system: SystemArg,
    /// Cart displacement d, m (required without --load).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "load")]
    pub d: Option<f64>,
    /// Duration tf, s (required without --load).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "load")]
    pub tf: Option<f64>,
    #[command(flatten)]
    pub choice: DesignChoice,
}

impl DesignSource {
    /// The design's description, read (and verified) from `--load` or taken from the options,
    /// and the design it gives.
    pub fn design(&self) -> Result<(Resolved, Designed), CliError> {
        match &self.load {
            Some(path) => load(path),
            None => {
                let missing = |name: &str| CliError::Usage(format!("missing --{name}"));
                let r = Resolved {
                    model: ModelArgs {
                        l: self.l.ok_or_else(|| missing("l"))?,
                        g: self.g,
                        system: self.system,
                    },
                    mv: MoveArgs {
                        d: self.d.ok_or_else(|| missing("d"))?,
                        tf: self.tf.ok_or_else(|| missing("tf"))?,
                    },
                    choice: self.choice.clone(),
                };
                let designed = r.design()?;
                Ok((r, designed))
            }
        }
    }
}

fn objective_name(o: ObjectiveArg) -> String {
    o.to_possible_value()
        .map(|v| v.get_name().to_string())
        .unwrap_or_default()
}

/// The design file of a solved design.
pub fn design_file(
    model: &ModelArgs,
    mv: &MoveArgs,
    choice: &DesignChoice,
    designed: &Designed,
) -> DesignFile {
    let system = model
        .system
        .to_possible_value()
        .map(|v| v.get_name().to_string())
        .unwrap_or_default();
    DesignFile {
        format: FORMAT.into(),
        version: VERSION,
        written_by: format!("sta {}", env!("CARGO_PKG_VERSION")),
        description: Description {
            l: model.l,
            g: model.g,
            system,
            d: mv.d,
            tf: mv.tf,
            ansatz: choice.ansatz.clone(),
            objective: choice.objective.map(objective_name),
            robust: choice.robust,
            limits: choice.limits(),
        },
        label: designed.name(),
        basis_coefficients: basis_coefficients(designed),
    }
}

fn basis_coefficients(designed: &Designed) -> Vec<f64> {
    match designed {
        Designed::Linear(p, _) => p.coefficients().to_vec(),
        Designed::Exact(p) => p.coefficients().to_vec(),
    }
}

/// Writes the design file of a solved design to `path` (`-`: standard output).
pub fn save(
    path: &Path,
    model: &ModelArgs,
    mv: &MoveArgs,
    choice: &DesignChoice,
    designed: &Designed,
) -> Result<(), CliError> {
    let file = design_file(model, mv, choice, designed);
    let text = serde_json::to_string_pretty(&file).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    crate::sink::write_text(path, &(text + "\n"))
}

/// Reads a design file, re-derives its design and checks the coefficients.
pub fn load(path: &Path) -> Result<(Resolved, Designed), CliError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| DesignFileError::Read {
        path: shown.clone(),
        source,
    })?;
    let invalid = |reason: String| DesignFileError::Invalid {
        path: shown.clone(),
        reason,
    };
    let file: DesignFile = serde_json::from_str(&text).map_err(|e| invalid(e.to_string()))?;
    if file.format != FORMAT {
        return Err(invalid(format!("format is '{}', not '{FORMAT}'", file.format)).into());
    }
    if file.version != VERSION {
        return Err(invalid(format!(
            "format version {} (this sta reads version {VERSION})",
            file.version
        ))
        .into());
    }
    let d = &file.description;
    let system = SystemArg::from_str(&d.system, false)
        .map_err(|_| invalid(format!("unknown system '{}'", d.system)))?;
    let objective = match &d.objective {
        None => None,
        Some(o) => Some(
            ObjectiveArg::from_str(o, false)
                .map_err(|_| invalid(format!("unknown objective '{o}'")))?,
        ),
    };
    let choice = DesignChoice {
        ansatz: d.ansatz.clone(),
        objective,
        robust: d.robust,
        v_max: d.limits.v_max,
        a_max: d.limits.a_max,
        j_max: d.limits.j_max,
        x_min: d.limits.x_min,
        x_max: d.limits.x_max,
        theta_max: d.limits.theta_max_deg,
    };
    let resolved = Resolved {
        model: ModelArgs {
            l: d.l,
            g: d.g,
            system,
        },
        mv: MoveArgs { d: d.d, tf: d.tf },
        choice,
    };
    let designed = resolved.design()?;
    let derived = basis_coefficients(&designed);
    if derived.len() != file.basis_coefficients.len() {
        return Err(invalid(format!(
            "{} coefficients saved, the description gives {}",
            file.basis_coefficients.len(),
            derived.len()
        ))
        .into());
    }
    let scale = derived
        .iter()
        .fold(0.0f64, |m, c| m.max(c.abs()))
        .max(1e-300);
    for (index, (&saved, &new)) in file.basis_coefficients.iter().zip(&derived).enumerate() {
        if !saved.is_finite() || (saved - new).abs() > COEFFICIENT_RTOL * scale {
            return Err(DesignFileError::Mismatch {
                path: shown,
                index,
                saved,
                derived: new,
            }
            .into());
        }
    }
    Ok((resolved, designed))
}
