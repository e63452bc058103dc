//! The design choice shared by every command (`--ansatz`, `--objective`, limits, `--robust`,
//! `--insensitive` with `--residual-max`),
//! mapped onto the facade's [`sta_design::DesignChoice`]: every design of the CLI is made by
//! `sta_design::Designer` (closed form, optimiser or exact design).

use clap::{Args, ValueEnum};
use sta_core::Deadline;
pub use sta_design::Designed;
use sta_design::{Designer, PlantSpec};
use sta_optim::{Limits, Objective};

use crate::crane2d_args::AxisPair;
use crate::error::CliError;

/// Objective for the freedom left after the conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Least acceleration energy ∫x0''² dt (the default when freedom is left).
    AccelEnergy,
    /// Least peak |x0''| (a linear program).
    PeakAccel,
    /// Least force energy ∫F² dt on the linear force model (a plant whose cart has a mass:
    /// `--cart-mass`).
    ForceEnergy,
}

/// Which design to make.
#[derive(Debug, Clone, Args)]
pub struct DesignChoice {
    /// Ansatz: poly7 (the paper's), poly:N (odd N, 7 <= N <= 15), fourier:N (4 <= N <= 200),
    /// bernstein:N (7 <= N <= 100), or a design on the exact nonlinear model: exact (one link:
    /// by inversion, exact:BASIS for θ in another basis; a chain: by multiple shooting) or
    /// exact-shooting (shooting for one link too), or the exact optimal control: optimal (least
    /// ∫u² dt on the exact model, every limit a constraint, the cart's end accelerations zero;
    /// least tf with min-time) or optimal:free (the end accelerations free, the same as
    /// --end-accel free). Default: the plant's unique polynomial
    /// design, poly7 for one link, poly:(4N+3) for two and three links, bernstein:(4N+3) (the
    /// same polynomial) for four and more.
    #[arg(long)]
    pub ansatz: Option<String>,
    /// Objective for spare freedom (default accel-energy).
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Make the final state insensitive to a common length error to first order (a pair of
    /// conditions per mode).
    #[arg(long)]
    pub robust: bool,
    /// Limit on |x0'|, m/s (a 2-D move: one per axis, `0.8,0.5`).
    #[arg(long, value_name = "V_MAX", value_parser = crate::crane2d_args::parse_axes, allow_negative_numbers = true)]
    pub v_max: Option<AxisPair>,
    /// Limit on |x0''|, m/s² (a 2-D move: one per axis, `0.5,0.3`).
    #[arg(long, value_name = "A_MAX", value_parser = crate::crane2d_args::parse_axes, allow_negative_numbers = true)]
    pub a_max: Option<AxisPair>,
    /// Limit on |x0'''|, m/s³ (a 2-D move: one per axis).
    #[arg(long, value_name = "J_MAX", value_parser = crate::crane2d_args::parse_axes, allow_negative_numbers = true)]
    pub j_max: Option<AxisPair>,
    /// Lowest cart position allowed, m.
    #[arg(long, allow_negative_numbers = true)]
    pub x_min: Option<f64>,
    /// Highest cart position allowed, m.
    #[arg(long, allow_negative_numbers = true)]
    pub x_max: Option<f64>,
    /// Limit on |F|, the force on the cart, N (a plant whose cart has a mass: `--cart-mass`):
    /// imposed on the linear force model, checked on the exact model.
    #[arg(long, allow_negative_numbers = true)]
    pub f_max: Option<f64>,
    /// Largest angle of any link allowed, degrees (linear-model angle for linear designs).
    #[arg(long, allow_negative_numbers = true)]
    pub theta_max: Option<f64>,
    /// Wall-time budget of the command's designs, s (at most 86400): the exact designs'
    /// iterations, and a sweep's, search's or map's designs and simulations, stop when it runs
    /// out (exit 4, naming the iterations and the residual reached).
    #[arg(long, value_name = "S", default_value_t = DEFAULT_MAX_SECONDS, allow_negative_numbers = true)]
    pub max_seconds: f64,
    /// Bound the residual Θ over a range of one plant parameter, PARAM=LO:HI: PARAM is l
    /// (every length), lK (link K's length), g or mK (link K's mass), K = 1 at the cart; LO and
    /// HI are relative changes (-10% or -0.1). The linear model's residual at sampled values
    /// is bounded by --residual-max (a second-order cone each), then checked on the exact
    /// model at every sample; an optimised basis such as bernstein:24 is needed.
    #[arg(long, value_name = "PARAM=LO:HI", value_parser = parse_range, allow_hyphen_values = true, requires = "residual_max")]
    pub insensitive: Option<sta_design::InsensitivitySpec>,
    /// The bound of --insensitive on Θ at every sampled parameter value, degrees (0 to 90).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        requires = "insensitive"
    )]
    pub residual_max: Option<f64>,
    /// Sampled values of the --insensitive range, 2 to 101 (default: 11 to 41, enough that
    /// the fastest mode's phase ω tf moves by at most π/16 between neighbours).
    #[arg(long, value_name = "N", requires = "insensitive")]
    pub range_samples: Option<usize>,
    #[command(flatten)]
    pub hoist: crate::hoist_args::HoistArgs,
    /// The move's start and end states (`--start-theta-deg`, `--end-v`, …).
    #[command(flatten)]
    pub ends: crate::boundary_args::BoundaryArgs,
    /// The optimal design's end accelerations (`--end-accel`).
    #[command(flatten)]
    pub end_accel: crate::end_accel_args::EndAccelArgs,
    #[command(flatten)]
    pub crane2d: crate::crane2d_args::Crane2dArgs,
}

