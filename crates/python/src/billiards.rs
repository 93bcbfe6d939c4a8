//! `densest.billiards`: packings of growing disks (densest-billiards) with
//! the defaults, seeds and result JSON of `densest billiards`; the
//! container's frame, the grain analysis and the float32-safe GSD frame of
//! a result. The runner is a binary, not a library, so its plan
//! (`input/billiards_file.rs`), its JSON (`cmd/billiards.rs`) and its GSD
//! frame (`gsd_export/disks.rs`) are mirrored here field for field.

use crate::value_error;
use crate::watch::{Value, Watch, watched};
use densest_billiards::{
    BilliardsError, ContactKind, Container, Disk, Frame, GrainThresholds, Grains, Observer, Packing, Params,
    Progress, RateMeter, Restarts, Start, StopReason, find_grains, ladder_rate, search, start,
};
use densest_shapes::CONTACT_TOLERANCE;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Largest number of disks for which the defaults search several seeds on
/// the rate ladder, each with restarts.
const SMALL_N: usize = 64;

/// Default number of seeds up to [`SMALL_N`] disks (else 1).
const SMALL_SEEDS: u64 = 16;

/// Default number of restarts per seed up to [`SMALL_N`] disks (else 0).
const SMALL_RESTARTS: usize = 3;

/// Default displacement of a shake, in disk radii.
const SHAKE: f64 = 0.25;

/// The shaken disks regrow from this fraction of the largest radius their
/// centres allow.
const REGROW_FROM: f64 = 0.8;

/// Most seeds of one run.
const MAX_SEEDS: u64 = 100_000;

/// Relative difference of density within which two packings count as the same.
const SAME_PACKING: f64 = 1e-9;

/// The container of a name and an optional aspect (torus and strip only).
pub(crate) fn parse_container(name: &str, aspect: Option<f64>) -> PyResult<Container> {
    let a = aspect.unwrap_or(1.0);
    let c = match name {
        "torus" => Container::Torus { aspect: a },
        "strip" => Container::Strip { aspect: aspect.unwrap_or(0.25) },
        "hexagon" => Container::Hexagon,
        "square" => Container::Square,
        "circle" => Container::Circle,
        "triangle" => Container::Triangle,
        other => {
            return Err(value_error(format!(
                "container: unknown container {other:?}: use torus, strip, hexagon, square, circle or triangle"
            )));
        }
    };
    if aspect.is_some() && !matches!(c, Container::Torus { .. } | Container::Strip { .. }) {
        return Err(value_error(format!("aspect: applies to the torus and the strip only, not the {name}")));
    }
    Ok(c)
}

/// Everything a run needs, resolved from the keyword arguments.
struct Plan {
    params: Params,
    ladder: bool,
    restarts: Restarts,
    seeds: u64,
    first_seed: u64,
    reference: Option<f64>,
}

/// The keyword arguments of [`billiards`], all optional but the container.
#[derive(Default)]
struct Options {
    n: Option<usize>,
    seeds: Option<u64>,
    first_seed: Option<u64>,
    rate: Option<f64>,
    aspect: Option<f64>,
    stop: Option<f64>,
    window: Option<u64>,
    max_collisions: Option<u64>,
    hex: Option<String>,
    shrink: Option<f64>,
    enlarge: Option<f64>,
    restarts: Option<usize>,
    shake: Option<f64>,
    polish: bool,
    reference_phi: Option<f64>,
}

