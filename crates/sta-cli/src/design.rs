//! The design choice shared by every command (`--ansatz`, `--objective`, limits, `--robust`)
//! and the design it produces: a linear design (closed form, or optimised with Clarabel when a
//! limit or a peak objective is asked for) or an exact-model design.

use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use sta_core::{CartMotion, Move, Pendulum, Protocol};
use sta_exact::{ExactDesign, ExactProtocol};
use sta_optim::{DesignRequest, Limits, Objective, OptimReport};
use sta_sweep::{named, AnsatzDesign, Design};

use crate::error::CliError;

/// Objective for the freedom left after the conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Least acceleration energy ∫x0''² dt (the default when freedom is left).
    AccelEnergy,
    /// Least peak |x0''| (a linear program).
    PeakAccel,
}

/// Which design to make.
#[derive(Debug, Clone, Args)]
pub struct DesignChoice {
    /// Ansatz: poly7 (the paper's), poly:N (odd N, 7 <= N <= 15), fourier:N (4 <= N <= 200),
    /// bernstein:N (7 <= N <= 100), or exact, exact:BASIS for a design on the exact nonlinear
    /// model.
    #[arg(long, default_value = "poly7")]
    pub ansatz: String,
    /// Objective for spare freedom (default accel-energy).
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Make the final state insensitive to the pendulum length to first order.
    #[arg(long)]
    pub robust: bool,
    /// Limit on |x0'|, m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub v_max: Option<f64>,
    /// Limit on |x0''|, m/s².
    #[arg(long, allow_negative_numbers = true)]
    pub a_max: Option<f64>,
    /// Limit on |x0'''|, m/s³.
    #[arg(long, allow_negative_numbers = true)]
    pub j_max: Option<f64>,
    /// Lowest cart position allowed, m.
    #[arg(long, allow_negative_numbers = true)]
    pub x_min: Option<f64>,
    /// Highest cart position allowed, m.
    #[arg(long, allow_negative_numbers = true)]
    pub x_max: Option<f64>,
    /// Largest pendulum angle allowed, degrees (linear-model angle for linear designs).
    #[arg(long, allow_negative_numbers = true)]
    pub theta_max: Option<f64>,
}

/// A design, whatever method made it.
pub enum Designed {
    /// A linear invariant-based design, with the optimiser's report when it ran.
    Linear(Box<Protocol>, Option<Box<OptimReport>>),
    /// An exact-model design.
    Exact(Box<ExactProtocol>),
}

impl Designed {
    /// The cart motion to simulate.
    pub fn motion(&self) -> &dyn CartMotion {
        match self {
            Designed::Linear(p, _) => p.as_ref(),
            Designed::Exact(p) => p.as_ref(),
        }
    }

    /// The design's name.
    pub fn name(&self) -> String {
        self.motion().label()
    }

    /// The JSON keys of `sta design` that describe the coefficients and conditions.
    pub fn json(&self) -> Value {
        match self {
            Designed::Linear(p, optim) => {
                let r = p.report();
                let mut v = json!({
                    "coefficients": p.alpha_monomials(),
                    "basis_coefficients": p.coefficients(),
                    "cart_coefficients": p.cart_monomials(),
                    "conditions": r.conditions.iter().map(|c| json!({"name": c.name, "target": c.target, "residual": c.residual})).collect::<Vec<_>>(),
                    "condition_number": r.condition_number,
                    "rank": r.rank,
                    "identically_met": r.identically_met,
                    "redundant": r.redundant,
                    "objective": r.objective,
                    "objective_value": r.objective_value,
                });
                if let (Some(o), Some(rep)) = (v.as_object_mut(), optim) {
                    o.insert("objective".into(), json!(rep.objective.map(|o| o.as_str())));
                    o.insert("objective_value".into(), json!(rep.objective_value));
                    o.insert("condition_number".into(), json!(rep.condition_number));
                    o.insert(
                        "optimiser".into(),
                        serde_json::to_value(rep).unwrap_or(Value::Null),
                    );
                }
                v
            }
            Designed::Exact(p) => {
                let r = p.report();
                json!({
                    "coefficients": p.theta_monomials(),
                    "coefficients_unit": "rad",
                    "basis_coefficients": p.coefficients(),
                    "cart_coefficients": Value::Null,
                    "conditions": r.conditions.iter().map(|c| json!({"name": c.name, "target": c.target, "residual": c.residual})).collect::<Vec<_>>(),
                    "condition_number": Value::Null,
                    "newton_iterations": r.newton_iterations,
                    "continuation_steps": r.continuation_steps,
                    "identically_met": r.identically_met,
                    "dropped_conditions": r.dropped_conditions,
                    "quadrature_nodes": r.quadrature_nodes,
                    "max_abs_theta_deg": r.max_theta_deg,
                    "objective": r.objective,
                    "objective_value": r.objective_value,
                })
            }
        }
    }
}

impl Designed {
    /// The design as an owned cart motion (for sweeps).
    pub fn into_motion(self) -> Box<dyn CartMotion> {
        match self {
            Designed::Linear(p, _) => p,
            Designed::Exact(p) => p,
        }
    }
}

