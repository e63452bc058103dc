//! The `sta` command line (`sta --help`); the program is the `sta-cli` crate.

fn main() -> std::process::ExitCode {
    sta_cli::main()
}
