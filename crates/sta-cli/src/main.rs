//! `sta`: design and validate shortcut-to-adiabaticity moves of a cart-pole from the command
//! line. A thin layer over the library crates: parse, call, print.

mod args;
mod cmd_animate;
mod cmd_completions;
mod cmd_design;
mod cmd_export;
mod cmd_figures;
mod cmd_map;
mod cmd_min_time;
mod cmd_optimal_tf;
mod cmd_plot;
mod cmd_simulate;
mod cmd_sweep;
mod design;
mod error;
mod output;
mod sink;
mod source;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// Inverse-engineered feedforward moves for cart-pole systems (shortcuts to adiabaticity).
#[derive(Debug, Parser)]
#[command(
    name = "sta",
    version,
    about = "Inverse-engineered feedforward moves for cart-pole systems (shortcuts to adiabaticity)",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Design a move: coefficients of alpha and of the cart trajectory, conditions, peaks.
    Design(cmd_design::DesignArgs),
    /// Design a move and validate it on the exact (nonlinear) pendulum.
    Simulate(cmd_simulate::SimulateArgs),
    /// Final excitation Θ against the duration tf (the paper's Fig. 4).
    Sweep(cmd_sweep::SweepArgs),
    /// The duration of least Θ, with every local minimum.
    OptimalTf(cmd_optimal_tf::OptimalTfArgs),
    /// Optimal tf and least Θ over a (d, l) grid (the paper's Fig. 5).
    Map(cmd_map::MapArgs),
    /// Write the paper's Figs. 2-5 (PNG and SVG).
    Figures(cmd_figures::FiguresArgs),
    /// Sample a design for a drive: t, x, v, a, jerk and the designed angle (CSV or JSON).
    Export(cmd_export::ExportArgs),
    /// The shortest move under limits: the least tf for which a design meets every limit.
    MinTime(cmd_min_time::MinTimeArgs),
    /// Animate a move: the cart and the pendulum, with time and Θ (GIF, or SVG frames).
    Animate(cmd_animate::AnimateArgs),
    /// Plot a move: θ(t) exact against linear, and the cart's x, v, a and jerk (PNG or SVG).
    Plot(cmd_plot::PlotArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions(cmd_completions::CompletionsArgs),
    /// Print the man page (roff) of sta and its commands.
    Man(cmd_completions::ManArgs),
}

fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Design(a) => cmd_design::run(a),
        Command::Simulate(a) => cmd_simulate::run(a),
        Command::Sweep(a) => cmd_sweep::run(a),
        Command::OptimalTf(a) => cmd_optimal_tf::run(a),
        Command::Map(a) => cmd_map::run(a),
        Command::Figures(a) => cmd_figures::run(a),
        Command::Export(a) => cmd_export::run(a),
        Command::MinTime(a) => cmd_min_time::run(a),
        Command::Animate(a) => cmd_animate::run(a),
        Command::Plot(a) => cmd_plot::run(a),
        Command::Completions(a) => cmd_completions::run(a),
        Command::Man(a) => cmd_completions::man(a),
    }
}

/// Restores the default SIGPIPE action, so that `sta … | head` ends quietly like other Unix
/// tools instead of failing on a closed pipe.
#[cfg(unix)]
fn reset_sigpipe() {
    extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    const SIGPIPE: i32 = 13;
    const SIG_DFL: usize = 0;
    // SAFETY: setting a signal's disposition to the default has no preconditions.
    unsafe {
        signal(SIGPIPE, SIG_DFL);
    }
}

fn main() {
    #[cfg(unix)]
    reset_sigpipe();
    let cli = Cli::parse();
    if let Err(e) = run(&cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
