//! Where a command's design comes from: the command line (`--l --d --tf` and the design choice
//! of `design.rs`) or a design file written by `sta design --save` (`--load FILE.json`, or
//! `--load -` for standard input).
//!
//! A design file stores the description of the design (`sta_design::DesignSpec`: plant, move,
//! ansatz, objective, limits, robustness), with a format version, the coefficients it
//! produced and a check (`design_file.rs`). Loading re-derives the design from the
//! description through the same code as the command line and compares it with the file — the
//! parts of the description and the label against their digests, the coefficients, and the
//! motion at the check's instants — so a file reproduces exactly the protocol that was saved,
//! and a file edited by hand (or one from a version that designs differently) is refused,
//! naming what differs.

use std::path::{Path, PathBuf};

use clap::Args;
use sta_design::{DesignSpec, PlantSpec};

use crate::args::{ModelArgs, MoveArgs};
use crate::design::{DesignChoice, Designed};
use crate::design_file::{
    DesignCheck, DesignFile, DesignFileError, FORMAT, KINDS_SINCE, MAX_BYTES, OLDEST_READ, VERSION,
};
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
        let spec = DesignSpec::new(self.plant.clone(), self.mv.d, self.mv.tf)
            .with_choice(self.choice.choice());
        // the options were checked when the design was made: no boundary is rest to rest
        match self.boundary().ok().flatten() {
            Some(b) => spec.with_boundary(b),
            None => spec,
        }
    }

    /// The start and end states (`--start-*`, `--end-v`), when not rest to rest.
    pub fn boundary(&self) -> Result<Option<sta_core::Boundary>, CliError> {
        self.choice.ends.boundary(self.mv.d)
    }

    /// A simulator that starts every run at the design's start state and judges it against
    /// its end state (`docs/theory.md` (T12.8)–(T12.9)); `sim` itself for a rest-to-rest move.
    pub fn simulator(&self, sim: sta_sim::Simulator) -> Result<sta_sim::Simulator, CliError> {
        self.choice.ends.simulator(sim, self.mv.d)
    }

    /// The design, through the facade.
    pub fn design(&self) -> Result<Designed, CliError> {
        let mv = sta_core::Move::new(self.mv.d, self.mv.tf)?;
        self.choice.ends.check_links(self.plant.links())?;
        Ok(self.choice.designer()?.design(&self.plant, mv)?)
    }
}

