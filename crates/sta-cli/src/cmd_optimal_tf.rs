//! `sta optimal-tf`: the duration of least Θ (T3.2) for one (d, l): scan, refine every local
//! minimum to 1e-6 s by Brent's method, report the global one and list the others
//! (`docs/theory.md` §3, "Two mechanisms").

use clap::Args;
use sta_sweep::report::{OptimalTfReport, SweepParams};
use sta_sweep::{optimal_tf, Case, TfSearch};

use crate::args::{Format, ModelArgs, SimArgs};
use crate::cmd_sweep::{opt_csv, sweep_err, write_csv};
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::output::{num, print_json, print_table};

/// Arguments of `sta optimal-tf`.
#[derive(Debug, Clone, Args)]
pub struct OptimalTfArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Cart displacement d, m.
    #[arg(long, allow_negative_numbers = true, value_parser = crate::crane2d_args::parse_planar)]
    d: f64,
    /// Shortest duration searched, s (default: ω tf = 1).
    #[arg(long, allow_negative_numbers = true)]
    tf_min: Option<f64>,
    /// Longest duration searched, s (default: ω tf = 25).
    #[arg(long, allow_negative_numbers = true)]
    tf_max: Option<f64>,
    /// Scan points before refinement, at most 100000 (default: 4 per unit of ω tf, at most
    /// 10000).
    #[arg(long)]
    scan_points: Option<usize>,
    /// Tolerance of the refinement, s.
    #[arg(long, default_value = "1e-6", allow_negative_numbers = true)]
    xtol: f64,
    #[command(flatten)]
    choice: DesignChoice,
    #[command(flatten)]
    sim: SimArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// Runs `sta optimal-tf`.
pub fn run(args: &OptimalTfArgs) -> Result<(), CliError> {
    let spec = args.model.spec()?;
    let plant = args.sim.plant_spec(&spec)?;
    // exact designs are validated in the deviation form, as by `sta simulate`
    let sim = args.choice.ends.simulator(args.sim.simulator()?, args.d)?;
    let omega = crate::args::slowest_omega(&spec)?;
    let tf_min = args.tf_min.unwrap_or(1.0 / omega);
    let tf_max = args.tf_max.unwrap_or(25.0 / omega);
    let points = match args.scan_points {
        Some(n) => crate::args::count("scan-points", n, 2, crate::args::MAX_POINTS)?,
        None => {
            ((tf_max - tf_min) * omega * 4.0)
                .ceil()
                .clamp(2.0, crate::args::MAX_AUTO_SCAN_POINTS as f64 - 1.0) as usize
                + 1
        }
    };
    let search = TfSearch::new(tf_min, tf_max, points, args.xtol).map_err(sweep_err)?;
    let case = Case::new(spec.clone(), args.d)
        .and_then(|c| c.with_plant(plant.clone()))
        .map_err(sweep_err)?;
    let design = args.choice.sweep_design(&spec)?;
    let bar = crate::output::progress(None, "optimal-tf", "scanning and refining");
    let r = optimal_tf(&design, &case, &search, &sim).map_err(sweep_err);
    bar.finish_and_clear();
    let r = r?;
    match args.format {
        Format::Json => print_json(&crate::output::to_json(&OptimalTfReport::new(
            &r,
            omega,
            &search,
            SweepParams::new(&spec, &plant, args.d, design.label(&spec), sim.settings()),
        ))?),
        Format::Csv => write_csv(
            &["rank", "tf_s", "omega_tf", "fictitious_angle_deg"],
            r.local_minima.iter().enumerate().map(|(i, m)| {
                vec![
                    (i + 1).to_string(),
                    format!("{}", m.tf),
                    format!("{}", m.tf * omega),
                    opt_csv(m.theta),
                ]
            }),
        ),
        Format::Table => {
            let mut rows = vec![
                (
                    "optimal tf".to_string(),
                    match r.tf_opt {
                        Some(t) if r.at_range_end => {
                            format!("{} (an end of the search range, not a minimum)", num(t))
                        }
                        Some(t) => num(t),
                        None => "none (falls or out of range everywhere)".into(),
                    },
                    if r.tf_opt.is_some() { "s" } else { "" },
                ),
                (
                    "ω tf".to_string(),
                    r.tf_opt.map(|t| num(t * omega)).unwrap_or("-".into()),
                    "",
                ),
                (
                    "least Θ".to_string(),
                    r.theta.map(num).unwrap_or("-".into()),
                    "deg",
                ),
                ("simulations".to_string(), r.evaluations.to_string(), ""),
            ];
            for (i, m) in r.local_minima.iter().enumerate() {
                rows.push((
                    format!("local minimum {}", i + 1),
                    format!(
                        "tf = {} s, Θ = {} deg",
                        num(m.tf),
                        m.theta.map(num).unwrap_or("out of range".into())
                    ),
                    "",
                ));
            }
            print_table(
                &format!(
                    "optimal duration: {} design, {}, d = {} m, tf in [{}, {}] s",
                    design.label(&spec),
                    spec.parameters_text(),
                    args.d,
                    num(tf_min),
                    num(tf_max)
                ),
                &rows,
            )
        }
    }
}
