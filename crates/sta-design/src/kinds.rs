//! The design kinds ([`DesignKind`]): a linear invariant-based design (`docs/theory.md` §2,
//! §4, §7, closed form or optimised), the single pendulum's exact inversion ((T5.1), §5) and
//! the exact design of any plant by multiple shooting (§8); each gives its own report.

use sta_core::{CartMotion, ConditionResidual, Protocol};
use sta_exact::shooting::ShootingProtocol;
use sta_exact::ExactProtocol;
use sta_optim::OptimReport;

use crate::designed::DesignKind;
use crate::report::{BasisCoefficients, DesignFigures, MethodFigures};

/// A linear design and the optimiser's report when it ran.
pub struct LinearDesigned {
    /// The designed protocol.
    pub protocol: Protocol,
    /// The optimiser's report, when an objective, a limit or robustness was asked for.
    pub optimiser: Option<OptimReport>,
}

impl DesignKind for LinearDesigned {
    fn motion(&self) -> &dyn CartMotion {
        &self.protocol
    }

    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion> {
        Box::new(self.protocol)
    }

    fn figures(&self) -> DesignFigures {
        let p = &self.protocol;
        let r = p.report();
        // the optimiser's objective and condition number are those of the problem it solved
        let (objective, objective_value, condition_number) = match &self.optimiser {
            Some(o) => (o.objective.clone(), o.objective_value, o.condition_number),
            None => (r.objective.clone(), r.objective_value, r.condition_number),
        };
        DesignFigures {
            coefficients: p.output_monomials().map(<[f64]>::to_vec),
            coefficients_of: p.coefficients_of(),
            basis_coefficients: BasisCoefficients::Basis(p.coefficients().to_vec()),
            cart_coefficients: p.cart_monomials().map(<[f64]>::to_vec),
            conditions: r.conditions.clone(),
            condition_number: Some(condition_number),
            objective,
            objective_value,
            method: MethodFigures::Linear {
                rank: r.rank,
                identically_met: r.identically_met.clone(),
                redundant: r.redundant.clone(),
                optimiser: self.optimiser.clone().map(Box::new),
            },
        }
    }

    fn stored_coefficients(&self) -> Vec<f64> {
        self.protocol.coefficients().to_vec()
    }

    fn angle_bound(&self, deg: f64) -> f64 {
        deg.to_radians().sin()
    }

    fn is_exact(&self) -> bool {
        false
    }

    fn optimiser(&self) -> Option<&OptimReport> {
        self.optimiser.as_ref()
    }

    fn cart_monomials(&self) -> Option<&[f64]> {
        self.protocol.cart_monomials()
    }
}

impl DesignKind for ExactProtocol {
    fn motion(&self) -> &dyn CartMotion {
        self
    }

    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion> {
        self
    }

    fn figures(&self) -> DesignFigures {
        let r = self.report();
        DesignFigures {
            coefficients: self.theta_monomials().map(<[f64]>::to_vec),
            coefficients_of: "theta",
            basis_coefficients: BasisCoefficients::Basis(self.coefficients().to_vec()),
            cart_coefficients: None,
            conditions: r.conditions.clone(),
            condition_number: None,
            objective: r.objective.clone(),
            objective_value: r.objective_value,
            method: MethodFigures::Exact {
                coefficients_unit: "rad",
                newton_iterations: r.newton_iterations,
                continuation_steps: r.continuation_steps,
                identically_met: r.identically_met.clone(),
                dropped_conditions: r.dropped_conditions.clone(),
                quadrature_nodes: r.quadrature_nodes,
                max_abs_theta_deg: r.max_theta_deg,
            },
        }
    }

    fn stored_coefficients(&self) -> Vec<f64> {
        self.coefficients().to_vec()
    }

    fn angle_bound(&self, deg: f64) -> f64 {
        deg.to_radians()
    }

    fn is_exact(&self) -> bool {
        true
    }
}

impl DesignKind for ShootingProtocol {
    fn motion(&self) -> &dyn CartMotion {
        self
    }

    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion> {
        self
    }

    fn figures(&self) -> DesignFigures {
        let r = self.report();
        let n = r.end_residuals.len() / 2;
        let condition = |name: String, residual: f64| ConditionResidual {
            name,
            target: 0.0,
            residual,
        };
        let mut conditions: Vec<_> = (0..n)
            .map(|i| condition(format!("theta_{}(tf)", i + 1), r.end_residuals[i]))
            .chain(
                (0..n)
                    .map(|i| condition(format!("theta_dot_{}(tf)", i + 1), r.end_residuals[n + i])),
            )
            .collect();
        // robust (T8.7): the sensitivities to a common length error, ∂θ_i/∂ε and ∂θ_i'/∂ε
        // at tf, are end conditions too
        if r.robust_residuals.len() == 2 * n {
            conditions.extend(
                (0..n).map(|i| {
                    condition(format!("dtheta_{}/deps(tf)", i + 1), r.robust_residuals[i])
                }),
            );
            conditions.extend((0..n).map(|i| {
                condition(
                    format!("dtheta_dot_{}/deps(tf)", i + 1),
                    r.robust_residuals[n + i],
                )
            }));
        }
        DesignFigures {
            coefficients: None,
            coefficients_of: "u",
            basis_coefficients: BasisCoefficients::Segments(self.correction_coefficients()),
            cart_coefficients: None,
            conditions,
            condition_number: None,
            objective: Some("accel-energy".into()),
            objective_value: Some(r.objective),
            method: MethodFigures::Shooting {
                newton_iterations: r.newton_iterations,
                continuation_steps: r.continuation_steps,
                shooting_segments: r.shooting_segments,
                end_residuals: r.end_residuals.clone(),
                max_abs_theta_deg: r.max_abs_theta_deg(),
                shooting: self.summary(),
            },
        }
    }

    fn stored_coefficients(&self) -> Vec<f64> {
        self.correction_coefficients().concat()
    }

    fn angle_bound(&self, deg: f64) -> f64 {
        deg.to_radians()
    }

    fn is_exact(&self) -> bool {
        true
    }
}
