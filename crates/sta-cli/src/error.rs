//! The CLI's error type: every failure becomes one line on stderr and a nonzero exit.

use thiserror::Error;

/// Everything a command can fail with.
#[derive(Debug, Error)]
pub enum CliError {
    /// A bad number, range or name given on the command line (exit 2).
    #[error("{0}")]
    Usage(String),
    /// A design or physical parameter rejected by the library (exit 2).
    #[error(transparent)]
    Core(#[from] sta_core::CoreError),
    /// The simulator failed (exit 2 for bad settings, 4 otherwise).
    #[error(transparent)]
    Sim(#[from] sta_sim::SimError),
    /// An optimised design failed (infeasible limits, solver failure).
    #[error(transparent)]
    Optim(#[from] sta_optim::OptimError),
    /// An exact design found no solution, or was asked for something it cannot do.
    #[error(transparent)]
    Exact(#[from] sta_exact::ExactError),
    /// A design could not be made (the facade's rule: 2 for the input, 4 for the computation).
    #[error(transparent)]
    Design(#[from] sta_design::DesignError),
    /// The pendulum fell during the simulated move (exit 3; the figures were printed).
    #[error("the pendulum fell at t = {} s (|theta| reached 90 deg): the fictitious angle is undefined", sta_core::figure_text(*.0))]
    Fell(f64),
    /// A design file that cannot be read, is not valid, or no longer reproduces its design
    /// (exit 2).
    #[error(transparent)]
    DesignFile(#[from] crate::design_file::DesignFileError),
    /// The least-time search failed: bad settings (exit 2) or no feasible duration (exit 4).
    #[error(transparent)]
    MinTime(#[from] sta_sweep::MinTimeError),
    /// A figure or animation could not be drawn or written (exit 4; 2 for data that cannot be
    /// drawn).
    #[error(transparent)]
    Plot(#[from] sta_plot::PlotError),
    /// The time budget (`--max-seconds`) ran out before a search or map finished (exit 4).
    #[error("{0}")]
    TimeBudget(String),
    /// A computation gave a non-finite or otherwise unusable result (exit 4).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// Writing output failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// File or stream.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
}

impl CliError {
    /// The process exit code, one rule for every command (README, `sta --help`):
    /// 2 = the input cannot be designed or simulated as asked (bad values or names, limits that
    /// provably cannot be met: an infeasibility certificate or a contradiction),
    /// 3 = the pendulum fell,
    /// 4 = a numerical failure, a search that found no solution (which proves nothing), or
    /// output that cannot be written.
    pub fn exit_code(&self) -> i32 {
        use sta_exact::ExactError as E;
        use sta_optim::OptimError as O;
        let core = |e: &sta_core::CoreError| if e.is_numerical() { 4 } else { 2 };
        match self {
            CliError::Usage(_) => 2,
            CliError::Core(e) | CliError::Optim(O::Core(e)) | CliError::Exact(E::Core(e)) => {
                core(e)
            }
            CliError::Sim(e) if e.is_input_error() => 2,
            CliError::Optim(e) if e.is_input_error() => 2,
            CliError::Design(e) => e.exit_code(),
            CliError::Exact(
                E::InvalidInput { .. } | E::InvalidName { .. } | E::NotEnoughFreedom { .. },
            ) => 2,
            CliError::DesignFile(_) => 2,
            CliError::MinTime(
                sta_sweep::MinTimeError::InvalidInput { .. }
                | sta_sweep::MinTimeError::FeasibleAtFloor { .. },
            ) => 2,
            CliError::Plot(sta_plot::PlotError::InvalidInput(_)) => 2,
            CliError::Fell(_) => 3,
            _ => 4,
        }
    }
}
