//! Output destinations: a file, or standard output for `-`. Every write is checked, so a full
//! disk or a closed stream is an error (exit 4) and not a truncated file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::CliError;

/// Whether `path` means standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// A buffered writer to `path`, or to standard output for `-`.
pub fn open(path: &Path) -> Result<Box<dyn Write>, CliError> {
    if is_stdout(path) {
        return Ok(Box::new(BufWriter::new(crate::embed::stdout())));
    }
    let f = File::create(path).map_err(|source| io_err(path, source))?;
    Ok(Box::new(BufWriter::new(f)))
}

/// The error of a failed write to `path`.
pub fn io_err(path: &Path, source: std::io::Error) -> CliError {
    CliError::Io {
        path: if is_stdout(path) {
            "stdout".into()
        } else {
            path.display().to_string()
        },
        source,
    }
}

/// Writes `text` to `path` (or standard output) and flushes it.
pub fn write_text(path: &Path, text: &str) -> Result<(), CliError> {
    let mut w = open(path)?;
    w.write_all(text.as_bytes())
        .and_then(|_| w.flush())
        .map_err(|e| io_err(path, e))
}

/// Writes `bytes` to `path` (or standard output) and flushes it.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut w = open(path)?;
    w.write_all(bytes)
        .and_then(|_| w.flush())
        .map_err(|e| io_err(path, e))
}
