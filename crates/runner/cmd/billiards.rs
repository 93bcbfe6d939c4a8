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

use crate::gsd_export::{DiskTrajectory, DiskTrajectoryFrame, write_disk_trajectory, write_disks};
use crate::input::billiards_file::{Options, Plan, plan};
use crate::output::{prepare_dir, write_atomic};
use crate::render::{self, disks};
use crate::seeds::{self, Bar, run_items};
use anyhow::{Context, Result, bail};
use clap::Args;
use densest_billiards::{
    ContactKind, Container, Disk, GrainThresholds, Grains, Observer, Packing, Params, Progress, RateMeter,
    StopReason, ladder_rate, search,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};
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

#[derive(Serialize)]
struct DiskOut {
    x: f64,
    y: f64,
    r: f64,
}

#[derive(Serialize)]
struct ContactOut {
    i: usize,
    /// Other disk, or null for a wall.
    j: Option<usize>,
    /// Wall index (flat walls in container order; the circle is 0), or null.
    wall: Option<usize>,
    gap: f64,
}

/// Grain statistics of one packing (see `densest_billiards::Packing::grains`).
#[derive(Serialize, Clone, Copy)]
struct GrainsOut {
    /// Fraction of the disks with |ψ6| above the threshold.
    crystalline_fraction: f64,
    /// Number of grains of at least `min_grain` disks.
    grains: usize,
    /// Mean size of those grains, in disks.
    mean_size: f64,
    /// Size of the largest grain, in disks.
    largest: usize,
    /// The largest grain over n.
    largest_fraction: f64,
}

/// The thresholds of the grain analysis, for the JSON reader.
#[derive(Serialize)]
struct GrainDefinition {
    /// Neighbours: centres closer than this many contact distances.
    neighbour_cutoff: f64,
    /// Fewest neighbours of a crystalline disk.
    min_neighbours: usize,
    /// |ψ6| a crystalline disk exceeds.
    psi6_threshold: f64,
    /// Largest misorientation of neighbours in one grain, degrees.
    angle_deg: f64,
    /// Fewest disks of a counted grain.
    min_grain: usize,
}

#[derive(Serialize)]
struct PackingOut {
    phi: f64,
    n: usize,
    container: String,
    aspect: Option<f64>,
    seed: u64,
    rate: f64,
    disks: Vec<DiskOut>,
    contacts: usize,
    rattlers: usize,
    rattler_ids: Vec<usize>,
    contact_list: Vec<ContactOut>,
    contact_tol: f64,
    min_noncontact_gap: f64,
    collisions: u64,
    elapsed_s: f64,
    polished: bool,
    /// Whether the contacts certify the packing as jammed (see `Packing::certified`).
    certified: Option<bool>,
    phi_dynamics: f64,
    stop: &'static str,
    grains: GrainsOut,
    /// Effective expansion rate over the ordering stretch (see `RateMeter`).
    effective_rate: Option<f64>,
    /// Mean r.m.s. speed over the ordering stretch, in units of the speed
    /// the velocities are rescaled to.
    heating: Option<f64>,
}

#[derive(Serialize)]
struct RunOut {
    seed: u64,
    /// The expansion rate of this seed's runs.
    rate: f64,
    phi: f64,
    /// The density of each of the seed's runs: the random start, then the restarts.
    run_phis: Vec<f64>,
    contacts: usize,
    rattlers: usize,
    collisions: u64,
    elapsed_s: f64,
    polished: bool,
    grains: GrainsOut,
    effective_rate: Option<f64>,
    heating: Option<f64>,
}

/// How sure the search is of its best packing.
#[derive(Serialize)]
struct Confidence {
    /// Distinct densities (to [`SAME_PACKING`]) among all runs of all seeds.
    distinct_packings: usize,
    /// Seeds whose densest packing is the best one (to [`SAME_PACKING`]).
    seeds_at_best: usize,
    /// Seeds run.
    seeds: usize,
    /// Runs over all seeds (random starts and restarts).
    runs: usize,
    /// Whether the polishing LP certifies the best packing as jammed.
    certified: Option<bool>,
}

/// Relative difference of density within which two packings count as the same.
const SAME_PACKING: f64 = 1e-9;

#[derive(Serialize)]
struct Output {
    best: PackingOut,
    confidence: Confidence,
    runs: Vec<RunOut>,
    reference: Option<f64>,
    elapsed_s: f64,
    grain_definition: GrainDefinition,
    /// Set when a signal stopped the seeds before they jammed.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    interrupted: bool,
}

