//! The report of a design (`sta design --format json`, Python's `Protocol.report`): its
//! coefficients and conditions (`docs/theory.md` §2, §4 for a linear design, (T5.1) for the
//! single pendulum's exact inversion, §8 for shooting), the cart's figures and `params`.

use serde::Serialize;
use sta_core::{CartFigures, ConditionResidual};
use sta_exact::shooting::ShootingSummary;
use sta_optim::OptimReport;

use super::{CartReport, DesignParams};
use crate::choice::DesignSpec;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::exact_check::ExactCheck;
use sta_sim::{SimSettings, Simulator};

/// A design's coefficients as reported: one list (a linear or an exact design's basis
/// coefficients) or, for shooting, each segment's four correction coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum BasisCoefficients {
    /// The basis coefficients of the ansatz.
    Basis(Vec<f64>),
    /// Per shooting segment, the cubic correction of the cart's acceleration, m/s².
    Segments(Vec<[f64; 4]>),
}

/// What a design says of itself, whatever method made it: the keys `coefficients` (y in
/// powers of τ, with `coefficients_of` saying whether y is α, z or θ; `null` for shooting),
/// `basis_coefficients`, `cart_coefficients` (x0 in powers of τ, m), `conditions`,
/// `condition_number`, `objective`, `objective_value`, and the method's own figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignFigures {
    /// The designed output in powers of τ = t/tf (m for α and z, rad for θ), when it is a
    /// polynomial.
    pub coefficients: Option<Vec<f64>>,
    /// What `coefficients` are of: `alpha`, `z`, `theta` or `u` (shooting).
    pub coefficients_of: &'static str,
    /// The coefficients in the ansatz's basis.
    pub basis_coefficients: BasisCoefficients,
    /// The cart position x0 in powers of τ, m, when it is a polynomial.
    pub cart_coefficients: Option<Vec<f64>>,
    /// The residual of every boundary condition.
    pub conditions: Vec<ConditionResidual>,
    /// The condition number of the linear system (`null` for exact designs).
    pub condition_number: Option<f64>,
    /// The objective that chose among the remaining freedom, if any.
    pub objective: Option<String>,
    /// Its value.
    pub objective_value: Option<f64>,
    /// The method's own figures.
    #[serde(flatten)]
    pub method: MethodFigures,
}

/// The figures only one design method has.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MethodFigures {
    /// A linear invariant-based design (closed form or optimised).
    Linear {
        /// Rank of the condition matrix.
        rank: usize,
        /// Conditions that hold for every coefficient.
        identically_met: Vec<String>,
        /// Conditions that repeat others.
        redundant: Vec<String>,
        /// The optimiser's report, when it ran.
        #[serde(skip_serializing_if = "Option::is_none")]
        optimiser: Option<Box<OptimReport>>,
    },
    /// The single pendulum's exact inversion (T5.1).
    Exact {
        /// The unit of `coefficients`.
        coefficients_unit: &'static str,
        /// Newton iterations.
        newton_iterations: usize,
        /// Continuation steps in d.
        continuation_steps: usize,
        /// Conditions that hold for every coefficient.
        identically_met: Vec<String>,
        /// Conditions dropped as dependent.
        dropped_conditions: Vec<String>,
        /// Quadrature nodes of the end conditions.
        quadrature_nodes: usize,
        /// max |θ| of the design, deg.
        max_abs_theta_deg: f64,
    },
    /// An exact design by multiple shooting (§8).
    Shooting {
        /// SQP iterations.
        newton_iterations: usize,
        /// Continuation steps.
        continuation_steps: usize,
        /// Shooting segments.
        shooting_segments: usize,
        /// θ_i(tf), then θ_i'(tf) (rad, rad/s).
        end_residuals: Vec<f64>,
        /// max |θ| over every link, deg.
        max_abs_theta_deg: f64,
        /// The iteration's summary.
        shooting: ShootingSummary,
    },
    /// A hoisting move (`docs/theory.md` §11.1): the rope's profile and, for the exact
    /// design, Newton's iterations.
    Hoist {
        /// Rope length at the start, m.
        rope_length_m: f64,
        /// Rope length at the end, m.
        rope_length_final_m: f64,
        /// Start of the hoisting, s.
        hoist_start_s: f64,
        /// End of the hoisting, s.
        hoist_end_s: f64,
        /// max |l'|, m/s.
        hoist_peak_velocity_m_s: f64,
        /// max |l''|, m/s².
        hoist_peak_acceleration_m_s2: f64,
        /// Newton's iterations of the exact design (T11.15); `null` for the linear one.
        newton_iterations: Option<usize>,
    },
    /// The exact optimal control (`docs/theory.md` §12.3): objective, grid, iterations,
    /// refinement history, limit violation.
    Optimal {
        /// The solve's report.
        optimal: sta_ocp::OcpReport,
    },
}

