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

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    /// Every `.toml` under `dir`, subfolders included.
    fn toml_files(dir: &Path) -> Vec<PathBuf> {
        let mut out = Vec::new();
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                out.extend(toml_files(&path));
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
        out
    }

    /// Every run file the repository ships is accepted by the command it is
    /// written for (so a renamed shape or a moved start packing is caught).
    #[test]
    fn every_file_in_runs_loads() {
        let files = toml_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("runs"));
        assert!(files.len() > 20, "{} files", files.len());
        for path in files {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let loaded = if crate::sweep_file::is_sweep_file(&path).unwrap() {
                crate::sweep_file::load_sweep(&path).map(drop)
            } else if name.starts_with("billiards_") {
                let args =
                    crate::billiards_cmd::BilliardsArgs { file: Some(path.clone()), ..Default::default() };
                crate::billiards_cmd::plan(&args).map(drop)
            } else {
                crate::cmd_run::plan(&path, &[], None, None)
                    .and_then(|plan| crate::cmd_run::load_start(&plan))
                    .map(drop)
            };
            if let Err(e) = loaded {
                panic!("{}: {e:#}", path.display());
            }
        }
    }
}
