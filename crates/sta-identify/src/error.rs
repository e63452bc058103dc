//! Errors of the identification.

/// Why no plant was identified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// The trace cannot be read or does not have what a fit needs (exit 2).
    #[error("trace: {0}")]
    Trace(String),
    /// A setting is out of range (exit 2).
    #[error("invalid {name}: {why}")]
    InvalidInput {
        /// The setting.
        name: &'static str,
        /// What is wrong.
        why: String,
    },
    /// The fit did not converge or its result is unusable (exit 4).
    #[error("no fit: {0}")]
    NoFit(String),
}
