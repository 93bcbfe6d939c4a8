//! `densest sweep`: one search per point of a parameter sweep, over the
//! sweep's basis sizes as `densest run` searches them (see
//! [`crate::basis_sizes`]); a point reports the best over its sizes.
//!
//! A sweep lives in a directory laid out as a workspace of glotzerlab's
//! `row`, whether it runs here or through Slurm:
//!
//! ```text
//! DIR/inputs/          copies of the base run file and shape file
//! DIR/workspace/POINT/ value.json (the point's setup: see [`setup::Setup`]),
//!                      best.json/svg/png and, written last, result.json
//! DIR/workflow.toml    row's action: `densest sweep --point DIR/workspace/POINT`
//! DIR/sweep.csv, sweep.svg/png, contact_sheet.svg/png
//! ```
//!
//! A point's `value.json` records everything its result depends on (see
//! [`setup::Setup`]). A point is finished when its `result.json` records the
//! same setup; every file is written atomically, so a rerun after a crash or
//! `kill -9` skips finished points and redoes only the one that was cut
//! short. A rerun with other settings never reuses a point: it refuses,
//! naming what differs, unless `--recompute` is given, which recomputes the
//! points whose setup changed.
//!
//! A sweep (or `--workspace`) holds an exclusive advisory lock on DIR for
//! as long as it runs; `--point` and `--collect` hold a shared one (and
//! `--point` an exclusive one on its point directory), so a second sweep
//! into a directory in use stops at once with a message.

mod collect;
mod point;
mod setup;

