//! Run files (`runs/*.toml`): a shape file, basis sizes, seeds and the
//! search schedule, so that a published run can be repeated by name.
//!
//! Which basis sizes a run searches: a run file naming one `basis = N`
//! searches N alone, from random starts, as it always has (so published
//! runs repeat move for move). A list (`basis = [1, 2, 4]`), a range
//! (`basis = "1-6"`), `--basis` on the command line (even a single size)
//! and a bare shape file (N = 1…6) search the sizes and every divisor of
//! them, each size also starting from supercells of its divisors' best
//! packings, so a larger size never ends below a smaller one.

use crate::input::gsd_frame::{self, GsdPacking};
use crate::input::numbers::{MAX_BASIS, MAX_SEEDS, parse_sizes};
use crate::input::packing_file::{
    DensityAboveOne, EdgeDifference, MAX_DENSITY_EXCESS, ShapeJson, check_decidable, edge_difference,
    read as read_packing,
};
use crate::input::shape_file::{LoadedShape, line_of, load_shape, parse_sets, parse_shape};
use crate::input::{Kind, exists, expect_kind, read_toml};
use anyhow::{Result, anyhow, bail};
use densest_asc::{FineTune, Packing, Polish, Schedule, Stage, StartKind, StrainStep};
use densest_shapes::{CONTACT_TOLERANCE, Shape, overlaps_within};
use serde::Deserialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Overrides of one stage's parameters; absent keys keep their defaults.
#[derive(Debug, Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    moves_per_particle: Option<usize>,
    max_cycles: Option<usize>,
    rotation_probability: Option<f64>,
    paired_rotations: Option<bool>,
    target_acceptance: Option<f64>,
    translation: Option<f64>,
    rotation: Option<f64>,
    strain_max: Option<f64>,
    strain_attempts: Option<usize>,
    strain_shrink: Option<f64>,
    uphill: Option<f64>,
    convergence_window: Option<usize>,
    convergence_tol: Option<f64>,
    reexpansion: Option<f64>,
    reexpand_ratio: Option<f64>,
    min_reexpansion: Option<f64>,
}

/// Fine-tuning overrides.
#[derive(Debug, Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
pub struct FineTuneSpec {
    enabled: Option<bool>,
    expansion: Option<f64>,
    #[serde(flatten)]
    stage: StageSpec,
}

/// A run file's `basis`: one size, a list, or a string the basis parser reads
/// (`"1-6"`, `"1,2,4"`).
#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
pub enum BasisSpec {
    /// One size, searched alone.
    One(usize),
    /// A list of sizes.
    List(Vec<usize>),
    /// Sizes as text ([`parse_sizes`]).
    Text(String),
}

impl BasisSpec {
    /// The sizes searched: one size alone, or a list's or text's sizes and
    /// all their divisors.
    pub fn sizes(&self) -> Result<Vec<usize>> {
        Ok(match self {
            BasisSpec::One(n) => vec![*n],
            BasisSpec::List(list) => {
                let text = list.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",");
                with_divisors(&parse_sizes(&text)?)
            }
            BasisSpec::Text(text) => with_divisors(&parse_sizes(text)?),
        })
    }
}

/// A given starting packing: a packing file, relative to the run file.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// Packing JSON whose lattice and particles start every seed.
    pub packing: PathBuf,
}

/// The content of a run file.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// `"run"` when given (see [`crate::input::Kind`]).
    #[serde(rename = "kind")]
    _kind: Option<String>,
    /// Shape file, relative to the run file.
    shape: toml::Spanned<PathBuf>,
    /// Parameter overrides of the shape file.
    #[serde(default)]
    set: BTreeMap<String, f64>,
    /// Particles per cell: one size, a list or a range.
    basis: Option<BasisSpec>,
    /// Number of seeds (seeds 1..=S).
    seeds: Option<u64>,
    /// Reference entry id in the seed tables.
    reference: Option<String>,
    /// Density of the random initial packings.
    start_density: Option<f64>,
    /// Quick compressions from random starts per seed before the main search.
    quenches: Option<usize>,
    /// How the quenches start: "random", "inverted_pairs",
    /// "inverted_lattice" or "alternate" (see [`StartKind`]).
    starts: Option<String>,
    /// Main-stage overrides.
    #[serde(default)]
    main: StageSpec,
    /// Fine-tuning overrides.
    #[serde(default)]
    fine_tune: FineTuneSpec,
    /// Given initial packing.
    start: Option<StartSpec>,
    /// `false` skips the polishing stage (sequential LP) for experiments.
    polish: Option<bool>,
}

