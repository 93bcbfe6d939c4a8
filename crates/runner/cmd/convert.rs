//! `densest convert PACKING.json --gsd OUT.gsd [--allow-overlap]`: a packing
//! file as GSD, an ASC packing (`densest run`) or a growing-disk packing
//! (`densest billiards`, its best packing). The output is checked before
//! anything is read (never the input, never a directory, device or FIFO);
//! an ASC packing is re-checked as `densest verify` does, an overlapping
//! one refused unless `--allow-overlap`, and its φ recomputed.

use crate::cmd::verify;
use crate::gsd_export;
use crate::input::packing_file;
use crate::output::check_outputs;
use anyhow::{Result, anyhow, bail};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `densest convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Packing file (`best.json` of `densest run` or `densest billiards`, or a GSD file densest wrote).
    packing: PathBuf,
    /// GSD file to write (HOOMD schema; opens in OVITO and with the `gsd` Python package).
    #[arg(long, value_name = "OUT.gsd")]
    gsd: PathBuf,
    /// Write a packing whose particles overlap (they are refused otherwise);
    /// the overlaps are kept as they are, not scaled away.
    #[arg(long)]
    allow_overlap: bool,
}

/// Runs `densest convert`.
pub fn run(args: ConvertArgs) -> Result<ExitCode> {
    let name = args.packing.display().to_string();
    check_outputs(&[&args.gsd], &[&args.packing])?;
    if !crate::input::gsd_frame::is_gsd(&args.packing) {
        let text = crate::input::read_text(&args.packing).map_err(|e| anyhow!("{name}: cannot read: {e}"))?;
        let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| anyhow!("{name}: {e}"))?;
        if let Some(disks) = gsd_export::billiards_packing(&value) {
            let (container, disks, phi) = disks.map_err(|e| anyhow!("{name}: {e}"))?;
            gsd_export::write_disks(&args.gsd, container, &disks, phi, &text)?;
            println!("wrote {} ({} disks, {container}, φ = {phi:.12})", args.gsd.display(), disks.len());
            return Ok(ExitCode::SUCCESS);
        }
    }
    let mut json = packing_file::read(&args.packing)?;
    let (shape, packing) = json.to_packing(&name)?;
    let verdict = verify::verify(&shape, &packing);
    if verdict.overlapping_pairs > 0 && !args.allow_overlap {
        bail!(
            "{name}: {} overlapping pairs (as `densest verify` finds them); not converted (--allow-overlap writes \
             it anyway)",
            verdict.overlapping_pairs
        );
    }
    if !verify::phi_agrees(verdict.phi, json.phi) {
        eprintln!(
            "densest: {name}: the stated φ = {} is not the packing's, {:.15}; the GSD file records the recomputed one",
            json.phi, verdict.phi
        );
    }
    json.phi = verdict.phi;
    gsd_export::write(&args.gsd, &json, &shape)?;
    let overlaps = match verdict.overlapping_pairs {
        0 => String::new(),
        n => format!(", {n} overlapping pairs kept"),
    };
    println!(
        "wrote {} ({} particles, φ = {:.12}{overlaps})",
        args.gsd.display(),
        json.particles.len(),
        json.phi
    );
    Ok(ExitCode::SUCCESS)
}