#[derive(Debug, Clone, Args)]
pub struct DesignSource {
    /// Take the design from a file written by `sta design --save` instead of the options
    /// (`-`: read it from standard input); a file edited by hand is refused.
    #[arg(long, value_name = "FILE", conflicts_with_all = [
        "l", "m", "d", "tf", "g", "system", "ansatz", "objective", "robust",
        "v_max", "a_max", "j_max", "x_min", "x_max", "theta_max",
        "insensitive", "residual_max", "range_samples",
        "com", "inertia", "rod", "damping", "cart_mass", "cart_friction", "plant", "set",
        "plant_file", "l_final", "start_x", "start_v", "start_a", "start_theta_deg", "start_omega_deg_s",
        "end_v", "end_accel",
        "v_max_norm", "a_max_norm", "j_max_norm", "start_theta_y_deg", "start_omega_y_deg_s",
    ])]
    pub load: Option<PathBuf>,
    /// The design's plant (required without --load: `--l`, or `--plant KIND --set …`).
    #[command(flatten)]
    pub model: ModelArgs,
    /// Cart displacement d, m (required without --load); `X,Y` is a 2-D move (x and y,
    /// `docs/theory.md` §11.2), which simulate takes.
    #[arg(long, value_name = "D", value_parser = crate::crane2d_args::parse_axes, allow_negative_numbers = true, required_unless_present = "load")]
    pub d: Option<crate::crane2d_args::AxisPair>,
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
            Some(path) => load(path, self.choice.max_seconds),
            None => {
                let missing = |name: &str| CliError::Usage(format!("missing --{name}"));
                let r = Resolved {
                    plant: self.model.spec()?,
                    mv: MoveArgs {
                        d: crate::crane2d_args::planar(self.d.ok_or_else(|| missing("d"))?)?,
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

/// The design file of a solved design: its description, label, coefficients and check.
pub fn design_file(resolved: &Resolved, designed: &Designed) -> DesignFile {
    described_file(resolved.spec(), designed)
}

/// The design file of `designed`, made from `description`.
pub fn described_file(description: DesignSpec, designed: &Designed) -> DesignFile {
    let label = designed.name();
    let check = DesignCheck::of(&description, &label, designed.motion());
    DesignFile {
        format: FORMAT.into(),
        version: VERSION,
        written_by: format!("sta {}", env!("CARGO_PKG_VERSION")),
        description,
        label,
        basis_coefficients: designed.stored_coefficients(),
        check: Some(check),
    }
}

/// Writes the design file of a solved design to `path` (`-`: standard output, which the
/// command then leaves to the file alone: see [`refuse_save_to_stdout`]).
pub fn save(path: &Path, resolved: &Resolved, designed: &Designed) -> Result<(), CliError> {
    let file = design_file(resolved, designed);
    let text = serde_json::to_string_pretty(&file).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    crate::sink::write_text(path, &(text + "\n"))
}

/// `--save -` refused for a command whose report is on standard output too (two documents in
/// one stream cannot be read apart); `sta design --save -` writes the file instead of its
/// report.
pub fn refuse_save_to_stdout(save: Option<&Path>, command: &str) -> Result<(), CliError> {
    match save {
        Some(p) if crate::sink::is_stdout(p) => Err(CliError::Usage(format!(
            "invalid save = -: {command} writes its report to standard output, which would \
             mix with the design file (give a file, or use sta design --save -, which writes \
             the file alone)"
        ))),
        _ => Ok(()),
    }
}

/// The text of a design file: `path`, or standard input for `-`, at most
/// [`MAX_BYTES`] bytes.
fn read_text(path: &Path, shown: &str) -> Result<String, DesignFileError> {
    use std::io::Read;
    let read = |source| DesignFileError::Read {
        path: shown.to_string(),
        source,
    };
    let mut bytes = Vec::new();
    if crate::sink::is_stdout(path) {
        std::io::stdin()
            .lock()
            .take(MAX_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(read)?;
    } else {
        std::fs::File::open(path)
            .and_then(|f| f.take(MAX_BYTES + 1).read_to_end(&mut bytes))
            .map_err(read)?;
    }
    if bytes.len() as u64 > MAX_BYTES {
        return Err(DesignFileError::Invalid {
            path: shown.to_string(),
            reason: format!("larger than {} MiB", MAX_BYTES >> 20),
        });
    }
    String::from_utf8(bytes).map_err(|_| DesignFileError::Invalid {
        path: shown.to_string(),
        reason: "not UTF-8 text".into(),
    })
}

/// Reads a design file (`-`: standard input), re-derives its design from the description
/// and checks that nothing was edited: no unknown key, every part of the description and the
/// label as saved (versions 3 and 4), the same coefficients and the same motion at the check's
/// instants.
pub fn load(path: &Path, max_seconds: f64) -> Result<(Resolved, Designed), CliError> {
    let shown = if crate::sink::is_stdout(path) {
        "standard input".to_string()
    } else {
        path.display().to_string()
    };
    let text = read_text(path, &shown)?;
    let invalid = |reason: String| DesignFileError::Invalid {
        path: shown.clone(),
        reason,
    };
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| invalid(e.to_string()))?;
    // the format and version first: an older file is named as such, not by a missing field
    match value.get("format").and_then(|f| f.as_str()) {
        Some(FORMAT) => {}
        Some(f) => return Err(invalid(format!("format is '{f}', not '{FORMAT}'")).into()),
        None => return Err(invalid(format!("no format field (a '{FORMAT}' file has one)")).into()),
    }
    match value.get("version").and_then(|v| v.as_u64()) {
        Some(1) => {
            return Err(invalid(format!(
                "format version 1 is a single pendulum's file from before chains, which this \
                 sta does not read (it reads versions {OLDEST_READ} to {VERSION}): design again \
                 and save"
            ))
            .into())
        }
        Some(v) if (OLDEST_READ as u64..=VERSION as u64).contains(&v) => {}
        Some(v) => {
            return Err(invalid(format!(
                "format version {v} (this sta reads versions {OLDEST_READ} to {VERSION})"
            ))
            .into())
        }
        None => return Err(invalid("no version number".into()).into()),
    }
    let file: DesignFile =
        serde_json::from_value(value.clone()).map_err(|e| invalid(e.to_string()))?;
    let known = serde_json::to_value(&file).map_err(|e| invalid(e.to_string()))?;
    if let Some(key) = crate::design_file::unknown_key(&value, &known, "") {
        return Err(invalid(format!("unknown key '{key}'")).into());
    }
    let edited = |field: String| DesignFileError::Edited {
        path: shown.clone(),
        field,
    };
    let d = &file.description;
    if file.version < KINDS_SINCE {
        // an older file describes a chain by its l and m alone: anything else was added to it
        if d.plant.kind != sta_design::CHAIN {
            return Err(invalid(format!(
                "a version {} file has no plant kind (kinds are version {KINDS_SINCE})",
                file.version
            ))
            .into());
        }
        if let Some(n) = d.plant.parameter_names().find(|n| !["l", "m"].contains(n)) {
            return Err(invalid(format!(
                "a version {} file has no plant.{n} (it is version {KINDS_SINCE})",
                file.version
            ))
            .into());
        }
    }
    if file.version >= 3 {
        let check = file
            .check
            .as_ref()
            .ok_or_else(|| invalid(format!("a version {} file has a check", file.version)))?;
        if let Some(field) = check.edited_part(d, &file.label, file.version) {
            return Err(edited(field).into());
        }
    }
    d.plant.build().map_err(|e| invalid(e.to_string()))?;
    let resolved = Resolved {
        plant: d.plant.clone(),
        mv: MoveArgs { d: d.d, tf: d.tf },
        choice: DesignChoice {
            max_seconds,
            ends: crate::boundary_args::BoundaryArgs::from_boundary(d.boundary.as_ref()),
            ..DesignChoice::from_choice(&d.choice)
        },
    };
    let designed = resolved.design()?;
    if designed.name() != file.label {
        return Err(edited("label".into()).into());
    }
    let derived = designed.stored_coefficients();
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
    if let Some(check) = &file.check {
        if let Some((what, t, saved, derived)) = check.motion_difference(designed.motion()) {
            return Err(DesignFileError::Motion {
                path: shown,
                what,
                t,
                saved,
                derived,
            }
            .into());
        }
    }
    Ok((resolved, designed))
}
