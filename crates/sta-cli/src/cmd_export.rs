//! `sta export`: a designed move sampled for a motor drive or a PLC — time, the cart's
//! position, velocity, acceleration and jerk (x0 and its derivatives, `docs/theory.md` (T2.3))
//! and the designed angle ((T1.3), or §5's θ for an exact design) — at a fixed rate, with the
//! last sample exactly at tf, as CSV or JSON; for a cart with mass also the force that realises
//! the move on the exact model (`f_n`, N, `docs/theory.md` §10: `force_column.rs`).
//!
//! `--format c` and `--format st` write instead the move as code a controller runs (a C99
//! header, IEC 61131-3 Structured Text: `sta_codegen`, `docs/theory.md` §14.2).
//!
//! The samples are evaluated as they are written (`sta_core::SampledMove`, and the force on the
//! exact run's dense output), never held: the memory is the same for ten rows as for the most
//! a grid may have (10^7).

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use sta_core::{CartMotion, SampledMove, TimeGrid};
use sta_design::DesignSpec;
use sta_sim::ForceLaw;

use crate::drive_grid::SampleRateArgs;
use crate::error::CliError;
use crate::sink;
use crate::source::DesignSource;

/// Output format of `sta export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ExportFormat {
    /// A comment line on the end rows' jerk, one header line of column names with units, one
    /// row per sample.
    #[default]
    Csv,
    /// One object: the design's description and one array per column.
    Json,
    /// A self-contained C99 header: `void NAME_eval(double t, double out[3])` (x, v, a) and
    /// `NAME_eval_f` in float, `NAME_DURATION`, the piecewise polynomial as constants.
    C,
    /// IEC 61131-3 Structured Text: FUNCTION_BLOCK NAME with input t, outputs x, v, a.
    St,
}

/// Arguments of `sta export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    source: DesignSource,
    /// Sample rate, Hz (default: --sample-rate, or 1000); at most 10^7 samples over the move.
    #[arg(
        long,
        value_name = "HZ",
        conflicts_with = "dt",
        allow_negative_numbers = true
    )]
    rate: Option<f64>,
    /// Sample step, s (instead of --rate); at most 10^7 samples over the move.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    dt: Option<f64>,
    #[command(flatten)]
    grid: SampleRateArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ExportFormat::Csv)]
    format: ExportFormat,
    /// Output file; `-` writes to standard output.
    #[arg(long, value_name = "FILE", default_value = "-")]
    out: PathBuf,
    /// Name of the generated code (`--format c` or `st`): an identifier of C and Structured
    /// Text (letters, digits, single '_').
    #[arg(long, value_name = "IDENT", default_value = sta_codegen::DEFAULT_NAME)]
    name: String,
}

/// The default sample rate, Hz.
pub const DEFAULT_RATE_HZ: f64 = 1000.0;

/// What the first and last rows' jerk is: the comment line of the CSV and the `jerk_ends`
/// field of the JSON say it in these words.
const JERK_ENDS: &str = "one-sided: j_m_s3 at t = 0 and at t = tf is the limit from inside \
                         the move (the jerk steps there; the cart rests outside)";

/// Appends the shortest text of `v` that reads back to the same value.
fn push_cell(line: &mut String, v: f64) {
    let a = v.abs();
    // writing to a String cannot fail
    let _ = if v == 0.0 {
        write!(line, "0")
    } else if (1e-4..1e15).contains(&a) {
        write!(line, "{v}")
    } else {
        write!(line, "{v:e}")
    };
}

/// The one-sided jerk of the end rows, in the JSON document.
#[derive(Serialize)]
struct JerkEnds {
    /// [`JERK_ENDS`].
    kind: &'static str,
    /// x0'''(0⁺), m/s³.
    start_m_s3: f64,
    /// x0'''(tf⁻), m/s³.
    end_m_s3: f64,
}