struct Reporter<'a> {
    seed: u64,
    verbose: bool,
    meter: RateMeter,
    bar: &'a Bar,
    /// The seed's runs: the random start is run 1, each restart the next.
    run: usize,
    /// Runs of the seed's search (1 + restarts).
    runs: usize,
    /// Collisions at the last report (fewer at a report: a new run).
    last_collisions: u64,
}

impl Observer for Reporter<'_> {
    fn progress(&mut self, p: &Progress) -> bool {
        if seeds::stop_requested() {
            return false;
        }
        if p.collisions < self.last_collisions {
            self.run += 1;
        }
        self.last_collisions = p.collisions;
        self.bar.message(format!(
            "seed {} run {}/{}: φ {:.9}, {} collisions",
            self.seed, self.run, self.runs, p.phi, p.collisions
        ));
        let rate = self.meter.window(p);
        if self.verbose {
            let (e, heat) = rate.unwrap_or((f64::NAN, f64::NAN));
            eprintln!(
                "seed {} run {}: {} collisions, phi {:.12}, growth {:.2e}, t {:.4}, Z {:.3e}, E_eff {:.3e}, heating {:.3}",
                self.seed, self.run, p.collisions, p.phi, p.rel_growth, p.time, p.pressure, e, heat
            );
        }
        true
    }
}

/// One seed's outcome.
struct SeedResult {
    seed: u64,
    rate: f64,
    packing: Packing,
    run_phis: Vec<f64>,
    elapsed_s: f64,
    grains: GrainsOut,
    effective_rate: Option<f64>,
    heating: Option<f64>,
}

fn grain_stats(g: &Grains) -> GrainsOut {
    GrainsOut {
        crystalline_fraction: g.crystalline_fraction(),
        grains: g.sizes.len(),
        mean_size: g.mean_size(),
        largest: g.largest(),
        largest_fraction: g.largest_fraction(),
    }
}

fn grain_definition() -> GrainDefinition {
    let t = GrainThresholds::default();
    GrainDefinition {
        neighbour_cutoff: t.neighbour_cutoff,
        min_neighbours: t.min_neighbours,
        psi6_threshold: t.psi6,
        angle_deg: t.angle_deg,
        min_grain: t.min_grain,
    }
}

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Jammed => "jammed",
        StopReason::CollisionLimit => "collision limit",
        StopReason::Observer => "observer",
    }
}

fn to_out(r: &SeedResult) -> PackingOut {
    let p = &r.packing;
    let aspect = match p.container {
        Container::Torus { aspect } | Container::Strip { aspect } => Some(aspect),
        _ => None,
    };
    PackingOut {
        phi: p.phi,
        n: p.disks.len(),
        container: p.container.name().to_string(),
        aspect,
        seed: r.seed,
        rate: r.rate,
        disks: p.disks.iter().map(|d| DiskOut { x: d.x, y: d.y, r: d.r }).collect(),
        contacts: p.contacts.len(),
        rattlers: p.rattlers.len(),
        rattler_ids: p.rattlers.clone(),
        contact_list: p
            .contacts
            .iter()
            .map(|c| match c.kind {
                ContactKind::Pair { j, .. } => ContactOut { i: c.i, j: Some(j), wall: None, gap: c.gap },
                ContactKind::Wall { wall } => ContactOut { i: c.i, j: None, wall: Some(wall), gap: c.gap },
                ContactKind::Circle => ContactOut { i: c.i, j: None, wall: Some(0), gap: c.gap },
            })
            .collect(),
        contact_tol: p.contact_tol,
        min_noncontact_gap: p.min_noncontact_gap,
        collisions: p.collisions,
        elapsed_s: r.elapsed_s,
        polished: p.polished,
        certified: p.certified,
        phi_dynamics: p.phi_dynamics,
        stop: stop_name(p.stop),
        grains: r.grains,
        effective_rate: r.effective_rate,
        heating: r.heating,
    }
}

