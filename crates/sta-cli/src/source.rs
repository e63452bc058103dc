//! Where a command's design comes from: the command line (`--l --d --tf` and the design choice
//! of `design.rs`) or a design file written by `sta design --save` (`--load FILE.json`).
//!
//! A design file stores the description of the design (`sta_design::DesignSpec`: plant, move, ansatz, objective,
//! limits, robustness — with a format version, and the coefficients it produced. Loading
//! re-derives the design from the description through the same code as the command line and
//! checks that the coefficients agree, so a file reproduces exactly the protocol that was saved
//! (and a file edited by hand, or one from a version that designs differently, is refused).

use std::path::{Path, PathBuf};

use clap::Args;
use sta_design::{DesignSpec, PlantSpec};

use crate::args::{parse_list, plant_spec, FloatList, MoveArgs, SystemArg};
use crate::design::{DesignChoice, Designed};
use crate::design_file::{DesignFile, DesignFileError, FORMAT, VERSION};
use crate::error::CliError;

/// Largest relative difference between saved and re-derived coefficients (of the largest one).
const COEFFICIENT_RTOL: f64 = 1e-9;

/// A design resolved to the command line's types.
pub struct Resolved {
    /// The design model.
    pub plant: PlantSpec,
    /// The move.
    pub mv: MoveArgs,
    /// The design choice.
    pub choice: DesignChoice,
}

impl Resolved {
    /// The whole description, as a design file stores it.
    pub fn spec(&self) -> DesignSpec {
        DesignSpec::new(self.plant.clone(), self.mv.d, self.mv.tf).with_choice(self.choice.choice())
    }

    /// The design, through the facade.
    pub fn design(&self) -> Result<Designed, CliError> {
        Ok(sta_design::design(&self.spec())?)
    }
}

#[derive(Debug, Clone, Args)]
pub struct DesignSource {
    /// Take the design from a file written by `sta design --save` instead of the options.
    #[arg(long, value_name = "FILE", conflicts_with_all = [
        "l", "m", "d", "tf", "g", "system", "ansatz", "objective", "robust",
        "v_max", "a_max", "j_max", "x_min", "x_max", "theta_max",
        "insensitive", "residual_max", "range_samples",
    ])]
    pub load: Option<PathBuf>,
    /// Link lengths, m, cart outward (required without --load): `--l 1,0.8` is a double
    /// pendulum.
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true, required_unless_present = "load")]
    pub l: Option<FloatList>,
    /// Link masses, kg, cart outward (default 1 each; only ratios matter).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub m: Option<FloatList>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    pub g: f64,
    /// Orientation of the plant.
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
                let l = self.l.as_ref().ok_or_else(|| missing("l"))?;
                let r = Resolved {
                    plant: plant_spec(
                        &l.0,
                        self.m.as_ref().map(|m| m.0.as_slice()),
                        self.g,
                        self.system,
                    )?,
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

pub fn design_file(resolved: &Resolved, designed: &Designed) -> DesignFile {
    DesignFile {
        format: FORMAT.into(),
        version: VERSION,
        written_by: format!("sta {}", env!("CARGO_PKG_VERSION")),
        description: resolved.spec(),
        label: designed.name(),
        basis_coefficients: basis_coefficients(designed),
    }
}

fn basis_coefficients(designed: &Designed) -> Vec<f64> {
    match designed {
        Designed::Linear(p, _) => p.coefficients().to_vec(),
        Designed::Exact(p) => p.coefficients().to_vec(),
        Designed::Shooting(p) => p.correction_coefficients().concat(),
    }
}

/// Writes the design file of a solved design to `path` (`-`: standard output).
pub fn save(path: &Path, resolved: &Resolved, designed: &Designed) -> Result<(), CliError> {
    let file = design_file(resolved, designed);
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
    d.plant.build().map_err(|e| invalid(e.to_string()))?;
    let resolved = Resolved {
        plant: d.plant.clone(),
        mv: MoveArgs { d: d.d, tf: d.tf },
        choice: DesignChoice::from_choice(&d.choice),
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
