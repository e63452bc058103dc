//! Why a design could not be made, and the one exit-code rule of every front end: 2 = the
//! input cannot be designed as asked (bad values or names, limits that provably cannot be met),
//! 4 = a numerical failure or a search that found no solution (which proves nothing).

use thiserror::Error;

/// What can go wrong from a description to a motion.
#[derive(Debug, Error)]
pub enum DesignError {
    /// A description that cannot be designed as given (a name, a list, an option that the
    /// chosen method does not take).
    #[error("{0}")]
    Input(String),
    /// The core rejected a value or a numerical step failed.
    #[error(transparent)]
    Core(#[from] sta_core::CoreError),
    /// The optimiser failed or proved the limits infeasible.
    #[error(transparent)]
    Optim(#[from] sta_optim::OptimError),
    /// The exact-model design failed.
    #[error(transparent)]
    Exact(#[from] sta_exact::ExactError),
    /// The exact design by shooting failed.
    #[error(transparent)]
    Shooting(#[from] sta_exact::shooting::ShootingError),
    /// The wall-time budget ran out before this design was started.
    #[error("the time budget of {} s ran out before this design (raise it with --max-seconds)", sta_core::number_text(*.seconds))]
    TimeBudget {
        /// The budget, s.
        seconds: f64,
    },
    /// A simulation of the design's own check failed (the residual over a range on the exact
    /// model).
    #[error(transparent)]
    Simulation(#[from] sta_sim::SimError),
    /// A numerical step of the design failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl DesignError {
    /// Whether the input itself is at fault (exit 2) rather than the computation (exit 4).
    pub fn is_input_error(&self) -> bool {
        use sta_exact::ExactError as E;
        match self {
            DesignError::Input(_) => true,
            DesignError::Core(e) | DesignError::Exact(E::Core(e)) => !e.is_numerical(),
            DesignError::Optim(e) => e.is_input_error(),
            DesignError::Simulation(e) => matches!(e, sta_sim::SimError::InvalidInput { .. }),
            DesignError::Numerical(_) => false,
            DesignError::Shooting(sta_exact::shooting::ShootingError::Core(e)) => !e.is_numerical(),
            DesignError::Shooting(e) => matches!(
                e,
                sta_exact::shooting::ShootingError::InvalidInput { .. }
                    | sta_exact::shooting::ShootingError::TooManySegments { .. }
            ),
            DesignError::TimeBudget { .. } => false,
            DesignError::Exact(e) => matches!(
                e,
                E::InvalidInput { .. } | E::InvalidName { .. } | E::NotEnoughFreedom { .. }
            ),
        }
    }

    /// Whether the wall-time budget stopped the design (exit 4; it says nothing of the move).
    pub fn is_time_budget(&self) -> bool {
        use sta_exact::shooting::{ShootingError, ShootingFailure};
        match self {
            DesignError::TimeBudget { .. } => true,
            DesignError::Exact(sta_exact::ExactError::NoSolution { cause, .. }) => {
                matches!(cause, sta_exact::Failure::TimeBudget { .. })
            }
            DesignError::Shooting(ShootingError::NoSolution { cause, .. }) => {
                matches!(cause, ShootingFailure::TimeBudget { .. })
            }
            _ => false,
        }
    }

    /// The process exit code of the rule above.
    pub fn exit_code(&self) -> i32 {
        if self.is_input_error() {
            2
        } else {
            4
        }
    }
}