use crate::basis_sizes::{self, best_overall, size_bests};
use crate::input::packing_file::PackingJson;
use crate::input::run_file::{load_run, load_start, plan_from_text, settings_json};
use crate::input::sweep_file::{
    SweepSpec, check_basis, check_seed_particles, check_seeds, cli_sizes, from_command_line, parse_sweep,
};
use crate::input::{Kind, read_toml};
use crate::output::{DirLock, LockMode, check_outputs, lock_dir, prepare_dir, write_atomic, write_packing};
use crate::reference;
use crate::seeds::{self, Bar};
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use collect::collect;
use cpu_time::ProcessTime;
use point::{
    INPUTS, PointResult, RESULT, ReferenceJson, SeedJson, SizeJson, SweepInfo, VALUE, WORKSPACE, finished,
    point_plan, read_setup, set_point, summary,
};
use setup::Setup;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest sweep`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("mode").args(["file", "collect", "point"]).required(true)))]
pub struct SweepArgs {
    /// Sweep file (`runs/sweep_*.toml`), or a run or shape file with `--param`.
    file: Option<PathBuf>,
    /// A parameter and its values: `w=0.2,0.3` or a range `k=-0.9:0.95:38`.
    #[arg(long = "param", value_name = "KEY=VALUES")]
    params: Vec<String>,
    /// Basis sizes every point searches: `4`, `1,2,4` or `1-6`, each with
    /// its divisors [default: the file's].
    #[arg(long, value_name = "SIZES", allow_negative_numbers = true)]
    basis: Option<String>,
    /// Seeds per point [default: the file's].
    #[arg(long, allow_negative_numbers = true, value_parser = super::run::seed_count)]
    seeds: Option<u64>,
    /// Sweep directory [default: out/<name>].
    #[arg(long, conflicts_with = "workspace")]
    out: Option<PathBuf>,
    /// Only write a row workspace in DIR (submit it with `row submit`).
    #[arg(long, value_name = "DIR")]
    workspace: Option<PathBuf>,
    /// Gather the finished points of a sweep directory into its CSV and plots.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["params", "basis", "seeds", "out", "workspace"])]
    collect: Option<PathBuf>,
    /// Run one point directory of a workspace (what row's action calls).
    #[arg(long, value_name = "POINT_DIR", conflicts_with_all = ["params", "basis", "seeds", "out", "workspace"])]
    point: Option<PathBuf>,
    /// Recompute the points of DIR that were set up with other settings
    /// (their old results are deleted) instead of refusing to run.
    #[arg(long, conflicts_with_all = ["collect", "point"])]
    recompute: bool,
}

/// The error when another sweep holds the sweep directory.
const BUSY: &str = "another `densest sweep` is running in this sweep directory (it holds the lock); wait for it to end, or use another --out";

/// The files of a point that come from its result.
const POINT_OUTPUTS: [&str; 4] = [RESULT, "best.json", "best.svg", "best.png"];

/// The files a sweep writes at the top of its directory.
const SWEEP_FILES: [&str; 7] = [
    "sweep.json",
    "workflow.toml",
    "sweep.csv",
    "sweep.svg",
    "sweep.png",
    "contact_sheet.svg",
    "contact_sheet.png",
];

/// Refuses, before any point runs, a sweep whose files in `dir` would
/// replace its own sweep file, a directory, device or FIFO.
fn check_sweep_outputs(dir: &Path, file: &Path) -> Result<()> {
    let paths = SWEEP_FILES.map(|f| dir.join(f));
    check_outputs(&paths.each_ref().map(PathBuf::as_path), &[file])
}

/// Runs `densest sweep`.
pub fn run(args: SweepArgs) -> Result<ExitCode> {
    if let Some(point) = &args.point {
        let root = point.parent().and_then(Path::parent).unwrap_or(Path::new("."));
        let _sweep = lock_dir(root, LockMode::Shared, BUSY)?;
        let _point =
            lock_dir(point, LockMode::Exclusive, "another `densest sweep --point` is running this point")?;
        seeds::install_stop_handler();
        return Ok(match run_point(point)? {
            Some(_) => ExitCode::SUCCESS,
            None => seeds::stopped_exit_code(),
        });
    }
    if let Some(dir) = &args.collect {
        if !dir.is_dir() {
            bail!("{}: not a sweep directory", dir.display());
        }
        let _lock = lock_dir(dir, LockMode::Shared, BUSY)?;
        return collect(dir, true);
    }
    let file = args.file.as_ref().expect("clap requires a mode");
    let (kind, text) = read_toml(file)?;
    let mut spec = if kind == Kind::Sweep {
        let mut spec = parse_sweep(file, &text)?;
        if !args.params.is_empty() {
            let cli = from_command_line(&spec.base, &args.params, None, None)?;
            for (key, values) in cli.params {
                match spec.params.iter_mut().find(|(k, _)| *k == key) {
                    Some(slot) => slot.1 = values,
                    None => spec.params.push((key, values)),
                }
            }
        }
        spec.check().map_err(|e| anyhow!("{}: {e}", spec.name))?;
        spec
    } else {
        from_command_line(file, &args.params, None, None)?
    };
    if let Some(text) = &args.basis {
        let sizes = cli_sizes(text)?;
        check_basis(&sizes).map_err(|e| anyhow!("--basis: {e}"))?;
        spec.sizes = Some(sizes);
    }
    if let Some(seeds) = args.seeds {
        check_seeds(seeds).map_err(|e| anyhow!("--seeds {seeds}: {e}"))?;
        spec.seeds = Some(seeds);
    }
    let name = file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "sweep".into());
    if let Some(dir) = &args.workspace {
        prepare_dir(dir)?;
        let _lock = lock_dir(dir, LockMode::Exclusive, BUSY)?;
        check_sweep_outputs(dir, file)?;
        let points = prepare(&spec, dir, args.recompute)?;
        println!("wrote a row workspace with {} points in {}", points.len(), dir.display());
        println!("submit it with:  cd {} && row submit", dir.display());
        println!("gather it with:  densest sweep --collect {}", dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(name));
    prepare_dir(&dir)?;
    let _lock: DirLock = lock_dir(&dir, LockMode::Exclusive, BUSY)?;
    check_sweep_outputs(&dir, file)?;
    let points = prepare(&spec, &dir, args.recompute)?;
    seeds::install_stop_handler();
    let t0 = Instant::now();
    let total = points.len();
    for (i, point) in points.iter().enumerate() {
        let label = point.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if finished(point).is_some() {
            println!("[{}/{total}] {label}: finished earlier, skipped", i + 1);
            continue;
        }
        match run_point(point)? {
            Some(r) => println!("[{}/{total}] {label}: {}", i + 1, summary(&r)),
            None => {
                println!("[{}/{total}] {label}: interrupted (rerun the same command to go on)", i + 1);
                collect(&dir, false)?;
                return Ok(seeds::stopped_exit_code());
            }
        }
    }
    println!("sweep of {total} points in {:.1} s", t0.elapsed().as_secs_f64());
    collect(&dir, false)
}

/// Most points and differences listed when a rerun is refused.
const LISTED: usize = 4;

/// Writes (or checks) the sweep directory: inputs, workflow, one directory
/// per point with its value file. Returns the point directories in order.
/// A directory set up with other inputs, or a point with another setup, is
/// refused with what differs, unless `recompute` (then the inputs are
/// replaced, and the results of every point whose setup changed deleted).
fn prepare(spec: &SweepSpec, dir: &Path, recompute: bool) -> Result<Vec<PathBuf>> {
    let (kind, text) = read_toml(&spec.base)?;
    let plan_of = |sets: &[(String, f64)]| plan_from_text(&spec.base, kind, &text, sets);
    let plan = plan_of(&[])?;
    let points = spec.points(&plan.sizes, plan.seeds);
    // Every point must build before anything is written or run.
    let mut setups = Vec::new();
    for point in &points {
        let fail = |e: anyhow::Error| anyhow!("{}: point {}: {e:#}", spec.name, point.label());
        check_seeds(point.seeds).map_err(|e| fail(anyhow!("seeds = {}: {e}", point.seeds)))?;
        let largest = point.sizes.iter().copied().max().unwrap_or(1);
        check_seed_particles(largest, point.seeds).map_err(fail)?;
        let mut p = plan_of(&point.sets()).map_err(fail)?;
        set_point(&mut p, point).map_err(fail)?;
        let start = load_start(&p).map_err(fail)?;
        setups.push(Setup::of(point, &p, start.as_ref()));
    }
    let ws = dir.join(WORKSPACE);
    let mut changed: Vec<(String, Vec<String>)> = Vec::new();
    for setup in &setups {
        let label = setup.point().label();
        let Ok(old) = std::fs::read_to_string(ws.join(&label).join(VALUE)) else { continue };
        let diffs = match serde_json::from_str::<Setup>(&old) {
            Ok(old) => old.differences(setup),
            Err(_) => {
                vec!["value.json: written by another version of densest, without the full setup".into()]
            }
        };
        if !diffs.is_empty() {
            changed.push((label, diffs));
        }
    }
    let inputs = dir.join(INPUTS);
    let copies = input_copies(&spec.base)?;
    let mut other_inputs = Vec::new();
    for (file, text) in &copies {
        let path = inputs.join(file);
        if std::fs::read_to_string(&path).is_ok_and(|old| old != *text) {
            other_inputs.push(format!("{} differs from {}", path.display(), spec.base.display()));
        }
    }
    for file in ["run.toml", "shape.toml", "start.json"] {
        let path = inputs.join(file);
        if path.exists() && !copies.iter().any(|(f, _)| *f == file) {
            other_inputs.push(format!("{} is no input of {}", path.display(), spec.base.display()));
        }
    }
    if !recompute {
        if !changed.is_empty() {
            let mut message = format!(
                "{}: {} point(s) of this sweep were set up with other settings, so their results are not reused:",
                dir.display(),
                changed.len()
            );
            for (label, diffs) in changed.iter().take(LISTED) {
                let more = diffs.len().saturating_sub(LISTED);
                let listed = diffs.iter().take(LISTED).cloned().collect::<Vec<_>>().join("; ");
                let _ = write!(message, "\n  {label}/value.json: {listed}");
                if more > 0 {
                    let _ = write!(message, "; and {more} more");
                }
            }
            if changed.len() > LISTED {
                let _ = write!(message, "\n  and {} more points", changed.len() - LISTED);
            }
            message.push_str("\nrerun with --recompute to recompute them (their old results are deleted), or use another --out");
            bail!(message);
        }
        if !other_inputs.is_empty() {
            bail!(
                "{}: the sweep directory holds a different sweep ({}); rerun with --recompute to replace its inputs and recompute the points they change, or use another --out",
                dir.display(),
                other_inputs.join("; ")
            );
        }
    }
    for file in ["run.toml", "shape.toml", "start.json"] {
        let path = inputs.join(file);
        if path.exists() && !copies.iter().any(|(f, _)| *f == file) {
            std::fs::remove_file(&path).with_context(|| format!("{}: cannot remove", path.display()))?;
        }
    }
    for (file, text) in &copies {
        let path = inputs.join(file);
        if std::fs::read_to_string(&path).ok().as_ref() != Some(text) {
            write_atomic(&path, text.as_bytes())?;
        }
    }
    let info = SweepInfo {
        title: spec.title.clone(),
        params: spec.params.iter().map(|(k, _)| k.clone()).collect(),
        source: spec.base.display().to_string(),
    };
    write_atomic(&dir.join("sweep.json"), serde_json::to_string_pretty(&info)?.as_bytes())?;
    write_atomic(&dir.join("workflow.toml"), workflow()?.as_bytes())?;
    let mut dirs = Vec::new();
    for setup in setups {
        let label = setup.point().label();
        let pdir = ws.join(&label);
        if let Some((_, diffs)) = changed.iter().find(|(l, _)| *l == label) {
            println!("{label}: set up with other settings ({}): recomputing", diffs.join("; "));
            for file in POINT_OUTPUTS {
                let path = pdir.join(file);
                if path.exists() {
                    std::fs::remove_file(&path)
                        .with_context(|| format!("{}: cannot remove", path.display()))?;
                }
            }
        }
        let value_path = pdir.join(VALUE);
        let text = setup.to_text();
        if std::fs::read_to_string(&value_path).ok() != Some(text.clone()) {
            write_atomic(&value_path, text.as_bytes())?;
        }
        dirs.push(pdir);
    }
    Ok(dirs)
}

/// The files copied into `inputs/`: the base run file with its shape (and
/// start packing) renamed beside it, or the shape file alone.
fn input_copies(base: &Path) -> Result<Vec<(&'static str, String)>> {
    let name = base.display().to_string();
    let (kind, text) = read_toml(base)?;
    if kind == Kind::Shape {
        return Ok(vec![("shape.toml", text)]);
    }
    // Validate it as a run file first, so errors name the original file.
    load_run(base, &[])?;
    let mut table: toml::Table = toml::from_str(&text).map_err(|e| anyhow!("{name}: {e}"))?;
    let dir = base.parent().unwrap_or(Path::new("."));
    let mut copies = Vec::new();
    let shape = table.get("shape").and_then(|v| v.as_str()).ok_or_else(|| anyhow!("{name}: no `shape`"))?;
    let shape_text = std::fs::read_to_string(dir.join(shape))
        .with_context(|| format!("{name}: cannot read the shape file {shape}"))?;
    copies.push(("shape.toml", shape_text));
    table.insert("shape".into(), "shape.toml".into());
    if let Some(start) = table.get_mut("start").and_then(|s| s.as_table_mut()) {
        let packing = start.get("packing").and_then(|v| v.as_str()).unwrap_or_default().to_string();
        let packing_text = std::fs::read_to_string(dir.join(&packing))
            .with_context(|| format!("{name}: cannot read the start packing {packing}"))?;
        copies.push(("start.json", packing_text));
        start.insert("packing".into(), "start.json".into());
    }
    let header = format!("# Copied from {name} by `densest sweep`; paths point at the copies beside it.\n");
    copies.push(("run.toml", header + &toml::to_string(&table)?));
    Ok(copies)
}

/// row's `workflow.toml`: one action running this `densest` on each point.
fn workflow() -> Result<String> {
    let exe = std::env::current_exe().context("cannot find the path of the densest binary")?;
    let exe = exe.display().to_string();
    if exe.contains(['{', '}', '"']) {
        bail!("the densest binary's path {exe:?} contains characters row templates cannot hold");
    }
    Ok(format!(
        r#"# A glotzerlab `row` project: `row submit` runs each point directory's ASC
# search (through Slurm where row is set up for it); a point is complete when
# its result.json exists. Gather the results with `densest sweep --collect .`.
[workspace]
path = "{WORKSPACE}"
value_file = "{VALUE}"

[[action]]
name = "densest"
command = "{exe} sweep --point {{workspace_path}}/{{directory}}"
products = ["best.json", "{RESULT}"]

[action.resources]
processes.per_submission = 1
threads_per_process = 2
walltime.per_directory = "01:00:00"

[action.group]
maximum_size = 1
"#
    ))
}

/// Runs one point directory: all its seeds at all its sizes in parallel,
/// then best.json and pictures, then result.json. `None` if interrupted
/// (result.json is then not written, so the point stays unfinished).
fn run_point(pdir: &Path) -> Result<Option<PointResult>> {
    let value = read_setup(pdir)?;
    let (plan, start) = point_plan(pdir, &value)?;
    let entry = reference::lookup(&plan.shape.family, &plan.shape.params)?;
    let t0 = Instant::now();
    let cpu0 = ProcessTime::try_now().ok();
    let bar = Bar::new(basis_sizes::task_count(&plan), "searches");
    let results = basis_sizes::search(&plan, start.as_ref(), entry.as_ref().and_then(|e| e.value()), &bar);
    bar.finish();
    if results.is_empty() {
        return Ok(None);
    }
    let best = best_overall(&results);
    let shape = &plan.shape.shape;
    let per_size = size_bests(shape, &results);
    let overall = per_size.iter().find(|s| std::ptr::eq(s.best, best)).expect("the best is some size's best");
    let mut json =
        PackingJson::new(&best.outcome.best, shape, &plan.shape.family, &plan.shape.params, Some(best.seed));
    json.interrupted = seeds::stop_requested() || best.outcome.interrupted;
    json.settings = Some(settings_json(&plan));
    write_packing(pdir, &json, shape, &best.outcome.best).with_context(|| {
        format!("{}: best φ = {:.12} (seed {}) found but not written", pdir.display(), json.phi, best.seed)
    })?;
    if json.interrupted {
        return Ok(None);
    }
    let result = PointResult {
        value,
        phi: best.outcome.phi,
        basis: best.basis,
        best_seed: best.seed,
        primitive_basis: overall.structure.primitive_basis,
        group: overall.structure.group.name().to_string(),
        certified: overall.structure.certified,
        best_per_size: per_size
            .iter()
            .map(|s| SizeJson {
                basis: s.best.basis,
                phi: s.best.outcome.phi,
                seed: s.best.seed,
                primitive_basis: s.structure.primitive_basis,
                group: s.structure.group.name().to_string(),
                certified: s.structure.certified,
                elapsed_s: s.seconds,
            })
            .collect(),
        elapsed_s: t0.elapsed().as_secs_f64(),
        cpu_s: cpu0.and_then(|c| c.try_elapsed().ok()).map(|d| d.as_secs_f64()),
        reference: entry
            .and_then(|e| e.value().map(|phi| ReferenceJson { id: e.id.clone(), phi, check: e.check })),
        runs: results
            .iter()
            .map(|r| SeedJson {
                seed: r.seed,
                basis: r.basis,
                phi: r.outcome.phi,
                elapsed_s: r.elapsed.as_secs_f64(),
                trial_moves: r.outcome.trial_moves,
            })
            .collect(),
        slurm_job_id: std::env::var("SLURM_JOB_ID").ok(),
    };
    write_atomic(&pdir.join(RESULT), (serde_json::to_string_pretty(&result)? + "\n").as_bytes())?;
    Ok(Some(result))
}
