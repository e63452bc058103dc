//! The design file written by `sta design --save` and read by `--load`: its format, its
//! fields and the ways a file can be refused. The reading and writing are in `source.rs`.

use serde::{Deserialize, Serialize};
use sta_design::DesignSpec;
use thiserror::Error;

/// The `format` field of a design file.
pub const FORMAT: &str = "sta-design";
/// The version of the design-file format this build reads and writes.
pub const VERSION: u32 = 2;

/// A design file that cannot be used.
#[derive(Debug, Error)]
pub enum DesignFileError {
    /// The file cannot be read.
    #[error("cannot read design file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a design file of this format.
    #[error("{path} is not a valid sta design file: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The description no longer produces the saved coefficients.
    #[error(
        "{path} does not reproduce its design: coefficient {index} is {saved:e} in the file and \
         {derived:e} re-derived (the file was edited or written by a version that designs \
         differently; save it again)"
    )]
    Mismatch {
        /// The file.
        path: String,
        /// The first coefficient that differs.
        index: usize,
        /// Its saved value.
        saved: f64,
        /// Its re-derived value.
        derived: f64,
    },
}

/// The description of a design: everything needed to derive it again.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The version of sta that wrote it (for information).
    pub written_by: String,
    /// What to design.
    pub description: DesignSpec,
    /// The design's label (ansatz name).
    pub label: String,
    /// The coefficients in the ansatz's basis, to verify the re-derived design.
    pub basis_coefficients: Vec<f64>,
}
