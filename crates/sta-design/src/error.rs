//! Why a design could not be made, and the one exit-code rule of every front end: 2 = the
//! input cannot be designed as asked (bad values or names, limits that provably cannot be met),
//! 4 = a numerical failure or a search that found no solution (which proves nothing).

use sta_core::Verdict;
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
    /// The exact optimal control failed (no convergence, certified infeasible limits).
    #[error(transparent)]
    Ocp(#[from] sta_ocp::OcpError),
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
    /// A hoisting design (`--l-final`) was refused or not found.
    #[error(transparent)]
    Hoist(#[from] crate::hoist::HoistDesignError),
}

impl DesignError {
    /// What the error says about the input: each wrapped error classifies itself (the crate
    /// that owns it knows its variants), so nothing here names another crate's variants.
    pub fn verdict(&self) -> Verdict {
        match self {
            DesignError::Input(_) => Verdict::Input,
            DesignError::Core(e) => e.verdict(),
            DesignError::Optim(e) => e.verdict(),
            DesignError::Exact(e) => e.verdict(),
            DesignError::Shooting(e) => e.verdict(),
            DesignError::Ocp(e) => e.verdict(),
            DesignError::Simulation(e) => e.verdict(),
            DesignError::TimeBudget { .. } => Verdict::TimeBudget,
            DesignError::Numerical(_) => Verdict::Numerical,
            DesignError::Hoist(e) => e.verdict(),
        }
    }

    /// Whether the input itself is at fault (exit 2) rather than the computation (exit 4).
    pub fn is_input_error(&self) -> bool {
        self.verdict().is_input()
    }

    /// Whether the wall-time budget stopped the design (exit 4; it says nothing of the move).
    pub fn is_time_budget(&self) -> bool {
        self.verdict() == Verdict::TimeBudget
    }

    /// The process exit code of the rule above.
    pub fn exit_code(&self) -> i32 {
        self.verdict().exit_code()
    }
}
