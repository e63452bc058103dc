//! The one place a hoisting move's design is chosen (`docs/theory.md` §11.1): the load path
//! `d·a1(τ)` as the flat output (T11.6) — the linear design — or its exact-model counterpart
//! (T11.13)–(T11.16). What has no meaning with a rope of changing length is refused by name.

use serde::Serialize;
use sta_core::{CartFigures, CartMotion, HoistError, HoistMove, HoistProfile, Move};
use sta_exact::{ExactError, HoistExactDesign};
use thiserror::Error;

/// Why a hoisting design is refused or not found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HoistDesignError {
    /// The profile or move is invalid (a slack rope, a broken hoist limit, …).
    #[error(transparent)]
    Hoist(#[from] HoistError),
    /// The exact design found no solution.
    #[error(transparent)]
    Exact(#[from] ExactError),
    /// A design option that the hoisting move does not take.
    #[error("with hoisting (--l-final), {0}")]
    Unsupported(String),
    /// The unique design breaks a trolley limit.
    #[error(
        "the hoisting design breaks --{limit}: its peak is {peak:.6} {unit} > {max} {unit} \
         (a longer tf lowers it)"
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
    },
}

impl HoistDesignError {
    /// The CLI's exit code: 2 for input and refusals, 4 when no exact solution was found.
    pub fn exit_code(&self) -> i32 {
        match self {
            HoistDesignError::Exact(ExactError::NoSolution { .. } | ExactError::Numerical(_)) => 4,
            _ => 2,
        }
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

    /// The design's name in reports.
    pub fn name(&self) -> &'static str {
        match self {
            HoistDesigned::Linear(_) => "hoist",
            HoistDesigned::Exact(_) => "hoist exact",
        }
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

/// Trolley limits checked on the unique design (m/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrolleyLimits {
    /// Limit on |x0'|, m/s.
    pub v_max: Option<f64>,
    /// Limit on |x0''|, m/s².
    pub a_max: Option<f64>,
}

/// Designs the hoisting move `mv` with the rope of `hoist` under gravity `g` (m/s²): the
/// linear design, or with `exact` its exact-model counterpart; the trolley limits are checked
/// on the design (the design is unique: a limit it breaks is refused, naming the peak).
pub fn design_hoist(
    mv: Move,
    hoist: &HoistSpec,
    g: f64,
    exact: bool,
    limits: TrolleyLimits,
) -> Result<HoistDesigned, HoistDesignError> {
    let rope = HoistProfile::new(hoist.l0, hoist.l1, hoist.start, hoist.end)?;
    rope.check(g, hoist.v_max, hoist.a_max)?;
    let linear = HoistMove::new(mv, rope, g)?;
    let designed = if exact {
        HoistDesigned::Exact(HoistExactDesign::solve(linear)?)
    } else {
        HoistDesigned::Linear(linear)
    };
    let figures = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    for (limit, max, peak, unit) in [
        ("v-max", limits.v_max, figures.peak_velocity, "m/s"),
        ("a-max", limits.a_max, figures.peak_acceleration, "m/s^2"),
    ] {
        if let Some(max) = max.filter(|&m| peak > m) {
            return Err(HoistDesignError::Limit {
                limit,
                peak,
                max,
                unit,
            });
        }
    }
    Ok(designed)
}
