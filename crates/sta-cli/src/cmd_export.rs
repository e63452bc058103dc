//! `sta export`: a designed move sampled for a motor drive or a PLC — time, the cart's
//! position, velocity, acceleration and jerk (x0 and its derivatives, `docs/theory.md` (T2.3))
//! and the designed angle ((T1.3), or §5's θ for an exact design) — at a fixed rate, with the
//! last sample exactly at tf, as CSV or JSON.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde_json::json;
use sta_core::{SampledMove, TimeGrid};

use crate::error::CliError;
use crate::sink;
use crate::source::{design_file, DesignSource};

/// Output format of `sta export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ExportFormat {
    /// One header line of column names with units, one row per sample.
    #[default]
    Csv,
    /// One object: the design's description and one array per column.
    Json,
}

/// Arguments of `sta export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    source: DesignSource,
    /// Sample rate, Hz (default 1000 when --dt is not given).
    #[arg(
        long,
        value_name = "HZ",
        conflicts_with = "dt",
        allow_negative_numbers = true
    )]
    rate: Option<f64>,
    /// Sample step, s (instead of --rate).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ExportFormat::Csv)]
    format: ExportFormat,
    /// Output file; `-` writes to standard output.
    #[arg(long, value_name = "FILE", default_value = "-")]
    out: PathBuf,
}

/// The default sample rate, Hz.
pub const DEFAULT_RATE_HZ: f64 = 1000.0;

/// A number for a CSV cell: the shortest text that reads back to the same value.
pub fn cell(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Runs `sta export`.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let (src, designed) = args.source.design()?;
    // the exported move checked on the exact model: a warning line beyond 1 degree
    let sim = sta_sim::Simulator::new(sta_sim::SimSettings::default())?;
    let check = crate::exact_check::check(
        &designed,
        &src.plant,
        None,
        &sim,
        sta_design::DEFAULT_THETA_FINAL_MAX_DEG,
    )?;
    crate::exact_check::warn(&check, &designed);
    let tf = src.mv.tf;
    let grid = match (args.rate, args.dt) {
        (_, Some(dt)) => TimeGrid::from_step(tf, dt)?,
        (rate, None) => TimeGrid::from_rate(tf, rate.unwrap_or(DEFAULT_RATE_HZ))?,
    };
    if grid.short_last_step {
        crate::output::say(&format!(
            "note: tf = {tf} s is not a multiple of the step {} s; the last interval is {:.6e} s",
            grid.dt,
            tf - grid.t[grid.len() - 2]
        ));
    }
    let samples = SampledMove::sample(designed.motion(), &grid);
    if let Some(i) = (0..samples.len()).find(|&i| samples.row(i).iter().any(|v| !v.is_finite())) {
        return Err(CliError::Numerical(format!(
            "the design is not finite at t = {} s",
            samples.t[i]
        )));
    }
    let columns = samples.columns();
    let mut w = sink::open(&args.out)?;
    let io = |e| sink::io_err(&args.out, e);
    match args.format {
        ExportFormat::Csv => {
            writeln!(w, "{}", columns.join(",")).map_err(io)?;
            let mut line = String::new();
            for i in 0..samples.len() {
                line.clear();
                for (k, v) in samples.row(i).into_iter().enumerate() {
                    if k > 0 {
                        line.push(',');
                    }
                    line.push_str(&cell(v));
                }
                line.push('\n');
                w.write_all(line.as_bytes()).map_err(io)?;
            }
        }
        ExportFormat::Json => {
            let file = design_file(&src, &designed);
            let mut data = serde_json::Map::new();
            for (k, name) in columns.iter().enumerate() {
                let col: Vec<f64> = (0..samples.len()).map(|i| samples.row(i)[k]).collect();
                data.insert(name.clone(), json!(col));
            }
            let v = json!({
                "format": "sta-trajectory",
                "version": 1,
                "label": designed.name(),
                "description": file.description,
                "samples": samples.len(),
                "dt_s": grid.dt,
                "tf_s": tf,
                "columns": columns,
                "data": data,
                "exact_check": check,
            });
            let text = serde_json::to_string(&v).map_err(|e| io(std::io::Error::other(e)))?;
            writeln!(w, "{text}").map_err(io)?;
        }
    }
    w.flush().map_err(io)
}
