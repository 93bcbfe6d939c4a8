//! Measures what each part of the search over basis sizes buys.
//!
//! `cargo run --release -p densest-asc --example basis_search -- SHAPE [PARAM] [OPTIONS]`
//!
//! SHAPE PARAM is a family and its parameter: `regular_polygon n=5`,
//! `fat_cross w=0.55`, `curved_triangle k=0.7` (`k=reuleaux` for 1/√3),
//! `moon k=-0.5`. Seeds `1..=S` search `N = 1, 2, …, Nmax` in phases, as
//! the runner does: every seed at `N` also quenches from the supercells of
//! the best packing (over seeds) at every proper divisor of `N`; the seeds
//! of one phase run in parallel. The schedule is the runner's default for a
//! bare shape file (start density 0.2, [`Schedule::default`]).
//!
//! Options: `--seeds S` (4), `--nmax N` (6), `--no-supercells` (random
//! starts only), `--starts KIND` (`random`, `inverted_pairs`,
//! `inverted_lattice`, `alternate`, `spread`; default `random`),
//! `--quenches Q` (8), `--scaled-quenches` (`Q · N / 2` quenches at `N ≥ 2`),
//! `--csv FILE` (append one row per seed and `N`).
//!
//! Prints one block per `N`: the best φ, its seed, every seed's φ and
//! seconds, and the structure of the best packing.

use densest_asc::{
    Packing, Schedule, SeedSearch, Silent, StartKind, StructureTolerances, structure, supercell_starts,
};
use densest_shapes::{Shape, families};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::io::Write;
use std::time::Instant;

/// The runner's start density for a bare shape file.
const START_DENSITY: f64 = 0.2;

/// What to measure, from the command line.
struct Options {
    shape: Shape,
    /// The shape as given on the command line (for the CSV).
    shape_name: String,
    seeds: u64,
    nmax: usize,
    supercells: bool,
    starts: StartKind,
    starts_name: String,
    quenches: usize,
    scaled_quenches: bool,
    csv: Option<String>,
}

/// One seed's result at one `N`.
struct SeedResult {
    seed: u64,
    phi: f64,
    seconds: f64,
    best: Packing,
}

fn main() {
    let opts = match parse(std::env::args().skip(1).collect()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("basis_search: {e}");
            std::process::exit(2);
        }
    };
    let mut csv = opts.csv.as_ref().map(|path| {
        let new = !std::path::Path::new(path).exists();
        let mut file =
            std::fs::OpenOptions::new().create(true).append(true).open(path).expect("open the CSV");
        if new {
            writeln!(file, "shape,supercells,starts,quenches,n,seed,phi,seconds").expect("write the CSV");
        }
        file
    });
    println!(
        "{}: seeds 1..={}, supercells {}, starts {}, quenches {}{}",
        opts.shape_name,
        opts.seeds,
        if opts.supercells { "on" } else { "off" },
        opts.starts_name,
        opts.quenches,
        if opts.scaled_quenches { " x N/2" } else { "" }
    );
    let mut bests: Vec<(usize, Packing)> = Vec::new();
    for n in 1..=opts.nmax {
        let starts = if opts.supercells { supercell_starts(&bests, n) } else { Vec::new() };
        let quenches = if opts.scaled_quenches {
            (opts.quenches * n).div_ceil(2).max(opts.quenches)
        } else {
            opts.quenches
        };
        let schedule = Schedule { quenches, starts: opts.starts, ..Schedule::default() };
        let phase = Instant::now();
        let results: Vec<SeedResult> = (1..=opts.seeds)
            .into_par_iter()
            .map(|seed| {
                let clock = Instant::now();
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let search = SeedSearch::from_random_with_starts(
                    &opts.shape,
                    n,
                    START_DENSITY,
                    &schedule,
                    starts.clone(),
                );
                let out = search.run(&mut rng, &mut Silent);
                SeedResult { seed, phi: out.phi, seconds: clock.elapsed().as_secs_f64(), best: out.best }
            })
            .collect();
        let wall = phase.elapsed().as_secs_f64();
        let best = results.iter().max_by(|a, b| a.phi.total_cmp(&b.phi)).expect("at least one seed");
        let s = structure(&opts.shape, &best.best, &StructureTolerances::default());
        println!(
            "N={n}  best {:.7} (seed {})  {} starts  {:.1} s wall  primitive {} {} {}",
            best.phi,
            best.seed,
            starts.len(),
            wall,
            s.primitive_basis,
            s.group.name(),
            if s.certified { "certified" } else { "not certified" }
        );
        for r in &results {
            println!("    seed {}  {:.7}  {:6.1} s", r.seed, r.phi, r.seconds);
            if let Some(file) = csv.as_mut() {
                // One write per row, so that runs appending to the same file
                // concurrently do not interleave within a row.
                let row = format!(
                    "{},{},{},{},{n},{},{:.10},{:.2}\n",
                    opts.shape_name, opts.supercells, opts.starts_name, quenches, r.seed, r.phi, r.seconds
                );
                file.write_all(row.as_bytes()).expect("write the CSV");
            }
        }
        bests.push((n, best.best.clone()));
    }
}

