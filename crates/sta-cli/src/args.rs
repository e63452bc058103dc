//! Arguments shared by the commands, and their conversion into validated library types.

use clap::{Args, ValueEnum};
use sta_core::Orientation;
use sta_design::PlantSpec;
use sta_sim::{Formulation, Method, SimSettings, Simulator};

use crate::error::CliError;

/// Most durations of `sweep --points`, scan points (`--scan-points`), Fig. 4 points and
/// values per map axis.
pub const MAX_POINTS: usize = 100_000;
/// Most cells of `sta map` (d points × l points).
pub const MAX_MAP_CELLS: usize = 1_000_000;
/// Most samples of `simulate --trace-points`.
pub const MAX_TRACE_POINTS: usize = 1_000_000;
/// Most scan points chosen automatically (4 per unit of ω tf), so that a wide range given
/// without `--scan-points` does not silently ask for millions of simulations.
pub const MAX_AUTO_SCAN_POINTS: usize = 10_000;

/// Checks a count against its documented range `min..=max` (exit 2 with one line outside).
pub fn count(name: &str, value: usize, min: usize, max: usize) -> Result<usize, CliError> {
    if value < min {
        return Err(CliError::Usage(format!(
            "invalid {name} = {value}: need at least {min}"
        )));
    }
    if value > max {
        return Err(CliError::Usage(format!(
            "invalid {name} = {value}: at most {max} (the documented bound; see sta --help)"
        )));
    }
    Ok(value)
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Human-readable table with units.
    #[default]
    Table,
    /// JSON (a stable interface for scripts).
    Json,
    /// CSV.
    Csv,
}

/// Which equilibrium the pendulum is balanced about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum SystemArg {
    /// Inverted pendulum (cart-pole), the paper's system.
    #[default]
    Inverted,
    /// Hanging pendulum (overhead crane).
    Hanging,
}

impl From<SystemArg> for Orientation {
    fn from(s: SystemArg) -> Self {
        match s {
            SystemArg::Inverted => Orientation::Inverted,
            SystemArg::Hanging => Orientation::Hanging,
        }
    }
}

/// A comma-separated list of numbers (`--l 1,0.8`): one per link, cart outward.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatList(pub Vec<f64>);

/// Parses `1,0.8`: no empty item, every item a number (the plant rejects non-positive and
/// non-finite values, naming the option).
pub fn parse_list(s: &str) -> Result<FloatList, String> {
    if s.trim().is_empty() {
        return Err("an empty list: give at least one value".into());
    }
    s.split(',')
        .map(|item| {
            let item = item.trim();
            if item.is_empty() {
                return Err(format!("an empty item in '{s}'"));
            }
            item.parse::<f64>()
                .map_err(|_| format!("'{item}' is not a number"))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(FloatList)
}

/// The plant model a design assumes: one link (a pendulum) or a chain.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Link lengths, m, cart outward: `--l 10` is a pendulum, `--l 1,0.8` a double pendulum.
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub l: FloatList,
    /// Link masses, kg, cart outward (default 1 each; only ratios matter).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub m: Option<FloatList>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    pub g: f64,
    /// Orientation of the plant.
    #[arg(long, value_enum, default_value_t = SystemArg::Inverted)]
    pub system: SystemArg,
}

impl ModelArgs {
    /// The validated description of the design model.
    pub fn spec(&self) -> Result<PlantSpec, CliError> {
        plant_spec(
            &self.l.0,
            self.m.as_ref().map(|m| m.0.as_slice()),
            self.g,
            self.system,
        )
    }
}

/// The validated description of a plant (lengths, masses, gravity, orientation).
pub fn plant_spec(
    l: &[f64],
    m: Option<&[f64]>,
    g: f64,
    system: SystemArg,
) -> Result<PlantSpec, CliError> {
    let spec = PlantSpec {
        l: l.to_vec(),
        m: m.map(<[f64]>::to_vec).unwrap_or_default(),
        g,
        system: system.into(),
    };
    spec.build()?;
    Ok(spec)
}

/// ω of the plant's slowest mode, rad/s (`√(g/l)` for a pendulum): the scale of durations.
pub fn slowest_omega(spec: &PlantSpec) -> Result<f64, CliError> {
    spec.build()?
        .flat()
        .modes
        .first()
        .map(|m| m.omega())
        .ok_or_else(|| CliError::Usage("the plant has no mode".into()))
}

/// The move: distance and duration.
#[derive(Debug, Clone, Args)]
pub struct MoveArgs {
    /// Cart displacement d, m.
    #[arg(long, allow_negative_numbers = true)]
    pub d: f64,
    /// Duration tf, s.
    #[arg(long, allow_negative_numbers = true)]
    pub tf: f64,
}

/// Integrator settings and the plant the design is tried on.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-10", allow_negative_numbers = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator (rad, rad/s), at least 1e-18.
    #[arg(long, default_value = "1e-12", allow_negative_numbers = true)]
    pub atol: f64,
    /// Integration method.
    #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
    pub method: MethodArg,
    /// Integrate the deviation from the designed angle (about 1e-11 relative instead of 1e-6);
    /// the default for a single pendulum's exact design, whose designed angle is a formula (a
    /// shooting design is integrated directly, with its tolerances on the final state). The
    /// simulated plant must have the design's number of links.
    #[arg(long)]
    pub high_accuracy: bool,
    /// True lengths of the simulated plant, m, cart outward (default: the design's --l).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_l: Option<FloatList>,
    /// True masses of the simulated plant, kg (default: the design's --m, or 1 each for a
    /// --plant-l of another number of links).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    pub plant_m: Option<FloatList>,
    /// True gravity of the simulated plant, m/s² (default: the design's --g).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_g: Option<f64>,
}

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Dormand–Prince 8(5,3).
    Dop853,
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Dormand–Prince 8(5,3) from ode_solvers (a cross-check of dop853).
    Dop853OdeSolvers,
}

