//! A point directory of a sweep: its recorded setup, the plan it runs,
//! and its result (`result.json`).

use super::setup::Setup;
use crate::input::read_toml;
use crate::input::run_file::{RunPlan, load_start, plan_from_text};
use crate::input::sweep_file::{PointValue, check_basis, check_seeds};
use anyhow::{Context, Result, anyhow, bail};
use densest_asc::Packing;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// What `sweep.json` records about the sweep as a whole.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepInfo {
    /// Title of the plot.
    pub title: String,
    /// Swept parameter names, in order; the first is the plot's x axis.
    pub params: Vec<String>,
    /// Where the base file was copied from.
    pub source: String,
}

/// A finished point (`result.json`): its setup and what came of it.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointResult {
    #[serde(flatten)]
    pub value: Setup,
    /// The best over every size and seed.
    pub phi: f64,
    /// The size the best was found at (the smallest of a tie).
    pub basis: usize,
    pub best_seed: u64,
    /// The best packing's structure.
    pub primitive_basis: usize,
    pub group: String,
    pub certified: bool,
    /// The best at each size.
    pub best_per_size: Vec<SizeJson>,
    pub elapsed_s: f64,
    /// CPU seconds of the whole process while the point ran (every thread;
    /// points run one after another), where the platform reports them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_s: Option<f64>,
    pub reference: Option<ReferenceJson>,
    pub runs: Vec<SeedJson>,
    /// The Slurm job that ran the point, if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slurm_job_id: Option<String>,
}

/// The tabulated value a point is compared with.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceJson {
    pub id: String,
    pub phi: f64,
    pub check: Option<String>,
}

/// The best packing at one basis size of a point.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SizeJson {
    pub basis: usize,
    pub phi: f64,
    pub seed: u64,
    pub primitive_basis: usize,
    pub group: String,
    pub certified: bool,
    pub elapsed_s: f64,
}

/// One seed's search at one size.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedJson {
    pub seed: u64,
    pub basis: usize,
    pub phi: f64,
    pub elapsed_s: f64,
    pub trial_moves: u64,
}

/// The sweep directory's copies of its input files.
pub const INPUTS: &str = "inputs";
/// The folder of point directories (row's workspace).
pub const WORKSPACE: &str = "workspace";
/// A point's setup.
pub const VALUE: &str = "value.json";
/// A finished point's result, written last.
pub const RESULT: &str = "result.json";

/// A finished point in one line: φ, where it was found, its structure.
pub fn summary(r: &PointResult) -> String {
    let cpu = r.cpu_s.map(|c| format!(", {c:.1} s CPU")).unwrap_or_default();
    let mut s = format!(
        "φ = {:.12} (N = {}, seed {}; primitive basis {}, {}{}; {:.1} s wall{cpu})",
        r.phi,
        r.basis,
        r.best_seed,
        r.primitive_basis,
        r.group,
        if r.certified { ", certified" } else { "" },
        r.elapsed_s
    );
    if let Some(t) = &r.reference {
        let _ = write!(s, "  tabulated {} = {}  difference {:+.3e}", t.id, t.phi, r.phi - t.phi);
    }
    s
}

/// Gives a plan the point's sizes and seeds; a start packing fixes one size.
pub fn set_point(plan: &mut RunPlan, point: &PointValue) -> Result<()> {
    if plan.start.is_some() && point.sizes.len() > 1 {
        bail!(
            "a start packing fixes the basis size, but {} sizes are searched ({:?})",
            point.sizes.len(),
            point.sizes
        );
    }
    plan.sizes = point.sizes.clone();
    plan.basis = point.sizes[0];
    plan.seeds = point.seeds;
    Ok(())
}

/// The base plan of a sweep directory's inputs, with parameter overrides.
pub fn base_plan(inputs: &Path, sets: &[(String, f64)]) -> Result<RunPlan> {
    let run = inputs.join("run.toml");
    let path = if run.exists() { run } else { inputs.join("shape.toml") };
    let (kind, text) = read_toml(&path)?;
    plan_from_text(&path, kind, &text, sets)
}

/// The plan and start of a point from the sweep directory's inputs, and
/// the setup they make, which must be the one its value file records.
pub fn point_plan(pdir: &Path, recorded: &Setup) -> Result<(RunPlan, Option<Packing>)> {
    let root = pdir.parent().and_then(Path::parent).unwrap_or(Path::new("."));
    let point = recorded.point();
    let mut plan = base_plan(&root.join(INPUTS), &point.sets())?;
    set_point(&mut plan, &point)?;
    let start = load_start(&plan)?;
    let diffs = recorded.differences(&Setup::of(&point, &plan, start.as_ref()));
    if !diffs.is_empty() {
        bail!(
            "{}: the point was set up with other settings than {} give now ({}); set the sweep up again with `densest sweep ... --recompute`",
            pdir.join(VALUE).display(),
            root.join(INPUTS).display(),
            diffs.join("; ")
        );
    }
    Ok((plan, start))
}

/// A point's recorded setup (its value file).
pub fn read_setup(pdir: &Path) -> Result<Setup> {
    let value_path = pdir.join(VALUE);
    let text = std::fs::read_to_string(&value_path)
        .with_context(|| format!("{}: cannot read the point's value file", value_path.display()))?;
    let setup: Setup = serde_json::from_str(&text).map_err(|e| {
        anyhow!(
            "{}: {e} (a point set up by another version of densest? set it up again with --recompute)",
            value_path.display()
        )
    })?;
    if setup.sizes.is_empty() || setup.sizes.contains(&0) || setup.seeds == 0 {
        bail!("{}: sizes (at least one) and seeds must be at least 1", value_path.display());
    }
    check_basis(&setup.sizes).map_err(|e| anyhow!("{}: sizes: {e}", value_path.display()))?;
    check_seeds(setup.seeds)
        .map_err(|e| anyhow!("{}: seeds = {}: {e}", value_path.display(), setup.seeds))?;
    Ok(setup)
}

/// The point's result if it is finished: its `result.json` records the same
/// setup as its value file (a result of another setup does not count).
pub fn finished(pdir: &Path) -> Option<PointResult> {
    let setup = read_setup(pdir).ok()?;
    let text = std::fs::read_to_string(pdir.join(RESULT)).ok()?;
    let result: PointResult = serde_json::from_str(&text).ok()?;
    result.value.differences(&setup).is_empty().then_some(result)
}
