//! `densest`: densest packings of hard particles from the command line.
//!
//! `main` only parses arguments and turns errors into a message and an exit
//! code; each subcommand lives in its own module under `cmd/`, except the
//! two that describe the command line itself (`completions`, `man`).
//! `println!` and its kin are [`console`]'s throughout (declared first, they
//! shadow the standard ones), so no write on stdout or stderr can panic.

#[macro_use]
mod console;
mod basis_sizes;
mod billiards_seeds;
mod cmd;
mod data;
mod input;
mod output;
mod reference;
mod render;
mod seeds;

use clap::{CommandFactory, Parser, Subcommand};
use cmd::{billiards, check, convert, lattice, overlap, run, shape, sweep, verify};
use densest::formats::gsd_export;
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
    Shape(shape::ShapeArgs),
    /// Densest periodic packing search (ASC) from a run or shape file.
    Run(run::RunArgs),
    /// Parameter sweep: one run per point, resumable, CSV and plots; or a row workspace.
    Sweep(sweep::SweepArgs),
    /// Run reference cases and compare with tabulated densities.
    Check(check::CheckArgs),
    /// Re-check a packing file: overlaps, φ, contacts, smallest other gap.
    Verify(verify::VerifyArgs),
    /// Write a packing file as GSD (HOOMD schema) for OVITO and HOOMD-blue.
    Convert(convert::ConvertArgs),
    /// Overlap test of two shapes on a file of poses.
    Overlap(overlap::OverlapArgs),
    /// Densest packing of one aligned body per site of a fixed lattice.
    Lattice(lattice::LatticeArgs),
    /// Event-driven growing-disk packings.
    Billiards(Box<billiards::BilliardsArgs>),
    /// Print a shell completion script (e.g. `densest completions bash > /etc/bash_completion.d/densest`).
    Completions {
        /// The shell to complete for.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff; `densest man > densest.1; man ./densest.1`).
    Man {
        /// A subcommand's page instead (`densest man run` is densest-run(1)).
        subcommand: Option<String>,
    },
}

/// Writes the completion script for `shell` on stdout.
fn completions(shell: clap_complete::Shell) -> anyhow::Result<ExitCode> {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "densest", &mut script);
    print_bytes(&script)
}

/// Writes a manual page (roff) on stdout: `densest`'s own (its subcommands
/// listed), or with `subcommand` the page `densest-SUBCOMMAND` with all its
/// options.
fn man(subcommand: Option<String>) -> anyhow::Result<ExitCode> {
    let top = Cli::command();
    let page = match subcommand {
        None => top,
        Some(name) => {
            let Some(sub) = top.find_subcommand(&name).cloned() else {
                let names: Vec<&str> = top.get_subcommands().map(|c| c.get_name()).collect();
                anyhow::bail!("man {name}: no such subcommand (one of {})", names.join(", "));
            };
            let title = format!("densest-{name}");
            sub.name(title.clone()).bin_name(title)
        }
    };
    let mut out = Vec::new();
    clap_mangen::Man::new(page).render(&mut out)?;
    print_bytes(&out)
}

/// Writes `bytes` on stdout (see [`console::write_bytes`]).
fn print_bytes(bytes: &[u8]) -> anyhow::Result<ExitCode> {
    console::write_bytes(bytes);
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Shape(args) => shape::run(args),
        Command::Overlap(args) => overlap::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Run(args) => run::run(args),
        Command::Verify(args) => verify::run(args),
        Command::Check(args) => check::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Lattice(args) => lattice::run(args),
        Command::Billiards(args) => billiards::run(*args),
        Command::Completions { shell } => completions(shell),
        Command::Man { subcommand } => man(subcommand),
    };
    let code = match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("densest: error: {e:#}");
            ExitCode::from(2)
        }
    };
    match console::finish() {
        Some(e) => {
            eprintln!("densest: error: cannot write to stdout: {e}");
            ExitCode::from(2)
        }
        None => code,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn completions_and_man_pages_render_for_every_shell_and_subcommand() {
        use clap::ValueEnum;
        for shell in clap_complete::Shell::value_variants() {
            let mut script = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "densest", &mut script);
            let text = String::from_utf8(script).unwrap();
            assert!(
                text.contains("densest") && text.contains("billiards") && text.contains("gsd"),
                "{shell}"
            );
        }
        let mut page = Vec::new();
        clap_mangen::Man::new(Cli::command()).render(&mut page).unwrap();
        let page = String::from_utf8(page).unwrap();
        assert!(page.contains(".TH densest 1") && page.contains("convert"), "{page}");
        for sub in Cli::command().get_subcommands() {
            let mut page = Vec::new();
            let title = format!("densest-{}", sub.get_name());
            clap_mangen::Man::new(sub.clone().name(title.clone())).render(&mut page).unwrap();
            assert!(String::from_utf8(page).unwrap().contains(&format!(".TH {title} 1")), "{title}");
        }
    }
}