/// The columns of the JSON document: one array per column, each written as it is evaluated,
/// and the cart force (`f_n`, on the exact run's dense output) last when there is one.
struct Columns<'a> {
    samples: &'a SampledMove<'a, dyn CartMotion + 'a>,
    names: &'a [String],
    forces: Option<&'a dyn ForceLaw>,
}

impl Serialize for Columns<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        struct Column<'b>(&'b SampledMove<'b, dyn CartMotion + 'b>, usize);
        impl Serialize for Column<'_> {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use serde::ser::{Error, SerializeSeq};
                let mut seq = s.serialize_seq(Some(self.0.len()))?;
                for (i, v) in self.0.column(self.1).enumerate() {
                    if !v.is_finite() {
                        return Err(S::Error::custom(NotFinite(self.0.grid().at(i))));
                    }
                    seq.serialize_element(&v)?;
                }
                seq.end()
            }
        }
        // the force at each sample, evaluated as it is written
        struct Forces<'b>(&'b SampledMove<'b, dyn CartMotion + 'b>, &'b dyn ForceLaw);
        impl Serialize for Forces<'_> {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use serde::ser::{Error, SerializeSeq};
                let grid = self.0.grid();
                let mut seq = s.serialize_seq(Some(self.0.len()))?;
                for t in grid.instants() {
                    let f = self.1.force(t);
                    if !f.is_finite() {
                        return Err(S::Error::custom(NotFinite(t)));
                    }
                    seq.serialize_element(&f)?;
                }
                seq.end()
            }
        }
        let mut map = s.serialize_map(Some(self.names.len()))?;
        let motion_columns = self.names.len() - usize::from(self.forces.is_some());
        for (k, name) in self.names.iter().enumerate().take(motion_columns) {
            map.serialize_entry(name, &Column(self.samples, k))?;
        }
        if let Some(f) = self.forces {
            map.serialize_entry(crate::force_column::NAME, &Forces(self.samples, f))?;
        }
        map.end()
    }
}

/// The JSON document of `sta export --format json` (format `sta-trajectory`, version 1).
#[derive(Serialize)]
struct Trajectory<'a> {
    format: &'static str,
    version: u32,
    label: String,
    description: DesignSpec,
    samples: usize,
    dt_s: f64,
    tf_s: f64,
    columns: &'a [String],
    jerk_ends: JerkEnds,
    exact_check: &'a sta_design::ExactCheck,
    data: Columns<'a>,
}

/// A value that is not finite, met while writing: the export stops there (no NaN is
/// written) and fails.
#[derive(Debug)]
struct NotFinite(f64);

impl std::fmt::Display for NotFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the design is not finite at t = {} s", self.0)
    }
}

impl std::error::Error for NotFinite {}

/// The formats of samples (the others are code: `write_code`).
#[derive(Clone, Copy)]
enum Samples {
    Csv,
    Json,
}

/// Writes the samples in `format` to `w`, checking each value as it is evaluated: every
/// sample is evaluated once, and a value that is not finite stops the output before it is
/// written (exit 4).
fn write<'a>(
    format: Samples,
    path: &std::path::Path,
    w: &mut dyn Write,
    samples: &'a SampledMove<'a, dyn CartMotion + 'a>,
    columns: &'a [String],
    forces: Option<&dyn ForceLaw>,
    document: impl FnOnce(&'a [String]) -> Trajectory<'a>,
) -> Result<(), CliError> {
    let fail = |e: std::io::Error| sink::io_err(path, e);
    match format {
        Samples::Csv => {
            writeln!(w, "# {JERK_ENDS}").map_err(fail)?;
            writeln!(w, "{}", columns.join(",")).map_err(fail)?;
            let (mut line, mut row, mut r) = (String::new(), Vec::new(), Vec::new());
            for i in 0..samples.len() {
                samples.row_into(i, &mut row, &mut r);
                if let Some(f) = forces {
                    row.push(f.force(samples.grid().at(i)));
                }
                if row.iter().any(|v| !v.is_finite()) {
                    return Err(CliError::Numerical(
                        NotFinite(samples.grid().at(i)).to_string(),
                    ));
                }
                line.clear();
                for (k, &v) in row.iter().enumerate() {
                    if k > 0 {
                        line.push(',');
                    }
                    push_cell(&mut line, v);
                }
                line.push('\n');
                w.write_all(line.as_bytes()).map_err(fail)?;
            }
        }
        Samples::Json => {
            serde_json::to_writer(&mut *w, &document(columns)).map_err(|e| {
                if e.is_io() {
                    fail(e.into())
                } else {
                    CliError::Numerical(e.to_string())
                }
            })?;
            writeln!(w).map_err(fail)?;
        }
    }
    w.flush().map_err(fail)
}