impl DesignChoice {
    /// The plain design in ansatz `name`: no objective, no limit, not robust.
    pub fn named(name: &str) -> Self {
        Self {
            ansatz: name.to_string(),
            objective: None,
            robust: false,
            v_max: None,
            a_max: None,
            j_max: None,
            x_min: None,
            x_max: None,
            theta_max: None,
        }
    }

    /// The design method a sweep calls for every (pendulum, move): the cached closed-form
    /// design when only an ansatz is named, otherwise this whole choice (objective, limits,
    /// robust, exact) solved afresh for every point. The name is checked here, once.
    pub fn sweep_design(&self) -> Result<Box<dyn Design>, CliError> {
        if sta_exact::is_exact_name(&self.ansatz) {
            sta_exact::parse_name(&self.ansatz)?;
        } else if !self.optimised() {
            return Ok(Box::new(
                AnsatzDesign::from_name(&self.ansatz).map_err(crate::cmd_sweep::sweep_err)?,
            ));
        } else {
            sta_core::bases::from_name(&self.ansatz)?;
        }
        self.check_structure()?;
        let choice = self.clone();
        let label = if self.robust {
            format!("{} (robust)", self.ansatz)
        } else {
            self.ansatz.clone()
        };
        Ok(Box::new(named(label, move |p, mv| {
            choice.design(p, mv).map(Designed::into_motion)
        })))
    }

    /// Rejects, once and before a sweep, a choice that no point of it could satisfy whatever the
    /// move: a basis without room for the robustness conditions, a malformed limit. Errors
    /// that depend on the move (an infeasible limit at some tf) stay per point.
    fn check_structure(&self) -> Result<(), CliError> {
        let nominal = Pendulum::new(1.0)?.with_orientation(sta_core::Orientation::Inverted);
        match self.design(nominal, Move::new(1.0, 3.0)?) {
            Err(e @ CliError::Core(_))
            | Err(e @ CliError::Usage(_))
            | Err(
                e @ CliError::Optim(
                    sta_optim::OptimError::Core(_) | sta_optim::OptimError::InvalidLimit { .. },
                ),
            )
            | Err(
                e @ CliError::Exact(
                    sta_exact::ExactError::NotEnoughFreedom { .. }
                    | sta_exact::ExactError::InvalidOption { .. }
                    | sta_exact::ExactError::InvalidName { .. },
                ),
            ) => Err(e),
            _ => Ok(()),
        }
    }

    /// Whether any optimisation option (objective, limit, robust) was given.
    fn optimised(&self) -> bool {
        self.objective.is_some() || self.robust || self.limits() != Limits::none()
    }

    /// The limits given on the command line.
    pub fn limits(&self) -> Limits {
        Limits {
            v_max: self.v_max,
            a_max: self.a_max,
            j_max: self.j_max,
            x_min: self.x_min,
            x_max: self.x_max,
            theta_max_deg: self.theta_max,
        }
    }

    /// Solves the chosen design of `mv` on `pendulum`.
    pub fn design(&self, pendulum: Pendulum, mv: Move) -> Result<Designed, CliError> {
        if sta_exact::is_exact_name(&self.ansatz) {
            if self.objective == Some(ObjectiveArg::PeakAccel)
                || self.v_max.is_some()
                || self.j_max.is_some()
            {
                return Err(CliError::Usage(
                    "the exact design supports --robust, --theta-max, --a-max, --x-min and --x-max only".into(),
                ));
            }
            let mut d = ExactDesign::from_name(&self.ansatz, pendulum, mv)?.robust(self.robust);
            if let Some(t) = self.theta_max {
                d = d.theta_max_deg(t);
            }
            if let Some(a) = self.a_max {
                d = d.a_max(a);
            }
            if let Some(x) = self.x_min {
                d = d.x_min(x);
            }
            if let Some(x) = self.x_max {
                d = d.x_max(x);
            }
            return Ok(Designed::Exact(Box::new(d.solve()?)));
        }
        if !self.optimised() {
            let ansatz = sta_core::bases::from_name(&self.ansatz)?;
            let protocol = sta_core::LinearDesign::new(pendulum, mv, ansatz).solve()?;
            return Ok(Designed::Linear(Box::new(protocol), None));
        }
        let mut req = DesignRequest::new(pendulum, mv, self.ansatz.clone())
            .with_limits(self.limits())
            .with_robust(self.robust);
        if let Some(o) = self.objective {
            req = req.with_objective(match o {
                ObjectiveArg::AccelEnergy => Objective::AccelerationEnergy,
                ObjectiveArg::PeakAccel => Objective::PeakAcceleration,
            });
        }
        let sol = req.solve()?;
        Ok(Designed::Linear(
            Box::new(sol.protocol),
            Some(Box::new(sol.report)),
        ))
    }

    /// The `params` entries of the choice.
    pub fn params(&self) -> Value {
        json!({
            "ansatz": self.ansatz,
            "objective": self.objective.map(|o| match o {
                ObjectiveArg::AccelEnergy => "accel-energy",
                ObjectiveArg::PeakAccel => "peak-accel",
            }),
            "limits": self.limits(),
            "robust": self.robust,
        })
    }
}
