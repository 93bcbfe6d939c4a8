//! `densest convert PACKING.json --gsd OUT.gsd`: a packing file as GSD.

use crate::gsd_export;
use crate::input::packing_file;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `densest convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Packing file (`best.json`).
    packing: PathBuf,
    /// GSD file to write (HOOMD schema; opens in OVITO and with the `gsd` Python package).
    #[arg(long, value_name = "OUT.gsd")]
    gsd: PathBuf,
}

/// Runs `densest convert`.
pub fn run(args: ConvertArgs) -> Result<ExitCode> {
    let name = args.packing.display().to_string();
    let json = packing_file::read(&args.packing)?;
    let (shape, _) = json.to_packing(&name)?;
    gsd_export::write(&args.gsd, &json, &shape)?;
    println!("wrote {} ({} particles, φ = {:.12})", args.gsd.display(), json.particles.len(), json.phi);
    Ok(ExitCode::SUCCESS)
}