/// Writes the move as code (`--format c` or `st`): the fit is made and checked before the
/// file is opened, so a failing fit writes nothing.
fn write_code(
    args: &ExportArgs,
    designed: &sta_design::Designed,
    check: &sta_design::ExactCheck,
    rounding_note: Option<String>,
) -> Result<(), CliError> {
    if designed.motion().rope().is_some() {
        // the generated code has one input channel; a rope emitted beside it untested would
        // be worse than none
        return Err(CliError::Usage(
            "with hoisting (--l-final), --format c and st are not available: the code has the \
             trolley's channel only (export the samples as csv or json, which have the rope's \
             l_m, l_dot_m_s, l_ddot_m_s2)"
                .into(),
        ));
    }
    let fit = sta_codegen::fit(designed.motion(), designed.cart_monomials())
        .map_err(|e| CliError::Numerical(e.to_string()))?;
    let label = designed.name();
    let text = if args.format == ExportFormat::C {
        sta_codegen::c_header(&fit, &args.name, &label)
    } else {
        sta_codegen::structured_text(&fit, &args.name, &label)
    };
    let mut w = sink::open(&args.out)?;
    let fail = |e: std::io::Error| sink::io_err(&args.out, e);
    w.write_all(text.as_bytes()).map_err(fail)?;
    w.flush().map_err(fail)?;
    if let Some(note) = rounding_note {
        crate::output::say(&note);
    }
    crate::exact_check::warn(check, designed);
    Ok(())
}

