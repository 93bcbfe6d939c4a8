//! `densest run FILE [--basis N|N,M,..|A-B] [--seeds S] [--set key=value] [--out DIR] [--json]
//! [--gsd OUT.gsd [--trajectory CYCLES]]`.
//!
//! Searches every seed at every basis size of the plan (a bare shape file:
//! N = 1…6; see [`crate::input::run_file`] for which sizes a run file and
//! `--basis` give) through [`crate::basis_sizes`], so results do not
//! depend on the thread count, and reports the densest packing over all
//! sizes with one table row per size. SIGINT (Ctrl-C) or SIGTERM stops
//! every seed and still writes the best packing so far, marked as
//! interrupted; the exit code is then 130 or 143. `--trajectory` replays
//! the best result's seed after the search to record its compression.

use crate::basis_sizes::{self, SizeBest, best_overall, size_bests};
use crate::gsd_export::{self, Trajectory, TrajectoryFrame};
use crate::input::numbers::{MAX_SEEDS, parse_sizes};
use crate::input::packing_file::PackingJson;
use crate::input::run_file::{RunPlan, load_start, plan, settings_json, start_particles};
use crate::output::{self, LockMode, write_packing};
use crate::reference::{self, Entry};
use crate::seeds::{self, AscTask, Bar, SeedResult};
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use densest_asc::{Control, Neighbourhood, Observer, Packing, Phase, Progress, Structure, supercell_starts};
use densest_shapes::CONTACT_TOLERANCE;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Run file (`runs/*.toml`) or shape file (`shapes/*.toml`, run with defaults).
    file: PathBuf,
    /// Particles per cell: one size, a list `1,2,4` or a range `1-8`; every
    /// divisor of them is searched too (overrides the file).
    #[arg(long, value_name = "SIZES", allow_negative_numbers = true)]
    basis: Option<String>,
    /// Number of seeds; seeds 1..=S run in parallel (overrides the file).
    #[arg(long, allow_negative_numbers = true, value_parser = seed_count)]
    seeds: Option<u64>,
    /// Override a shape parameter, e.g. `--set k=0.3`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Output directory for best.json, best.svg and best.png [default: out/<name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    json: bool,
    /// Start every seed from this packing (JSON or a GSD frame) instead of
    /// the file's start; it must be a packing of the run's shape. Its
    /// particle count is the basis size; `--basis` may give one multiple of
    /// it instead, searched alone from the start repeated as a supercell.
    #[arg(long, value_name = "PACKING")]
    start: Option<PathBuf>,
    /// Also write the best packing as a GSD file (HOOMD schema).
    #[arg(long, value_name = "FILE")]
    gsd: Option<PathBuf>,
    /// With --gsd: write the compression of the best packing's seed as a
    /// trajectory, a frame every CYCLES cycles and the best packing last
    /// (the seed's search is run again, on one thread, after the search).
    #[arg(long, value_name = "CYCLES", requires = "gsd", allow_negative_numbers = true, value_parser = clap::value_parser!(u64).range(1..))]
    trajectory: Option<u64>,
    /// Skip the fine-tuning stage.
    #[arg(long)]
    no_fine_tune: bool,
    /// Skip the polishing stage (sequential linear programming).
    #[arg(long)]
    no_polish: bool,
}

/// Why a run's `--out` directory is refused when another run holds it.
const RUN_BUSY: &str = "another densest run is writing in this directory; wait for it or give another --out";

/// Parses a seed count (`--seeds`): a whole number, at least 1. Negative
/// numbers reach it as values, so that `--seeds -1` is told what a seed
/// count is rather than to write `-- -1`.
pub fn seed_count(text: &str) -> std::result::Result<u64, String> {
    match text.parse::<i128>() {
        Ok(n) if n > i128::from(MAX_SEEDS) => Err(format!("seeds = {n}: at most {MAX_SEEDS}")),
        Ok(n) if n >= 1 => Ok(n as u64),
        Ok(n) => Err(format!("{n} seeds: the seed count must be at least 1")),
        Err(_) => Err(format!("{text:?} is not a whole number of seeds (at least 1)")),
    }
}

