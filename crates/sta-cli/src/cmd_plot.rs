//! stub
use crate::error::CliError;
use clap::Args;
/// Arguments.
#[derive(Debug, Clone, Args)]
pub struct PlotArgs {}
/// Runs.
pub fn run(_a: &PlotArgs) -> Result<(), CliError> {
    Ok(())
}
