//! `densest lattice` (being built; see the issue tracker).

use anyhow::{Result, bail};
use clap::Args;
use std::process::ExitCode;

/// Arguments of `densest lattice`.
#[derive(Args, Debug)]
pub struct LatticeArgs {}

/// Runs the subcommand.
pub fn run(_args: LatticeArgs) -> Result<ExitCode> {
    bail!("densest lattice is not built yet")
}
