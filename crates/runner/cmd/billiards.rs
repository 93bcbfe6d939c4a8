//! `densest billiards`: event-driven growing-disk packings (Lubachevsky,
//! Graham & Stillinger 1997).
//!
//! Seeds run in parallel through [`crate::seeds`]; seed `k` draws from
//! `ChaCha8Rng::seed_from_u64(k)`, so every seed's packing is the same
//! whatever the thread count. A run file (`runs/billiards_*.toml`) holds the
//! same options as the flags; flags given on the command line win. SIGINT
//! or SIGTERM stops every seed where it is; the best packing so far is
//! reported and written, marked as interrupted. `--gsd OUT.gsd
//! --trajectory WINDOWS` runs the best seed again to record its growth.

use crate::billiards_seeds::{best_of, seed_params, seed_results};
use crate::gsd_export::{DiskTrajectory, DiskTrajectoryFrame, write_disk_trajectory, write_disks};
use crate::input::billiards_file::{Options, Plan, plan};
use crate::output::{check_outputs, prepare_dir, write_atomic, write_result};
use crate::render::{self, disks};
use crate::seeds::{self, Bar};
use anyhow::{Context, Result, bail};
use clap::Args;
use densest::formats::billiards_json::{self, SeedResult};
use densest_billiards::{Disk, Observer, Packing, Progress, search};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest billiards`.
#[derive(Args, Debug, Default)]
pub struct BilliardsArgs {
    /// Run file (TOML) with the options below; flags override it.
    pub file: Option<PathBuf>,
    /// The run's options (flags win over the file).
    #[command(flatten)]
    pub options: Box<Options>,
    /// Skip the final polishing step.
    #[arg(long)]
    pub no_polish: bool,
    /// Deprecated: the size of the thread pool; use RAYON_NUM_THREADS, as
    /// for the other commands.
    #[arg(long, hide = true)]
    pub threads: Option<usize>,
    /// Write an SVG picture of the best packing here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write best.json, best.svg and best.png into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the best packing as a GSD file (HOOMD schema) here.
    #[arg(long, value_name = "OUT.gsd")]
    pub gsd: Option<PathBuf>,
    /// With --gsd: write the growth of the best packing's seed as a
    /// trajectory, a frame every WINDOWS windows of collisions (over all its
    /// runs) and the best packing last (the seed is run again after the search).
    #[arg(long, value_name = "WINDOWS", requires = "gsd", value_parser = clap::value_parser!(u64).range(1..))]
    pub trajectory: Option<u64>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Report progress on stderr.
    #[arg(long, short)]
    pub verbose: bool,
}

/// Runs the subcommand.
pub fn run(args: BilliardsArgs) -> Result<ExitCode> {
    let plan = plan(args.file.as_deref(), &args.options, args.no_polish)?;
    // Outputs that cannot be written are refused before the seeds run.
    if let Some(dir) = &args.out {
        prepare_dir(dir)?;
    }
    let outputs = output_paths(&args);
    check_outputs(
        &outputs.iter().map(PathBuf::as_path).collect::<Vec<_>>(),
        &[args.file.as_deref()].into_iter().flatten().collect::<Vec<_>>(),
    )?;
    seeds::install_stop_handler();
    let t0 = Instant::now();
    let bar = Bar::new(plan.seeds, "seeds");
    match args.threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(k) => seeds::ask_threads(k),
        None => {}
    }
    let results = seed_results(&plan, args.verbose, &bar);
    bar.finish();
    let interrupted = seeds::stop_requested();
    let results = results?;
    let best = best_of(&results)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let out = billiards_json::output(&results, best, plan.reference, elapsed, interrupted);
    let json = serde_json::to_string_pretty(&out)?;
    if args.json {
        println!("{json}");
    } else {
        for (r, run) in out.runs.iter().zip(&results) {
            println!(
                "seed {:>4}  E {:<6}  phi {:.12}  contacts {:>5}  rattlers {:>4}  collisions {:>11}  {:.2} s{}",
                r.seed,
                r.rate,
                r.phi,
                r.contacts,
                r.rattlers,
                r.collisions,
                r.elapsed_s,
                if r.polished { "" } else { "  (not polished)" }
            );
            let g = &run.grains;
            let rate = match (run.effective_rate, run.heating) {
                (Some(e), Some(h)) => format!("  effective E {e:.3e} (heating {h:.3})"),
                _ => String::new(),
            };
            println!(
                "           crystalline {:.3}  grains {:>4}  mean {:>7.1}  largest {:>5} ({:.3} of n){rate}",
                g.crystalline_fraction, g.grains, g.mean_size, g.largest, g.largest_fraction
            );
        }
        println!(
            "best: seed {}  phi {:.12}  ({} disks, {}, E = {})",
            out.best.seed, out.best.phi, out.best.n, best.packing.container, out.best.rate
        );
        let c = &out.confidence;
        let certified = match c.certified {
            Some(true) => "certified jammed by the contact LP",
            Some(false) => "NOT certified jammed: the contact LP finds a motion that grows the disks",
            None => "not certified (not polished)",
        };
        println!(
            "search: {} distinct packings in {} runs; {} of {} seeds reached the best; {certified}",
            c.distinct_packings, c.runs, c.seeds_at_best, c.seeds
        );
        if let Some(r) = plan.reference {
            println!("reference phi {r:.12}  difference {:+.3e}", out.best.phi - r);
        }
        if interrupted {
            println!("interrupted: the packings are the seeds' states at the stop");
        }
    }
    // Written after the table is printed, so a failed write loses no result.
    let trajectory = match args.trajectory {
        Some(every) if args.gsd.is_some() && !interrupted => replay(&plan, best, every)?,
        _ => None,
    };
    if args.trajectory.is_some() && trajectory.is_none() {
        eprintln!(
            "densest: stopped before the trajectory was replayed; the GSD file holds the best packing only"
        );
    }
    write_outputs(&args, &json, &best.packing, best.rate, trajectory.as_ref())?;
    Ok(if interrupted { seeds::stopped_exit_code() } else { ExitCode::SUCCESS })
}

/// Runs the best seed's search again, recording a frame every `every`
/// windows; `None` when a stop request ends the replay. A replay that does
/// not end at the seed's packing is an error.
fn replay(plan: &Plan, best: &SeedResult, every: u64) -> Result<Option<DiskTrajectory>> {
    let seed = best.seed;
    let bar = Bar::new(1, &format!("trajectory of seed {seed}"));
    let mut recorder =
        DiskRecorder { every, windows: 0, run: 1, last: 0, before: 0, frames: Vec::new(), bar: &bar };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let found = search(&seed_params(plan, seed), plan.restarts, &mut rng, &mut recorder)
        .with_context(|| format!("the trajectory's replay of seed {seed}"))?;
    bar.finish();
    if seeds::stop_requested() {
        return Ok(None);
    }
    if found.best.phi != best.packing.phi || found.collisions != best.packing.collisions {
        bail!(
            "internal error: the replay of seed {seed} ended at φ = {:.15} after {} collisions, not at φ = {:.15} \
             after {}; please report this",
            found.best.phi,
            found.collisions,
            best.packing.phi,
            best.packing.collisions
        );
    }
    let runs = found.run_phis.len() as u64;
    Ok(Some(DiskTrajectory { frames: recorder.frames, collisions: found.collisions, runs }))
}

/// Observer of a replay: keeps the disks of every `every`-th window (over
/// all runs of the seed) and watches the stop flag.
struct DiskRecorder<'a> {
    every: u64,
    /// Windows so far.
    windows: u64,
    /// The run now (1: the random start), its collisions at the last
    /// report, and the collisions of the runs before it.
    run: u64,
    last: u64,
    before: u64,
    frames: Vec<DiskTrajectoryFrame>,
    bar: &'a Bar,
}

impl Observer for DiskRecorder<'_> {
    fn progress(&mut self, p: &Progress) -> bool {
        if p.collisions < self.last {
            // A new run: the counter starts again.
            self.run += 1;
            self.before += self.last;
        }
        self.last = p.collisions;
        self.windows += 1;
        self.bar.message(format!("run {}: φ {:.9}, {} frames", self.run, p.phi, self.frames.len()));
        !seeds::stop_requested()
    }

    fn window(&mut self, p: &Progress, disks: &dyn Fn() -> Vec<Disk>) {
        if self.windows.is_multiple_of(self.every) {
            let collisions = self.before + p.collisions;
            self.frames.push(DiskTrajectoryFrame { disks: disks(), phi: p.phi, collisions, run: self.run });
        }
    }
}

/// The files `--out`, `--svg` and `--gsd` ask for, in the order
/// [`write_outputs`] writes them.
fn output_paths(args: &BilliardsArgs) -> Vec<PathBuf> {
    let names = ["best.json", "best.svg", "best.png", "best_grains.svg", "best_grains.png"];
    let in_out = args.out.iter().flat_map(|dir| names.map(|name| dir.join(name)));
    in_out.chain(args.svg.clone()).chain(args.gsd.clone()).collect()
}

/// Writes the files `--out`, `--svg` and `--gsd` ask for; best.json first
/// and through [`write_result`], so the result is kept somewhere when it
/// cannot be written.
fn write_outputs(
    args: &BilliardsArgs,
    json: &str,
    best: &Packing,
    rate: f64,
    trajectory: Option<&DiskTrajectory>,
) -> Result<()> {
    if let Some(dir) = &args.out {
        write_result(&dir.join("best.json"), json)?;
        let picture = disks::svg(best);
        write_atomic(&dir.join("best.svg"), picture.as_bytes())?;
        write_atomic(&dir.join("best.png"), &render::png(&picture)?)?;
        let grains = disks::grains_svg(best, rate);
        write_atomic(&dir.join("best_grains.svg"), grains.as_bytes())?;
        write_atomic(&dir.join("best_grains.png"), &render::png(&grains)?)?;
    }
    if let Some(path) = &args.svg {
        write_atomic(path, disks::svg(best).as_bytes())?;
    }
    match (&args.gsd, trajectory) {
        (Some(path), Some(t)) => write_disk_trajectory(path, best.container, &best.disks, best.phi, json, t)?,
        (Some(path), None) => write_disks(path, best.container, &best.disks, best.phi, json)?,
        (None, _) => {}
    }
    Ok(())
}
