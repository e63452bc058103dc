//! `sta`: design and validate shortcut-to-adiabaticity moves of a cart-pole from the command
//! line. A thin layer over the library crates: parse, call, print.
//!
//! This crate is the command line as a library; the `sta` binary is the root package's
//! `src/main.rs`, which calls [`main`] (so that `cargo install --path .` installs it). The
//! commands themselves are private: scripts in Rust call the library crates, which give the
//! same results.

#![warn(missing_docs)]
// every write to stdout goes through `output::emit` and friends, whose failure is exit 4, and
// every line to stderr through `output::say` (a note, held until the command succeeds, so a
// failure is one line) or `output::error_line`: `println!` and `eprintln!` panic on a full or
// closed stream
#![deny(clippy::print_stdout, clippy::print_stderr)]

mod animate_crane2d;
mod args;
mod boundary_args;
mod cmd_animate;
mod cmd_completions;
mod cmd_crane2d;
mod cmd_design;
mod cmd_export;
mod cmd_figures;
mod cmd_identify;
mod cmd_map;
mod cmd_min_time;
mod cmd_optimal_tf;
mod cmd_plot;
mod cmd_sensitivity;
mod cmd_simulate;
mod cmd_sweep;
mod cmd_track;
mod crane2d_args;
mod deferred;
mod design;
mod design_file;
mod drive_grid;
pub mod embed;
mod end_accel_args;
mod error;
mod exact_check;
mod fall_hint;
mod force_column;
mod force_input;
mod gains_file;
mod help_examples;
mod hoist_args;
mod measure_args;
mod min_time_2d;
mod min_time_verdict;
mod output;
mod replan_args;
mod retarget_args;
mod sink;
mod source;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::deferred::Deferred;
use crate::error::CliError;

/// A few examples and the exit-code rule of every command, shown by `sta --help` and the man
/// page (the rule is in the README too; each command's own help has its examples).
const EXIT_CODES: &str = "\
Examples:
  sta simulate --l 10 --d 2 --tf 6
  sta design --l 8,3 --m 50,2000 --system hanging --d 20 --tf 20 --save crane.json
  sta export --load crane.json --rate 1000 --out crane.csv
  sta help simulate

Exit codes (every error is one line on stderr):
  0  success
  2  the input cannot be designed or simulated as asked: a bad value, name or count, or limits
     that provably cannot be met (an infeasibility certificate, or a contradiction such as
     --x-min above the start x0(0) = 0)
  3  the pendulum (a link of a chain) fell (the figures are printed first, when they can all
     be computed)
  4  a numerical failure (including a design whose finished motion misses its own end
     conditions), a search that found no solution (which proves nothing), or output that
     cannot be written

Counts are bounded: --points, --scan-points, --fig4-points and each map axis at most 100000,
map cells (d points x l points) at most 1000000, --trace-points at most 1000000, export
samples at most 10^7, animate frames at most 3000 (--hold included) and a strip at most 6e7
pixels, a design file at most 16 MiB;
tolerances (--rtol, --atol) must be below 1e-2.";

/// Inverse-engineered feedforward moves for cart-pole systems (shortcuts to adiabaticity).
#[derive(Debug, Parser)]
#[command(
    name = "sta",
    version,
    about = "Inverse-engineered feedforward moves for cart-pole systems (shortcuts to adiabaticity)",
    long_about = None,
    after_help = EXIT_CODES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Each command's arguments are `Deferred`: built only for the command parsed (or the help,