impl DesignFigures {
    /// The figures of `designed` ([`crate::DesignKind::figures`]).
    pub fn of(designed: &Designed) -> Self {
        designed.figures()
    }

    /// Newton's (or the SQP's) iterations and continuation steps, for an exact design.
    pub fn newton(&self) -> Option<(usize, usize)> {
        match &self.method {
            MethodFigures::Exact {
                newton_iterations,
                continuation_steps,
                ..
            }
            | MethodFigures::Shooting {
                newton_iterations,
                continuation_steps,
                ..
            } => Some((*newton_iterations, *continuation_steps)),
            MethodFigures::Optimal { optimal } => Some((optimal.iterations, 0)),
            MethodFigures::Hoist {
                newton_iterations, ..
            } => newton_iterations.map(|n| (n, 0)),
            MethodFigures::Linear { .. } => None,
        }
    }

    /// The unit of `coefficients`: rad for θ, m otherwise.
    pub fn coefficients_unit(&self) -> &'static str {
        match self.coefficients_of {
            "theta" => "rad",
            _ => "m",
        }
    }

    /// Conditions that hold for every coefficient and conditions that repeat others, by kind
    /// (`identically met`, `redundant`, `dropped`), for the lines of a table.
    pub fn named_conditions(&self) -> Vec<(&'static str, &[String])> {
        match &self.method {
            MethodFigures::Linear {
                identically_met,
                redundant,
                ..
            } => vec![
                ("identically met", identically_met),
                ("redundant", redundant),
            ],
            MethodFigures::Exact {
                identically_met,
                dropped_conditions,
                ..
            } => vec![
                ("identically met", identically_met),
                ("dropped", dropped_conditions),
            ],
            MethodFigures::Shooting { .. }
            | MethodFigures::Optimal { .. }
            | MethodFigures::Hoist { .. } => Vec::new(),
        }
    }
}

/// The report of a design: [`DesignFigures`], the cart figures ([`CartReport`]), `label`
/// (the design's name), `links` (the number of angles), the check on the exact model
/// (`exact_check`, when made) and `params`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// The design's own figures.
    #[serde(flatten)]
    pub figures: DesignFigures,
    /// The cart's figures.
    #[serde(flatten)]
    pub cart: CartReport,
    /// The design's label (the ansatz name, `exact:poly7`, …).
    pub label: String,
    /// Number of links (angles) of the design plant.
    pub links: usize,
    /// Θ after the move on the exact model, against a tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_check: Option<ExactCheck>,
    /// The design description.
    pub params: DesignParams,
}

/// The [`DesignReport`] of `designed` with its cart `figures`, its check on the exact model
/// and its `params`.
pub fn design_report(
    designed: &Designed,
    figures: &CartFigures,
    check: Option<ExactCheck>,
    params: DesignParams,
) -> DesignReport {
    DesignReport {
        figures: DesignFigures::of(designed),
        cart: figures.into(),
        label: designed.name(),
        links: designed.motion().plant().coordinates(),
        exact_check: check,
        params,
    }
}

/// The whole report of the design `designed` of `spec`: its cart figures (an error, exit 4,
/// when one overflows: [`super::measured`]), its check on the exact model of the design plant
/// at the default settings against `tolerance_deg` (`docs/theory.md` (T3.2), (T7.8)), and
/// `params`. The command line's `sta design` and Python's `Protocol.report` are renderings
/// of it.
pub fn checked_design_report(
    designed: &Designed,
    spec: &DesignSpec,
    tolerance_deg: f64,
) -> Result<DesignReport, DesignError> {
    let figures = super::measured(designed.motion())?;
    let plant = spec.plant.build()?;
    let mut sim = Simulator::new(SimSettings::default())?;
    // a design between two states is judged against its end state, from its start state
    if let Some(b) = &spec.boundary {
        sim = sim.between(b)?;
    }
    let check = ExactCheck::run(designed.motion(), &*plant, None, &sim, tolerance_deg)?
        .with_force_limit(spec.choice.limits.f_max);
    Ok(design_report(
        designed,
        &figures,
        Some(check),
        super::design_params(spec),
    ))
}
