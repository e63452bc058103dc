//! `sta track --retarget-at S --retarget-d D`: the target changed mid-move for every
//! controller (`docs/theory.md` §12.2, "A new target mid-move"): the open loop flies the rest
//! of the move re-designed at S from its planned state to rest at D, the TVLQR tracks that
//! re-design with gains recomputed on it, the LQR regulates to D and the re-planner plans to D.

use std::sync::Arc;

use clap::Args;
use sta_core::{bases, LinearDesign, Move, Plant};
use sta_design::DesignSpec;
use sta_track::{Retarget, Tracking, TvlqrSettings, Weights};

use crate::error::CliError;

/// A change of target during the move.
#[derive(Debug, Clone, Copy, Default, PartialEq, Args)]
pub struct RetargetArgs {
    /// Change the target at this time, s (inside (0, tf)), to --retarget-d: every controller
    /// heads there from then on (the rest of the move is re-designed from the planned state
    /// over the remaining time, in the plant's closed-form ansatz: poly7 for one link,
    /// poly:11 for two).
    #[arg(
        long,
        value_name = "S",
        requires = "retarget_d",
        allow_negative_numbers = true
    )]
    pub retarget_at: Option<f64>,
    /// The new target of --retarget-at, m (the cart's final error is measured against it).
    #[arg(
        long,
        value_name = "M",
        requires = "retarget_at",
        allow_negative_numbers = true
    )]
    pub retarget_d: Option<f64>,
}

impl RetargetArgs {
    /// `tracking` with its target changed as asked (itself when not asked), the design `spec`
    /// of `plant` re-designed over the same tf, its regulators of `weights`. Exit 2 for a time
    /// outside (0, tf), a design the re-design cannot continue, or a run that measures the
    /// angles alone.
    pub fn apply(
        &self,
        tracking: Tracking,
        spec: &DesignSpec,
        plant: Arc<dyn Plant>,
        weights: &Weights,
        observed: bool,
    ) -> Result<Tracking, CliError> {
        let (Some(at), Some(d)) = (self.retarget_at, self.retarget_d) else {
            return Ok(tracking);
        };
        let tf = spec.tf;
        if !(at.is_finite() && at > 0.0 && at < tf) {
            return Err(CliError::Usage(format!(
                "invalid retarget-at = {}: the target changes during the move, give a time \
                 inside (0, tf) = (0, {})",
                sta_core::number_text(at),
                sta_core::number_text(tf)
            )));
        }
        if observed {
            return Err(CliError::Usage(
                "--retarget-at is not available with --measure angle: the Kalman filter's \
                 model follows one reference"
                    .into(),
            ));
        }
        let name = spec.plant.default_ansatz();
        let ansatz = bases::from_name(&name).map_err(|e| {
            CliError::Usage(format!("--retarget-at: the plant's ansatz '{name}': {e}"))
        })?;
        let mv = Move::new(spec.d, tf).map_err(|e| CliError::Usage(e.to_string()))?;
        let design = LinearDesign::shared(plant, mv, Arc::from(ansatz));
        let settings = TvlqrSettings::default().weights(weights.clone());
        let retarget = Retarget::new(&design, tracking.design().clone(), at, d, &settings)
            .map_err(crate::cmd_track::track_err)?;
        tracking
            .with_retarget(retarget)
            .map_err(crate::cmd_track::track_err)
    }

    /// Whether a change of target was asked for.
    pub fn is_given(&self) -> bool {
        self.retarget_at.is_some()
    }

    /// Table rows of the change, none without one.
    pub fn rows(&self) -> Vec<(String, String, &'static str)> {
        use crate::output::num;
        match (self.retarget_at, self.retarget_d) {
            (Some(at), Some(d)) => vec![
                ("target changed at".into(), num(at), "s"),
                ("new target".into(), num(d), "m"),
            ],
            _ => Vec::new(),
        }
    }
}
