//! `sta completions SHELL` and `sta man`: the shell completion script (clap_complete) and the
//! man page (clap_mangen), generated from the same definitions as the help, so they never
//! drift from the commands.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, CommandFactory};
use clap_complete::Shell;

use crate::error::CliError;
use crate::sink;

/// Arguments of `sta completions`.
#[derive(Debug, Clone, Args)]
pub struct CompletionsArgs {
    /// The shell.
    #[arg(value_enum)]
    shell: Shell,
}

/// Arguments of `sta man`.
#[derive(Debug, Clone, Args)]
pub struct ManArgs {
    /// Write one page per command (`sta.1`, `sta-design.1`, …) into this directory instead of
    /// printing the page of `sta` to standard output.
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
}

/// Prints the completion script of `shell` to standard output.
pub fn run(args: &CompletionsArgs) -> Result<(), CliError> {
    let mut cmd = crate::Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "sta", &mut buf);
    sink::write_bytes(&PathBuf::from("-"), &buf)
}

/// Prints the man page of `sta`, or writes every command's page into `--dir`.
pub fn man(args: &ManArgs) -> Result<(), CliError> {
    let cmd = crate::Cli::command();
    match &args.dir {
        None => {
            let mut buf = Vec::new();
            clap_mangen::Man::new(cmd)
                .render(&mut buf)
                .map_err(|e| sink::io_err(&PathBuf::from("-"), e))?;
            sink::write_bytes(&PathBuf::from("-"), &buf)
        }
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| sink::io_err(dir, e))?;
            clap_mangen::generate_to(cmd, dir).map_err(|e| sink::io_err(dir, e))?;
            let mut out = crate::embed::stdout();
            writeln!(out, "wrote the man pages to {}", dir.display())
                .map_err(|e| sink::io_err(&PathBuf::from("-"), e))
        }
    }
}
