//! The report of a simulation (`sta simulate`, Python's `sta.simulate`): the exact model's
//! outcome (Θ of (T3.2) / (T7.8), the final state, the fall), the linear model's (T1.2) /
//! (T7.3), the plant's modes, the integrator, the cart's figures, the force on the cart when
//! the plant has one (`docs/theory.md` §10), and how the design was found.

use serde::Serialize;
use sta_core::{CartFigures, ConditionResidual, Plant};
use sta_sim::{ErrorControl, ForceFigures, Formulation, LinearOutcome, LinkOutcome, Outcome};

use super::{angle_deg, CartReport, DesignFigures, Params};
use crate::designed::Designed;

/// The figures of one link (cart outward).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkReport {
    /// θ_i at the end, rad.
    pub theta_final_rad: f64,
    /// θ_i' at the end, rad/s.
    pub theta_dot_final_rad_s: f64,
    /// max |θ_i| over the run, deg.
    pub max_abs_theta_deg: f64,
}

impl From<&LinkOutcome> for LinkReport {
    fn from(l: &LinkOutcome) -> Self {
        Self {
            theta_final_rad: l.theta_final,
            theta_dot_final_rad_s: l.theta_dot_final,
            max_abs_theta_deg: l.max_abs_theta.to_degrees(),
        }
    }
}

/// The linear model's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearReport {
    /// θ_1(tf), rad.
    pub theta_final_rad: f64,
    /// θ_1'(tf), rad/s.
    pub theta_dot_final_rad_s: f64,
    /// Θ on the linear model, deg (`null` when undefined or out of range).
    pub fictitious_angle_deg: Option<f64>,
    /// Energy left per unit of total mass, J/kg.
    pub excitation_energy_j_per_kg: f64,
    /// Every link.
    pub links: Vec<LinkReport>,
    /// The force on the cart on the linear model, when the cart has a mass.
    #[serde(flatten)]
    pub force: Option<ForceFigures>,
    /// How far the linear model ended from the end state, for a move between two states
    /// (`docs/theory.md` (T12.9)); left out of JSON for a rest-to-rest move.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_state_error: Option<sta_sim::EndStateError>,
}

/// A mode of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeReport {
    /// Angular frequency, rad/s.
    pub omega_rad_s: f64,
}

/// The integrator's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IntegratorReport {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted_steps: u32,
    /// Rejected steps.
    pub rejected_steps: u32,
    /// The formulation integrated.
    pub formulation: Formulation,
    /// What the tolerances bounded.
    pub error_control: ErrorControl,
}

/// Θ on a plant whose every length is off by a relative error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LengthSensitivity {
    /// The relative error of every length.
    pub length_error: f64,
    /// The first link's length of that plant, m.
    pub plant_l: f64,
    /// Θ on it, deg (`null` when undefined or out of range).
    pub fictitious_angle_deg: Option<f64>,
    /// Whether it fell.
    pub fell: bool,
}

/// The report of a simulation: Θ (`fictitious_angle_deg`, `null` when the plant fell or Θ is
/// out of range, then `excitation_out_of_range`), the final state of link 1, `max_abs_theta_deg`
/// over every link, `fell`, `fell_at_s`, `excitation_energy_j_per_kg` (energy left per unit of
/// total mass), `links`, the `linear` model's figures, `modes`, `integrator`,
/// `theta_error_estimate_deg` (`null` unless estimated; the tolerances' share of the error, a
/// lower bound: `sta_sim::Outcome::theta_error_estimate_deg`), the cart figures, the force
/// figures when the cart has a mass, the design's `conditions` (and Newton's figures for an
/// exact design) when the design is known, `length_sensitivity` when asked for, and `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// Θ, deg.
    pub fictitious_angle_deg: Option<f64>,
    /// Whether the excitation is beyond Θ's range.
    pub excitation_out_of_range: bool,
    /// θ_1 at the end, rad.
    pub theta_final_rad: f64,
    /// θ_1' at the end, rad/s.
    pub theta_dot_final_rad_s: f64,
    /// max |θ_i| over every link, deg.
    pub max_abs_theta_deg: f64,
    /// Whether the plant fell.
    pub fell: bool,
    /// When it fell, s.
    pub fell_at_s: Option<f64>,
    /// Energy left per unit of total mass, J/kg.
    pub excitation_energy_j_per_kg: f64,
    /// Every link, cart outward.
    pub links: Vec<LinkReport>,
    /// The linear model's figures.
    pub linear: LinearReport,
    /// The simulated plant's modes, slowest first.
    pub modes: Vec<ModeReport>,
    /// The integrator's figures.
    pub integrator: IntegratorReport,
    /// The tolerances' share of Θ's error, deg.
    pub theta_error_estimate_deg: Option<f64>,
    /// The cart's figures.
    #[serde(flatten)]
    pub cart: CartReport,
    /// The force on the cart on the exact model, when the cart has a mass.
    #[serde(flatten)]
    pub force: Option<ForceFigures>,
    /// The design's condition residuals, when the design is known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conditions: Option<Vec<ConditionResidual>>,
    /// Newton's iterations, for an exact design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub newton_iterations: Option<usize>,
    /// Newton's continuation steps, for an exact design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuation_steps: Option<usize>,
    /// The linear system's condition number, for a linear design.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition_number: Option<f64>,
    /// Θ when every length is off by a relative error (asked for, or a robust design).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub length_sensitivity: Vec<LengthSensitivity>,
    /// How far the exact model ended from the end state, for a move between two states
    /// (`docs/theory.md` (T12.9)): Θ is then of the deviation from that state; left out of
    /// JSON for a rest-to-rest move.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_state_error: Option<sta_sim::EndStateError>,
    /// The design description and the run's settings.
    pub params: Params,
}

