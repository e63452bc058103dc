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
    /// The pendulum fell during the simulated move (exit 3; the figures were printed).
    #[error("the pendulum fell at t = {0:.6} s (|theta| reached 90 deg): the fictitious angle is undefined")]
    Fell(f64),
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
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) | CliError::Core(_) => 2,
            CliError::Sim(sta_sim::SimError::InvalidSetting { .. }) => 2,
            CliError::Fell(_) => 3,
            _ => 4,
        }
    }
}
