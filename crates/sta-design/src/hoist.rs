//! The one place a hoisting move's design is chosen (`docs/theory.md` §11.1): the load path
//! `d·a1(τ)` as the flat output (T11.6) — the linear design —, the load path `d·a1 + y` with y
//! in any ansatz at least acceleration energy (T11.21)–(T11.23) or, under the trolley's limits
//! or at least peak acceleration, by the optimiser (T11.24)–(T11.26), or the exact-model
//! counterpart of `d·a1` (T11.13)–(T11.16). What has no meaning with a rope of changing length
//! is refused by name.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use sta_core::{Ansatz, CartFigures, CartMotion, HoistError, HoistMove, HoistProfile, Move};
use sta_exact::{ExactError, HoistExactDesign};
use sta_optim::{Limits, Objective, OptimError};
use thiserror::Error;

use crate::designed::DesignKind;
use crate::report::{BasisCoefficients, DesignFigures, MethodFigures};

mod trolley;
pub use trolley::shape_load_path;

/// Why a hoisting design is refused or not found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HoistDesignError {
    /// The profile or move is invalid (a slack rope, a broken hoist limit, …).
    #[error(transparent)]
    Hoist(#[from] HoistError),
    /// The exact design found no solution.
    #[error(transparent)]
    Exact(#[from] ExactError),
    /// The optimiser of a shaped path found no solution or proved the limits infeasible.
    #[error(transparent)]
    Optim(#[from] OptimError),
    /// A design option that the hoisting move does not take.
    #[error("with hoisting (--l-final), {0}")]
    Unsupported(String),
    /// The unique design breaks a trolley limit.
    #[error(
        "the hoisting design breaks --{limit}: its peak is {peak:.6} {unit} > {max} {unit} \
         ({hint})"
    )]
    Limit {
        /// The limit's flag name.
        limit: &'static str,
        /// The design's peak.
        peak: f64,
        /// The limit.
        max: f64,
        /// Unit.
        unit: &'static str,
        /// What would meet it.
        hint: &'static str,
    },
    /// The unique design's trolley leaves the rail's range.
    #[error(
        "the hoisting design breaks --{limit}: the trolley reaches {reached:.6} m ({bound} m; \
         {hint})"
    )]
    Range {
        /// The limit's flag name.
        limit: &'static str,
        /// The trolley's least or greatest position, m.
        reached: f64,
        /// The limit, m.
        bound: f64,
        /// What would meet it.
        hint: &'static str,
    },
}

impl HoistDesignError {
    /// What kind of failure this is: the profile's or the exact design's own verdict; an
    /// option the hoisting move does not take is the input's, and a trolley limit broken by
    /// the unique design is certified infeasible.
    pub fn verdict(&self) -> sta_core::Verdict {
        match self {
            HoistDesignError::Hoist(e) => e.verdict(),
            HoistDesignError::Exact(e) => e.verdict(),
            HoistDesignError::Optim(e) => e.verdict(),
            HoistDesignError::Unsupported(_) => sta_core::Verdict::Input,
            HoistDesignError::Limit { .. } | HoistDesignError::Range { .. } => {
                sta_core::Verdict::Infeasible
            }
        }
    }

    /// The CLI's exit code: 2 for input and refusals, 4 when no exact solution was found.
    pub fn exit_code(&self) -> i32 {
        self.verdict().exit_code()
    }
}

/// A hoisting design: the linear one, or the exact-model one.
#[derive(Debug, Clone)]
pub enum HoistDesigned {
    /// The load path `d·a1(τ)` through (T11.4).
    Linear(HoistMove),
    /// The exact-model design (T11.13)–(T11.16).
    Exact(HoistExactDesign),
}

impl HoistDesigned {
    /// The trolley's motion.
    pub fn motion(&self) -> &dyn CartMotion {
        match self {
            HoistDesigned::Linear(m) => m,
            HoistDesigned::Exact(m) => m,
        }
    }

    /// The rope's profile.
    pub fn rope(&self) -> &HoistProfile {
        match self {
            HoistDesigned::Linear(m) => m.rope(),
            HoistDesigned::Exact(m) => m.linear().rope(),
        }
    }

    /// The design's name in reports (`hoist`, `hoist bernstein:16`, `hoist exact`).
    pub fn name(&self) -> String {
        self.motion().label()
    }
}

impl DesignKind for HoistDesigned {
    fn motion(&self) -> &dyn CartMotion {
        HoistDesigned::motion(self)
    }

    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion> {
        match *self {
            HoistDesigned::Linear(m) => Box::new(m),
            HoistDesigned::Exact(m) => Box::new(m),
        }
    }