/// The hexagonal start `hex` asks for: `"ROWSxPER_ROW"` (torus, strip,
/// square) or `"K"` (the 3K² perfect arrangement of the periodic hexagon).
fn hex_start(container: Container, spec: &str) -> PyResult<Vec<[f64; 2]>> {
    if container == Container::Hexagon {
        let k: usize = spec.trim().parse().map_err(|_| value_error(format!("hex {spec:?}: want K")))?;
        if k == 0 || k > 2000 {
            return Err(value_error(format!("hex: K must be between 1 and 2000, got {k}")));
        }
        return Ok(start::hexagon_lattice(k));
    }
    let bad = |what: &str| value_error(format!("hex {spec:?}: {what}"));
    let (r, c) = spec.split_once(['x', 'X']).ok_or_else(|| bad("want ROWSxPER_ROW"))?;
    let rows: usize = r.trim().parse().map_err(|_| bad("bad row count"))?;
    let per: usize = c.trim().parse().map_err(|_| bad("bad per-row count"))?;
    if rows == 0 || per == 0 || rows.saturating_mul(per) > 10_000_000 {
        return Err(bad("rows and per-row counts must be positive (and at most 1e7 disks)"));
    }
    if matches!(container, Container::Circle | Container::Triangle) {
        return Err(value_error("hex: ROWSxPER_ROW is for the torus, strip and square"));
    }
    Ok(start::hex_rows(&container, rows, per))
}

/// The plan of `densest billiards` for these options, with its defaults.
fn plan(container: &str, o: &Options) -> PyResult<Plan> {
    let container = parse_container(container, o.aspect)?;
    let mut n = o.n;
    let start = match &o.hex {
        None => Start::Random,
        Some(spec) => {
            let positions = hex_start(container, spec)?;
            match n {
                Some(k) if k != positions.len() => {
                    return Err(value_error(format!(
                        "n: {k} does not match the hexagonal start's {} disks",
                        positions.len()
                    )));
                }
                _ => n = Some(positions.len()),
            }
            Start::Positions { positions, shrink: o.shrink.unwrap_or(0.999) }
        }
    };
    let n = n.ok_or_else(|| value_error("give n, the number of disks (or a hexagonal start)"))?;
    let mut params = Params::new(container, n);
    params.start = start;
    let small = n <= SMALL_N;
    if let Some(r) = o.rate {
        params.rate = r;
    }
    if let Some(s) = o.stop {
        params.stop_growth = s;
    }
    if let Some(w) = o.window {
        params.window = w;
    }
    if let Some(m) = o.max_collisions {
        params.max_collisions = m;
    }
    if let Some(l) = o.enlarge {
        params.enlarge = l;
    }
    params.polish = o.polish;
    if let Err(e) = params.validate() {
        return Err(match &e {
            BilliardsError::InvalidParameter { name, reason } => value_error(format!("{name}: {reason}")),
            _ => value_error(e),
        });
    }
    let count = o.restarts.unwrap_or(if small { SMALL_RESTARTS } else { 0 });
    let shake = o.shake.unwrap_or(SHAKE);
    if !(shake.is_finite() && shake > 0.0 && shake <= 10.0) {
        return Err(value_error(format!("shake: must be in (0, 10] disk radii, got {shake}")));
    }
    if count > 1000 {
        return Err(value_error(format!("restarts: at most 1000, got {count}")));
    }
    let seeds = o.seeds.unwrap_or(if small { SMALL_SEEDS } else { 1 });
    if seeds == 0 || seeds > MAX_SEEDS {
        return Err(value_error(format!("seeds: must be between 1 and {MAX_SEEDS}, got {seeds}")));
    }
    let first_seed = o.first_seed.unwrap_or(0);
    if first_seed.checked_add(seeds).is_none() {
        return Err(value_error(format!(
            "first_seed: {first_seed} leaves no room for {seeds} seeds below 2^64"
        )));
    }
    Ok(Plan {
        params,
        ladder: small && o.rate.is_none(),
        restarts: Restarts { count, shake, shrink: REGROW_FROM },
        seeds,
        first_seed,
        reference: o.reference_phi,
    })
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
    j: Option<usize>,
    wall: Option<usize>,
    gap: f64,
}

#[derive(Serialize, Clone, Copy)]
struct GrainsOut {
    crystalline_fraction: f64,
    grains: usize,
    mean_size: f64,
    largest: usize,
    largest_fraction: f64,
}

