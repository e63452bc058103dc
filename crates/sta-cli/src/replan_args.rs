//! `sta track --controller replan`: the receding-horizon re-planner compared beside the open
//! loop, the TVLQR and the LQR (`docs/theory.md` §12.2).

use std::sync::Arc;

use clap::{Args, ValueEnum};
use sta_core::{bases, CartMotion, LinearDesign, Move, Plant};
use sta_design::DesignSpec;
use sta_track::{Replan, Weights};

use crate::error::CliError;

/// A controller compared in addition to the three of every run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExtraController {
    /// Re-plan from the measured state over the remaining time at every control step
    /// (--rate, 1000 Hz when not given), following each plan until the next; from one time
    /// constant before tf (or the last tenth of the move) the LQR on the deviation from the
    /// last plan, then the LQR at the target.
    Replan,
}

/// The extra controller of `sta track`.
#[derive(Debug, Clone, Args)]
pub struct ReplanArgs {
    /// Compare this controller too: `replan` re-plans the linear design from the measured
    /// state at every control step over the remaining time (a plain linear design whose
    /// conditions fix its ansatz, e.g. poly7 for one link, poly:11 for two).
    #[arg(long, value_enum)]
    pub controller: Option<ExtraController>,
}

impl ReplanArgs {
    /// The re-planner of the design `spec` on `plant` (`motion`: the solved design), when
    /// asked for; a usage error for a design it cannot re-plan.
    pub fn replan(
        &self,
        spec: &DesignSpec,
        plant: Arc<dyn Plant>,
        motion: Arc<dyn CartMotion>,
        weights: &Weights,
    ) -> Result<Option<Replan>, CliError> {
        let Some(ExtraController::Replan) = self.controller else {
            return Ok(None);
        };
        let name = spec
            .choice
            .ansatz
            .clone()
            .unwrap_or_else(|| spec.plant.default_ansatz());
        let refuse = |why: String| CliError::Usage(format!("--controller replan: {why}"));
        if motion.rope().is_some() {
            return Err(refuse(
                "re-plans a design at a constant length, not a hoisting move (--l-final)".into(),
            ));
        }
        if spec.choice.robust || spec.choice.objective.is_some() || spec.boundary.is_some() {
            return Err(refuse(
                "re-plans the plain linear design of the ansatz (no --robust, --objective or \
                 start and end states)"
                    .into(),
            ));
        }
        let ansatz = bases::from_name(&name).map_err(|_| {
            refuse(format!(
                "re-plans a linear design in an ansatz (such as poly7), not '{name}'"
            ))
        })?;
        let mv = Move::new(spec.d, spec.tf).map_err(|e| refuse(e.to_string()))?;
        let design = LinearDesign::shared(plant, mv, Arc::from(ansatz));
        Replan::new(&design, motion, weights)
            .map(Some)
            .map_err(crate::cmd_track::track_err)
    }
}
