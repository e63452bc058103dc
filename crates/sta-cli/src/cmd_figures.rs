//! `sta figures`: the paper's Figs. 2–5 as PNG and SVG (`docs/theory.md` §3, "The paper's
//! figures"), plus Fig. 5 for other designs, and the minima of the Fig. 4 curves.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget};
use sta_plot::paper;
use sta_sim::{SimSettings, Simulator};
use sta_sweep::{Designer, MapSettings, PlantSpec};

use crate::cmd_sweep::sweep_design;
use crate::error::CliError;
use crate::output::num;

/// Arguments of `sta figures`.
#[derive(Debug, Clone, Args)]
pub struct FiguresArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Other designs to draw Fig. 5 for, comma-separated (empty: none). Any ansatz name, or
    /// `exact` (slow: an exact design per duration).
    #[arg(
        long,
        default_value = "poly:9,fourier:8,bernstein:16",
        value_delimiter = ','
    )]
    designs: Vec<String>,
    /// Durations per curve of Fig. 4 (2 to 100000).
    #[arg(long, default_value_t = 300)]
    fig4_points: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-10", allow_negative_numbers = true)]
    rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value = "1e-12", allow_negative_numbers = true)]
    atol: f64,
}

/// A figure that cannot be drawn or written is an output failure (exit 4).
fn plot_err(e: sta_plot::PlotError) -> CliError {
    CliError::Plot(e)
}

/// Creates `dir` and checks that a file can be written in it, so that an unwritable place is
/// one clear line before any work is done.
fn writable(dir: &std::path::Path) -> Result<(), CliError> {
    let io = |source| CliError::Io {
        path: dir.display().to_string(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(io)?;
    let probe = dir.join(".sta-write-test");
    std::fs::write(&probe, b"").map_err(io)?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Runs `sta figures`.
pub fn run(args: &FiguresArgs) -> Result<(), CliError> {
    let sim = Simulator::new(SimSettings::default().rtol(args.rtol).atol(args.atol))?;
    let designs = args
        .designs
        .iter()
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .map(|n| sweep_design(n, &PlantSpec::pendulum(10.0)).map(|d| (n.to_string(), d)))
        .collect::<Result<Vec<_>, _>>()?;
    crate::args::count("fig4-points", args.fig4_points, 2, crate::args::MAX_POINTS)?;
    let dir = &args.out;
    writable(dir)?;
    let mut files = paper::fig2(dir).map_err(plot_err)?;
    let (f3, theta3) = paper::fig3(dir, &sim).map_err(plot_err)?;
    files.extend(f3);
    let paper_design = Designer::paper();
    let (f4, minima) = paper::fig4(dir, &paper_design, &sim, args.fig4_points).map_err(plot_err)?;
    files.extend(f4);
    let (d, l) = paper::fig5_grid();
    let settings = MapSettings::default();
    let show = std::io::stderr().is_terminal();
    let total = ((1 + designs.len()) * d.points() * l.points()) as u64;
    let bar = ProgressBar::with_draw_target(
        Some(total),
        if show {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    let mut offset = 0u64;
    let mut run_map = |stem: &str, design: &dyn sta_sweep::Design| {
        let base = offset;
        let obs = |done: usize, _t: usize| bar.set_position(base + done as u64);
        let r = paper::fig5(dir, stem, design, &d, &l, &settings, &sim, &obs).map_err(plot_err);
        offset += (d.points() * l.points()) as u64;
        r
    };
    let (f5, _) = run_map("fig5_min_theta", &paper_design)?;
    files.extend(f5);
    for (name, design) in &designs {
        let stem = format!("fig5_min_theta_{}", name.replace([':', ' ', '/'], "_"));
        let (f, _) = run_map(&stem, design)?;
        files.extend(f);
    }
    bar.finish_and_clear();
    files
        .extend(paper::double_pendulum_theta_vs_tf(dir, &sim, args.fig4_points).map_err(plot_err)?);
    let io = |source| CliError::Io {
        path: "stdout".into(),
        source,
    };
    let mut out = crate::embed::stdout();
    writeln!(out, "wrote {} files to {}:", files.len(), dir.display()).map_err(io)?;
    for f in &files {
        writeln!(out, "  {}", f.display()).map_err(io)?;
    }
    writeln!(
        out,
        "Fig. 3 final Θ = {} deg (rtol {:e})",
        theta3.map(num).unwrap_or("-".into()),
        args.rtol
    )
    .map_err(io)?;
    writeln!(out, "Fig. 4 minima (ω tf in [1, 25], refined to 1e-6 s):").map_err(io)?;
    writeln!(
        out,
        "  {:>5}  {:>6}  {:>6}  {:>12}  {:>10}  {:>12}  {:>6}",
        "panel", "d (m)", "l (m)", "tf_opt (s)", "ω tf_opt", "min Θ (deg)", "minima"
    )
    .map_err(io)?;
    for m in &minima {
        let o = |v: Option<f64>| v.map(num).unwrap_or("-".into());
        writeln!(
            out,
            "  {:>5}  {:>6}  {:>6}  {:>12}  {:>10}  {:>12}  {:>6}",
            m.panel,
            m.d,
            m.l,
            o(m.tf_opt),
            o(m.omega_tf_opt),
            o(m.theta_deg),
            m.local_minima
        )
        .map_err(io)?;
    }
    Ok(())
}
