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
    /// The pendulum fell, with a note on this run: its likely cause ("did you mean --system
    /// hanging?", `fall_hint.rs`) or what a picture leaves out (exit 3).
    #[error("the pendulum fell at t = {} s (|theta| reached 90 deg): the fictitious angle is undefined; {note}", sta_core::figure_text(*at))]
    FellNoted {
        /// When, s.
        at: f64,
        /// What the fall means here.
        note: String,
    },
    /// A design file that cannot be read, is not valid, or no longer reproduces its design
    /// (exit 2).
    #[error(transparent)]
    DesignFile(#[from] crate::design_file::DesignFileError),
    /// The least-time search failed: bad settings (exit 2) or no feasible duration (exit 4).
    #[error(transparent)]
    MinTime(#[from] sta_sweep::MinTimeError),
    /// A sweep, a map or a search for the optimal tf could not be set up or finished (exit 2
    /// for bad ranges and values, 4 otherwise).
    #[error(transparent)]
    Sweep(#[from] sta_sweep::SweepError),
    /// A tracked run could not be set up or integrated (exit 2 for bad settings, 4 otherwise).
    #[error(transparent)]
    Track(#[from] sta_track::TrackError),
    /// A figure or animation could not be drawn or written (exit 4; 2 for data that cannot be
    /// drawn).
    #[error(transparent)]
    Plot(#[from] sta_plot::PlotError),
    /// A computation gave a non-finite or otherwise unusable result (exit 4).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A hoisting design was refused or not found (`--l-final`).
    #[error(transparent)]
    Hoist(#[from] sta_design::hoist::HoistDesignError),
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
    /// This fall with `note` added to its line (a hint already there stays first).
    pub fn with_fall_note(self, note: &str) -> CliError {
        match self {
            CliError::Fell(at) => CliError::FellNoted {
                at,
                note: note.into(),
            },
            CliError::FellNoted { at, note: first } => CliError::FellNoted {
                at,
                note: format!("{first}; {note}"),
            },
            other => other,
        }
    }

    /// The process exit code, one rule for every command (README, `sta --help`):
    /// 2 = the input cannot be designed or simulated as asked (bad values or names, limits that
    /// provably cannot be met: an infeasibility certificate or a contradiction),
    /// 3 = the pendulum fell,
    /// 4 = a numerical failure, a search that found no solution (which proves nothing), or
    /// output that cannot be written.
    pub fn exit_code(&self) -> i32 {
        self.verdict().map_or(3, sta_core::Verdict::exit_code)
    }

    /// What the failure says about the input (each library crate's error classifies itself);
    /// `None` for a fall, which is the plant's answer, not a failure of the input or of the
    /// computation.
    pub fn verdict(&self) -> Option<sta_core::Verdict> {
        Some(match self {
            CliError::Core(e) => e.verdict(),
            CliError::Sim(e) => e.verdict(),
            CliError::Optim(e) => e.verdict(),
            CliError::Exact(e) => e.verdict(),
            CliError::Design(e) => e.verdict(),
            CliError::MinTime(e) => e.verdict(),
            CliError::Plot(e) => e.verdict(),
            CliError::Track(e) => e.verdict(),
            CliError::Sweep(e) => e.verdict(),
            CliError::Hoist(e) => e.verdict(),
            CliError::Numerical(_) => sta_core::Verdict::Numerical,
            CliError::Io { .. } => sta_core::Verdict::Output,
            CliError::Usage(_) | CliError::DesignFile(_) => sta_core::Verdict::Input,
            CliError::Fell(_) | CliError::FellNoted { .. } => return None,
        })
    }
}