    fn figures(&self) -> DesignFigures {
        let rope = self.rope();
        let (start, end) = rope.interval();
        let peaks = rope.peaks();
        let (monomials, of, newton) = match self {
            HoistDesigned::Linear(m) => (m.load_path_monomials(), "x_L", None),
            HoistDesigned::Exact(m) => (None, "theta", Some(m.iterations())),
        };
        let objective = match self {
            HoistDesigned::Linear(m) => m.path_objective(),
            HoistDesigned::Exact(_) => None,
        };
        DesignFigures {
            coefficients: monomials,
            coefficients_of: of,
            basis_coefficients: BasisCoefficients::Basis(self.stored_coefficients()),
            cart_coefficients: None,
            conditions: Vec::new(),
            condition_number: None,
            objective: objective.map(|o| o.0.to_string()),
            objective_value: objective.map(|o| o.1),
            method: MethodFigures::Hoist {
                rope_length_m: rope.initial(),
                rope_length_final_m: rope.final_length(),
                hoist_start_s: start,
                hoist_end_s: end,
                hoist_peak_velocity_m_s: peaks.velocity,
                hoist_peak_acceleration_m_s2: peaks.acceleration,
                newton_iterations: newton,
            },
        }
    }

    /// `d·a1`'s monomials (m), a shaped path's y in its basis (m), the exact design's
    /// corrections (rad).
    fn stored_coefficients(&self) -> Vec<f64> {
        match self {
            HoistDesigned::Linear(m) => match m.shape() {
                Some((_, c)) => c.to_vec(),
                None => m.load_path_monomials().unwrap_or_default(),
            },
            HoistDesigned::Exact(m) => m.coefficients().to_vec(),
        }
    }

    fn angle_bound(&self, deg: f64) -> f64 {
        deg.to_radians()
    }

    fn is_exact(&self) -> bool {
        matches!(self, HoistDesigned::Exact(_))
    }
}

/// The hoist's options: its profile and its limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HoistSpec {
    /// Rope length at the start, m.
    pub l0: f64,
    /// Rope length at the end, m.
    pub l1: f64,
    /// Start of the hoisting, s.
    pub start: f64,
    /// End of the hoisting, s.
    pub end: f64,
    /// Limit on |l'|, m/s.
    pub v_max: Option<f64>,
    /// Limit on |l''|, m/s².
    pub a_max: Option<f64>,
}

/// Hoisting as a design choice (`--l-final` and the profile's options): what a design file
/// keeps. The interval defaults to the whole move, so that one choice serves every tf of a
/// sweep or a search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoistChoice {
    /// Rope length at the end, m (the plant's length is the one at the start).
    pub l_final: f64,
    /// Start of the hoisting, s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// End of the hoisting, s (default tf).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<f64>,
    /// Limit on |l'|, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_max: Option<f64>,
    /// Limit on |l''|, m/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_max: Option<f64>,
}

impl HoistChoice {
    /// The hoist of a move of duration `tf` (s) starting at length `l0` (m).
    pub fn spec(&self, l0: f64, tf: f64) -> HoistSpec {
        HoistSpec {
            l0,
            l1: self.l_final,
            start: self.start.unwrap_or(0.0),
            end: self.end.unwrap_or(tf),
            v_max: self.v_max,
            a_max: self.a_max,
        }
    }
}

/// Which load path a hoisting design takes.
#[derive(Clone)]
pub enum HoistPath {
    /// `d·a1(τ)` (T11.6), the one polynomial of the ten rest conditions.
    Unique,
    /// `d·a1 + y`, y in the ansatz at least acceleration energy of the trolley
    /// (T11.21)–(T11.23), or by the optimiser under the trolley's limits or at least peak
    /// acceleration (T11.24)–(T11.26).
    Shaped(Arc<dyn Ansatz>),
    /// The exact-model counterpart of `d·a1` (T11.13)–(T11.16).
    Exact,
}

impl std::fmt::Debug for HoistPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.label())
    }
}