#[derive(Serialize)]
struct GrainDefinition {
    neighbour_cutoff: f64,
    min_neighbours: usize,
    psi6_threshold: f64,
    angle_deg: f64,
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
    certified: Option<bool>,
    phi_dynamics: f64,
    stop: &'static str,
    grains: GrainsOut,
    effective_rate: Option<f64>,
    heating: Option<f64>,
}

#[derive(Serialize)]
struct RunOut {
    seed: u64,
    rate: f64,
    phi: f64,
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

#[derive(Serialize)]
struct Confidence {
    distinct_packings: usize,
    seeds_at_best: usize,
    seeds: usize,
    runs: usize,
    certified: Option<bool>,
}

/// The JSON `densest billiards --json` prints and writes as `best.json`.
#[derive(Serialize)]
struct Output {
    best: PackingOut,
    confidence: Confidence,
    runs: Vec<RunOut>,
    reference: Option<f64>,
    elapsed_s: f64,
    grain_definition: GrainDefinition,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    interrupted: bool,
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

/// A seed's observer: measures the effective rate as the command does and
/// posts each window's report to the watching thread.
struct SeedObserver<'a> {
    seed: u64,
    watch: &'a Watch,
    seeds_done: &'a AtomicU64,
    seeds: u64,
    meter: RateMeter,
    run: u64,
    runs: u64,
    last_collisions: u64,
}

impl Observer for SeedObserver<'_> {
    fn progress(&mut self, p: &Progress) -> bool {
        if self.watch.stopped() {
            return false;
        }
        if p.collisions < self.last_collisions {
            self.run += 1;
        }
        self.last_collisions = p.collisions;
        self.meter.window(p);
        self.watch.report(vec![
            ("seed", Value::Int(self.seed)),
            ("run", Value::Int(self.run)),
            ("runs", Value::Int(self.runs)),
            ("phi", Value::Float(p.phi)),
            ("collisions", Value::Int(p.collisions)),
            ("pressure", Value::Float(p.pressure)),
            ("seeds_done", Value::Int(self.seeds_done.load(Ordering::Relaxed))),
            ("seeds", Value::Int(self.seeds)),
        ]);
        true
    }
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

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Jammed => "jammed",
        StopReason::CollisionLimit => "collision limit",
        StopReason::Observer => "observer",
    }
}

/// One seed's search, as the command runs it.
fn run_seed(plan: &Plan, seed: u64, watch: &Watch, seeds_done: &AtomicU64) -> Result<SeedResult, String> {
    let t = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let runs = if plan.params.enlarge > 0.0 { 1 } else { 1 + plan.restarts.count as u64 };
    let mut observer = SeedObserver {
        seed,
        watch,
        seeds_done,
        seeds: plan.seeds,
        meter: RateMeter::new(plan.params.container, plan.params.n),
        run: 1,
        runs,
        last_collisions: 0,
    };
    let mut params = plan.params.clone();
    if plan.ladder {
        params.rate = ladder_rate(seed);
    }
    let found =
        search(&params, plan.restarts, &mut rng, &mut observer).map_err(|e| format!("seed {seed}: {e}"))?;
    let elapsed_s = t.elapsed().as_secs_f64();
    let (effective_rate, heating) = observer.meter.summary();
    let grains = grain_stats(&found.best.grains());
    seeds_done.fetch_add(1, Ordering::Relaxed);
    Ok(SeedResult {
        seed,
        rate: params.rate,
        packing: found.best,
        run_phis: found.run_phis,
        elapsed_s,
        grains,
        effective_rate,
        heating,
    })
}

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

/// Packs `n` growing disks in `container` (torus, strip, hexagon, square,
/// circle, triangle) from seeds `first_seed ..`, with the defaults,
/// seeds and JSON of `densest billiards` (seed `k` draws from
/// `ChaCha8Rng::seed_from_u64(k)`; seeds run in parallel on rayon's
/// threads with the GIL released). Returns the JSON text of `best.json`.
/// `callback(dict)` gets the latest window report about five times a
/// second; returning `False` (or Ctrl-C) stops every seed where it is.
#[pyfunction]
#[pyo3(signature = (container, n=None, seeds=None, first_seed=None, rate=None, aspect=None, stop=None,
                    window=None, max_collisions=None, hex=None, shrink=None, enlarge=None, restarts=None,
                    shake=None, polish=true, reference_phi=None, callback=None))]