/// Runs `densest run`.
pub fn run(args: RunArgs) -> Result<ExitCode> {
    // With --start, --basis is one size, taken as it is (no divisors).
    let basis = if args.start.is_some() { None } else { args.basis.as_deref() };
    let mut plan = plan(&args.file, &args.sets, basis, args.seeds)?;
    if let Some(path) = &args.start {
        plan.start = Some(path.clone());
        let sizes =
            args.basis.as_deref().map(parse_sizes).transpose().map_err(|e| anyhow!("--basis: {e}"))?;
        plan.basis = match sizes.as_deref() {
            None => start_particles(path)?,
            Some(&[n]) => n,
            Some(sizes) => bail!(
                "--start fixes the basis size: --basis takes one size with it (the start's particle count or a \
                 multiple of it), not {} ({sizes:?})",
                sizes.len()
            ),
        };
        plan.sizes = vec![plan.basis];
    }
    if args.no_fine_tune {
        plan.schedule.fine_tune = None;
    }
    if args.no_polish {
        plan.schedule.polish = None;
    }
    let start = load_start(&plan)?;
    let out_dir = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&plan.name));
    output::prepare_dir(&out_dir)?;
    let _lock = output::lock_dir(&out_dir, LockMode::Exclusive, RUN_BUSY)?;
    let files = output::packing_files(&out_dir);
    let outputs: Vec<&Path> = files.iter().map(PathBuf::as_path).chain(args.gsd.as_deref()).collect();
    let inputs: Vec<&Path> = std::iter::once(args.file.as_path()).chain(args.start.as_deref()).collect();
    output::check_outputs(&outputs, &inputs)?;
    seeds::install_stop_handler();
    let t0 = Instant::now();
    let bar = Bar::new(basis_sizes::task_count(&plan), "searches");
    let reference = match &plan.reference {
        Some(id) => Some(reference::find(id)?),
        None => None,
    };
    let results =
        basis_sizes::search(&plan, start.as_ref(), reference.as_ref().and_then(|e| e.value()), &bar);
    bar.finish();
    let elapsed = t0.elapsed().as_secs_f64();
    let interrupted = seeds::stop_requested();
    if results.is_empty() {
        eprintln!("densest: stopped before any search ran; nothing written");
        return Ok(seeds::stopped_exit_code());
    }
    let best = best_overall(&results);
    let shape = &plan.shape.shape;
    let sizes = size_bests(shape, &results);
    // Every result is re-checked before it is reported.
    let near = Neighbourhood::new(&best.outcome.best, shape.circumradius());
    if near.any_overlap(shape) {
        bail!("internal error: the best packing (seed {}) has an overlap; please report this", best.seed);
    }
    let mut json =
        PackingJson::new(&best.outcome.best, shape, &plan.shape.family, &plan.shape.params, Some(best.seed));
    json.interrupted = interrupted || best.outcome.interrupted;
    json.settings = Some(settings_json(&plan));
    // A failed write still reports what was found, then the error; the
    // GSD file is written even when best.json was not.
    let written = write_packing(&out_dir, &json, shape, &best.outcome.best);
    let gsd_written = match &args.gsd {
        Some(gsd) => (|| {
            let trajectory = match args.trajectory {
                Some(every) if !json.interrupted => replay(&plan, start.as_ref(), &results, best, every)?,
                _ => None,
            };
            match &trajectory {
                Some(trajectory) => gsd_export::write_trajectory(gsd, &json, shape, trajectory),
                None => {
                    if args.trajectory.is_some() {
                        eprintln!(
                            "densest: stopped before the trajectory was replayed; {} holds the best packing only",
                            gsd.display()
                        );
                    }
                    gsd_export::write(gsd, &json, shape)
                }
            }
        })()
        .with_context(|| format!("{} was not written", gsd.display())),
        None => Ok(()),
    };
    if args.json {
        let runs: Vec<_> = results
            .iter()
            .map(|r| {
                serde_json::json!({
                    "seed": r.seed, "basis": r.basis, "phi": r.outcome.phi, "elapsed_s": r.elapsed.as_secs_f64(),
                    "trial_moves": r.outcome.trial_moves, "cycles": r.outcome.cycles,
                    "seconds_to_gap_1e-4": r.time_to_gap[0], "seconds_to_gap_1e-6": r.time_to_gap[1],
                    "unconverged": r.unconverged.map(|l| serde_json::json!({
                        "stage": stage_name(l.phase), "max_cycles": l.max_cycles, "rise": l.rise,
                        "window": l.window, "tolerance": l.tolerance,
                    })),
                })
            })
            .collect();
        let reference = reference
            .as_ref()
            .and_then(|e| e.value().map(|v| serde_json::json!({"phi": v, "source": e.source, "id": e.id})));
        let sizes: Vec<_> = sizes
            .iter()
            .map(|s| {
                serde_json::json!({
                    "basis": s.best.basis, "phi": s.best.outcome.phi, "seed": s.best.seed,
                    "primitive_basis": s.structure.primitive_basis, "group": s.structure.group.name(),
                    "certified": s.structure.certified, "elapsed_s": s.seconds,
                })
            })
            .collect();
        let out = serde_json::json!({
            "best": json, "runs": runs, "sizes": sizes, "reference": reference, "elapsed_s": elapsed,
            "interrupted": json.interrupted, "out": out_dir,
        });
        println!("{}", serde_json::to_string(&out)?);
    } else {
        print_table(&plan.name, shape.label(), &plan.sizes, plan.seeds, &results, &sizes);
        let overall =
            sizes.iter().find(|s| std::ptr::eq(s.best, best)).expect("the best is some size's best");
        print!(
            "best: N = {}, seed {}, phi = {:.12}, {}",
            best.basis,
            best.seed,
            best.outcome.phi,
            describe(&overall.structure)
        );
        println!();
        if let Some(e) = &reference {
            print_reference(e, best.outcome.phi);
        }
        print_cycle_limits(&sizes);
        if json.interrupted {
            println!("interrupted: the packing written is the best found before the stop");
        }
        if written.is_ok() {
            println!("wrote {}/best.json, best.svg, best.png ({elapsed:.1} s)", out_dir.display());
        }
    }
    let failed: Vec<String> =
        [written, gsd_written].into_iter().filter_map(|r| r.err()).map(|e| format!("{e:#}")).collect();
    if !failed.is_empty() {
        bail!(
            "the best packing (φ = {:.12}, N = {}, seed {}) was found, but {}",
            best.outcome.phi,
            best.basis,
            best.seed,
            failed.join("; and ")
        );
    }
    Ok(if json.interrupted || seeds::stop_requested() {
        seeds::stopped_exit_code()
    } else {
        ExitCode::SUCCESS
    })
}

