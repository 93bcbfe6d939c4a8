//! `densest billiards` (being built; see the issue tracker).

use anyhow::{Result, bail};
use clap::Args;
use std::process::ExitCode;

/// Arguments of `densest billiards`.
#[derive(Args, Debug)]
pub struct BilliardsArgs {}

/// Runs the subcommand.
pub fn run(_args: BilliardsArgs) -> Result<ExitCode> {
    bail!("densest billiards is not built yet")
}