#[allow(clippy::too_many_arguments)]
fn billiards(
    py: Python<'_>,
    container: &str,
    n: Option<usize>,
    seeds: Option<u64>,
    first_seed: Option<u64>,
    rate: Option<f64>,
    aspect: Option<f64>,
    stop: Option<f64>,
    window: Option<u64>,
    max_collisions: Option<u64>,
    hex: Option<String>,
    shrink: Option<f64>,
    enlarge: Option<f64>,
    restarts: Option<usize>,
    shake: Option<f64>,
    polish: bool,
    reference_phi: Option<f64>,
    callback: Option<Py<PyAny>>,
) -> PyResult<String> {
    let options = Options {
        n,
        seeds,
        first_seed,
        rate,
        aspect,
        stop,
        window,
        max_collisions,
        hex,
        shrink,
        enlarge,
        restarts,
        shake,
        polish,
        reference_phi,
    };
    let plan = plan(container, &options)?;
    let t0 = Instant::now();
    let watch = Watch::default();
    let seeds_done = AtomicU64::new(0);
    let seed_list: Vec<u64> = (0..plan.seeds).map(|k| plan.first_seed + k).collect();
    let (results, interrupted, error) = watched(py, callback.as_ref(), &watch, || {
        seed_list
            .par_iter()
            .map(
                |&seed| if watch.stopped() { None } else { Some(run_seed(&plan, seed, &watch, &seeds_done)) },
            )
            .collect::<Vec<_>>()
    });
    if let Some(e) = error {
        return Err(e);
    }
    let results: Vec<SeedResult> =
        results.into_iter().flatten().collect::<Result<_, _>>().map_err(value_error)?;
    let best = results
        .iter()
        .max_by(|a, b| a.packing.phi.total_cmp(&b.packing.phi).then(b.seed.cmp(&a.seed)))
        .ok_or_else(|| value_error("no seed finished"))?;
    let t = GrainThresholds::default();
    let out = Output {
        best: packing_out(best),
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
        elapsed_s: t0.elapsed().as_secs_f64(),
        grain_definition: GrainDefinition {
            neighbour_cutoff: t.neighbour_cutoff,
            min_neighbours: t.min_neighbours,
            psi6_threshold: t.psi6,
            angle_deg: t.angle_deg,
            min_grain: t.min_grain,
        },
        interrupted,
    };
    serde_json::to_string_pretty(&out).map_err(value_error)
}

/// The disks of `(x, y, r)` triples, each radius positive and every
/// coordinate finite.
fn disks_of(disks: &[(f64, f64, f64)]) -> PyResult<Vec<Disk>> {
    disks
        .iter()
        .enumerate()
        .map(|(i, &(x, y, r))| {
            if !(x.is_finite() && y.is_finite() && r.is_finite() && r > 0.0) {
                return Err(value_error(format!(
                    "disks[{i}] = ({x}, {y}, {r}): finite centre, positive radius"
                )));
            }
            Ok(Disk { x, y, r })
        })
        .collect()
}

/// The container's frame: `(origin, basis rows, periodic per row, area)`.
#[pyfunction]
#[pyo3(signature = (container, aspect=None))]
#[allow(clippy::type_complexity)]
fn container_frame(
    container: &str,
    aspect: Option<f64>,
) -> PyResult<([f64; 2], [[f64; 2]; 2], [bool; 2], f64)> {
    let c = parse_container(container, aspect)?;
    let f = c.frame();
    Ok((f.origin, f.basis, f.periodic, c.area()))
}