/// Everything `densest run` needs, resolved.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The shape.
    pub shape: LoadedShape,
    /// Particles per cell of a search at one size (a sweep point): the
    /// run file's basis, the smallest of its sizes, 1 for a shape file.
    pub basis: usize,
    /// Every basis size `densest run` searches, ascending: the run file's
    /// one basis alone, or the requested sizes and all their divisors.
    pub sizes: Vec<usize>,
    /// Seeds 1..=S.
    pub seeds: u64,
    /// Reference id.
    pub reference: Option<String>,
    /// Initial density of random starts.
    pub start_density: f64,
    /// The search schedule.
    pub schedule: Schedule,
    /// Given initial packing file.
    pub start: Option<PathBuf>,
    /// Name for outputs (the file's stem).
    pub name: String,
}

/// The run-file names of the kinds of start (`starts = "..."`).
pub const START_KINDS: [(&str, StartKind); 5] = [
    ("random", StartKind::Random),
    ("inverted_pairs", StartKind::InvertedPairs),
    ("inverted_lattice", StartKind::InvertedLattice),
    ("alternate", StartKind::Alternate),
    ("spread", StartKind::Spread),
];

/// The run-file name of a kind of start.
pub fn start_kind_name(kind: StartKind) -> &'static str {
    START_KINDS.iter().find(|(_, k)| *k == kind).map_or("random", |(key, _)| key)
}

/// Defaults for a bare shape file given to `densest run`.
pub const DEFAULT_SEEDS: u64 = 4;
/// Basis size of a one-size search of a shape file.
pub const DEFAULT_BASIS: usize = 1;
/// The largest basis size searched for a bare shape file (all of 1..=it).
pub const DEFAULT_MAX_BASIS: usize = 6;
/// Default density of random initial packings.
pub const DEFAULT_START_DENSITY: f64 = 0.2;

fn apply_stage(stage: &mut Stage, spec: &StageSpec, file: &str, table: &str) -> Result<()> {
    let pos = |v: f64, key: &str| -> Result<f64> {
        if !(v.is_finite() && v > 0.0) {
            bail!("{file}: [{table}] {key} = {v}: must be a positive number");
        }
        Ok(v)
    };
    let prob = |v: f64, key: &str| -> Result<f64> {
        if !(0.0..=1.0).contains(&v) {
            bail!("{file}: [{table}] {key} = {v}: must be a probability in [0, 1]");
        }
        Ok(v)
    };
    if let Some(v) = spec.moves_per_particle {
        stage.moves_per_particle = v;
    }
    if let Some(v) = spec.max_cycles {
        if v == 0 {
            bail!("{file}: [{table}] max_cycles = 0: must be at least 1");
        }
        stage.max_cycles = v;
    }
    if let Some(v) = spec.rotation_probability {
        stage.rotation_probability = prob(v, "rotation_probability")?;
    }
    if let Some(v) = spec.paired_rotations {
        stage.paired_rotations = v;
    }
    if let Some(v) = spec.target_acceptance {
        stage.target_acceptance = prob(v, "target_acceptance")?;
    }
    if let Some(v) = spec.translation {
        stage.translation = pos(v, "translation")?;
    }
    if let Some(v) = spec.rotation {
        stage.rotation = pos(v, "rotation")?;
    }
    if let Some(v) = spec.strain_max {
        stage.strain.max = pos(v, "strain_max")?;
        if v >= 0.5 {
            bail!(
                "{file}: [{table}] strain_max = {v}: must be below 0.5 (a strain that large can fold the cell)"
            );
        }
        stage.strain.cap = stage.strain.cap.max(v);
    }
    if let Some(v) = spec.strain_attempts {
        if v == 0 {
            bail!("{file}: [{table}] strain_attempts = 0: must be at least 1");
        }
        stage.strain.attempts = v;
    }
    if let Some(v) = spec.strain_shrink {
        if !(v > 0.0 && v < 1.0) {
            bail!("{file}: [{table}] strain_shrink = {v}: must be strictly between 0 and 1");
        }
        stage.strain.shrink = v;
    }
    if let Some(v) = spec.uphill {
        stage.strain.uphill = prob(v, "uphill")?;
    }
    if let Some(v) = spec.convergence_window {
        stage.convergence_window = v;
    }
    if let Some(v) = spec.convergence_tol {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{file}: [{table}] convergence_tol = {v}: must be a non-negative number");
        }
        stage.convergence_tol = v;
    }
    if let Some(v) = spec.reexpansion {
        if !(v.is_finite() && (0.0..0.5).contains(&v)) {
            bail!("{file}: [{table}] reexpansion = {v}: must be in [0, 0.5)");
        }
        stage.reexpansion = v;
    }
    if let Some(v) = spec.reexpand_ratio {
        if !(v > 0.0 && v < 1.0) {
            bail!("{file}: [{table}] reexpand_ratio = {v}: must be strictly between 0 and 1");
        }
        stage.reexpand_ratio = v;
    }
    if let Some(v) = spec.min_reexpansion {
        stage.min_reexpansion = pos(v, "min_reexpansion")?;
    }
    Ok(())
}

