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

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    // Display, not Debug: "Permission denied (os error 13)", not BackendError(DrawingError(Os…))
    PlotError::Draw(e.to_string())
}