/// Runs the subcommand.
pub fn run(args: BilliardsArgs) -> Result<ExitCode> {
    let plan = plan(args.file.as_deref(), &args.options, args.no_polish)?;
    // Outputs that cannot be written are refused before the seeds run.
    if let Some(dir) = &args.out {
        prepare_dir(dir)?;
    }
    if let Some(path) = &args.svg {
        prepare_dir(path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new(".")))?;
        if path.is_dir() {
            bail!("--svg {}: is a directory", path.display());
        }
    }
    seeds::install_stop_handler();
    let t0 = Instant::now();
    let bar = Bar::new(plan.seeds, "seeds");
    let work = || seed_results(&plan, args.verbose, &bar);
    let results = match args.threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(k) => rayon::ThreadPoolBuilder::new().num_threads(k).build()?.install(work),
        None => work(),
    };
    bar.finish();
    let interrupted = seeds::stop_requested();
    let results = results?;
    let best = best_of(&results)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let out = Output {
        best: to_out(best),
        confidence: confidence(&results, &best.packing),
        runs: results
            .iter()
            .map(|r| RunOut {
                seed: r.seed,
                rate: r.rate,
                phi: r.packing.phi,
                run_phis: r.run_phis.clone(),
                contacts: r.packing.contacts.len(),
                rattlers: r.packing.rattlers.len(),
                collisions: r.packing.collisions,
                elapsed_s: r.elapsed_s,
                polished: r.packing.polished,
                grains: r.grains,
                effective_rate: r.effective_rate,
                heating: r.heating,
            })
            .collect(),
        reference: plan.reference,
        elapsed_s: elapsed,
        grain_definition: grain_definition(),
        interrupted,
    };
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

/// Every seed's search, in parallel; seeds stopped by a signal before they
/// started are left out.
fn seed_results(plan: &Plan, verbose: bool, bar: &Bar) -> Result<Vec<SeedResult>> {
    let seed_list: Vec<u64> = (0..plan.seeds).map(|k| plan.first_seed + k).collect();
    let results = run_items(&seed_list, bar, |&seed| -> Result<SeedResult> {
        let t = Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let meter = RateMeter::new(plan.params.container, plan.params.n);
        let runs = if plan.params.enlarge > 0.0 { 1 } else { 1 + plan.restarts.count };
        let mut rep = Reporter { seed, verbose, meter, bar, run: 1, runs, last_collisions: 0 };
        let params = seed_params(plan, seed);
        let found =
            search(&params, plan.restarts, &mut rng, &mut rep).with_context(|| format!("seed {seed}"))?;
        let elapsed_s = t.elapsed().as_secs_f64();
        let (effective_rate, heating) = rep.meter.summary();
        let packing = found.best;
        let grains = grain_stats(&packing.grains());
        Ok(SeedResult {
            seed,
            rate: params.rate,
            packing,
            run_phis: found.run_phis,
            elapsed_s,
            grains,
            effective_rate,
            heating,
        })
    });
    results.into_iter().flatten().collect()
}

/// The parameters of seed `seed`'s search: the plan's, at the seed's
/// rung of the rate ladder if the plan climbs it.
fn seed_params(plan: &Plan, seed: u64) -> Params {
    let mut params = plan.params.clone();
    if plan.ladder {
        params.rate = ladder_rate(seed);
    }
    params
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

/// The densest seed's result (the lowest seed among equals).
fn best_of(results: &[SeedResult]) -> Result<&SeedResult> {
    results
        .iter()
        .max_by(|a, b| a.packing.phi.total_cmp(&b.packing.phi).then(b.seed.cmp(&a.seed)))
        .context("no seed finished")
}

/// The best density of `plan`'s seeds, for `densest check`.
pub fn best_phi(plan: &Plan, bar: &Bar) -> Result<f64> {
    Ok(best_of(&seed_results(plan, false, bar)?)?.packing.phi)
}

/// The search's summary: distinct densities over every run, the seeds that
/// reached the best packing, and its certificate.
fn confidence(results: &[SeedResult], best: &Packing) -> Confidence {
    let mut phis: Vec<f64> = results.iter().flat_map(|r| r.run_phis.iter().copied()).collect();
    phis.sort_by(|a, b| b.total_cmp(a));
    let same = |a: f64, b: f64| (a - b).abs() <= SAME_PACKING * a.abs().max(b.abs());
    let distinct = phis.iter().enumerate().filter(|&(k, &p)| k == 0 || !same(phis[k - 1], p)).count();
    Confidence {
        distinct_packings: distinct,
        seeds_at_best: results.iter().filter(|r| same(r.packing.phi, best.phi)).count(),
        seeds: results.len(),
        runs: phis.len(),
        certified: best.certified,
    }
}

/// Writes the files `--out`, `--svg` and `--gsd` ask for.
fn write_outputs(
    args: &BilliardsArgs,
    json: &str,
    best: &Packing,
    rate: f64,
    trajectory: Option<&DiskTrajectory>,
) -> Result<()> {
    if let Some(dir) = &args.out {
        write_atomic(&dir.join("best.json"), json.as_bytes())?;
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