/// Reads a run file.
pub fn load_run(path: &Path, sets: &[(String, f64)]) -> Result<RunPlan> {
    let (kind, text) = read_toml(path)?;
    expect_kind(path, kind, &[Kind::Run])?;
    parse_run(path, &text, sets)
}

/// Builds the plan of a run file from its text (`path` names it and
/// anchors its relative paths).
pub fn parse_run(path: &Path, text: &str, sets: &[(String, f64)]) -> Result<RunPlan> {
    let name = path.display().to_string();
    let run: RunFile = toml::from_str(text).map_err(|e| anyhow!("{name}: {}", e.to_string().trim_end()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let shape_path = dir.join(run.shape.get_ref());
    if !exists(&shape_path) {
        let line = line_of(text, run.shape.span().start);
        bail!("{name}: line {line}: shape file {} does not exist", shape_path.display());
    }
    let mut all_sets: Vec<(String, f64)> = run.set.iter().map(|(k, v)| (k.clone(), *v)).collect();
    all_sets.extend(sets.iter().cloned());
    let shape = load_shape(&shape_path, &all_sets)?;
    let mut schedule = Schedule::default();
    apply_stage(&mut schedule.main, &run.main, &name, "main")?;
    let ft = &run.fine_tune;
    if ft.enabled == Some(false) {
        schedule.fine_tune = None;
    } else {
        let mut f = FineTune::default();
        if let Some(e) = ft.expansion {
            if !(e.is_finite() && (0.0..0.1).contains(&e)) {
                bail!("{name}: [fine_tune] expansion = {e}: must be in [0, 0.1)");
            }
            f.expansion = e;
        }
        apply_stage(&mut f.stage, &ft.stage, &name, "fine_tune")?;
        schedule.fine_tune = Some(f);
    }
    if run.polish == Some(false) {
        schedule.polish = None;
    }
    if let Some(q) = run.quenches {
        if q == 0 {
            bail!("{name}: quenches = 0: must be at least 1");
        }
        schedule.quenches = q;
    }
    if let Some(a) = &run.starts {
        schedule.starts = match START_KINDS.iter().find(|(key, _)| key == a) {
            Some(&(_, kind)) => kind,
            None => {
                let keys: Vec<String> = START_KINDS.iter().map(|(key, _)| format!("\"{key}\"")).collect();
                bail!("{name}: starts = \"{a}\": must be one of {}", keys.join(", "))
            }
        };
    }
    let sizes = match &run.basis {
        None => vec![DEFAULT_BASIS],
        Some(spec) => spec.sizes().map_err(|e| anyhow!("{name}: {e}"))?,
    };
    let seeds = run.seeds.unwrap_or(DEFAULT_SEEDS);
    let start_density = run.start_density.unwrap_or(DEFAULT_START_DENSITY);
    if !(start_density > 0.0 && start_density < 1.0) {
        bail!("{name}: start_density = {start_density}: must be in (0, 1)");
    }
    Ok(RunPlan {
        // A run file's reference names the parameters it sets; parameters
        // set on top of those take the shape's (found by the new values).
        reference: if sets.is_empty() { run.reference.clone() } else { None }
            .or_else(|| shape.reference.clone()),
        shape,
        basis: sizes[0],
        sizes,
        seeds,
        start_density,
        schedule,
        start: run.start.map(|s| dir.join(s.packing)),
        name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into()),
    })
}

/// A bare shape file run with the defaults, from its text.
pub fn plan_for_shape(path: &Path, text: &str, sets: &[(String, f64)]) -> Result<RunPlan> {
    let shape = parse_shape(text, path, sets)?;
    Ok(RunPlan {
        reference: shape.reference.clone(),
        shape,
        basis: DEFAULT_BASIS,
        sizes: (1..=DEFAULT_MAX_BASIS).collect(),
        seeds: DEFAULT_SEEDS,
        start_density: DEFAULT_START_DENSITY,
        schedule: Schedule::default(),
        start: None,
        name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into()),
    })
}

