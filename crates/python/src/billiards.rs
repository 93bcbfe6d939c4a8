//! `densest.billiards`: packings of growing disks (densest-billiards) with
//! the defaults, seeds and result JSON of `densest billiards`; the
//! container's frame, the grain analysis and the GSD file of a result
//! (written by the command's library). The result JSON is the library's
//! (`densest::formats::billiards_json`); the command's plan
//! (`input/billiards_file.rs`) is part of the command, not of its library,
//! so it is mirrored here.

use crate::value_error;
use crate::watch::{Value, Watch, watched};
use densest::formats::billiards_json::{self, SeedResult, grain_stats};
use densest::formats::{containers, gsd_export};
use densest_billiards::{
    BilliardsError, Container, Disk, GrainThresholds, Observer, Params, Progress, RateMeter, Restarts, Start,
    find_grains, ladder_rate, search, start,
};
use pyo3::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::path::Path;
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

/// The container of a name and an optional aspect (torus and strip only),
/// as run files and flags name it; the error names the argument.
pub(crate) fn parse_container(name: &str, aspect: Option<f64>) -> PyResult<Container> {
    containers::parse_container(name, aspect).map_err(|e| {
        let key = if e.to_string().starts_with("unknown") { "container" } else { "aspect" };
        value_error(format!("{key}: {e}"))
    })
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
    let out = billiards_json::output(&results, best, plan.reference, t0.elapsed().as_secs_f64(), interrupted);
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

/// Writes a billiards result (the JSON text of `best.json`, or its `best`
/// packing) to `path` as the one-frame GSD file `densest billiards --gsd`
/// writes (HOOMD schema, Lz = 0, `Sphere` shapes, float32 overlap-free;
/// the text kept in `log/densest/billiards_json`).
#[pyfunction]
fn write_disks_gsd(py: Python<'_>, path: &str, result: &str) -> PyResult<()> {
    let value: serde_json::Value = serde_json::from_str(result).map_err(value_error)?;
    let (container, disks, phi) = gsd_export::billiards_packing(&value)
        .ok_or_else(|| value_error("not a billiards result (no container and disks)"))?
        .map_err(value_error)?;
    py.detach(|| gsd_export::write_disks(Path::new(path), container, &disks, phi, result))
        .map_err(value_error)
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(billiards, m)?)?;
    m.add_function(wrap_pyfunction!(container_frame, m)?)?;
    m.add_function(wrap_pyfunction!(disk_grains, m)?)?;
    m.add_function(wrap_pyfunction!(write_disks_gsd, m)?)?;
    Ok(())
}