impl SimulationReport {
    /// With Θ on plants whose every length is off: for each entry the relative error, the
    /// first link's length of that plant in m, and the exact model's outcome on it.
    pub fn with_length_sensitivity(mut self, entries: &[(f64, f64, Outcome)]) -> Self {
        self.length_sensitivity = entries
            .iter()
            .map(|(e, l, out)| LengthSensitivity {
                length_error: *e,
                plant_l: *l,
                fictitious_angle_deg: angle_deg(out.fictitious),
                fell: out.fell(),
            })
            .collect();
        self
    }
}

/// The [`SimulationReport`] of a run of the exact model (`outcome`) and the linear one
/// (`linear`) on `plant`, with the motion's cart `figures`, the design when known and `params`.
pub fn simulation_report(
    outcome: &Outcome,
    linear: &LinearOutcome,
    figures: &CartFigures,
    plant: &dyn Plant,
    designed: Option<&Designed>,
    params: impl Into<Params>,
) -> SimulationReport {
    let links = |l: &[LinkOutcome]| l.iter().map(LinkReport::from).collect();
    let design = designed.map(DesignFigures::of);
    let newton = design.as_ref().and_then(DesignFigures::newton);
    SimulationReport {
        fictitious_angle_deg: angle_deg(outcome.fictitious),
        excitation_out_of_range: outcome.out_of_range(),
        theta_final_rad: outcome.theta_final,
        theta_dot_final_rad_s: outcome.theta_dot_final,
        max_abs_theta_deg: outcome.max_abs_theta.to_degrees(),
        fell: outcome.fell(),
        fell_at_s: outcome.fell_at,
        excitation_energy_j_per_kg: outcome.excitation_energy,
        links: links(&outcome.links),
        linear: LinearReport {
            theta_final_rad: linear.theta_final,
            theta_dot_final_rad_s: linear.theta_dot_final,
            fictitious_angle_deg: angle_deg(linear.fictitious),
            excitation_energy_j_per_kg: linear.excitation_energy,
            links: links(&linear.links),
            force: linear.force,
            end_state_error: linear.end_state_error.clone(),
        },
        modes: plant
            .flat()
            .modes
            .iter()
            .map(|m| ModeReport {
                omega_rad_s: m.omega(),
            })
            .collect(),
        integrator: IntegratorReport {
            evaluations: outcome.stats.evaluations,
            accepted_steps: outcome.stats.accepted_steps,
            rejected_steps: outcome.stats.rejected_steps,
            formulation: outcome.formulation,
            error_control: outcome.error_control,
        },
        theta_error_estimate_deg: outcome.theta_error_estimate_deg,
        cart: figures.into(),
        force: outcome.force,
        newton_iterations: newton.map(|n| n.0),
        continuation_steps: newton.map(|n| n.1),
        condition_number: design
            .as_ref()
            .and_then(|d| d.condition_number)
            .filter(|k| k.is_finite()),
        conditions: design.map(|d| d.conditions),
        length_sensitivity: Vec::new(),
        end_state_error: outcome.end_state_error.clone(),
        params: params.into(),
    }
}
