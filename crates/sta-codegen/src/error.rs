//! Errors of the code generation.

/// Why no code was written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// The name is not usable as an identifier of the target language.
    #[error("--name {name:?} is not a usable identifier: {why}")]
    Name {
        /// The name asked for.
        name: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// The motion is not finite somewhere, or has no duration.
    #[error("the design is not finite at t = {0} s")]
    NotFinite(f64),
    /// The fit did not reach its tolerance within the piece limit.
    #[error(
        "no piecewise polynomial within {pieces} pieces matches the design to {tolerance:e} \
         (reached {reached:e})"
    )]
    NoFit {
        /// Pieces at the limit.
        pieces: usize,
        /// The tolerance, relative.
        tolerance: f64,
        /// The largest relative error reached.
        reached: f64,
    },
}
