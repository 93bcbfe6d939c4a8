//! The billiards result file (`densest billiards --json`, `best.json`):
//! every seed's summary and the best packing with its contacts, grains and
//! the search's confidence, built from the seeds' results. The command and
//! the Python package write it through [`output`].

use densest_billiards::{ContactKind, Container, GrainThresholds, Grains, Packing, StopReason};
use serde::Serialize;

/// A disk of the result file.
#[derive(Serialize)]
struct DiskOut {
    x: f64,
    y: f64,
    r: f64,
}

/// A contact of the result file.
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
pub struct GrainsOut {
    /// Fraction of the disks with |ψ6| above the threshold.
    pub crystalline_fraction: f64,
    /// Number of grains of at least `min_grain` disks.
    pub grains: usize,
    /// Mean size of those grains, in disks.
    pub mean_size: f64,
    /// Size of the largest grain, in disks.
    pub largest: usize,
    /// The largest grain over n.
    pub largest_fraction: f64,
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

/// The best packing, as `best` of the result file.
#[derive(Serialize)]
pub struct PackingOut {
    /// Packing fraction.
    pub phi: f64,
    /// Number of disks.
    pub n: usize,
    container: String,
    aspect: Option<f64>,
    /// The seed that found it.
    pub seed: u64,
    /// The seed's expansion rate.
    pub rate: f64,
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

/// One seed's summary, an entry of `runs`.
#[derive(Serialize)]
pub struct RunOut {
    /// The seed.
    pub seed: u64,
    /// The expansion rate of this seed's runs.
    pub rate: f64,
    /// Its densest packing's fraction.
    pub phi: f64,
    /// The density of each of the seed's runs: the random start, then the restarts.
    run_phis: Vec<f64>,
    /// Contacts of that packing.
    pub contacts: usize,
    /// Its rattlers.
    pub rattlers: usize,
    /// Collisions of its search.
    pub collisions: u64,
    /// Seconds of its search.
    pub elapsed_s: f64,
    /// Whether the packing was polished.
    pub polished: bool,
    grains: GrainsOut,
    effective_rate: Option<f64>,
    heating: Option<f64>,
}

/// How sure the search is of its best packing.
#[derive(Serialize)]
pub struct Confidence {
    /// Distinct densities (to [`SAME_PACKING`]) among all runs of all seeds.
    pub distinct_packings: usize,
    /// Seeds whose densest packing is the best one (to [`SAME_PACKING`]).
    pub seeds_at_best: usize,
    /// Seeds run.
    pub seeds: usize,
    /// Runs over all seeds (random starts and restarts).
    pub runs: usize,
    /// Whether the polishing LP certifies the best packing as jammed.
    pub certified: Option<bool>,
}

/// Relative difference of density within which two packings count as the same.
const SAME_PACKING: f64 = 1e-9;

/// The result file: what `densest billiards --json` prints and writes as
/// `best.json` (docs/FILES.md).
#[derive(Serialize)]
pub struct Output {
    /// The densest packing over the seeds.
    pub best: PackingOut,
    /// How sure the search is of it.
    pub confidence: Confidence,
    /// Every seed's summary.
    pub runs: Vec<RunOut>,
    reference: Option<f64>,
    elapsed_s: f64,
    grain_definition: GrainDefinition,
    /// Set when a signal stopped the seeds before they jammed.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    interrupted: bool,
}

/// One seed's outcome.
pub struct SeedResult {
    /// The seed.
    pub seed: u64,
    /// Its expansion rate.
    pub rate: f64,
    /// Its densest packing.
    pub packing: Packing,
    /// The density of each of its runs: the random start, then the restarts.
    pub run_phis: Vec<f64>,
    /// Seconds of its search.
    pub elapsed_s: f64,
    /// The grain statistics of its packing.
    pub grains: GrainsOut,
    /// Effective expansion rate over the ordering stretch, if measured.
    pub effective_rate: Option<f64>,
    /// Mean r.m.s. speed over the ordering stretch, in units of the rescaled speed.
    pub heating: Option<f64>,
}

/// The grain statistics of a packing's grains.
pub fn grain_stats(g: &Grains) -> GrainsOut {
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

/// The result file's form of a seed's packing.
fn packing_out(r: &SeedResult) -> PackingOut {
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

/// The result file of a search: its seeds' results (in seed order), the
/// best of them, the reference density if any, the seconds it took, and
/// whether a stop request cut it short.
pub fn output(
    results: &[SeedResult],
    best: &SeedResult,
    reference: Option<f64>,
    elapsed_s: f64,
    interrupted: bool,
) -> Output {
    Output {
        best: packing_out(best),
        confidence: confidence(results, &best.packing),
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
        reference,
        elapsed_s,
        grain_definition: grain_definition(),
        interrupted,
    }
}