/// The plan of a run file, or of a shape file run with the defaults, from
/// the file's kind and text, with the shape parameters overridden by `sets`.
pub fn plan_from_text(path: &Path, kind: Kind, text: &str, sets: &[(String, f64)]) -> Result<RunPlan> {
    expect_kind(path, kind, &[Kind::Run, Kind::Shape])?;
    if kind == Kind::Shape { plan_for_shape(path, text, sets) } else { parse_run(path, text, sets) }
}

/// Every divisor of every size, ascending.
pub fn with_divisors(sizes: &[usize]) -> Vec<usize> {
    let mut all: Vec<usize> =
        sizes.iter().flat_map(|&n| (1..=n).filter(move |d| n.is_multiple_of(*d))).collect();
    all.sort_unstable();
    all.dedup();
    all
}

/// Loads the plan from a run or shape file with the command-line overrides
/// (`--set`, `--basis` as [`parse_sizes`] reads it, `--seeds`).
pub fn plan(path: &Path, sets: &[String], basis: Option<&str>, seeds: Option<u64>) -> Result<RunPlan> {
    let sets = parse_sets(sets)?;
    let (kind, text) = read_toml(path)?;
    let mut plan = plan_from_text(path, kind, &text, &sets)?;
    if let Some(b) = basis {
        let sizes = parse_sizes(b).map_err(|e| anyhow!("--basis: {e}"))?;
        // A start packing fixes one size: its own or a supercell's.
        plan.sizes = if plan.start.is_some() { sizes } else { with_divisors(&sizes) };
        plan.basis = plan.sizes[0];
    }
    if let Some(s) = seeds {
        plan.seeds = s;
    }
    if plan.sizes.contains(&0) {
        bail!("{}: basis must be at least 1", path.display());
    }
    if plan.start.is_some() && plan.sizes.len() > 1 {
        bail!(
            "{}: a start packing fixes the basis size, but {} sizes are searched ({:?})",
            path.display(),
            plan.sizes.len(),
            plan.sizes
        );
    }
    if plan.seeds == 0 {
        bail!("{}: seeds must be at least 1", path.display());
    }
    if plan.seeds > MAX_SEEDS {
        bail!("{}: seeds = {}: at most {MAX_SEEDS}", path.display(), plan.seeds);
    }
    if let Some(&n) = plan.sizes.iter().find(|&&n| n > MAX_BASIS) {
        bail!("{}: basis {n}: at most {MAX_BASIS} particles per cell", path.display());
    }
    Ok(plan)
}

/// The number of particles of a start packing file (JSON or GSD).
pub fn start_particles(path: &Path) -> Result<usize> {
    Ok(read_start(path)?.0.len())
}

/// A start packing file (JSON, or a GSD frame) as a packing, with the shape
/// it states (a GSD frame another program wrote states none).
fn read_start(path: &Path) -> Result<(Packing, Option<(ShapeJson, Shape)>)> {
    let name = path.display().to_string();
    // A GSD frame another program wrote holds only float32 values: its
    // positions are the centroids of the run's shape.
    if let Some(GsdPacking::Float32(frame)) =
        gsd_frame::is_gsd(path).then(|| gsd_frame::read(path)).transpose()?
    {
        return Ok((frame.to_packing().map_err(|e| anyhow!("{name}: {e}"))?, None));
    }
    let json = read_packing(path)?;
    let (shape, packing) = json.to_packing(&name)?;
    Ok((packing, Some((json.shape, shape))))
}