impl HoistPath {
    /// The path an `--ansatz` asks for: none or `poly7` for `d·a1`, `exact`, or a basis of
    /// [`sta_core::bases::from_name`] for y; anything else is refused by name.
    pub fn from_name(ansatz: Option<&str>) -> Result<Self, HoistDesignError> {
        match ansatz {
            None | Some("poly7") => Ok(HoistPath::Unique),
            Some("exact") => Ok(HoistPath::Exact),
            Some(name) => sta_core::bases::from_name(name)
                .map(|a| HoistPath::Shaped(Arc::from(a)))
                .map_err(|e| {
                    HoistDesignError::Unsupported(format!(
                        "--ansatz {name} is not available: the load path takes a basis ({}) or                          exact ({e})",
                        sta_core::bases::KNOWN.join(", ")
                    ))
                }),
        }
    }

    /// The design's label in reports: `hoist`, `hoist bernstein:16`, `hoist exact`.
    pub fn label(&self) -> String {
        match self {
            HoistPath::Unique => "hoist".into(),
            HoistPath::Shaped(a) => format!("hoist {}", a.name()),
            HoistPath::Exact => "hoist exact".into(),
        }
    }
}

/// What a load path without freedom (`d·a1`, the exact design) says of a limit it breaks.
const UNIQUE_HINT: &str =
    "a longer tf lowers it, and a basis such as --ansatz bernstein:16 shapes the load path under it";
/// The exact design's hint: it corrects `d·a1`, whose limits a longer move lowers.
const EXACT_HINT: &str = "a longer tf lowers it";

/// Designs the hoisting move `mv` with the rope of `hoist` under gravity `g` (m/s²) on the
/// load path `path`, at least `objective` under the trolley's `limits` (m/s, m/s², m/s³, m;
/// θ-max in degrees on the linear model's angle). A shaped path takes them through the
/// optimiser (T11.24)–(T11.26) (its limits no basis coefficients meet are infeasible, naming
/// them); the unique paths take no objective and no θ-max, and their trolley limits are
/// checked (a limit they break is refused, naming the peak and suggesting a basis).
pub fn design_hoist(
    mv: Move,
    hoist: &HoistSpec,
    g: f64,
    path: &HoistPath,
    limits: Limits,
    objective: Objective,
) -> Result<HoistDesigned, HoistDesignError> {
    let rope = HoistProfile::new(hoist.l0, hoist.l1, hoist.start, hoist.end)?;
    rope.check(g, hoist.v_max, hoist.a_max)?;
    let linear = HoistMove::new(mv, rope, g)?;
    let unique = |what: &str| {
        HoistDesignError::Unsupported(format!(
            "{what} is not available for {} (the load path is unique: a basis such as \
             --ansatz bernstein:16 leaves freedom for it)",
            path.label()
        ))
    };
    let (designed, hint) = match path {
        HoistPath::Shaped(ansatz) => {
            let m = if limits.is_empty() && objective == Objective::AccelerationEnergy {
                linear.shaped(ansatz.clone())?
            } else {
                shape_load_path(linear, ansatz.clone(), limits, objective)?.0
            };
            // the optimiser measured its limits on its own check grid
            return Ok(HoistDesigned::Linear(m));
        }
        _ if objective != Objective::AccelerationEnergy => {
            return Err(unique(&format!("--objective {objective}")));
        }
        _ if limits.theta_max_deg.is_some() => return Err(unique("--theta-max")),
        _ if limits.f_max.is_some() => {
            return Err(HoistDesignError::Unsupported(
                "--f-max is not available (the hoisting crane has no cart mass)".into(),
            ))
        }
        HoistPath::Unique => (HoistDesigned::Linear(linear), UNIQUE_HINT),
        HoistPath::Exact => (
            HoistDesigned::Exact(HoistExactDesign::solve(linear)?),
            EXACT_HINT,
        ),
    };
    if limits.is_empty() {
        return Ok(designed);
    }
    let figures = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    for (limit, bound, reached) in [
        ("x-min", limits.x_min, figures.min_position),
        ("x-max", limits.x_max, figures.max_position),
    ] {
        // the trolley starts at 0 and stops at d: a bound there holds within rounding
        let slack = 1e-9 * mv.d().abs().max(1.0);
        let outside = |b: f64| match limit {
            "x-min" => reached < b - slack,
            _ => reached > b + slack,
        };
        if let Some(bound) = bound.filter(|&b| outside(b)) {
            return Err(HoistDesignError::Range {
                limit,
                reached,
                bound,
                hint,
            });
        }
    }
    for (limit, max, peak, unit) in [
        ("v-max", limits.v_max, figures.peak_velocity, "m/s"),
        ("a-max", limits.a_max, figures.peak_acceleration, "m/s^2"),
        ("j-max", limits.j_max, figures.peak_jerk, "m/s^3"),
    ] {
        if let Some(max) = max.filter(|&m| peak > m) {
            return Err(HoistDesignError::Limit {
                limit,
                peak,
                max,
                unit,
                hint,
            });
        }
    }
    Ok(designed)
}

