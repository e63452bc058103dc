//! The command line called from another program in the same process (the Python package's
//! `sta.min_time`, `sta.export`, `sta.map`, `sta.plot`, `sta.animate` and its `sta` console
//! script): a command runs from an argument list, with what it would print on standard output
//! captured in a buffer, its notes returned, and its failure typed (message, exit code, time of
//! a fall) instead of printed. The commands themselves are the same code as the binary's, so
//! the figures are the command line's to the last digit.

use std::ffi::OsString;
use std::io::Write;
use std::sync::Mutex;

use crate::error::CliError;

/// Standard output while a command runs embedded: `Some` collects, `None` is the process's.
static CAPTURE: Mutex<Option<Vec<u8>>> = Mutex::new(None);

/// One embedded command at a time: the capture and the held notes are the process's.
static RUNNING: Mutex<()> = Mutex::new(());

/// What a command that succeeded produced.
#[derive(Debug, Clone, Default)]
pub struct Captured {
    /// Everything written to standard output (a report, a CSV, a JSON document).
    pub stdout: Vec<u8>,
    /// The notes the binary prints on stderr after success, one line each, without `note: `'s
    /// line ending.
    pub notes: Vec<String>,
}

/// A command that failed: the one line the binary prints on stderr, without `error: `.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The message.
    pub message: String,
    /// The binary's exit code: 2 input or proven infeasible, 3 fell, 4 numerical, no solution
    /// or output.
    pub exit_code: i32,
    /// When the pendulum fell, s (exit 3).
    pub fell_at_s: Option<f64>,
    /// What the command wrote to standard output before it failed (a fallen run's figures).
    pub stdout: Vec<u8>,
}

impl Failure {
    fn of(e: &CliError) -> Self {
        let fell_at_s = match e {
            CliError::Fell(at) | CliError::FellNoted { at, .. } => Some(*at),
            _ => None,
        };
        Failure {
            message: e.to_string(),
            exit_code: e.exit_code(),
            fell_at_s,
            stdout: Vec::new(),
        }
    }
}

/// A writer to standard output, or into the capture when a command runs embedded.
pub(crate) fn stdout() -> Box<dyn Write> {
    if lock_capture().is_some() {
        Box::new(Collect)
    } else {
        Box::new(std::io::stdout().lock())
    }
}

fn lock_capture() -> std::sync::MutexGuard<'static, Option<Vec<u8>>> {
    CAPTURE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Ends the capture when dropped.
struct Restore;

impl Drop for Restore {
    fn drop(&mut self) {
        lock_capture().take();
    }
}

/// Appends to the capture.
struct Collect;

impl Write for Collect {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Some(out) = lock_capture().as_mut() {
            out.extend_from_slice(buf);
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Runs `sta ARGS…` (without the program name) in this process: its standard output and notes
/// are returned, nothing is printed. Help and `--version` are output too. The caller's rayon
/// pool (or rayon's default) does the parallel work; calls from several threads run one after
/// the other.
pub fn invoke<I, T>(args: I) -> Result<Captured, Failure>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let _one = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
    crate::output::drop_notes();
    *lock_capture() = Some(Vec::new());
    // the process's standard output again however the command ends, a panic included
    let _restore = Restore;
    let argv = std::iter::once(OsString::from("sta")).chain(args.into_iter().map(Into::into));
    let result = match crate::parse_from(argv) {
        Ok(cli) => crate::run(&cli).map_err(|e| Failure::of(&e)),
        Err(Ok(text)) => {
            // help or version: the text the binary prints, as output
            lock_capture()
                .get_or_insert_with(Vec::new)
                .extend_from_slice(text.as_bytes());
            Ok(())
        }
        Err(Err(message)) => Err(Failure {
            message,
            exit_code: 2,
            fell_at_s: None,
            stdout: Vec::new(),
        }),
    };
    let stdout = lock_capture().take().unwrap_or_default();
    let notes = crate::output::take_notes();
    match result {
        Ok(()) => Ok(Captured { stdout, notes }),
        Err(f) => Err(Failure { stdout, ..f }),
    }
}

/// The text of the design file (`sta design --save`, read by `--load`) of the design that
/// `spec` describes, designed now through the library's facade as the command line designs it.
pub fn design_file_text(spec: &sta_design::DesignSpec) -> Result<String, Failure> {
    let designed = sta_design::design(spec).map_err(|e| Failure::of(&e.into()))?;
    let file = crate::source::described_file(spec.clone(), &designed);
    serde_json::to_string_pretty(&file)
        .map(|t| t + "\n")
        .map_err(|e| Failure::of(&CliError::Numerical(e.to_string())))
}
