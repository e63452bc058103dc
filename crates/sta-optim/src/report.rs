//! What an optimised design returns: the protocol and a report of how it was found, with the
//! true figures measured on the finished motion (`docs/theory.md` (T4.4)–(T4.6)).

use serde::Serialize;
use sta_core::Protocol;

use crate::limits::{LimitKind, Limits};
use crate::measure::Peaks;

/// A designed protocol and how it was found.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The protocol (validate it with the exact simulator).
    pub protocol: Protocol,
    /// Objective, limits, true peaks, solver figures.
    pub report: OptimReport,
}

/// What Clarabel did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverSummary {
    /// Final status of the last solve (`Solved`, `AlmostSolved`).
    pub status: String,
    /// Interior-point iterations of the last solve.
    pub iterations: u32,
    /// Solves done (1 + refinement rounds).
    pub solves: usize,
    /// Clarabel solves in all: the cutting-plane rounds of every solve (and any retry with
    /// iterative refinement).
    pub lp_solves: usize,
    /// Constraint rows of the last Clarabel solve (with `coarse_start`, the rows of the last
    /// cutting-plane round, a subset of the constraint grid's).
    pub rows: usize,
    /// Variables of the last solve.
    pub variables: usize,
}

/// The report of an optimised design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimReport {
    /// Ansatz name.
    pub ansatz: String,
    /// Name of the objective that fixed the spare freedom (`accel-energy`, `peak-accel`, or
    /// the name of a quadratic objective set on the [`LinearDesign`](sta_core::LinearDesign));
    /// `None` when the conditions left none.
    pub objective: Option<String>,
    /// Objective value: `∫x0''² dt` (m²/s³), the true peak |x0''| (m/s²), or the quadratic
    /// form of the design's own objective.
    pub objective_value: Option<f64>,
    /// Whether the robustness conditions (T4.8), (T7.7) were imposed (a pair per mode).
    pub robust: bool,
    /// The limits imposed.
    pub limits: Limits,
    /// Limits at their bound (within 0.1 %) on the check grid (θ-max: on some link).
    pub active_limits: Vec<LimitKind>,
    /// Coefficients of the ansatz.
    pub coefficients: usize,
    /// Independent conditions.
    pub rank: usize,
    /// Coefficients left free by the conditions.
    pub free: usize,
    /// Condition number of the row-scaled independent conditions.
    pub condition_number: f64,
    /// Points of the constraint grid (plus those added by refinement).
    pub grid_points: usize,
    /// Peak |x0''| on the constraint grid (the LP's epigraph variable, a lower bound of the
    /// optimum in the basis), m/s².
    pub grid_peak_acceleration: Option<f64>,
    /// The plant the design was made for (`Plant::describe`).
    pub plant: String,
    /// The true figures, measured on the check grid.
    pub peaks: Peaks,
    /// Clarabel's figures, when it was used.
    pub solver: Option<SolverSummary>,
    /// Non-fatal remarks (e.g. an `AlmostSolved` status).
    pub warnings: Vec<String>,
    /// The residual over a parameter range (T7.12), when one was bounded: the linear model's
    /// at every sample, and the exact model's once checked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<crate::insensitivity::RangeReport>,
    /// Wall time of the design, s.
    pub design_time_s: f64,
}
