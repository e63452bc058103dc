//! `sta track --export-gains FILE.csv`: the feedforward and the time-varying LQR's gain rows
//! on the control grid (`sta_track::gains`, `docs/theory.md` (T14.27)–(T14.29)), for a drive
//! that runs the feedback itself.

use std::io::Write;
use std::path::Path;

use sta_core::TimeGrid;
use sta_track::{gain_columns, gain_row, Tvlqr};

use crate::error::CliError;
use crate::sink;

/// The grid's rate when the controller is continuous (no `--rate`), Hz.
pub const DEFAULT_GAIN_RATE_HZ: f64 = 1000.0;

/// Writes the table of `tvlqr` at `rate` Hz (last row at tf) to `path`: two comment lines
/// (the control law and the interpolation rule), the header with units, one row per instant.
pub fn write(path: &Path, tvlqr: &Tvlqr, rate: Option<f64>) -> Result<(), CliError> {
    if sink::is_stdout(path) {
        return Err(CliError::Usage(
            "--export-gains needs a file: standard output carries the report".into(),
        ));
    }
    let tf = tvlqr.motion().duration();
    let grid = TimeGrid::from_rate(tf, rate.unwrap_or(DEFAULT_GAIN_RATE_HZ))?;
    let n = tvlqr.motion().plant().coordinates();
    let mut text = String::new();
    text.push_str(
        "# u = a_ref - K (state - state_ref), state = (x, v, theta.., omega..), u the cart's \
         acceleration command in m/s^2\n# K and the references linear between rows; after the \
         last row (t = tf) hold it: the time-invariant LQR at rest at d\n",
    );
    text.push_str(&gain_columns(n).join(","));
    text.push('\n');
    let mut row = Vec::new();
    for t in grid.instants() {
        gain_row(tvlqr, t, &mut row);
        if let Some(bad) = row.iter().position(|v| !v.is_finite()) {
            return Err(CliError::Numerical(format!(
                "the gain table is not finite at t = {t} s (column {})",
                gain_columns(n)[bad]
            )));
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let mut w = sink::open(path)?;
    let fail = |e: std::io::Error| sink::io_err(path, e);
    w.write_all(text.as_bytes()).map_err(fail)?;
    w.flush().map_err(fail)
}
