//! stub
use crate::error::CliError;
use clap::Args;
/// Arguments.
#[derive(Debug, Clone, Args)]
pub struct AnimateArgs {}
/// Runs.
pub fn run(_a: &AnimateArgs) -> Result<(), CliError> {
    Ok(())
}
