//! `sta`: design and validate shortcut-to-adiabaticity moves of a cart-pole from the command
//! line. A thin layer over the library crates: parse, call, print.

mod args;
mod cmd_design;
mod cmd_simulate;
mod design;
mod error;
mod output;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// Inverse-engineered feedforward moves for cart-pole systems (shortcuts to adiabaticity).
#[derive(Debug, Parser)]
#[command(name = "sta", version, about, long_about = None)]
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
}

fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Design(a) => cmd_design::run(a),
        Command::Simulate(a) => cmd_simulate::run(a),
    }
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(&cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