/// Reads the command line (see the module doc).
fn parse(args: Vec<String>) -> Result<Options, String> {
    let mut it = args.into_iter();
    let family = it.next().ok_or("no shape given")?;
    let mut opts_args = Vec::new();
    let mut param = None;
    for a in it.by_ref() {
        if a.starts_with("--") {
            opts_args.push(a);
            break;
        }
        param = Some(a);
    }
    opts_args.extend(it);
    let value = |p: &Option<String>| -> Result<String, String> {
        let p = p.as_ref().ok_or(format!("{family} needs a parameter"))?;
        Ok(p.split_once('=').map_or(p.as_str(), |(_, v)| v).to_string())
    };
    let number = |v: &str| v.parse::<f64>().map_err(|e| format!("{v}: {e}"));
    let shape = match family.as_str() {
        "regular_polygon" => {
            let n = value(&param)?.parse::<usize>().map_err(|e| e.to_string())?;
            families::regular_polygon(n)
        }
        "fat_cross" => families::fat_cross(number(&value(&param)?)?),
        "curved_triangle" => {
            let v = value(&param)?;
            families::curved_triangle(if v == "reuleaux" { 1.0 / 3f64.sqrt() } else { number(&v)? })
        }
        "moon" => families::moon(number(&value(&param)?)?),
        other => return Err(format!("unknown family {other}")),
    }
    .map_err(|e| e.to_string())?;
    let shape_name = format!("{family} {}", param.unwrap_or_default());
    let mut opts = Options {
        shape,
        shape_name,
        seeds: 4,
        nmax: 6,
        supercells: true,
        starts: StartKind::Random,
        starts_name: "random".into(),
        quenches: Schedule::default().quenches,
        scaled_quenches: false,
        csv: None,
    };
    let mut it = opts_args.into_iter();
    while let Some(flag) = it.next() {
        let mut arg = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--seeds" => opts.seeds = arg()?.parse().map_err(|e| format!("--seeds: {e}"))?,
            "--nmax" => opts.nmax = arg()?.parse().map_err(|e| format!("--nmax: {e}"))?,
            "--quenches" => opts.quenches = arg()?.parse().map_err(|e| format!("--quenches: {e}"))?,
            "--no-supercells" => opts.supercells = false,
            "--scaled-quenches" => opts.scaled_quenches = true,
            "--csv" => opts.csv = Some(arg()?),
            "--starts" => {
                let name = arg()?;
                opts.starts = match name.as_str() {
                    "random" => StartKind::Random,
                    "inverted_pairs" => StartKind::InvertedPairs,
                    "inverted_lattice" => StartKind::InvertedLattice,
                    "alternate" => StartKind::Alternate,
                    "spread" => StartKind::Spread,
                    other => return Err(format!("unknown start kind {other}")),
                };
                opts.starts_name = name;
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    Ok(opts)
}
