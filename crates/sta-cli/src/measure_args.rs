//! `sta track --measure`: what the controller measures (`docs/theory.md` §14.4). With
//! `angle` the rates are not measured: a Kalman filter on the TVLQR's linearisation estimates
//! them, and the comparison gains the observed tracker's run.

use clap::Args;
use sta_track::{Measure, RunBuilder};

/// What the controller measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Args)]
pub struct MeasureArgs {
    /// What the controller measures: `full` (the whole state, rates included) or `angle`
    /// (the cart's position and speed and the link angles; a Kalman filter at the controller's
    /// rate estimates the rates, its noise from --noise-deg and its initial uncertainty from
    /// --theta0-deg and --theta0-std-deg). With `angle` the comparison adds the observed
    /// tracker's run beside the full-state one, and the controller is sampled (1000 Hz when
    /// --rate is not given).
    #[arg(long, value_enum, default_value_t = MeasureArg::Full)]
    pub measure: MeasureArg,
}

/// `--measure`'s values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum MeasureArg {
    /// The whole state.
    #[default]
    Full,
    /// The cart's position and speed and the angles.
    Angle,
}

impl MeasureArgs {
    /// The choice given to the library's builder of a run.
    pub fn apply(&self, builder: RunBuilder) -> RunBuilder {
        builder.measure(match self.measure {
            MeasureArg::Full => Measure::Full,
            MeasureArg::Angle => Measure::Angle,
        })
    }
}