/// The grain analysis of disks in a container at the default thresholds:
/// per disk ψ6 (complex), its neighbour count, whether it is
/// crystalline, and its grain (or `None`).
#[pyfunction]
#[pyo3(signature = (container, aspect, disks))]
#[allow(clippy::type_complexity)]
fn disk_grains(
    container: &str,
    aspect: Option<f64>,
    disks: Vec<(f64, f64, f64)>,
) -> PyResult<(Vec<(f64, f64)>, Vec<usize>, Vec<bool>, Vec<Option<usize>>)> {
    let c = parse_container(container, aspect)?;
    let g = find_grains(c, &disks_of(&disks)?, GrainThresholds::default());
    Ok((g.psi6.iter().map(|p| (p[0], p[1])).collect(), g.neighbours, g.crystalline, g.grain))
}

/// The float32 values of a disk frame, and where the container lies in them.
struct DiskFrame {
    box_: [f32; 6],
    position: Vec<[f32; 3]>,
    diameter: Vec<f32>,
    scale: f64,
    centre: [f64; 2],
}

impl DiskFrame {
    /// Overlapping pairs (minimum images in the periodic box) and disks
    /// crossing a hard wall, from the float32 values in f64, touching
    /// allowed within [`CONTACT_TOLERANCE`] of the larger radius.
    fn overlaps(&self, container: Container) -> usize {
        let [lx, ly, _, xy, _, _] = self.box_.map(f64::from);
        let frame = Frame { origin: [0.0, 0.0], basis: [[lx, 0.0], [xy * ly, ly]], periodic: [true, true] };
        let p: Vec<[f64; 2]> = self.position.iter().map(|q| [f64::from(q[0]), f64::from(q[1])]).collect();
        let r: Vec<f64> = self.diameter.iter().map(|&d| 0.5 * f64::from(d)).collect();
        let mut count = 0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = frame.min_image([p[j][0] - p[i][0], p[j][1] - p[i][1]]);
                let reach = r[i] + r[j] - CONTACT_TOLERANCE * r[i].max(r[j]);
                count += usize::from(d[0] * d[0] + d[1] * d[1] < reach * reach);
            }
        }
        let (s, c) = (self.scale, self.centre);
        for (q, &ri) in p.iter().zip(&r) {
            let inside = ri * (1.0 - CONTACT_TOLERANCE);
            let x = [q[0] + s * c[0], q[1] + s * c[1]];
            let off_wall = container
                .walls()
                .iter()
                .any(|w| w.normal[0] * x[0] + w.normal[1] * x[1] - s * w.offset < inside);
            let off_circle = container.circle_radius().is_some_and(|rc| x[0].hypot(x[1]) > s * rc - inside);
            count += usize::from(off_wall || off_circle);
        }
        count
    }
}

/// Relative step of the scale search: float32 rounds to 2⁻²⁴.
const SCALE_STEP: f64 = 1.0 / (1u64 << 24) as f64;

/// Largest scale tried.
const MAX_SCALE: f64 = 1.0 + 1e-3;

/// Bisection steps between the last failing and the first overlap-free scale.
const SCALE_BISECTIONS: usize = 12;

/// The smallest factor found that leaves `overlaps(factor)` zero (1, or the
/// first of `1 + 2^k·2⁻²⁴` that does, narrowed by bisection), and the
/// overlaps at 1.
fn overlap_free_scale(mut overlaps: impl FnMut(f64) -> usize) -> PyResult<(f64, usize)> {
    let at_one = overlaps(1.0);
    if at_one == 0 {
        return Ok((1.0, 0));
    }
    let (mut lo, mut hi) = (1.0, 1.0 + SCALE_STEP);
    while overlaps(hi) != 0 {
        lo = hi;
        hi = 1.0 + 2.0 * (hi - 1.0);
        if hi > MAX_SCALE {
            return Err(value_error(format!(
                "the float32 values overlap ({at_one} pairs) however the box is scaled up to {MAX_SCALE}"
            )));
        }
    }
    for _ in 0..SCALE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if overlaps(mid) == 0 { hi = mid } else { lo = mid }
    }
    Ok((hi, at_one))
}

