//! Typed errors of the plotting crate.

use thiserror::Error;

/// What can go wrong while drawing a figure.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The backend failed (file not writable, font missing, …).
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The output directory could not be created.
    #[error("cannot create {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The figure has nothing to draw, or data that cannot be drawn.
    #[error("invalid figure: {0}")]
    InvalidInput(String),
    /// Computing the figure's data failed.
    #[error("computing the figure failed: {0}")]
    Compute(String),
}

impl PlotError {
    /// What the error says about the input: data that cannot be drawn is
    /// [`Verdict::Input`](sta_core::Verdict::Input); a backend or a file that failed is
    /// [`Verdict::Output`](sta_core::Verdict::Output); a failed computation of the data is
    /// [`Verdict::Numerical`](sta_core::Verdict::Numerical).
    pub fn verdict(&self) -> sta_core::Verdict {
        match self {
            PlotError::InvalidInput(_) => sta_core::Verdict::Input,
            PlotError::Draw(_) | PlotError::Io { .. } => sta_core::Verdict::Output,
            PlotError::Compute(_) => sta_core::Verdict::Numerical,
        }
    }
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    // Display, not Debug: "Permission denied (os error 13)", not BackendError(DrawingError(Os…))
    PlotError::Draw(e.to_string())
}