/// Refuses a start packing of another shape than the run's.
fn check_start_shape(name: &str, stated: &ShapeJson, shape: &Shape, run: &LoadedShape) -> Result<()> {
    let Some(difference) = edge_difference(shape, &run.shape) else { return Ok(()) };
    let params =
        |p: &[(String, f64)]| p.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ");
    let stated_params: Vec<(String, f64)> =
        stated.params.iter().map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(f64::NAN))).collect();
    let how = match difference {
        EdgeDifference::Count(a, b) => format!("{a} edges against the run's {b}"),
        EdgeDifference::Edge(k) => format!("edge {k} differs"),
    };
    bail!(
        "{name}: shape: the start packing is of family {} ({}), the run packs family {} ({}): {how}; \
         a start must be a packing of the run's shape",
        stated.family,
        params(&stated_params),
        run.family,
        params(&run.params)
    )
}

/// The plan's given start packing, checked against the run's shape and
/// repeated as a supercell (the first of [`densest_asc::supercells`]) when
/// the basis is a multiple of its particle count.
pub fn load_start(plan: &RunPlan) -> Result<Option<Packing>> {
    let Some(path) = &plan.start else { return Ok(None) };
    let name = path.display().to_string();
    let (p, stated) = read_start(path)?;
    let shape = &plan.shape.shape;
    if let Some((json, own)) = &stated {
        check_start_shape(&name, json, own, &plan.shape)?;
    }
    let phi = p.density(shape.area());
    if phi > 1.0 + MAX_DENSITY_EXCESS {
        bail!("{name}: {} ({})", DensityAboveOne(phi), shape.label());
    }
    check_decidable(&name, shape, &p)?;
    let p = if p.len() == plan.basis {
        p
    } else if plan.basis.is_multiple_of(p.len()) {
        densest_asc::supercells(&p, plan.basis / p.len()).swap_remove(0)
    } else {
        bail!(
            "{name}: the start packing has {} particles but basis is {}, not a multiple of it \
             (a start fills a larger basis as a supercell)",
            p.len(),
            plan.basis
        );
    };
    if let Some((i, j)) = overlapping_pair(shape, &p) {
        let which =
            if i == j { format!("particle {i} and its own image") } else { format!("particles {i} and {j}") };
        bail!(
            "{name}: particles of the start packing overlap ({}): {which}; a search starts from a packing \
             without overlaps",
            shape.label()
        );
    }
    Ok(Some(p))
}

/// The first pair of particles (a particle and its own image: `i == j`)
/// that overlap, at [`CONTACT_TOLERANCE`].
fn overlapping_pair(shape: &Shape, p: &Packing) -> Option<(usize, usize)> {
    let mut found = None;
    densest_asc::Neighbourhood::new(p, shape.circumradius()).for_each_pair(|i, j, pose| {
        if found.is_none() && overlaps_within(shape, shape, &pose, CONTACT_TOLERANCE) {
            found = Some((i, j));
        }
    });
    found
}

/// Every number of a schedule, as JSON. The structs are taken apart field
/// by field without `..`, so a field added to the schedule fails to compile
/// here until it is recorded.
pub fn schedule_json(schedule: &Schedule) -> Value {
    let Schedule { quenches, starts, main, fine_tune, polish } = schedule;
    json!({
        "quenches": quenches,
        "starts": start_kind_name(*starts),
        "main": stage_json(main),
        "fine_tune": fine_tune.as_ref().map(|f| {
            let FineTune { expansion, stage } = f;
            json!({ "expansion": expansion, "stage": stage_json(stage) })
        }),
        "polish": polish.as_ref().map(|p| {
            let Polish { max_iterations, trust, min_trust, tolerance } = p;
            json!({ "max_iterations": max_iterations, "trust": trust, "min_trust": min_trust, "tolerance": tolerance })
        }),
    })
}

