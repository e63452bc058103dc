//! `sta map`: for every (d, l) of a grid, the optimal tf and the least Θ (T3.2), searched over
//! ω tf ∈ [1, 25] by default — the paper's Fig. 5 (`docs/theory.md` §3). Cells run in
//! parallel; a progress bar on stderr appears only when stderr is a terminal. For a chain
//! (`--l 1,0.8 --l-scale A:B:N`) the columns are a common scale of every length.

use std::io::{IsTerminal, Write};

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sta_sweep::{map, map_scaled, Grid, MapSettings};

use crate::args::{parse_list, plant_spec, FloatList, Format, SimArgs, SystemArg};
use crate::cmd_sweep::{opt_csv, sweep_err, write_csv};
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::output::{cell, num, print_json};
use sta_sweep::report::{MapParams, MapReport};
use sta_sweep::PlantSpec;

/// Arguments of `sta map`.
#[derive(Debug, Clone, Args)]
pub struct MapArgs {
    /// Displacements, `A:B:N` (m), e.g. 1:12:12; N at most 100000, and at most 1000000 cells.
    #[arg(long, allow_hyphen_values = true)]
    d: String,
    /// Rod lengths, `A:B:N` (m), e.g. 2:20:10; N at most 100000. With --l-scale: the
    /// chain's lengths, cart outward (`1,0.8`).
    #[arg(long, allow_hyphen_values = true)]
    l: String,
    /// A common scale of every length of the chain --l, `A:B:N`: the map's columns.
    #[arg(long, allow_hyphen_values = true)]
    l_scale: Option<String>,
    /// Link masses of the chain, kg (with --l-scale; default 1 each).
    #[arg(long, value_parser = parse_list, allow_negative_numbers = true)]
    m: Option<FloatList>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    g: f64,
    /// Orientation of the pendulum.
    #[arg(long, value_enum, default_value_t = SystemArg::Inverted)]
    system: SystemArg,
    /// Rigid links, damping, a cart mass (with --l-scale), as in `sta design`.
    #[command(flatten)]
    bodies: crate::args::BodyArgs,
    /// Lower end of the search, in units of ω tf.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    omega_tf_min: f64,
    /// Upper end of the search, in units of ω tf.
    #[arg(long, default_value_t = 25.0, allow_negative_numbers = true)]
    omega_tf_max: f64,
    /// Scan points per cell before refinement, at most 100000 (default: 4 per unit of ω tf,
    /// at most 10000).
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

/// Runs `sta map`.
pub fn run(args: &MapArgs) -> Result<(), CliError> {
    if args.sim.mismatched() {
        return Err(CliError::Usage(
            "map runs every cell on its own model: --plant-l/--plant-m/--plant-g are not supported here"
                .into(),
        ));
    }
    let d = Grid::parse("d", &args.d).map_err(sweep_err)?;
    // a chain: its lengths, scaled by the grid --l-scale; a pendulum: the grid of lengths
    let base = match &args.l_scale {
        Some(_) => {
            let lengths =
                parse_list(&args.l).map_err(|e| CliError::Usage(format!("invalid l: {e}")))?;
            Some(plant_spec(
                Some(&lengths),
                args.m.as_ref(),
                args.g,
                args.system,
                &args.bodies,
            )?)
        }
        None if args.l.contains(',') || args.m.is_some() || args.bodies.given() => return Err(CliError::Usage(
            "a chain's map runs over a common length scale: give --l-scale A:B:N with --l 1,0.8"
                .into(),
        )),
        None => None,
    };
    let l = match &args.l_scale {
        Some(k) => Grid::parse("l-scale", k),
        None => Grid::parse("l", &args.l),
    }
    .map_err(sweep_err)?;
    use crate::args::{count, MAX_AUTO_SCAN_POINTS, MAX_MAP_CELLS, MAX_POINTS};
    count("d points", d.points(), 1, MAX_POINTS)?;
    count("l points", l.points(), 1, MAX_POINTS)?;
    count("cells", d.points() * l.points(), 1, MAX_MAP_CELLS)?;
    // exact designs are validated in the deviation form, as by `sta simulate`
    // every cell starts at the start state; the end's x (each cell's d) judges only the cart's
    // end error, which the map does not report, so one simulator serves every cell
    let sim = args.choice.ends.simulator(args.sim.simulator()?, 0.0)?;
    let span = args.omega_tf_max - args.omega_tf_min;
    let scan_points = match args.scan_points {
        Some(n) => count("scan-points", n, 2, MAX_POINTS)?,
        None => {
            (span * 4.0)
                .ceil()
                .clamp(1.0, MAX_AUTO_SCAN_POINTS as f64 - 1.0) as usize
                + 1
        }
    };
    let settings = MapSettings {
        omega_tf_min: args.omega_tf_min,
        omega_tf_max: args.omega_tf_max,
        scan_points,
        xtol: args.xtol,
        g: args.g,
        orientation: args.system.into(),
    };
    if !(args.xtol.is_finite() && args.xtol > 0.0) {
        return Err(CliError::Usage(format!(
            "invalid xtol = {}: must be a positive finite number",
            sta_core::number_text(args.xtol)
        )));
    }
    let model = base.clone().unwrap_or_else(|| {
        PlantSpec::pendulum(1.0)
            .with_gravity(args.g)
            .with_system(args.system.into())
    });
    let design = args.choice.sweep_design(&model)?;
    let omega_base = crate::args::slowest_omega(&model)?;
    let total = (d.points() * l.points()) as u64;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} cells ({elapsed}, eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix("map");
    let observer = |done: usize, _total: usize| bar.set_position(done as u64);
    let t0 = std::time::Instant::now();
    let m = match &base {
        Some(b) => map_scaled(&design, b, &d, &l, &settings, &sim, &observer),
        None => map(&design, &d, &l, &settings, &sim, &observer),
    }
    .map_err(sweep_err)?;
    let elapsed = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    match args.format {
        Format::Csv => write_csv(
            &["d", "l", "tf_opt_s", "fictitious_angle_deg"],
            m.cells.iter().map(|c| {
                vec![
                    format!("{}", c.d),
                    format!("{}", c.l),
                    opt_csv(c.tf_opt),
                    opt_csv(c.theta),
                ]
            }),
        ),
        Format::Json => {
            let omega = |l: f64| match &base {
                Some(_) => omega_base / l.sqrt(),
                None => (args.g / l).sqrt(),
            };
            let params = MapParams {
                d: args.d.clone(),
                l: args.l.clone(),
                l_scale: args.l_scale.clone(),
                g: args.g,
                system: settings.orientation.as_str(),
                ansatz: design.label(&model),
                omega_tf_min: settings.omega_tf_min,
                omega_tf_max: settings.omega_tf_max,
                scan_points: settings.scan_points,
                xtol_s: settings.xtol,
                rtol: sim.settings().rtol,
                atol: sim.settings().atol,
            };
            print_json(&crate::output::to_json(&MapReport::new(
                &m, omega, elapsed, params,
            ))?)
        }
        Format::Table => {
            let io = |source| CliError::Io {
                path: "stdout".into(),
                source,
            };
            let mut out = crate::embed::stdout();
            writeln!(
                out,
                "least Θ over tf (deg), {} design, ω tf in [{}, {}]; rows d (m), columns {}; '-' = no valid tf",
                design.label(&model),
                settings.omega_tf_min,
                settings.omega_tf_max,
                if base.is_some() {
                    format!("the length scale of l = {} m", args.l)
                } else {
                    "l (m)".to_string()
                }
            )
            .map_err(io)?;
            write!(out, "{:>8}", "d \\ l").map_err(io)?;
            for l in &m.l {
                write!(
                    out,
                    " {:>9}",
                    num(*l).trim_end_matches('0').trim_end_matches('.')
                )
                .map_err(io)?;
            }
            writeln!(out).map_err(io)?;
            for (i, d) in m.d.iter().enumerate() {
                write!(
                    out,
                    "{:>8}",
                    num(*d).trim_end_matches('0').trim_end_matches('.')
                )
                .map_err(io)?;
                for j in 0..m.l.len() {
                    let c = m.cell(i, j);
                    let s = c.theta.map(cell).unwrap_or_else(|| "-".into());
                    write!(out, " {s:>9}").map_err(io)?;
                }
                writeln!(out).map_err(io)?;
            }
            writeln!(out, "{} simulations in {:.3} s", m.evaluations, elapsed).map_err(io)?;
            Ok(())
        }
    }
}
