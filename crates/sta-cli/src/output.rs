//! Output helpers: aligned tables with units, finite-or-null numbers, writing files.

use std::io::Write;

use crate::error::CliError;

/// `v` with `digits` decimals where `|v|` is in `fixed` (or zero), in scientific form with
/// `mantissa` decimals outside it; "-" for a non-finite value.
fn figure(v: f64, fixed: std::ops::Range<f64>, digits: usize, mantissa: usize) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    let a = v.abs();
    if a != 0.0 && !fixed.contains(&a) {
        format!("{v:.mantissa$e}")
    } else {
        format!("{v:.digits$}")
    }
}

/// A number formatted for a table (never "NaN": non-finite values print as "-").
pub fn num(v: f64) -> String {
    figure(v, 1e-4..1e6, 6, 6)
}

/// A nonnegative figure for a narrow table cell (at most nine characters): four decimals from
/// 1e-3 to 1e4, three significant digits in scientific form below (a hanging crane's least Θ of
/// 1e-6°, which four decimals would print as 0.0000) and above; "-" for a non-finite value.
pub fn cell(v: f64) -> String {
    figure(v, 1e-3..1e4, 4, 2)
}

/// Prints `rows` of (label, value, unit) aligned.
pub fn print_table(title: &str, rows: &[(String, String, &str)]) -> Result<(), CliError> {
    let w = rows.iter().map(|r| r.0.len()).max().unwrap_or(0);
    let mut s = format!("{title}\n");
    for (label, value, unit) in rows {
        if unit.is_empty() {
            s.push_str(&format!("  {label:<w$}  {value}\n"));
        } else {
            s.push_str(&format!("  {label:<w$}  {value} {unit}\n"));
        }
    }
    emit(&s)
}

/// Writes `text` to stdout: the one checked path for table output (a full disk or a closed
/// stream is an error, exit 4, never a panic in `println!`).
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = crate::embed::stdout();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|source| CliError::Io {
            path: "stdout".into(),
            source,
        })
}

/// Notes held until the command has succeeded (a failing command prints its one error line
/// and nothing else); at most [`MAX_NOTES`] are kept.
static NOTES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// The most notes a command keeps for stderr.
const MAX_NOTES: usize = 16;

/// A note for stderr (`note: …`): held, and printed only when the command succeeds, after
/// its output, so that a failure is exactly one line on stderr.
pub fn say(line: &str) {
    let mut notes = NOTES.lock().unwrap_or_else(|e| e.into_inner());
    if notes.len() < MAX_NOTES {
        notes.push(line.to_string());
    }
}

/// Prints the held notes (on success), one line each.
pub fn flush_notes() {
    for line in take_notes() {
        error_line(&line);
    }
}

/// Takes the held notes (an embedded command's, `embed.rs`, returned instead of printed).
pub fn take_notes() -> Vec<String> {
    std::mem::take(&mut *NOTES.lock().unwrap_or_else(|e| e.into_inner()))
}

/// Forgets the held notes (on failure: the error line is the only one).
pub fn drop_notes() {
    NOTES.lock().unwrap_or_else(|e| e.into_inner()).clear();
}

/// Writes one line to stderr now: the error line of a failure. A stderr that cannot be
/// written (a full device, a closed descriptor) is ignored: the exit code still tells what
/// happened, where `eprintln!` would panic and turn an exit 2 into 101.
pub fn error_line(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}").and_then(|()| err.flush());
}

/// A typed report as a JSON value.
pub fn to_json(v: &impl serde::Serialize) -> Result<serde_json::Value, CliError> {
    serde_json::to_value(v).map_err(|e| CliError::Usage(e.to_string()))
}

/// Prints a JSON value, pretty.
pub fn print_json(v: &serde_json::Value) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(v).map_err(|e| CliError::Usage(e.to_string()))?;
    let mut out = crate::embed::stdout();
    writeln!(out, "{s}").map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

/// A progress bar on stderr for `len` steps of work, drawn only when stderr is a terminal (a
/// script reading stderr gets its one error line and nothing else); `None` as `len` gives a
/// spinner for work whose length is not known in advance.
pub fn progress(len: Option<u64>, prefix: &'static str, unit: &str) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(len, target);
    let template = match len {
        Some(_) => {
            format!("{{prefix}} [{{bar:40}}] {{pos}}/{{len}} {unit} ({{elapsed}}, eta {{eta}})")
        }
        None => format!("{{prefix}} {{spinner}} {unit} ({{elapsed}})"),
    };
    bar.set_style(
        ProgressStyle::with_template(&template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(prefix);
    if len.is_none() {
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::cell;

    #[test]
    fn cells_keep_small_and_large_figures_and_fit_nine_characters() {
        assert_eq!(cell(4.26421), "4.2642");
        assert_eq!(cell(0.0042), "0.0042");
        assert_eq!(cell(2.0820251816549482e-6), "2.08e-6");
        assert_eq!(cell(0.0), "0.0000");
        assert_eq!(cell(f64::NAN), "-");
        for v in [1e-300, 3.3e-12, 9999.99, 99999.9, 123456.0, 7.7e200] {
            assert!(cell(v).len() <= 9, "{v}: {}", cell(v));
            let back: f64 = cell(v).parse().unwrap();
            assert!((back - v).abs() <= 5e-3 * v.abs(), "{v}");
        }
    }
}
