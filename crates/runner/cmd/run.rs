//! `densest run FILE [--basis N] [--seeds S] [--set key=value] [--out DIR] [--json]`.
//!
//! Seeds run in parallel through [`crate::seeds`], so results do not
//! depend on the thread count. SIGINT (Ctrl-C) or SIGTERM stops every seed
//! and still writes the best packing so far, marked as interrupted; the
//! exit code is then 130 or 143.

use crate::input::packing_file::PackingJson;
use crate::input::run_file::{load_start, plan};
use crate::output::write_packing;
use crate::reference;
use crate::seeds::{self, Bar, best_of, run_asc_seeds};
use anyhow::{Result, bail};
use clap::Args;
use densest_asc::Neighbourhood;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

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
    seeds::install_stop_handler();
    let t0 = Instant::now();
    let bar = Bar::new(plan.seeds, "seeds");
    let reference = match &plan.reference {
        Some(id) => Some(reference::find(id)?),
        None => None,
    };
    let results = run_asc_seeds(&plan, start.as_ref(), reference.as_ref().and_then(|e| e.value()), &bar);
    bar.finish();
    let elapsed = t0.elapsed().as_secs_f64();
    let interrupted = seeds::stop_requested();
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
    write_packing(&out_dir, &json, shape, &best.outcome.best)?;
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
    Ok(if json.interrupted { seeds::stopped_exit_code() } else { ExitCode::SUCCESS })
}
