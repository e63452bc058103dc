//! Arguments shared by the commands, and their conversion into validated library types.

use clap::{Args, ValueEnum};
use sta_core::{Move, Orientation, Pendulum};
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

/// The pendulum model a design assumes.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Pendulum length l, m.
    #[arg(long, allow_negative_numbers = true)]
    pub l: f64,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    pub g: f64,
    /// Orientation of the pendulum.
    #[arg(long, value_enum, default_value_t = SystemArg::Inverted)]
    pub system: SystemArg,
}

impl ModelArgs {
    /// The validated design pendulum.
    pub fn pendulum(&self) -> Result<Pendulum, CliError> {
        Ok(Pendulum::new(self.l)?
            .with_gravity(self.g)?
            .with_orientation(self.system.into()))
    }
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

impl MoveArgs {
    /// The validated move.
    pub fn movement(&self) -> Result<Move, CliError> {
        Ok(Move::new(self.d, self.tf)?)
    }
}

/// Integrator settings and the plant the design is tried on.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, allow_negative_numbers = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator (rad, rad/s).
    #[arg(long, default_value_t = 1e-12, allow_negative_numbers = true)]
    pub atol: f64,
    /// Integration method.
    #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
    pub method: MethodArg,
    /// Integrate the deviation from the designed angle (about 1e-11 relative instead of 1e-6);
    /// always on for exact designs, whose designed angle is the motion's own.
    #[arg(long)]
    pub high_accuracy: bool,
    /// True length of the simulated pendulum, m (default: the design's --l).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_l: Option<f64>,
    /// True gravity of the simulated pendulum, m/s² (default: the design's --g).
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
    /// The validated simulator.
    pub fn simulator(&self) -> Result<Simulator, CliError> {
        let method = match self.method {
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Dopri5 => Method::Dopri5,
            MethodArg::Dop853OdeSolvers => Method::Dop853OdeSolvers,
        };
        let formulation = if self.high_accuracy {
            Formulation::Deviation
        } else {
            Formulation::Direct
        };
        Ok(Simulator::new(
            SimSettings::default()
                .method(method)
                .rtol(self.rtol)
                .atol(self.atol)
                .formulation(formulation),
        )?)
    }

    /// The simulator for a design: the deviation formulation whenever it is the more accurate
    /// one — asked for, or an exact design (its designed θ is what the plant should follow, so
    /// the deviation stays at rounding level where θ itself would carry the integrator's
    /// e^{ω tf}-amplified error).
    pub fn simulator_for(&self, exact: bool) -> Result<Simulator, CliError> {
        let sim = self.simulator()?;
        if exact && !self.high_accuracy {
            return Ok(Simulator::new(
                (*sim.settings()).formulation(Formulation::Deviation),
            )?);
        }
        Ok(sim)
    }

    /// The plant: the design pendulum with `--plant-l`/`--plant-g` applied.
    pub fn plant(&self, design: &Pendulum) -> Result<Pendulum, CliError> {
        let mut p = *design;
        if let Some(l) = self.plant_l {
            p = p.with_length(l).map_err(|e| {
                CliError::Usage(e.to_string().replace("invalid l", "invalid plant-l"))
            })?;
        }
        if let Some(g) = self.plant_g {
            p = p.with_gravity(g).map_err(|e| {
                CliError::Usage(e.to_string().replace("invalid g", "invalid plant-g"))
            })?;
        }
        Ok(p)
    }
}
