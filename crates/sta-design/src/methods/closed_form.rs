//! The closed-form linear design: the conditions alone fix the coefficients
//! (`docs/theory.md` (T2.4)–(T2.6), (T7.6)), solved once per degree of the plant's flat
//! operator and scaled, since the solution is linear in the one target that depends on the
//! move, `d/(a_0 tf²)`.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use sta_core::{bases, Ansatz, LinearDesign, Move, Plant, Protocol, SolveReport};

use super::{linear_family, DesignJob, DesignMethod};
use crate::choice::DesignChoice;
use crate::designed::Designed;
use crate::error::DesignError;

/// `(flat degree, ansatz name)` → the parsed ansatz and its unit solution, if unique.
type UnitCache = HashMap<(usize, String), (Arc<dyn Ansatz>, Option<UnitSolution>)>;

/// Coefficients for a unit target, and the report of their solve.
type UnitSolution = (Vec<f64>, SolveReport);

/// The closed-form design, with the unit solutions of the moves it has designed.
#[derive(Default)]
pub(crate) struct ClosedForm {
    unit: Mutex<UnitCache>,
}

impl DesignMethod for ClosedForm {
    fn takes(&self, choice: &DesignChoice) -> bool {
        linear_family(choice) && !choice.optimised()
    }

    fn check(&self, choice: &DesignChoice) -> Result<(), DesignError> {
        if let Some(name) = &choice.ansatz {
            bases::from_name(name)?;
        }
        Ok(())
    }

    fn design(&self, job: &DesignJob<'_>) -> Result<Designed, DesignError> {
        let name = job.choice.ansatz_for(job.plant);
        if !job.boundary.is_rest_to_rest(&job.mv) {
            // any other boundary: its values are the conditions' targets (T12.2)–(T12.5); the
            // default poly:N (N > 7) pins y's higher derivatives at the ends to rest, so the
            // same polynomial in Bernstein form, which holds any end values, stands for it
            let name = match (&job.choice.ansatz, name.strip_prefix("poly:")) {
                (None, Some(degree)) => format!("bernstein:{degree}"),
                _ => name,
            };
            let ansatz: Arc<dyn Ansatz> = bases::from_name(&name)?.into();
            let protocol = LinearDesign::shared(job.model.clone(), job.mv, ansatz)
                .with_boundary(job.boundary.clone())?
                .solve()?;
            return Ok(Designed::linear(protocol, None));
        }
        Ok(Designed::linear(
            self.solve(job.model.clone(), job.mv, &name)?,
            None,
        ))
    }
}

impl ClosedForm {
    /// The design in `name`, scaled from the unit solution when that is unique.
    fn solve(&self, model: Arc<dyn Plant>, mv: Move, name: &str) -> Result<Protocol, DesignError> {
        sta_core::check_representable(&*model, &mv)?;
        let flat = model.flat();
        let key = (flat.degree(), name.to_string());
        let cached = self
            .unit
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
            .cloned();
        let (ansatz, unit) = match cached {
            Some(c) => c,
            None => {
                // solved outside the lock, so that parallel sweeps do not wait on each other
                let ansatz: Arc<dyn Ansatz> = bases::from_name(name)?.into();
                let entry = (ansatz.clone(), unit_solution(&model, ansatz));
                self.unit
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .entry(key)
                    .or_insert(entry)
                    .clone()
            }
        };
        let Some((coefficients, report)) = unit else {
            return Ok(LinearDesign::shared(model, mv, ansatz).solve()?);
        };
        let k = mv.d() / (flat.accel[0] * mv.tf() * mv.tf());
        let mut report = report;
        for c in &mut report.conditions {
            c.target *= k;
            c.residual *= k;
        }
        let protocol = Protocol::from_coefficients(
            model,
            mv,
            ansatz,
            coefficients.iter().map(|c| k * c).collect(),
            report,
        );
        sta_core::verify_end_conditions(&protocol, mv.d())?;
        Ok(protocol)
    }
}

/// The coefficients for the unit target `d/(a_0 tf²) = 1`, when the conditions fix them (no
/// objective took part); `None` otherwise.
fn unit_solution(model: &Arc<dyn Plant>, ansatz: Arc<dyn Ansatz>) -> Option<UnitSolution> {
    let flat = model.flat();
    // a move with d = a_0 tf², tf = 1: the target of (T7.6) is 1
    let mv = Move::new(flat.accel[0], 1.0).ok()?;
    let p = LinearDesign::shared(model.clone(), mv, ansatz)
        .solve()
        .ok()?;
    if p.report().objective.is_some() {
        return None;
    }
    Some((p.coefficients().to_vec(), p.report().clone()))
}