/// Runs the best result's search again (its seed at its basis size, from
/// the same start or supercell starts) recording a frame every `every`
/// cycles; `None` when a stop request ends the replay. A replay that does
/// not end at the result's density is an error.
fn replay(
    plan: &RunPlan,
    start: Option<&Packing>,
    results: &[SeedResult],
    best: &SeedResult,
    every: u64,
) -> Result<Option<Trajectory>> {
    let n = best.basis;
    // The best packings of the smaller sizes, as the search gave them to size n.
    let bests: Vec<(usize, Packing)> = basis_sizes::best_per_size(results)
        .into_iter()
        .filter(|r| r.basis < n)
        .map(|r| (r.basis, r.outcome.best.clone()))
        .collect();
    let task = AscTask { seed: best.seed, basis: n, starts: supercell_starts(&bests, n) };
    let bar = Bar::new(1, &format!("trajectory of seed {} at N = {n}", best.seed));
    let mut recorder = Recorder { every, cycles: 0, frames: Vec::new(), bar: &bar };
    let outcome = seeds::replay_asc_task(plan, start, task, &mut recorder);
    bar.finish();
    if outcome.interrupted {
        return Ok(None);
    }
    if outcome.phi != best.outcome.phi || recorder.cycles != outcome.cycles as u64 {
        bail!(
            "internal error: the replay of seed {} at N = {n} ended at φ = {:.15} after {} cycles, not at φ = {:.15} \
             after {}; please report this",
            best.seed,
            outcome.phi,
            recorder.cycles,
            best.outcome.phi,
            best.outcome.cycles
        );
    }
    Ok(Some(Trajectory { frames: recorder.frames, cycles: recorder.cycles }))
}

/// Observer of a replay: keeps the packing of every `every`-th search
/// cycle (polishing steps are not cycles) and watches the stop flag.
struct Recorder<'a> {
    every: u64,
    /// Search cycles so far.
    cycles: u64,
    frames: Vec<TrajectoryFrame>,
    bar: &'a Bar,
}

impl Observer for Recorder<'_> {
    fn cycle(&mut self, p: &Progress<'_>) -> Control {
        if seeds::stop_requested() {
            return Control::Stop;
        }
        if p.phase == Phase::Polish {
            return Control::Continue;
        }
        self.cycles += 1;
        if self.cycles.is_multiple_of(self.every) {
            self.frames.push(TrajectoryFrame {
                packing: p.packing.clone(),
                cycle: self.cycles,
                phase: p.phase,
            });
        }
        if self.cycles.is_multiple_of(64) {
            self.bar.message(format!("{} cycles, {} frames, φ {:.9}", self.cycles, self.frames.len(), p.phi));
        }
        Control::Continue
    }
}

