//! `sta sweep`: Θ(tf) (T3.2), θ(tf), θ'(tf) and the fall for evenly spaced durations
//! (`docs/theory.md` §3; the paper's Fig. 4), as a table, CSV or JSON. Also the helpers the
//! other sweep commands share: the design by name and the error mapping.

use std::io::Write;

use clap::Args;
use sta_sweep::report::{status_text, SweepParams, SweepReport};
use sta_sweep::{sweep_tf, Case, Designer, Grid, PlantSpec, SweepError};

use crate::args::{Format, ModelArgs, SimArgs};
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::output::{num, print_json};

/// Arguments of `sta sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Cart displacement d, m.
    #[arg(long, allow_negative_numbers = true, value_parser = crate::crane2d_args::parse_planar)]
    d: f64,
    /// Shortest duration, s.
    #[arg(long, allow_negative_numbers = true)]
    tf_min: f64,
    /// Longest duration, s.
    #[arg(long, allow_negative_numbers = true)]
    tf_max: f64,
    /// Number of durations (evenly spaced, ends included), at most 100000.
    #[arg(long, default_value_t = 50)]
    points: usize,
    #[command(flatten)]
    choice: DesignChoice,
    #[command(flatten)]
    sim: SimArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// The design to sweep, by name: any ansatz of `sta_core::bases` (linear design), or `exact`,
/// `exact:BASIS` (exact-model design).
pub fn sweep_design(name: &str, plant: &PlantSpec) -> Result<Designer, CliError> {
    DesignChoice::named(name).sweep_design(plant)
}

/// A sweep error as a CLI error (its verdict chooses the exit code: bad ranges and values 2,
/// a budget run out 4).
pub fn sweep_err(e: SweepError) -> CliError {
    CliError::Sweep(e)
}

/// An optional number for CSV (empty when absent or not finite).
pub fn opt_csv(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x}"),
        _ => String::new(),
    }
}

/// Writes CSV rows to stdout.
pub fn write_csv(
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<String>>,
) -> Result<(), CliError> {
    let io = |source| CliError::Io {
        path: "stdout".into(),
        source,
    };
    let mut w = csv::Writer::from_writer(crate::embed::stdout());
    w.write_record(header).map_err(|e| io(e.into()))?;
    for r in rows {
        w.write_record(&r).map_err(|e| io(e.into()))?;
    }
    w.flush().map_err(io)
}

/// Runs `sta sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let spec = args.model.spec()?;
    let plant = args.sim.plant_spec(&spec)?;
    // exact designs are validated in the deviation form, as by `sta simulate`
    let sim = args.choice.ends.simulator(args.sim.simulator()?, args.d)?;
    crate::args::count("points", args.points, 1, crate::args::MAX_POINTS)?;
    let grid = Grid::new("tf", args.tf_min, args.tf_max, args.points).map_err(sweep_err)?;
    if args.tf_min <= 0.0 {
        return Err(CliError::Usage(format!(
            "invalid tf-min = {}: durations must be positive",
            sta_core::number_text(args.tf_min)
        )));
    }
    let case = Case::new(spec.clone(), args.d)
        .and_then(|c| c.with_plant(plant.clone()))
        .map_err(sweep_err)?;
    let design = args.choice.sweep_design(&spec)?;
    // in chunks, so that a long sweep shows its progress on a terminal
    let tfs = grid.values();
    let bar = crate::output::progress(Some(tfs.len() as u64), "sweep", "durations");
    let chunk = (tfs.len() / 100).max(64);
    let mut pts = Vec::with_capacity(tfs.len());
    for part in tfs.chunks(chunk) {
        pts.extend(sweep_tf(&design, &case, part, &sim).map_err(sweep_err)?);
        bar.inc(part.len() as u64);
    }
    bar.finish_and_clear();
    match args.format {
        Format::Csv => write_csv(
            &[
                "tf_s",
                "fictitious_angle_deg",
                "theta_final_rad",
                "theta_dot_final_rad_s",
                "fell",
            ],
            pts.iter().map(|p| {
                vec![
                    format!("{}", p.tf),
                    opt_csv(p.fictitious_angle_deg),
                    opt_csv(p.theta_final),
                    opt_csv(p.theta_dot_final),
                    p.fell().to_string(),
                ]
            }),
        ),
        Format::Json => print_json(&crate::output::to_json(&SweepReport::new(
            &pts,
            SweepParams::new(&spec, &plant, args.d, design.label(&spec), sim.settings()),
            sim.settings(),
        ))?),
        Format::Table => {
            let mut out = crate::embed::stdout();
            let io = |source| CliError::Io {
                path: "stdout".into(),
                source,
            };
            writeln!(
                out,
                "Θ against tf: {} design, {}, d = {} m, rtol {:e}",
                design.label(&spec),
                spec.parameters_text(),
                args.d,
                sim.settings().rtol
            )
            .map_err(io)?;
            writeln!(
                out,
                "  {:>12}  {:>14}  {:>16}  {:>18}  status",
                "tf (s)", "Θ (deg)", "θ(tf) (rad)", "θ'(tf) (rad/s)"
            )
            .map_err(io)?;
            for p in &pts {
                let o = |v: Option<f64>| v.map(num).unwrap_or_else(|| "-".into());
                writeln!(
                    out,
                    "  {:>12}  {:>14}  {:>16}  {:>18}  {}",
                    num(p.tf),
                    o(p.fictitious_angle_deg),
                    o(p.theta_final),
                    o(p.theta_dot_final),
                    status_text(&p.status)
                )
                .map_err(io)?;
            }
            Ok(())
        }
    }
}