// completions and man page that show them). A doc comment here would be the root's `about`.
#[derive(Debug, Subcommand)]
enum Command {
    /// Design a move: coefficients of the flat output (α, or z of a chain) and of the cart
    /// trajectory, conditions, peaks.
    #[command(after_help = help_examples::DESIGN)]
    Design(Deferred<cmd_design::DesignArgs>),
    /// Design a move and validate it on the exact (nonlinear) model of the plant.
    #[command(after_help = help_examples::SIMULATE)]
    Simulate(Deferred<cmd_simulate::SimulateArgs>),
    /// Final excitation Θ against the duration tf (the paper's Fig. 4).
    #[command(after_help = help_examples::SWEEP)]
    Sweep(Deferred<cmd_sweep::SweepArgs>),
    /// The duration of least Θ, with every local minimum.
    #[command(after_help = help_examples::OPTIMAL_TF)]
    OptimalTf(Deferred<cmd_optimal_tf::OptimalTfArgs>),
    /// Optimal tf and least Θ over a (d, l) grid (the paper's Fig. 5).
    #[command(after_help = help_examples::MAP)]
    Map(Deferred<cmd_map::MapArgs>),
    /// Write the paper's Figs. 2-5 (PNG and SVG).
    #[command(after_help = help_examples::FIGURES)]
    Figures(Deferred<cmd_figures::FiguresArgs>),
    /// Sample a design for a drive: t, x, v, a, jerk (one-sided at the ends) and the designed
    /// angle (CSV or JSON, at most 10^7 samples, streamed).
    #[command(after_help = help_examples::EXPORT)]
    Export(Deferred<cmd_export::ExportArgs>),
    /// The shortest move under limits: the least tf for which a design meets every limit.
    #[command(after_help = help_examples::MIN_TIME)]
    MinTime(Deferred<cmd_min_time::MinTimeArgs>),
    /// Animate a move: the cart and every link, with time, angles and Θ (GIF, or SVG/PNG
    /// frames); with --track, the closed-loop run.
    #[command(after_help = help_examples::ANIMATE)]
    Animate(Deferred<cmd_animate::AnimateArgs>),
    /// Plot a move: θ(t) of every link exact against linear, and the cart's x, v, a and jerk
    /// (PNG or SVG).
    #[command(after_help = help_examples::PLOT)]
    Plot(Deferred<cmd_plot::PlotArgs>),
    /// The exact model's residual Θ of one or more designs against a parameter ratio (l, a
    /// link's length, g, a mass): the residual-versus-error curve of input shaping.
    #[command(after_help = help_examples::SENSITIVITY)]
    Sensitivity(Deferred<cmd_sensitivity::SensitivityArgs>),
    /// Track the designed move with feedback under realistic errors: open loop, feedforward +
    /// time-varying LQR, and LQR alone (one run, or a Monte Carlo with --runs). The limits
    /// (--a-max, …) are the design's; the drive's are --drive-a-max and --drive-v-max.
    #[command(after_help = help_examples::TRACK)]
    Track(Deferred<cmd_track::TrackArgs>),
    /// Fit the plant to a measured free swing: modes (ω, ζ) with 95 % intervals, a link's
    /// effective length and damping (`--save-plant` for `--plant-file`).
    #[command(after_help = help_examples::IDENTIFY)]
    Identify(Deferred<cmd_identify::IdentifyArgs>),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    #[command(after_help = help_examples::COMPLETIONS)]
    Completions(Deferred<cmd_completions::CompletionsArgs>),
    /// Print the man page (roff) of sta and its commands.
    #[command(after_help = help_examples::MAN)]
    Man(Deferred<cmd_completions::ManArgs>),
}

impl Command {
    /// Whether the command runs cases on rayon's pool (sweeps, maps, searches over tf, Monte
    /// Carlo): only those start worker threads, so that a single design or run does not pay
    /// for a pool it never uses (thread creation and a malloc arena per thread, at start-up).
    fn runs_in_parallel(&self) -> bool {
        matches!(
            self,
            Command::Sweep(_)
                | Command::OptimalTf(_)
                | Command::Map(_)
                | Command::Figures(_)
                | Command::MinTime(_)
                | Command::Sensitivity(_)
                | Command::Track(_)
        )
    }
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
        Command::Sensitivity(a) => cmd_sensitivity::run(a),
        Command::Track(a) => cmd_track::run(a),
        Command::Identify(a) => cmd_identify::run(a),
        Command::Completions(a) => cmd_completions::run(a),
        Command::Man(a) => cmd_completions::man(a),
    }
}