/// Slack above a reference optimum that contacts accepted at the touching
/// tolerance explain: each contact may interpenetrate by up to
/// [`CONTACT_TOLERANCE`] of the circumradius, which lets the cell shrink
/// by about as much relative to its size, so φ rises by a few times that.
const TOUCHING_SLACK: f64 = 10.0 * CONTACT_TOLERANCE;

/// The reference line: its value, where it is published and how the best
/// density compares, with the reason when it lies just above an optimum.
fn print_reference(e: &Entry, found: f64) {
    let Some(v) = e.value() else { return };
    let source = e.source.as_deref().unwrap_or("no source given");
    println!("reference: phi = {v:.12}, {source} (seed tables: {})", e.id);
    let diff = found - v;
    print!("found − reference = {diff:+.3e}");
    if diff > 0.0 && diff <= TOUCHING_SLACK {
        print!(
            " (above it by less than the touching tolerance allows: particles count as touching when they \
             interpenetrate by less than {CONTACT_TOLERANCE:e} of their circumradius)"
        );
    }
    println!();
}

/// A note for every size whose best seed had a stage end at its cycle
/// limit before it converged: a larger limit may find a denser packing.
fn print_cycle_limits(rows: &[SizeBest<'_>]) {
    for row in rows {
        let Some(limit) = row.best.unconverged else { continue };
        let stage = stage_name(limit.phase);
        println!(
            "note: N = {}, seed {}: the {stage} stage ended at its limit of {} cycles, not converged \
             (best φ rose by {:.1e} over its last {} cycles; converged is ≤ {:.0e}): raise [{stage}] \
             max_cycles in the run file for a denser packing",
            row.best.basis, row.best.seed, limit.max_cycles, limit.rise, limit.window, limit.tolerance
        );
    }
}

/// A stage's table name in a run file (`[main]`, `[fine_tune]`).
fn stage_name(phase: Phase) -> &'static str {
    if phase == Phase::FineTune { "fine_tune" } else { "main" }
}

/// A structure in a few words: primitive basis, plane group, certificate.
fn describe(s: &Structure) -> String {
    format!(
        "primitive basis {}, {}, {}",
        s.primitive_basis,
        s.group.name(),
        if s.certified { "certified jammed" } else { "not certified" }
    )
}

/// The table: every seed for a one-size search, then one row per size.
fn print_table(
    name: &str,
    label: &str,
    sizes: &[usize],
    seeds: u64,
    results: &[SeedResult],
    rows: &[SizeBest<'_>],
) {
    let list = sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ");
    // The label follows --set; the run's name (its file) names the output.
    let title = if label == name { label.to_string() } else { format!("{label} ({name})") };
    println!("{title} with N = {list}, {seeds} seeds");
    if let [n] = sizes {
        println!(
            "{:>6}  {:>14}  {:>9}  {:>12}  {:>15}  {:>15}",
            "seed", "phi", "CPU s", "trial moves", "CPU s to δ<1e-4", "CPU s to δ<1e-6"
        );
        let secs = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.2}"));
        for r in results.iter().filter(|r| r.basis == *n) {
            println!(
                "{:>6}  {:>14.10}  {:>9.2}  {:>12}  {:>15}  {:>15}",
                r.seed,
                r.outcome.phi,
                r.elapsed.as_secs_f64(),
                r.outcome.trial_moves,
                secs(r.time_to_gap[0]),
                secs(r.time_to_gap[1])
            );
        }
    }
    println!(
        "{:>3}  {:>14}  {:>4}  {:>9}  {:>5}  {:>9}  {:>9}",
        "N", "best phi", "seed", "primitive", "group", "certified", "CPU s"
    );
    for row in rows {
        let s = &row.structure;
        let note = if s.primitive_basis < row.best.basis {
            format!("  (a {}-particle packing)", s.primitive_basis)
        } else {
            String::new()
        };
        println!(
            "{:>3}  {:>14.10}  {:>4}  {:>9}  {:>5}  {:>9}  {:>9.1}{note}",
            row.best.basis,
            row.best.outcome.phi,
            row.best.seed,
            s.primitive_basis,
            s.group.name(),
            if s.certified { "yes" } else { "no" },
            row.seconds
        );
    }
}