impl SimArgs {
    /// The validated simulator: the deviation form when `--high-accuracy` asks for it, the
    /// simulator's own choice per motion otherwise ([`Formulation::Auto`],
    /// [`sta_sim::ErrorControl::Auto`]): a linear design's angles directly; the deviation from
    /// a designed angle given by a formula (the single pendulum's exact design), which stays at
    /// rounding level where θ itself would carry the integrator's e^{ω tf}-amplified error; a
    /// shooting design's angles, sampled from an integration, directly with tolerances on the
    /// final state.
    pub fn simulator(&self) -> Result<Simulator, CliError> {
        let method = match self.method {
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Dopri5 => Method::Dopri5,
            MethodArg::Dop853OdeSolvers => Method::Dop853OdeSolvers,
        };
        let formulation = if self.high_accuracy {
            Formulation::Deviation
        } else {
            Formulation::Auto
        };
        Ok(Simulator::new(
            SimSettings::default()
                .method(method)
                .rtol(self.rtol)
                .atol(self.atol)
                .formulation(formulation),
        )?)
    }

    /// Whether any of `--plant-l`, `--plant-m`, `--plant-g` was given.
    pub fn mismatched(&self) -> bool {
        self.plant_l.is_some() || self.plant_m.is_some() || self.plant_g.is_some()
    }

    /// The simulated plant's description: the design model with `--plant-l`, `--plant-m`,
    /// `--plant-g` applied.
    pub fn plant_spec(&self, design: &PlantSpec) -> Result<PlantSpec, CliError> {
        let mut p = design.clone();
        if let Some(l) = &self.plant_l {
            if l.0.len() != p.l.len() && self.plant_m.is_none() {
                p.m = Vec::new();
            }
            p.l = l.0.clone();
        }
        if let Some(m) = &self.plant_m {
            p.m = m.0.clone();
        }
        if let Some(g) = self.plant_g {
            p.g = g;
        }
        let plant = |e: String| {
            CliError::Usage(
                e.replace("invalid l", "invalid plant-l")
                    .replace("invalid g", "invalid plant-g")
                    .replace("invalid m", "invalid plant-m")
                    .replace("(--l)", "(--plant-l)")
                    .replace("(--m)", "(--plant-m)"),
            )
        };
        if self.mismatched() {
            p.build().map_err(|e| plant(e.to_string()))?;
        }
        Ok(p)
    }
}
