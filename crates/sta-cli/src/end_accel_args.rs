//! `--end-accel zero|free`: the cart's accelerations at the ends of the exact optimal control
//! (`docs/theory.md` §12.3). Zero (the default) is what a drive wants; free is the classic
//! optimal-control problem peers solve, so the two can be compared. `--ansatz optimal:free` is
//! the same choice spelled in the ansatz.

use clap::{Args, ValueEnum};
use sta_design::optimal::{is_optimal_name, OPTIMAL, OPTIMAL_FREE};

use crate::error::CliError;

/// The cart's accelerations at t = 0 and t = tf.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EndAccel {
    /// The boundary's (zero at rest): the cart starts and stops without a jump in its force.
    Zero,
    /// Free at both ends: the classic optimal-control problem.
    Free,
}

/// The end accelerations of the optimal design.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Args)]
pub struct EndAccelArgs {
    /// The cart's accelerations at the ends of `--ansatz optimal`: zero (default; the
    /// boundary's, what a drive wants) or free (the classic optimal-control problem, the
    /// same as `--ansatz optimal:free`).
    #[arg(long, value_enum, value_name = "zero|free")]
    pub end_accel: Option<EndAccel>,
}

impl EndAccelArgs {
    /// The ansatz name the choice stands for: `optimal` becomes `optimal:free` with
    /// `--end-accel free`; any other name is kept.
    pub fn ansatz(&self, ansatz: Option<&str>) -> Option<String> {
        match (ansatz, self.end_accel) {
            (Some(OPTIMAL), Some(EndAccel::Free)) => Some(OPTIMAL_FREE.to_string()),
            (a, _) => a.map(str::to_string),
        }
    }

    /// Refuses `--end-accel` where it means nothing (an ansatz other than the optimal
    /// design's) or contradicts the ansatz (`zero` with `optimal:free`), exit 2.
    pub fn check(&self, ansatz: Option<&str>) -> Result<(), CliError> {
        let Some(end) = self.end_accel else {
            return Ok(());
        };
        match ansatz {
            Some(OPTIMAL_FREE) if end == EndAccel::Zero => Err(CliError::Usage(
                "--end-accel zero contradicts --ansatz optimal:free (its end accelerations are \
                 free): give --ansatz optimal"
                    .into(),
            )),
            Some(a) if is_optimal_name(a) => Ok(()),
            _ if end == EndAccel::Zero => Ok(()),
            _ => Err(CliError::Usage(
                "--end-accel free needs --ansatz optimal (the other designs end with the cart's \
                 acceleration zero)"
                    .into(),
            )),
        }
    }
}