/// The report of a hoisting move simulated on both models (SI units in the keys' suffixes; the
/// keys shared with `simulate`'s report keep its names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoistReport {
    /// The design's name.
    pub design: String,
    /// The move's distance, m.
    pub d_m: f64,
    /// The move's duration, s.
    pub tf_s: f64,
    /// Rope length at the start, m.
    pub rope_length_m: f64,
    /// Rope length at the end, m.
    pub rope_length_final_m: f64,
    /// Start of the hoisting, s.
    pub hoist_start_s: f64,
    /// End of the hoisting, s.
    pub hoist_end_s: f64,
    /// max |l'|, m/s.
    pub hoist_peak_velocity_m_s: f64,
    /// max |l''|, m/s².
    pub hoist_peak_acceleration_m_s2: f64,
    /// Θ for the final length (T11.11), degrees; `None` when it fell or is out of range.
    pub fictitious_angle_deg: Option<f64>,
    /// Whether the excitation exceeds the measure's range.
    pub excitation_out_of_range: bool,
    /// θ(tf) on the exact model, rad.
    pub theta_final_rad: f64,
    /// θ'(tf) on the exact model, rad/s.
    pub theta_dot_final_rad_s: f64,
    /// max |θ| on the exact model, degrees.
    pub max_abs_theta_deg: f64,
    /// Whether the load fell (|θ| reached 90°).
    pub fell: bool,
    /// When it fell, s.
    pub fell_at_s: Option<f64>,
    /// θ(tf) on the linear model, rad.
    pub linear_theta_final_rad: f64,
    /// θ'(tf) on the linear model, rad/s.
    pub linear_theta_dot_final_rad_s: f64,
    /// The trolley's x0(tf), m.
    pub cart_final_m: f64,
    /// The trolley's max |x0'|, m/s.
    pub peak_velocity_m_s: f64,
    /// The trolley's max |x0''|, m/s².
    pub peak_acceleration_m_s2: f64,
    /// The trolley's max |x0'''|, m/s³.
    pub peak_jerk_m_s3: f64,
    /// min x0, m.
    pub cart_min_m: f64,
    /// max x0, m.
    pub cart_max_m: f64,
    /// The integrator's relative tolerance.
    pub rtol: f64,
    /// The integrator's absolute tolerance.
    pub atol: f64,
}

impl HoistReport {
    /// The report of the trolley `motion` with the simulated `rope` run to `outcome` at
    /// tolerances `(rtol, atol)`.
    pub fn new(
        motion: &dyn CartMotion,
        rope: &HoistProfile,
        outcome: &sta_sim::HoistOutcome,
        tolerances: (f64, f64),
    ) -> Self {
        let m = motion;
        let (start, end) = rope.interval();
        let peaks = rope.peaks();
        let f = CartFigures::measure(m, CartFigures::DEFAULT_POINTS);
        Self {
            design: m.label(),
            d_m: m.cart(m.duration()).position,
            tf_s: m.duration(),
            rope_length_m: rope.initial(),
            rope_length_final_m: outcome.rope_length_final,
            hoist_start_s: start,
            hoist_end_s: end,
            hoist_peak_velocity_m_s: peaks.velocity,
            hoist_peak_acceleration_m_s2: peaks.acceleration,
            fictitious_angle_deg: outcome.fictitious_angle_deg(),
            excitation_out_of_range: matches!(
                outcome.fictitious,
                Some(sta_sim::FictitiousAngle::OutOfRange { .. })
            ),
            theta_final_rad: outcome.theta_final,
            theta_dot_final_rad_s: outcome.theta_dot_final,
            max_abs_theta_deg: outcome.max_abs_theta.to_degrees(),
            fell: outcome.fell_at.is_some(),
            fell_at_s: outcome.fell_at,
            linear_theta_final_rad: outcome.linear_theta_final,
            linear_theta_dot_final_rad_s: outcome.linear_theta_dot_final,
            cart_final_m: f.final_position,
            peak_velocity_m_s: f.peak_velocity,
            peak_acceleration_m_s2: f.peak_acceleration,
            peak_jerk_m_s3: f.peak_jerk,
            cart_min_m: f.min_position,
            cart_max_m: f.max_position,
            rtol: tolerances.0,
            atol: tolerances.1,
        }
    }
}