/// Restores the default SIGPIPE action, so that `sta … | head` ends quietly like other Unix
/// tools instead of failing on a closed pipe.
#[cfg(unix)]
fn reset_sigpipe() {
    unsafe extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    const SIGPIPE: i32 = 13;
    const SIG_DFL: usize = 0;
    // SAFETY: setting a signal's disposition to the default has no preconditions.
    unsafe {
        signal(SIGPIPE, SIG_DFL);
    }
}

/// Most worker threads the parallel commands use, whatever `RAYON_NUM_THREADS` asks for:
/// beyond a few per core threads only cost memory, and tens of thousands cannot be created.
const MAX_THREADS_PER_CORE: usize = 4;

/// Builds rayon's global pool with a thread count that can be had: `RAYON_NUM_THREADS` when
/// it is a sensible number, capped at [`MAX_THREADS_PER_CORE`] per core, and one thread if even
/// that cannot be created (rayon itself would panic on first use of a pool it cannot build).
fn init_threads() -> Result<(), CliError> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let asked = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or(cores);
    let n = asked.min(cores * MAX_THREADS_PER_CORE).max(1);
    let build = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
    };
    build(n)
        .or_else(|_| build(1))
        .map_err(|e| CliError::Usage(format!("cannot start worker threads: {e}")))
}

/// Parses the command line `argv` (the program's name first): the command, or `Err(Ok(text))`
/// for help and version (printed on stdout, exit 0), or `Err(Err(line))` for a parse error, the
/// one line for stderr without its `error: ` (exit 2), like every other error of `sta`.
fn parse_from<I, T>(argv: I) -> Result<Cli, Result<String, String>>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match Cli::try_parse_from(argv) {
        Ok(cli) => Ok(cli),
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                return Err(Ok(e.render().to_string()));
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                return Err(Err("a subcommand is required (see sta --help)".into()));
            }
            let text = e.render().to_string();
            // clap's first paragraph, joined into one line ("… not provided: --tf <TF>")
            let line = text
                .lines()
                .skip_while(|l| l.trim().is_empty())
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect::<Vec<_>>()
                .join(" ");
            let line = line.strip_prefix("error: ").unwrap_or(&line);
            let line = if line.is_empty() {
                "invalid arguments"
            } else {
                line
            };
            let tip = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("tip: "))
                .map(|t| format!(" ({t})"))
                .unwrap_or_default();
            Err(Err(format!("{line}{tip}")))
        }
    }
}

/// Runs `sta` on the process's command line and returns its exit code (see `sta --help`):
/// 0 on success, and for an error one line on stderr and 2 (input), 3 (the pendulum fell) or
/// 4 (a numerical failure, no solution found, or output that cannot be written).
///
/// The whole program of the `sta` binary is `fn main() -> ExitCode { sta_cli::main() }`. It
/// restores the default SIGPIPE action (Unix) and, for the commands that run cases in parallel,
/// builds rayon's global thread pool, so it is meant to be called once, from a binary's `main`.
pub fn main() -> ExitCode {
    ExitCode::from(main_from(std::env::args_os()))
}

/// [`main`] on the command line `argv` (the program's name first) instead of the process's:
/// the entry point of a `sta` program that is not this crate's binary (the Python package's
/// console script); returns the exit code. The same once-per-process rule holds.
pub fn main_from<I, T>(argv: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    #[cfg(unix)]
    reset_sigpipe();
    let cli = match parse_from(argv) {
        Ok(cli) => cli,
        Err(Ok(text)) => {
            let _ = output::emit(&text);
            return 0;
        }
        Err(Err(line)) => {
            output::error_line(&format!("error: {line}"));
            return 2;
        }
    };
    let threads = if cli.command.runs_in_parallel() {
        init_threads()
    } else {
        Ok(())
    };
    match threads.and_then(|()| run(&cli)) {
        Ok(()) => {
            output::flush_notes();
            0
        }
        Err(e) => {
            output::drop_notes();
            output::error_line(&format!("error: {e}"));
            u8::try_from(e.exit_code()).unwrap_or(4)
        }
    }
}
