//! `densest run FILE [--basis N] [--seeds S] [--set key=value] [--out DIR] [--json]`.
//!
//! Seeds run in parallel on rayon's threads, taking turns in short slices,
//! each with its own random stream derived from its number, so results do
//! not depend on the thread count or on how the runs were cut. Ctrl-C
//! stops every seed and still writes the best packing so far, marked as
//! interrupted.

use crate::packing_file::{PackingJson, write_atomic};
use crate::picture;
use crate::reference;
use crate::run_file::{RunPlan, is_shape_file, load_run, plan_for_shape};
use crate::shape_file::parse_sets;
use anyhow::{Result, bail};
use clap::Args;
use densest_asc::{Control, Neighbourhood, Observer, Outcome, Packing, Progress, SeedSearch};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Set by Ctrl-C.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Arguments of `densest run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Run file (`runs/*.toml`) or shape file (`shapes/*.toml`, run with defaults).
    file: PathBuf,
    /// Particles per cell (overrides the file).
    #[arg(long)]
    basis: Option<usize>,
    /// Number of seeds; seeds 1..=S run in parallel (overrides the file).
    #[arg(long)]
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
    /// Also write the best packing as a GSD file (HOOMD schema).
    #[arg(long, value_name = "FILE")]
    gsd: Option<PathBuf>,
    /// Skip the fine-tuning stage.
    #[arg(long)]
    no_fine_tune: bool,
    /// Skip the polishing stage (sequential linear programming).
    #[arg(long)]
    no_polish: bool,
}

/// One seed's result.
pub struct SeedResult {
    /// Seed number.
    pub seed: u64,
    /// The search outcome.
    pub outcome: Outcome,
    /// Time this seed ran on a core.
    pub elapsed: Duration,
    /// Seconds on a core until the best density came within each of
    /// [`TIMED_GAPS`] of the reference (`None`: never, or no reference).
    pub time_to_gap: [Option<f64>; 2],
}

/// Loads the plan from a run or shape file with the command-line overrides.
pub fn plan(
    file: &std::path::Path,
    sets: &[String],
    basis: Option<usize>,
    seeds: Option<u64>,
) -> Result<RunPlan> {
    let sets = parse_sets(sets)?;
    let mut plan = if is_shape_file(file)? { plan_for_shape(file, &sets)? } else { load_run(file, &sets)? };
    if !sets.is_empty() {
        // The file's reference belongs to its own parameters, not the overridden ones.
        plan.reference = reference::lookup(&plan.shape.family, &plan.shape.params)?.map(|e| e.id);
    }
    if let Some(b) = basis {
        plan.basis = b;
    }
    if let Some(s) = seeds {
        plan.seeds = s;
    }
    if plan.basis == 0 {
        bail!("{}: basis must be at least 1", file.display());
    }
    if plan.seeds == 0 {
        bail!("{}: seeds must be at least 1", file.display());
    }
    Ok(plan)
}

/// The plan's given start packing, checked against its basis size.
pub fn load_start(plan: &RunPlan) -> Result<Option<Packing>> {
    let Some(path) = &plan.start else { return Ok(None) };
    let (_, p) = crate::packing_file::read(path)?.to_packing(&path.display().to_string())?;
    if p.len() != plan.basis {
        bail!("{}: the start packing has {} particles but basis is {}", path.display(), p.len(), plan.basis);
    }
    Ok(Some(p))
}

/// Observer that feeds the progress bar and watches for Ctrl-C.
struct SeedObserver<'a> {
    bar: &'a ProgressBar,
    /// Best density and trial movements over all seeds, for the bar.
    shared: &'a Mutex<(f64, u64)>,
    /// This seed's trial movements already added to `shared`.
    counted: u64,
    started: Instant,
    shown: &'a AtomicBool,
    /// Reference density, for the times to reach it.
    reference: Option<f64>,
    /// Seconds on a core until the best density came within each gap.
    reached: [Option<f64>; 2],
    /// Time on a core before the current slice, and the slice's start.
    on_core: Duration,
    slice_started: Instant,
    /// Trial movements so far.
    trial_moves: u64,
}

/// The gaps below the reference density whose first crossing is timed.
pub const TIMED_GAPS: [f64; 2] = [1e-4, 1e-6];

/// How long a seed runs before its thread turns to the seed that is furthest
/// behind.
const SLICE: Duration = Duration::from_millis(5);

impl SeedObserver<'_> {
    /// Time on a core so far.
    fn on_core(&self) -> Duration {
        self.on_core + self.slice_started.elapsed()
    }
}

impl Observer for SeedObserver<'_> {
    fn cycle(&mut self, p: &Progress) -> Control {
        if INTERRUPTED.load(Ordering::Relaxed) {
            return Control::Stop;
        }
        self.trial_moves = p.trial_moves;
        if let Some(r) = self.reference {
            let on_core = self.on_core().as_secs_f64();
            for (slot, gap) in self.reached.iter_mut().zip(TIMED_GAPS) {
                if slot.is_none() && r - p.best_phi < gap {
                    *slot = Some(on_core);
                }
            }
        }
        if p.cycle.is_multiple_of(16) {
            let mut shared = self.shared.lock().expect("progress lock");
            let (best, moves) = &mut *shared;
            *best = best.max(p.best_phi);
            *moves += p.trial_moves - self.counted;
            self.counted = p.trial_moves;
            self.bar.set_message(format!("best φ {best:.9}, {:.1} M trial movements", *moves as f64 * 1e-6));
            if !self.shown.load(Ordering::Relaxed) && self.started.elapsed() > Duration::from_secs(1) {
                self.shown.store(true, Ordering::Relaxed);
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
            }
            self.bar.tick();
        }
        Control::Continue
    }
}

/// One seed between its slices.
struct SeedTask<'a> {
    search: SeedSearch<'a>,
    rng: ChaCha8Rng,
    observer: SeedObserver<'a>,
}

/// Runs every seed of the plan on rayon's threads. The seeds take turns: a
/// thread runs a seed for a slice, then turns to the seed with the fewest
/// trial movements, so seeds of unequal cost per movement finish together
/// and a slower core simply does fewer slices. Each seed's result depends
/// only on its own random stream, not on how its run was cut.
pub fn run_seeds(
    plan: &RunPlan,
    start: Option<&Packing>,
    reference: Option<f64>,
    bar: &ProgressBar,
) -> Vec<SeedResult> {
    let shared = Mutex::new((0.0, 0));
    let shown = AtomicBool::new(false);
    let started = Instant::now();
    let shape = &plan.shape.shape;
    let tasks: Vec<Mutex<SeedTask<'_>>> = (1..=plan.seeds)
        .map(|seed| {
            let search = match start {
                Some(p) => SeedSearch::from_start(shape, p.clone(), &plan.schedule),
                None => SeedSearch::from_random(shape, plan.basis, plan.start_density, &plan.schedule),
            };
            let observer = SeedObserver {
                bar,
                shared: &shared,
                counted: 0,
                started,
                shown: &shown,
                reference,
                reached: [None; 2],
                on_core: Duration::ZERO,
                slice_started: started,
                trial_moves: 0,
            };
            Mutex::new(SeedTask { search, rng: ChaCha8Rng::seed_from_u64(seed), observer })
        })
        .collect();
    // Seeds waiting for a thread, by (trial movements, seed).
    let waiting = Mutex::new((1..=plan.seeds).map(|seed| (0u64, seed)).collect::<BTreeSet<_>>());
    let results = Mutex::new(Vec::new());
    let worker = || {
        loop {
            // (The queue's lock must not be held while the seed runs.)
            let next = waiting.lock().expect("seed queue").pop_first();
            let Some((_, seed)) = next else { break };
            // Only the thread that took the seed from the queue locks it.
            let mut guard = tasks[(seed - 1) as usize].lock().expect("seed");
            let task = &mut *guard;
            let t0 = Instant::now();
            task.observer.slice_started = t0;
            let outcome = task.search.advance(&mut task.rng, &mut task.observer, || t0.elapsed() < SLICE);
            task.observer.on_core += t0.elapsed();
            let (elapsed, time_to_gap, moves) =
                (task.observer.on_core, task.observer.reached, task.observer.trial_moves);
            drop(guard);
            match outcome {
                Some(outcome) => {
                    bar.inc(1);
                    results.lock().expect("results").push(SeedResult { seed, outcome, elapsed, time_to_gap });
                }
                None => {
                    waiting.lock().expect("seed queue").insert((moves, seed));
                }
            }
        }
    };
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads() {
            scope.spawn(|_| worker());
        }
    });
    let mut results = results.into_inner().expect("results");
    results.sort_by_key(|r| r.seed);
    results
}

/// The best result: highest φ, lowest seed on ties.
pub fn best_of(results: &[SeedResult]) -> &SeedResult {
    results
        .iter()
        .reduce(|a, b| if b.outcome.phi > a.outcome.phi { b } else { a })
        .expect("at least one seed")
}

/// Installs the Ctrl-C handler once.
pub fn install_interrupt_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    });
}

/// A progress bar over seeds, drawn only once the run passes a second.
pub fn seed_bar(seeds: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(seeds), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] seeds {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar
}

/// Runs `densest run`.
pub fn run(args: RunArgs) -> Result<ExitCode> {
    let mut plan = plan(&args.file, &args.sets, args.basis, args.seeds)?;
    if args.no_fine_tune {
        plan.schedule.fine_tune = None;
    }
    if args.no_polish {
        plan.schedule.polish = None;
    }
    let start = load_start(&plan)?;
    let out_dir = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&plan.name));
    install_interrupt_handler();
    let t0 = Instant::now();
    let bar = seed_bar(plan.seeds);
    let reference = match &plan.reference {
        Some(id) => Some(reference::find(id)?),
        None => None,
    };
    let results = run_seeds(&plan, start.as_ref(), reference.as_ref().and_then(|e| e.value()), &bar);
    bar.finish_and_clear();
    let elapsed = t0.elapsed().as_secs_f64();
    let interrupted = INTERRUPTED.load(Ordering::SeqCst);
    let best = best_of(&results);
    let shape = &plan.shape.shape;
    // Every result is re-checked before it is reported.
    let near = Neighbourhood::new(&best.outcome.best, shape.circumradius());
    if near.any_overlap(shape) {
        bail!("internal error: the best packing (seed {}) has an overlap; please report this", best.seed);
    }
    let mut json =
        PackingJson::new(&best.outcome.best, shape, &plan.shape.family, &plan.shape.params, Some(best.seed));
    json.interrupted = interrupted || best.outcome.interrupted;
    write_outputs(&out_dir, &json, shape, &best.outcome.best)?;
    if let Some(gsd) = &args.gsd {
        crate::gsd_export::write(gsd, &json, shape)?;
    }
    if args.json {
        let runs: Vec<_> = results
            .iter()
            .map(|r| {
                serde_json::json!({
                    "seed": r.seed, "phi": r.outcome.phi, "elapsed_s": r.elapsed.as_secs_f64(),
                    "trial_moves": r.outcome.trial_moves, "cycles": r.outcome.cycles,
                    "seconds_to_gap_1e-4": r.time_to_gap[0], "seconds_to_gap_1e-6": r.time_to_gap[1],
                })
            })
            .collect();
        let reference = reference
            .as_ref()
            .and_then(|e| e.value().map(|v| serde_json::json!({"phi": v, "source": e.source, "id": e.id})));
        let out = serde_json::json!({
            "best": json, "runs": runs, "reference": reference, "elapsed_s": elapsed,
            "interrupted": json.interrupted, "out": out_dir,
        });
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!("{}: {} with N = {}, {} seeds", plan.name, shape.label(), plan.basis, plan.seeds);
        println!(
            "{:>6}  {:>14}  {:>9}  {:>12}  {:>11}  {:>11}",
            "seed", "phi", "seconds", "trial moves", "s to δ<1e-4", "s to δ<1e-6"
        );
        let secs = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.2}"));
        for r in &results {
            println!(
                "{:>6}  {:>14.10}  {:>9.2}  {:>12}  {:>11}  {:>11}",
                r.seed,
                r.outcome.phi,
                r.elapsed.as_secs_f64(),
                r.outcome.trial_moves,
                secs(r.time_to_gap[0]),
                secs(r.time_to_gap[1])
            );
        }
        print!("best: seed {} phi = {:.12}", best.seed, best.outcome.phi);
        if let Some((e, v)) = reference.as_ref().and_then(|e| e.value().map(|v| (e, v))) {
            print!("   reference {} = {:.12} (found − reference = {:+.3e})", e.id, v, best.outcome.phi - v);
        }
        println!();
        if json.interrupted {
            println!("interrupted: the packing written is the best found before the stop");
        }
        println!("wrote {}/best.json, best.svg, best.png ({elapsed:.1} s)", out_dir.display());
    }
    Ok(if json.interrupted { ExitCode::from(130) } else { ExitCode::SUCCESS })
}

/// Writes best.json, best.svg and best.png into `dir`.
pub fn write_outputs(
    dir: &std::path::Path,
    json: &PackingJson,
    shape: &densest_shapes::Shape,
    packing: &Packing,
) -> Result<()> {
    write_atomic(&dir.join("best.json"), serde_json::to_string_pretty(json)?.as_bytes())?;
    let caption = format!(
        "{}  N = {}  φ = {:.10}{}",
        shape.label(),
        packing.len(),
        json.phi,
        if json.interrupted { "  (interrupted)" } else { "" }
    );
    let svg = picture::svg(shape, packing, &caption);
    write_atomic(&dir.join("best.svg"), svg.as_bytes())?;
    write_atomic(&dir.join("best.png"), &picture::png(&svg)?)?;
    Ok(())
}