/// The chunks of the one-frame GSD file `densest billiards --gsd` writes
/// for these disks (HOOMD schema, Lz = 0; box and positions scaled out by
/// the smallest factor found that leaves the float32 values overlap-free),
/// as a dict of chunk name (without `particles/`, `configuration/`,
/// `log/densest/`) to values.
#[pyfunction]
#[pyo3(signature = (container, aspect, disks))]
fn disk_gsd_frame<'py>(
    py: Python<'py>,
    container: &str,
    aspect: Option<f64>,
    disks: Vec<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = parse_container(container, aspect)?;
    let disks = disks_of(&disks)?;
    if disks.is_empty() {
        return Err(value_error("the packing holds no disk"));
    }
    let frame = c.frame();
    let [a, b] = frame.basis;
    let largest = disks.iter().map(|d| 2.0 * d.r).fold(0.0, f64::max);
    let lx = a[0] + if frame.periodic[0] { 0.0 } else { largest };
    let ly = b[1] + if frame.periodic[1] { 0.0 } else { largest };
    let xy = b[0] / b[1];
    let centre = [frame.origin[0] + 0.5 * (a[0] + b[0]), frame.origin[1] + 0.5 * (a[1] + b[1])];
    let positions: Vec<[f64; 2]> = disks
        .iter()
        .map(|d| {
            let p = frame.wrap([d.x, d.y]);
            let q = [p[0] - centre[0], p[1] - centre[1]];
            let f2 = q[1] / ly;
            let f1 = (q[0] - f2 * xy * ly) / lx;
            let (f1, f2) = (f1 - (f1 + 0.5).floor(), f2 - (f2 + 0.5).floor());
            [f1 * lx + f2 * xy * ly, f2 * ly]
        })
        .collect();
    let diameter: Vec<f32> = disks.iter().map(|d| (2.0 * d.r) as f32).collect();
    let frame_at = |scale: f64| DiskFrame {
        box_: [scale * lx, scale * ly, 0.0, xy, 0.0, 0.0].map(|v| v as f32),
        position: positions.iter().map(|p| [(scale * p[0]) as f32, (scale * p[1]) as f32, 0.0]).collect(),
        diameter: diameter.clone(),
        scale,
        centre,
    };
    let (scale, unscaled) = py.detach(|| overlap_free_scale(|s| frame_at(s).overlaps(c)))?;
    let out = frame_at(scale);
    let mut kinds: Vec<f32> = Vec::new();
    let typeid: Vec<u32> = diameter
        .iter()
        .map(|d| {
            let k = kinds.iter().position(|k| k == d).unwrap_or_else(|| {
                kinds.push(*d);
                kinds.len() - 1
            });
            k as u32
        })
        .collect();
    let types: Vec<String> = (0..kinds.len())
        .map(|k| if kinds.len() == 1 { "disk".to_string() } else { format!("disk{k}") })
        .collect();
    let d = PyDict::new(py);
    d.set_item("box", out.box_.to_vec())?;
    d.set_item("position", out.position)?;
    d.set_item("diameter", out.diameter)?;
    d.set_item("typeid", typeid)?;
    d.set_item("types", types)?;
    d.set_item("sphere_diameters", kinds)?;
    d.set_item("container", c.name())?;
    d.set_item("box_f64", vec![lx, ly, xy])?;
    d.set_item("position_f64", positions)?;
    d.set_item("radius_f64", disks.iter().map(|d| d.r).collect::<Vec<_>>())?;
    d.set_item("container_origin", vec![[-scale * centre[0], -scale * centre[1]]])?;
    d.set_item("scale", scale)?;
    d.set_item("unscaled_float32_overlaps", unscaled as u64)?;
    Ok(d)
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(billiards, m)?)?;
    m.add_function(wrap_pyfunction!(container_frame, m)?)?;
    m.add_function(wrap_pyfunction!(disk_grains, m)?)?;
    m.add_function(wrap_pyfunction!(disk_gsd_frame, m)?)?;
    Ok(())
}
