//! `densest`: densest packings of hard particles from the command line.
//!
//! `main` only parses arguments and turns errors into a message and an exit
//! code; each subcommand lives in its own module.

mod billiards_cmd;
mod cmd_check;
mod cmd_convert;
mod cmd_overlap;
mod cmd_run;
mod cmd_shape;
mod cmd_sweep;
mod cmd_verify;
mod gsd_export;
mod lattice_cmd;
mod packing_file;
mod picture;
mod plot;
mod reference;
mod run_file;
mod shape_file;
mod sweep_file;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Densest packings of hard particles.
#[derive(Parser, Debug)]
#[command(name = "densest", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Exact properties of a shape file.
    Shape(cmd_shape::ShapeArgs),
    /// Densest periodic packing search (ASC) from a run or shape file.
    Run(cmd_run::RunArgs),
    /// Parameter sweep: one run per point, resumable, CSV and plots; or a row workspace.
    Sweep(cmd_sweep::SweepArgs),
    /// Run reference cases and compare with tabulated densities.
    Check(cmd_check::CheckArgs),
    /// Re-check a packing file: overlaps, φ, contacts, smallest other gap.
    Verify(cmd_verify::VerifyArgs),
    /// Write a packing file as GSD (HOOMD schema) for OVITO and HOOMD-blue.
    Convert(cmd_convert::ConvertArgs),
    /// Overlap test of two shapes on a file of poses.
    Overlap(cmd_overlap::OverlapArgs),
    /// Densest packing of one aligned body per site of a fixed lattice.
    Lattice(lattice_cmd::LatticeArgs),
    /// Event-driven growing-disk packings.
    Billiards(billiards_cmd::BilliardsArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Shape(args) => cmd_shape::run(args),
        Command::Overlap(args) => cmd_overlap::run(args),
        Command::Convert(args) => cmd_convert::run(args),
        Command::Run(args) => cmd_run::run(args),
        Command::Verify(args) => cmd_verify::run(args),
        Command::Check(args) => cmd_check::run(args),
        Command::Sweep(args) => cmd_sweep::run(args),
        Command::Lattice(args) => lattice_cmd::run(args),
        Command::Billiards(args) => billiards_cmd::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("densest: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