/// Parses `--insensitive PARAM=LO:HI` (its bound is set from `--residual-max`).
fn parse_range(s: &str) -> Result<sta_design::InsensitivitySpec, String> {
    sta_design::InsensitivitySpec::parse(s, 1.0, None).map_err(|e| e.to_string())
}

/// Default of `--max-seconds`, s.
pub const DEFAULT_MAX_SECONDS: f64 = 60.0;

impl DesignChoice {
    /// The plain design in ansatz `name`: no objective, no limit, not robust, and no time budget
    /// short of a day (the paper's figures, whose linear designs are bounded work).
    pub fn named(name: &str) -> Self {
        Self {
            ansatz: Some(name.to_string()),
            objective: None,
            robust: false,
            v_max: None,
            a_max: None,
            j_max: None,
            x_min: None,
            x_max: None,
            theta_max: None,
            f_max: None,
            max_seconds: sta_core::deadline::MAX_SECONDS,
            insensitive: None,
            residual_max: None,
            range_samples: None,
            hoist: crate::hoist_args::HoistArgs::default(),
            ends: Default::default(),
            end_accel: Default::default(),
            crane2d: Default::default(),
        }
    }

    /// The options given on the command line, as the facade's description.
    pub fn choice(&self) -> sta_design::DesignChoice {
        sta_design::DesignChoice {
            ansatz: self.end_accel.ansatz(self.ansatz.as_deref()),
            objective: self.objective.map(|o| match o {
                ObjectiveArg::AccelEnergy => Objective::AccelerationEnergy,
                ObjectiveArg::PeakAccel => Objective::PeakAcceleration,
                ObjectiveArg::ForceEnergy => Objective::ForceEnergy,
            }),
            limits: self.limits(),
            robust: self.robust,
            insensitive: self.insensitive.clone().map(|mut s| {
                // clap makes --residual-max present with --insensitive; NaN is refused later
                s.residual_max_deg = self.residual_max.unwrap_or(f64::NAN);
                s.samples = self.range_samples;
                s
            }),
            hoist: self.hoist.choice(),
        }
    }

    /// The same options from the facade's description (a loaded design file).
    pub fn from_choice(c: &sta_design::DesignChoice) -> Self {
        Self {
            ansatz: c.ansatz.clone(),
            objective: c.objective.map(|o| match o {
                Objective::PeakAcceleration => ObjectiveArg::PeakAccel,
                Objective::ForceEnergy => ObjectiveArg::ForceEnergy,
                Objective::AccelerationEnergy => ObjectiveArg::AccelEnergy,
            }),
            robust: c.robust,
            v_max: c.limits.v_max.map(AxisPair::planar),
            a_max: c.limits.a_max.map(AxisPair::planar),
            j_max: c.limits.j_max.map(AxisPair::planar),
            x_min: c.limits.x_min,
            x_max: c.limits.x_max,
            theta_max: c.limits.theta_max_deg,
            f_max: c.limits.f_max,
            max_seconds: DEFAULT_MAX_SECONDS,
            residual_max: c.insensitive.as_ref().map(|s| s.residual_max_deg),
            range_samples: c.insensitive.as_ref().and_then(|s| s.samples),
            insensitive: c.insensitive.clone(),
            hoist: crate::hoist_args::HoistArgs::from_choice(c.hoist.as_ref()),
            ends: Default::default(),
            end_accel: Default::default(),
            crane2d: Default::default(),
        }
    }

    /// The designer of the options, its time budget (`--max-seconds`) starting now.
    pub fn designer(&self) -> Result<Designer, CliError> {
        self.planar_only()?;
        self.end_accel.check(self.ansatz.as_deref())?;
        let designer =
            Designer::new(self.choice())?.with_deadline(Deadline::after(self.max_seconds)?);
        Ok(match self.ends.ends()? {
            Some((start, end)) => designer.with_ends(start, end),
            None => designer,
        })
    }

    /// The design method a sweep calls for every (plant, move), checked once on `plant`
    /// before the sweep (names, and a structure no move could meet).
    pub fn sweep_design(&self, plant: &PlantSpec) -> Result<Designer, CliError> {
        self.ends.check_links(plant.links())?;
        let designer = self.designer()?;
        designer.check_structure(plant)?;
        Ok(designer)
    }

    /// The refusal of the 2-D move's options (two values of a limit, the magnitude limits,
    /// the swing out of the plane) by a planar design.
    pub fn planar_only(&self) -> Result<(), CliError> {
        if [self.v_max, self.a_max, self.j_max]
            .iter()
            .any(|l| l.is_some_and(|l| l.y.is_some()))
        {
            return Err(CliError::Usage(crate::crane2d_args::NOT_2D.into()));
        }
        self.crane2d.planar_only()
    }

    /// The same options for axis 0 (x) or 1 (y) of a 2-D move: that axis's limits (one value
    /// limits both axes); the track's ends `--x-min`, `--x-max` are the x axis's alone.
    pub fn for_axis(&self, axis: usize) -> Self {
        let pick = |l: Option<AxisPair>| l.map(|l| AxisPair::planar(l.axis(axis)));
        let along_x = |v: Option<f64>| v.filter(|_| axis == 0);
        Self {
            v_max: pick(self.v_max),
            a_max: pick(self.a_max),
            j_max: pick(self.j_max),
            x_min: along_x(self.x_min),
            x_max: along_x(self.x_max),
            crane2d: Default::default(),
            ..self.clone()
        }
    }

    /// The limits given on the command line (the x axis's of a 2-D move).
    pub fn limits(&self) -> Limits {
        Limits {
            v_max: self.v_max.map(|l| l.x),
            a_max: self.a_max.map(|l| l.x),
            j_max: self.j_max.map(|l| l.x),
            x_min: self.x_min,
            x_max: self.x_max,
            theta_max_deg: self.theta_max,
            f_max: self.f_max,
        }
    }
}
