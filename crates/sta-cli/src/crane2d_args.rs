//! The 2-D crane's options (`docs/theory.md` §11.2, (T11.30)–(T11.41)): a value per axis for
//! `--d` and the trolley's limits (`--d 10,4`, `--a-max 0.5,0.3`), limits on the trolley's
//! vector (`--a-max-norm`), and the swing out of the x–z plane at the start.
//!
//! One value is the planar move, unchanged; two values make the move 2-D, which `design`,
//! `simulate`, `export`, `animate` and `min-time` take: every other command refuses it in one
//! line rather than answer the planar move along x.

use clap::Args;
use sta_design::crane2d::MagnitudeLimits;

use crate::args::MoveArgs;
use crate::error::CliError;

/// A value per axis: x, and y when given (`10,4`), in the flag's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPair {
    /// The x axis's value (the planar move's).
    pub x: f64,
    /// The y axis's value: `Some` for a 2-D move.
    pub y: Option<f64>,
}

impl AxisPair {
    /// One value: the planar move's.
    pub fn planar(x: f64) -> Self {
        Self { x, y: None }
    }

    /// A limit's value on axis 0 (x) or 1 (y): one value limits both axes.
    pub fn axis(&self, axis: usize) -> f64 {
        match (axis, self.y) {
            (1, Some(y)) => y,
            _ => self.x,
        }
    }

    /// Both values of a 2-D move, `None` for a planar one.
    pub fn axes(&self) -> Option<[f64; 2]> {
        self.y.map(|y| [self.x, y])
    }
}

/// The one value of a planar move, refusing a 2-D one (exit 2).
pub fn planar(p: AxisPair) -> Result<f64, CliError> {
    match p.y {
        None => Ok(p.x),
        Some(_) => Err(CliError::Usage(NOT_2D.into())),
    }
}

/// The move of `sta design`: distance (one per axis for a 2-D move) and duration.
#[derive(Debug, Clone, Args)]
pub struct MoveAxes {
    /// Cart displacement d, m; `X,Y` is a 2-D move of the trolley in x and y (the rope's
    /// swing in both planes, `docs/theory.md` §11.2).
    #[arg(long, value_name = "D", value_parser = parse_axes, allow_negative_numbers = true)]
    pub d: AxisPair,
    /// Duration tf, s.
    #[arg(long, allow_negative_numbers = true)]
    pub tf: f64,
}

impl MoveAxes {
    /// The planar move, refusing a 2-D one.
    pub fn planar(&self) -> Result<MoveArgs, CliError> {
        Ok(MoveArgs {
            d: planar(self.d)?,
            tf: self.tf,
        })
    }
}

/// Parses `X` or `X,Y`; a value that is not finite is refused where it is used, as before.
pub fn parse_axes(s: &str) -> Result<AxisPair, String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|e| format!("'{v}' is not a number ({e})"))
        })
        .collect::<Result<_, _>>()?;
    match values.as_slice() {
        [x] => Ok(AxisPair::planar(*x)),
        [x, y] => Ok(AxisPair { x: *x, y: Some(*y) }),
        _ => Err("give one value (a planar move) or two, x and y (a 2-D move)".into()),
    }
}

/// The refusal of a 2-D value by a command that does not take the 2-D move yet.
pub const NOT_2D: &str = "a 2-D move (--d X,Y, or two values of --v-max, --a-max, --j-max) is \
                          taken by design, simulate, export, animate and min-time only: give one \
                          value for this command";

/// Parses the one value of a command that takes only the planar move, refusing `X,Y`.
pub fn parse_planar(s: &str) -> Result<f64, String> {
    let p = parse_axes(s)?;
    match p.y {
        None => Ok(p.x),
        Some(_) => Err(NOT_2D.into()),
    }
}

/// The 2-D move's own options: limits on the trolley's vector and the swing out of the x–z
/// plane at the start (the swing in the x–z plane is `--start-theta-deg`, `--start-omega-deg-s`).
#[derive(Debug, Clone, Default, Args)]
pub struct Crane2dArgs {
    /// A 2-D move (--d X,Y): limit on the trolley's speed √(x0'² + y0'²), m/s (met by
    /// splitting it along the line, `docs/theory.md` (T11.41)).
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub v_max_norm: Option<f64>,
    /// A 2-D move: limit on the trolley's acceleration √(x0''² + y0''²), m/s².
    #[arg(long, value_name = "M/S2", allow_negative_numbers = true)]
    pub a_max_norm: Option<f64>,
    /// A 2-D move: limit on the trolley's jerk √(x0'''² + y0'''²), m/s³.
    #[arg(long, value_name = "M/S3", allow_negative_numbers = true)]
    pub j_max_norm: Option<f64>,
    /// A 2-D move: the rope's angle out of the x–z plane (towards +y) at t = 0, degrees
    /// (β of `docs/theory.md` (T11.30); the angle in the plane is --start-theta-deg).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub start_theta_y_deg: Option<f64>,
    /// A 2-D move: the rate of that angle at t = 0, degrees/s (β').
    #[arg(long, value_name = "DEG/S", allow_negative_numbers = true)]
    pub start_omega_y_deg_s: Option<f64>,
}

impl Crane2dArgs {
    /// Whether any option of the 2-D move was given.
    pub fn any(&self) -> bool {
        self.v_max_norm.is_some()
            || self.a_max_norm.is_some()
            || self.j_max_norm.is_some()
            || self.start_theta_y_deg.is_some()
            || self.start_omega_y_deg_s.is_some()
    }

    /// The limits on the trolley's vector, each positive and finite when given.
    pub fn magnitude(&self) -> Result<MagnitudeLimits, CliError> {
        let check = |name: &str, v: Option<f64>| match v {
            Some(v) if !(v.is_finite() && v > 0.0) => Err(CliError::Usage(format!(
                "--{name} must be positive and finite, got {v}"
            ))),
            _ => Ok(v),
        };
        Ok(MagnitudeLimits {
            v_max: check("v-max-norm", self.v_max_norm)?,
            a_max: check("a-max-norm", self.a_max_norm)?,
            j_max: check("j-max-norm", self.j_max_norm)?,
        })
    }

    /// The refusal of these options by a planar move (one value of --d).
    pub fn planar_only(&self) -> Result<(), CliError> {
        if self.any() {
            return Err(CliError::Usage(
                "--v-max-norm, --a-max-norm, --j-max-norm, --start-theta-y-deg and \
                 --start-omega-y-deg-s are for a 2-D move: give --d X,Y"
                    .into(),
            ));
        }
        Ok(())
    }
}