fn stage_json(stage: &Stage) -> Value {
    let Stage {
        moves_per_particle,
        max_cycles,
        rotation_probability,
        paired_rotations,
        target_acceptance,
        translation,
        rotation,
        strain,
        convergence_window,
        convergence_tol,
        reexpansion,
        reexpand_ratio,
        min_reexpansion,
    } = stage;
    let StrainStep { max, attempts, shrink, uphill, cap } = strain;
    json!({
        "moves_per_particle": moves_per_particle,
        "max_cycles": max_cycles,
        "rotation_probability": rotation_probability,
        "paired_rotations": paired_rotations,
        "target_acceptance": target_acceptance,
        "translation": translation,
        "rotation": rotation,
        "strain": { "max": max, "attempts": attempts, "shrink": shrink, "uphill": uphill, "cap": cap },
        "convergence_window": convergence_window,
        "convergence_tol": convergence_tol,
        "reexpansion": reexpansion,
        "reexpand_ratio": reexpand_ratio,
        "min_reexpansion": min_reexpansion,
    })
}

/// What a packing file records of the run that found it: the basis sizes,
/// seeds, start density and the full schedule.
pub fn settings_json(plan: &RunPlan) -> Value {
    json!({
        "sizes": plan.sizes,
        "seeds": plan.seeds,
        "start_density": plan.start_density,
        "schedule": schedule_json(&plan.schedule),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sizes_of(text: &str) -> Result<Vec<usize>> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("runs/test.toml");
        Ok(parse_run(&path, &format!("shape = \"../shapes/octagon.toml\"\n{text}"), &[])?.sizes)
    }

    #[test]
    fn one_basis_runs_alone_and_lists_add_their_divisors() {
        assert_eq!(sizes_of("").unwrap(), [1]);
        assert_eq!(sizes_of("basis = 4").unwrap(), [4]);
        assert_eq!(sizes_of("basis = [4, 3]").unwrap(), [1, 2, 3, 4]);
        assert_eq!(sizes_of("basis = \"1-6\"").unwrap(), [1, 2, 3, 4, 5, 6]);
        assert_eq!(sizes_of("basis = \"6\"").unwrap(), [1, 2, 3, 6]);
        assert!(sizes_of("basis = [2, 2]").unwrap_err().to_string().contains("listed twice"));
        assert_eq!(with_divisors(&[4, 6]), [1, 2, 3, 4, 6]);
    }

    #[test]
    fn a_shape_file_searches_one_to_six() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("shapes/octagon.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let plan = plan_for_shape(&path, &text, &[]).unwrap();
        assert_eq!(plan.sizes, [1, 2, 3, 4, 5, 6]);
        assert_eq!(plan.basis, 1);
    }

    #[test]
    fn the_reference_follows_the_parameters_that_were_set() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("runs/test.toml");
        let reference = |text: &str, sets: &[(String, f64)]| {
            let text = format!("shape = \"../shapes/concave_curved_triangle.toml\"\n{text}");
            parse_run(&path, &text, sets).unwrap().reference
        };
        let kp = |v: f64| vec![("k_prime".to_string(), v)];
        // The shape file names the k' = 1/20 entry; a run file or --set that
        // changes k' takes the entry of the new value.
        assert_eq!(reference("", &[]).as_deref(), Some("ajt-fig17-concave-curvedtri-kp1/20"));
        assert_eq!(
            reference("set = { k_prime = 0.27 }", &[]).as_deref(),
            Some("ajt-fig17-concave-curvedtri-kp27/100")
        );
        assert_eq!(reference("", &kp(0.45)).as_deref(), Some("ajt-fig17-concave-curvedtri-kp9/20"));
        assert_eq!(reference("", &kp(0.3)), None);
        // A run file's own reference holds for the parameters it sets, not
        // for ones set on top.
        let own = "set = { k_prime = 0.27 }\nreference = \"ajt-fig17-concave-curvedtri-kp27/100\"";
        assert_eq!(reference(own, &[]).as_deref(), Some("ajt-fig17-concave-curvedtri-kp27/100"));
        assert_eq!(reference(own, &kp(0.45)).as_deref(), Some("ajt-fig17-concave-curvedtri-kp9/20"));
    }
}
