//! A finished design, whatever method made it, and its JSON description (the keys of
//! `sta design --format json`, `docs/theory.md` §4–§5).

use serde_json::{json, Value};
use sta_core::{CartMotion, Protocol};
use sta_exact::shooting::ShootingProtocol;
use sta_exact::ExactProtocol;
use sta_optim::OptimReport;

/// A design: a linear invariant-based one (closed form, or optimised with Clarabel when an
/// objective, a limit or robustness was asked for) or an exact-model one.
pub enum Designed {
    /// A linear design, with the optimiser's report when it ran.
    Linear(Box<Protocol>, Option<Box<OptimReport>>),
    /// An exact-model design (the single pendulum's inversion, (T5.1)).
    Exact(Box<ExactProtocol>),
    /// An exact-model design by multiple shooting (any plant, `docs/theory.md` §8).
    Shooting(Box<ShootingProtocol>),
}

impl std::fmt::Debug for Designed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Designed").field(&self.name()).finish()
    }
}

impl Designed {
    /// The cart motion, for the simulator and every figure.
    pub fn motion(&self) -> &dyn CartMotion {
        match self {
            Designed::Linear(p, _) => p.as_ref(),
            Designed::Exact(p) => p.as_ref(),
            Designed::Shooting(p) => p.as_ref(),
        }
    }

    /// The motion, owned.
    pub fn into_motion(self) -> Box<dyn CartMotion> {
        match self {
            Designed::Linear(p, _) => p,
            Designed::Exact(p) => p,
            Designed::Shooting(p) => p,
        }
    }

    /// The design's label (the ansatz name, `exact:poly7 (robust)`, …).
    pub fn name(&self) -> String {
        self.motion().label()
    }

    /// Whether the motion's reference angles are the exact model's own (an exact design), so
    /// that the deviation from them is what the simulator should integrate.
    pub fn is_exact(&self) -> bool {
        matches!(self, Designed::Exact(_) | Designed::Shooting(_))
    }

    /// The JSON keys that describe the coefficients and conditions: `coefficients` (y in
    /// powers of τ, with `coefficients_of` saying whether y is α, z or θ), `basis_coefficients`,
    /// `cart_coefficients` (x0 in powers of τ, m), `conditions`, `condition_number`, and the
    /// optimiser's or the exact design's report.
    pub fn json(&self) -> Value {
        let conditions = |c: &[sta_core::ConditionResidual]| -> Vec<Value> {
            c.iter()
                .map(|c| json!({"name": c.name, "target": c.target, "residual": c.residual}))
                .collect()
        };
        match self {
            Designed::Linear(p, optim) => {
                let r = p.report();
                let mut v = json!({
                    "coefficients": p.output_monomials(),
                    "coefficients_of": p.coefficients_of(),
                    "basis_coefficients": p.coefficients(),
                    "cart_coefficients": p.cart_monomials(),
                    "conditions": conditions(&r.conditions),
                    "condition_number": r.condition_number,
                    "rank": r.rank,
                    "identically_met": r.identically_met,
                    "redundant": r.redundant,
                    "objective": r.objective,
                    "objective_value": r.objective_value,
                });
                if let (Some(o), Some(rep)) = (v.as_object_mut(), optim) {
                    o.insert("objective".into(), json!(rep.objective));
                    o.insert("objective_value".into(), json!(rep.objective_value));
                    o.insert("condition_number".into(), json!(rep.condition_number));
                    if let Ok(report) = serde_json::to_value(rep) {
                        o.insert("optimiser".into(), report);
                    }
                }
                v
            }
            Designed::Shooting(p) => {
                let r = p.report();
                let n = r.end_residuals.len() / 2;
                let residual = |i: usize, what: &str| json!({"name": format!("{what}_{}(tf)", i + 1), "target": 0.0, "residual": r.end_residuals[if what == "theta" { i } else { n + i }]});
                let mut conditions: Vec<Value> = (0..n).map(|i| residual(i, "theta")).collect();
                conditions.extend((0..n).map(|i| residual(i, "theta_dot")));
                // robust (T8.7): the sensitivities to a common length error, ∂θ_i/∂ε and
                // ∂θ_i'/∂ε at tf, are end conditions too
                let sensitivity = |i: usize, what: &str, at: usize| json!({"name": format!("d{what}_{}/deps(tf)", i + 1), "target": 0.0, "residual": r.robust_residuals[at]});
                if r.robust_residuals.len() == 2 * n {
                    conditions.extend((0..n).map(|i| sensitivity(i, "theta", i)));
                    conditions.extend((0..n).map(|i| sensitivity(i, "theta_dot", n + i)));
                }
                json!({
                    "coefficients": Value::Null,
                    "coefficients_of": "u",
                    "basis_coefficients": p.correction_coefficients(),
                    "cart_coefficients": Value::Null,
                    "conditions": conditions,
                    "condition_number": Value::Null,
                    "newton_iterations": r.newton_iterations,
                    "continuation_steps": r.continuation_steps,
                    "shooting_segments": r.shooting_segments,
                    "end_residuals": r.end_residuals,
                    "max_abs_theta_deg": r.max_abs_theta_deg(),
                    "objective": "accel-energy",
                    "objective_value": r.objective,
                    "shooting": p.summary(),
                })
            }
            Designed::Exact(p) => {
                let r = p.report();
                json!({
                    "coefficients": p.theta_monomials(),
                    "coefficients_of": "theta",
                    "coefficients_unit": "rad",
                    "basis_coefficients": p.coefficients(),
                    "cart_coefficients": Value::Null,
                    "conditions": conditions(&r.conditions),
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