/// Runs `sta export`.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    // notes are written after the samples: a failing export prints its one error line alone
    let mut rounding_note = None;
    let source = match (&args.source.load, args.grid.sample_rate) {
        (Some(_), Some(_)) => {
            return Err(CliError::Usage(
                "--sample-rate rounds the tf of a new design: a loaded design keeps its tf \
                 (design it again with --sample-rate and --save)"
                    .into(),
            ))
        }
        (None, Some(_)) => {
            let mut s = args.source.clone();
            let asked = s.tf.unwrap_or(f64::NAN);
            let rounded = args.grid.round_tf(asked)?;
            rounding_note = args.grid.note(asked, rounded);
            s.tf = Some(rounded);
            std::borrow::Cow::Owned(s)
        }
        _ => std::borrow::Cow::Borrowed(&args.source),
    };
    let code = matches!(args.format, ExportFormat::C | ExportFormat::St);
    if code {
        sta_codegen::check_name(&args.name).map_err(|e| CliError::Usage(e.to_string()))?;
        if args.rate.is_some() || args.dt.is_some() {
            return Err(CliError::Usage(
                "--rate and --dt sample the move: code (--format c or st) evaluates it at any t"
                    .into(),
            ));
        }
    }
    if let Some(d) = source.d.and_then(|d| d.axes()) {
        if args.format != ExportFormat::Csv {
            return Err(CliError::Usage(
                "a 2-D move (--d X,Y) is exported as CSV only".into(),
            ));
        }
        let tf = source
            .tf
            .ok_or_else(|| CliError::Usage("missing --tf".into()))?;
        let mv = crate::cmd_crane2d::Move2d::new(&source.model, d, tf, &source.choice)?;
        let grid = match args.dt {
            Some(dt) => TimeGrid::from_step(tf, dt)?,
            None => TimeGrid::from_rate(
                tf,
                args.rate
                    .or(args.grid.sample_rate)
                    .unwrap_or(DEFAULT_RATE_HZ),
            )?,
        };
        crate::cmd_crane2d::export(&mv, &grid, &args.out)?;
        if let Some(note) = rounding_note {
            crate::output::say(&note);
        }
        return Ok(());
    }
    let (src, designed) = source.design()?;
    // the exported move checked on the exact model (a warning line beyond 1 degree, written
    // after the samples)
    let sim = src.simulator(sta_sim::Simulator::new(sta_sim::SimSettings::default())?)?;
    let check = crate::exact_check::check(
        &designed,
        &src.plant,
        None,
        &sim,
        sta_design::DEFAULT_THETA_FINAL_MAX_DEG,
        src.choice.limits().f_max,
    )?;
    let tf = src.mv.tf;
    if code {
        return write_code(args, &designed, &check, rounding_note);
    }
    let grid = match (args.rate, args.dt) {
        (_, Some(dt)) => TimeGrid::from_step(tf, dt)?,
        (rate, None) => TimeGrid::from_rate(
            tf,
            rate.or(args.grid.sample_rate).unwrap_or(DEFAULT_RATE_HZ),
        )?,
    };
    let motion: &dyn CartMotion = designed.motion();
    let samples = SampledMove::new(motion, &grid);
    let [start, end] = samples.jerk_at_ends();
    if !(start.is_finite() && end.is_finite()) {
        return Err(CliError::Numerical(
            "the design's jerk at its ends is not finite".into(),
        ));
    }
    // a cart with mass: the force of the exact run, evaluated at each sample as it is written
    // on the run's dense output (its accepted steps, not the samples, are held); the run is
    // made before any output, so that a fall writes nothing
    let design_plant = src.plant.build()?;
    let forces = match design_plant.cart_force_model() {
        Some(_) => {
            let force = sim.designed_force(motion, &*design_plant)?;
            if force.duration() < tf {
                // no force realises a move the plant does not follow: the run ended at the fall
                return Err(CliError::Fell(force.duration()));
            }
            Some(force)
        }
        None => None,
    };
    let forces = forces.as_ref().map(|f| f as &dyn ForceLaw);
    let mut columns = samples.columns();
    if forces.is_some() {
        columns.push(crate::force_column::NAME.into());
    }
    let mut w = sink::open(&args.out)?;
    let written = write(
        if args.format == ExportFormat::Json {
            Samples::Json
        } else {
            Samples::Csv
        },
        &args.out,
        &mut *w,
        &samples,
        &columns,
        forces,
        |columns| Trajectory {
            format: "sta-trajectory",
            version: 1,
            label: designed.name(),
            description: src.spec(),
            samples: samples.len(),
            dt_s: grid.dt,
            tf_s: tf,
            columns,
            jerk_ends: JerkEnds {
                kind: JERK_ENDS,
                start_m_s3: start,
                end_m_s3: end,
            },
            exact_check: &check,
            data: Columns {
                samples: &samples,
                names: columns,
                forces,
            },
        },
    );
    if let Err(e) = written {
        // a file is not left half written (standard output cannot be taken back)
        drop(w);
        if !sink::is_stdout(&args.out) {
            let _ = std::fs::remove_file(&args.out);
        }
        return Err(e);
    }
    if grid.short_last_step {
        crate::output::say(&format!(
            "note: tf = {} s is not a multiple of the step {} s; the last interval is {} s",
            sta_core::number_text(tf),
            sta_core::number_text(grid.dt),
            sta_core::number_text(grid.last_interval())
        ));
    }
    if let Some(note) = rounding_note {
        crate::output::say(&note);
    }
    crate::exact_check::warn(&check, &designed);
    Ok(())
}
