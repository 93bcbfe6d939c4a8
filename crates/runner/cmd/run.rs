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
use crate::input::numbers::parse_sizes;
use crate::input::packing_file::PackingJson;
use crate::input::run_file::{RunPlan, load_start, plan, settings_json, start_particles};
use crate::output::{self, write_packing};
use crate::reference;
use crate::seeds::{self, AscTask, Bar, SeedResult};
use anyhow::{Result, anyhow, bail};
use clap::Args;
use densest_asc::{Control, Neighbourhood, Observer, Packing, Phase, Progress, Structure, supercell_starts};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Run file (`runs/*.toml`) or shape file (`shapes/*.toml`, run with defaults).
    file: PathBuf,
    /// Particles per cell: one size, a list `1,2,4` or a range `1-8`; every
    /// divisor of them is searched too (overrides the file).
    #[arg(long, value_name = "SIZES")]
    basis: Option<String>,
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
    #[arg(long, value_name = "CYCLES", requires = "gsd", value_parser = clap::value_parser!(u64).range(1..))]
    trajectory: Option<u64>,
    /// Skip the fine-tuning stage.
    #[arg(long)]
    no_fine_tune: bool,
    /// Skip the polishing stage (sequential linear programming).
    #[arg(long)]
    no_polish: bool,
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
    // A failed write still reports what was found, then the error.
    let written = write_packing(&out_dir, &json, shape, &best.outcome.best).and_then(|()| match &args.gsd {
        Some(gsd) => {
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
        }
        None => Ok(()),
    });
    if args.json {
        let runs: Vec<_> = results
            .iter()
            .map(|r| {
                serde_json::json!({
                    "seed": r.seed, "basis": r.basis, "phi": r.outcome.phi, "elapsed_s": r.elapsed.as_secs_f64(),
                    "trial_moves": r.outcome.trial_moves, "cycles": r.outcome.cycles,
                    "seconds_to_gap_1e-4": r.time_to_gap[0], "seconds_to_gap_1e-6": r.time_to_gap[1],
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
        if let Some((e, v)) = reference.as_ref().and_then(|e| e.value().map(|v| (e, v))) {
            print!("   reference {} = {:.12} (found − reference = {:+.3e})", e.id, v, best.outcome.phi - v);
        }
        println!();
        if json.interrupted {
            println!("interrupted: the packing written is the best found before the stop");
        }
        if written.is_ok() {
            println!("wrote {}/best.json, best.svg, best.png ({elapsed:.1} s)", out_dir.display());
        }
    }
    written.map_err(|e| {
        e.context(format!(
            "the best packing (φ = {:.12}, N = {}, seed {}) was found but not written",
            best.outcome.phi, best.basis, best.seed
        ))
    })?;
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
    println!("{name}: {label} with N = {list}, {seeds} seeds");
    if let [n] = sizes {
        println!(
            "{:>6}  {:>14}  {:>9}  {:>12}  {:>11}  {:>11}",
            "seed", "phi", "seconds", "trial moves", "s to δ<1e-4", "s to δ<1e-6"
        );
        let secs = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.2}"));
        for r in results.iter().filter(|r| r.basis == *n) {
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
    }
    println!(
        "{:>3}  {:>14}  {:>4}  {:>9}  {:>5}  {:>9}  {:>9}",
        "N", "best phi", "seed", "primitive", "group", "certified", "seconds"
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
