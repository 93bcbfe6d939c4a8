//! `densest billiards`: event-driven growing-disk packings (Lubachevsky,
//! Graham & Stillinger 1997).
//!
//! Seeds run in parallel (rayon); seed `k` draws from
//! `ChaCha8Rng::seed_from_u64(k)`, so every seed's packing is the same
//! whatever the thread count. A run file (`runs/billiards_*.toml`) holds the
//! same options as the flags; flags given on the command line win.

use crate::packing_file::write_atomic;
use anyhow::{Context, Result, bail};
use clap::Args;
use densest_billiards::{
    ContactKind, Container, Disk, GrainThresholds, Grains, Observer, Packing, Params, Progress, Start,
    StopReason, pack, start,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest billiards`.
#[derive(Args, Debug, Default)]
pub struct BilliardsArgs {
    /// Run file (TOML) with the options below; flags override it.
    pub file: Option<PathBuf>,
    /// Container: torus, strip, hexagon, square, circle or triangle.
    #[arg(long)]
    pub container: Option<String>,
    /// Number of disks.
    #[arg(long)]
    pub n: Option<usize>,
    /// Number of seeds (run in parallel); the best packing is reported.
    #[arg(long)]
    pub seeds: Option<u64>,
    /// First seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Expansion rate E (diameter growth per unit time, in mean spacings).
    #[arg(long = "rate", visible_alias = "expansion", allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// Height over width of the torus or strip.
    #[arg(long, allow_negative_numbers = true)]
    pub aspect: Option<f64>,
    /// Stop when the relative radius growth over a window falls below this.
    #[arg(long, allow_negative_numbers = true)]
    pub stop: Option<f64>,
    /// Collisions per window (velocity rescaling and stop test); 0 = 50 n.
    #[arg(long)]
    pub window: Option<u64>,
    /// Hard limit on collisions per seed.
    #[arg(long)]
    pub max_collisions: Option<u64>,
    /// Start from a hexagonal arrangement, ROWSxPER_ROW (torus, strip, square), or K for
    /// the 3K² perfect arrangement of the periodic hexagon.
    #[arg(long)]
    pub hex: Option<String>,
    /// Starting radius of a hexagonal start, as a fraction of the largest that fits.
    #[arg(long, allow_negative_numbers = true)]
    pub shrink: Option<f64>,
    /// Enlarge one disk (the most central) to diameter 1 + λ times the others'.
    #[arg(long, allow_negative_numbers = true)]
    pub enlarge: Option<f64>,
    /// Skip the final polishing step.
    #[arg(long)]
    pub no_polish: bool,
    /// Threads (default: rayon's choice).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write an SVG picture of the best packing here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write best.json, best.svg and best.png into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Report progress on stderr.
    #[arg(long, short)]
    pub verbose: bool,
}

/// The options a run file may hold (all optional, same names as the flags).
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct RunFile {
    /// Free text for the reader of the file; not used.
    #[serde(rename = "description")]
    _description: Option<String>,
    container: Option<String>,
    n: Option<usize>,
    seeds: Option<u64>,
    seed: Option<u64>,
    rate: Option<f64>,
    aspect: Option<f64>,
    stop: Option<f64>,
    window: Option<u64>,
    max_collisions: Option<u64>,
    hex: Option<String>,
    shrink: Option<f64>,
    enlarge: Option<f64>,
    polish: Option<bool>,
    reference_phi: Option<f64>,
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
    /// Other disk, or null for a wall.
    j: Option<usize>,
    /// Wall index (flat walls in container order; the circle is 0), or null.
    wall: Option<usize>,
    gap: f64,
}

/// Grain statistics of one packing (see `densest_billiards::Packing::grains`).
#[derive(Serialize, Clone, Copy)]
struct GrainsOut {
    /// Fraction of the disks with |ψ6| above the threshold.
    crystalline_fraction: f64,
    /// Number of grains of at least `min_grain` disks.
    grains: usize,
    /// Mean size of those grains, in disks.
    mean_size: f64,
    /// Size of the largest grain, in disks.
    largest: usize,
    /// The largest grain over n.
    largest_fraction: f64,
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
    phi_dynamics: f64,
    stop: &'static str,
    grains: GrainsOut,
    /// Effective expansion rate over the ordering stretch (see `RateMeter`).
    effective_rate: Option<f64>,
    /// Mean r.m.s. speed over the ordering stretch, in units of the speed
    /// the velocities are rescaled to.
    heating: Option<f64>,
}

#[derive(Serialize)]
struct RunOut {
    seed: u64,
    phi: f64,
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
struct Output {
    best: PackingOut,
    runs: Vec<RunOut>,
    reference: Option<f64>,
    elapsed_s: f64,
    grain_definition: GrainDefinition,
}

/// Everything a run needs, resolved from the file and the flags.
pub(crate) struct Plan {
    params: Params,
    seeds: u64,
    first_seed: u64,
    reference: Option<f64>,
}

fn parse_container(name: &str, aspect: Option<f64>) -> Result<Container> {
    let a = aspect.unwrap_or(1.0);
    let c = match name {
        "torus" => Container::Torus { aspect: a },
        "strip" => Container::Strip { aspect: aspect.unwrap_or(0.25) },
        "hexagon" => Container::Hexagon,
        "square" => Container::Square,
        "circle" => Container::Circle,
        "triangle" => Container::Triangle,
        other => bail!("unknown container {other:?}: use torus, strip, hexagon, square, circle or triangle"),
    };
    if aspect.is_some() && !matches!(c, Container::Torus { .. } | Container::Strip { .. }) {
        bail!("--aspect applies to the torus and the strip only, not the {name}");
    }
    Ok(c)
}

pub(crate) fn plan(args: &BilliardsArgs) -> Result<Plan> {
    let file: RunFile = match &args.file {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            toml::from_str(&text).with_context(|| format!("parsing run file {}", p.display()))?
        }
        None => RunFile::default(),
    };
    let name = args.container.clone().or(file.container).context("give --container (or a run file)")?;
    let container = parse_container(&name, args.aspect.or(file.aspect))?;
    let hex = args.hex.clone().or(file.hex);
    let mut n = args.n.or(file.n);
    let start = match &hex {
        None => Start::Random,
        Some(spec) => {
            let positions = if container == Container::Hexagon {
                let k: usize = spec.trim().parse().with_context(|| format!("--hex {spec:?}: want K"))?;
                if k == 0 || k > 2000 {
                    bail!("--hex K must be between 1 and 2000, got {k}");
                }
                start::hexagon_lattice(k)
            } else {
                let (r, c) = spec
                    .split_once(['x', 'X'])
                    .with_context(|| format!("--hex {spec:?}: want ROWSxPER_ROW"))?;
                let rows: usize =
                    r.trim().parse().with_context(|| format!("--hex {spec:?}: bad row count"))?;
                let per: usize =
                    c.trim().parse().with_context(|| format!("--hex {spec:?}: bad per-row count"))?;
                if rows == 0 || per == 0 || rows.saturating_mul(per) > 10_000_000 {
                    bail!("--hex {spec:?}: rows and per-row counts must be positive (and at most 1e7 disks)");
                }
                if matches!(container, Container::Circle | Container::Triangle) {
                    bail!("--hex ROWSxPER_ROW is for the torus, strip and square");
                }
                start::hex_rows(&container, rows, per)
            };
            match n {
                Some(k) if k != positions.len() => {
                    bail!("--n {k} does not match the hexagonal start's {} disks", positions.len())
                }
                _ => n = Some(positions.len()),
            }
            Start::Positions { positions, shrink: args.shrink.or(file.shrink).unwrap_or(0.999) }
        }
    };
    let n = n.context("give --n (or a run file)")?;
    let mut params = Params::new(container, n);
    params.start = start;
    if let Some(r) = args.rate.or(file.rate) {
        params.rate = r;
    }
    if let Some(s) = args.stop.or(file.stop) {
        params.stop_growth = s;
    }
    if let Some(w) = args.window.or(file.window) {
        params.window = w;
    }
    if let Some(m) = args.max_collisions.or(file.max_collisions) {
        params.max_collisions = m;
    }
    if let Some(l) = args.enlarge.or(file.enlarge) {
        params.enlarge = l;
    }
    params.polish = !args.no_polish && file.polish.unwrap_or(true);
    let seeds = args.seeds.or(file.seeds).unwrap_or(1);
    if seeds == 0 || seeds > 100_000 {
        bail!("--seeds must be between 1 and 100000, got {seeds}");
    }
    Ok(Plan {
        params,
        seeds,
        first_seed: args.seed.or(file.seed).unwrap_or(0),
        reference: file.reference_phi,
    })
}

/// Reduced pressure from which on the structure is frozen: the dynamics
/// then slows the growth below the nominal rate (its `FREEZE_PRESSURE`).
const FROZEN_PRESSURE: f64 = 1e3;

/// Density from which on the disks order: the hard-disk fluid turns
/// hexatic and solid at φ ≈ 0.70–0.72. The *ordering stretch* of a run, over
/// which the effective rate is reported, runs from the window that reaches
/// this density to the last one below [`FROZEN_PRESSURE`].
const ORDERING_PHI: f64 = 0.70;

/// The effective expansion rate, measured from the window reports.
///
/// In a window of `W` collisions with reduced pressure `Z − 1` (the collision
/// virial), hard disks of diameter `σ` travel, each, a path
/// `∫v dt = W σ √(2π) / (2 N (Z − 1))` at r.m.s. speed `v` (Enskog: the
/// collision rate per disk is `2ρσg(σ)√(πkT)` and `Z − 1 = (π/2)ρσ²g(σ)`).
/// The effective rate is the diameter growth over that path, `Δσ / ∫v dt`:
/// `E` itself while the speed stays at its rescaled value, less as the
/// disks heat up between rescalings. Over a stretch of windows it is
/// `ΣΔσ / Σ∫v dt`; the heating is `Σ∫v dt / (v₀ ΣΔt)`, `v₀` the rescaled speed.
#[derive(Default)]
struct RateMeter {
    /// Mean spacing √(area / n): the rescaled r.m.s. speed per unit time.
    spacing: f64,
    n: f64,
    last_collisions: u64,
    last_time: f64,
    /// Sums over the ordering stretch: diameter growth, path, time.
    growth: f64,
    path: f64,
    time: f64,
}

impl RateMeter {
    fn new(container: Container, n: usize) -> RateMeter {
        RateMeter { spacing: (container.area() / n as f64).sqrt(), n: n as f64, ..RateMeter::default() }
    }

    /// Takes one window's report; returns its effective rate and heating.
    fn window(&mut self, p: &Progress) -> Option<(f64, f64)> {
        let collisions = (p.collisions - self.last_collisions) as f64;
        let dt = p.time - self.last_time;
        self.last_collisions = p.collisions;
        self.last_time = p.time;
        if !(p.pressure > 0.0 && dt > 0.0 && p.rel_growth.is_finite()) {
            return None;
        }
        // Equal disks: φ = nπR²/area, so R = ℓ √(φ/π).
        let sigma = 2.0 * self.spacing * (p.phi / std::f64::consts::PI).sqrt();
        let growth = sigma * p.rel_growth;
        let path = collisions * sigma * (2.0 * std::f64::consts::PI).sqrt() / (2.0 * self.n * p.pressure);
        if p.phi >= ORDERING_PHI && p.pressure < FROZEN_PRESSURE {
            self.growth += growth;
            self.path += path;
            self.time += dt;
        }
        Some((growth / path, path / (self.spacing * dt)))
    }

    /// Effective rate and heating over the ordering stretch, if the run had one.
    fn summary(&self) -> (Option<f64>, Option<f64>) {
        if self.path > 0.0 {
            (Some(self.growth / self.path), Some(self.path / (self.spacing * self.time)))
        } else {
            (None, None)
        }
    }
}

struct Reporter {
    seed: u64,
    verbose: bool,
    meter: RateMeter,
}

impl Observer for Reporter {
    fn progress(&mut self, p: &Progress) -> bool {
        let rate = self.meter.window(p);
        if self.verbose {
            let (e, heat) = rate.unwrap_or((f64::NAN, f64::NAN));
            eprintln!(
                "seed {}: {} collisions, phi {:.12}, growth {:.2e}, t {:.4}, Z {:.3e}, E_eff {:.3e}, heating {:.3}",
                self.seed, p.collisions, p.phi, p.rel_growth, p.time, p.pressure, e, heat
            );
        }
        true
    }
}

/// One seed's outcome.
struct SeedResult {
    seed: u64,
    packing: Packing,
    elapsed_s: f64,
    grains: GrainsOut,
    effective_rate: Option<f64>,
    heating: Option<f64>,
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

fn to_out(r: &SeedResult, plan: &Plan) -> PackingOut {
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
        rate: plan.params.rate,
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
        phi_dynamics: p.phi_dynamics,
        stop: stop_name(p.stop),
        grains: r.grains,
        effective_rate: r.effective_rate,
        heating: r.heating,
    }
}

/// Runs the subcommand.
pub fn run(args: BilliardsArgs) -> Result<ExitCode> {
    let plan = plan(&args)?;
    let t0 = Instant::now();
    let seeds: Vec<u64> = (0..plan.seeds).map(|k| plan.first_seed + k).collect();
    let work = || -> Vec<Result<SeedResult>> {
        seeds
            .par_iter()
            .map(|&seed| {
                let t = Instant::now();
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let meter = RateMeter::new(plan.params.container, plan.params.n);
                let mut rep = Reporter { seed, verbose: args.verbose, meter };
                let packing =
                    pack(&plan.params, &mut rng, &mut rep).with_context(|| format!("seed {seed}"))?;
                let elapsed_s = t.elapsed().as_secs_f64();
                let (effective_rate, heating) = rep.meter.summary();
                let grains = grain_stats(&packing.grains());
                Ok(SeedResult { seed, packing, elapsed_s, grains, effective_rate, heating })
            })
            .collect()
    };
    let results = match args.threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(k) => rayon::ThreadPoolBuilder::new().num_threads(k).build()?.install(work),
        None => work(),
    };
    let results: Vec<SeedResult> = results.into_iter().collect::<Result<_>>()?;
    let best = results
        .iter()
        .max_by(|a, b| a.packing.phi.total_cmp(&b.packing.phi).then(b.seed.cmp(&a.seed)))
        .context("no seed finished")?;
    let elapsed = t0.elapsed().as_secs_f64();
    let out = Output {
        best: to_out(best, &plan),
        runs: results
            .iter()
            .map(|r| RunOut {
                seed: r.seed,
                phi: r.packing.phi,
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
        elapsed_s: elapsed,
        grain_definition: grain_definition(),
    };
    let json = serde_json::to_string_pretty(&out)?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        write_atomic(&dir.join("best.json"), json.as_bytes())?;
        let picture = svg(&best.packing);
        write_atomic(&dir.join("best.svg"), picture.as_bytes())?;
        write_atomic(&dir.join("best.png"), &crate::picture::png(&picture)?)?;
        let grains = grains_svg(&best.packing, plan.params.rate);
        write_atomic(&dir.join("best_grains.svg"), grains.as_bytes())?;
        write_atomic(&dir.join("best_grains.png"), &crate::picture::png(&grains)?)?;
    }
    if let Some(path) = &args.svg {
        write_atomic(path, svg(&best.packing).as_bytes())?;
    }
    if args.json {
        println!("{json}");
    } else {
        for (r, run) in out.runs.iter().zip(&results) {
            println!(
                "seed {:>4}  phi {:.12}  contacts {:>5}  rattlers {:>4}  collisions {:>11}  {:.2} s{}",
                r.seed,
                r.phi,
                r.contacts,
                r.rattlers,
                r.collisions,
                r.elapsed_s,
                if r.polished { "" } else { "  (not polished)" }
            );
            let g = &run.grains;
            let rate = match (run.effective_rate, run.heating) {
                (Some(e), Some(h)) => format!("  effective E {e:.3e} (heating {h:.3})"),
                _ => String::new(),
            };
            println!(
                "           crystalline {:.3}  grains {:>4}  mean {:>7.1}  largest {:>5} ({:.3} of n){rate}",
                g.crystalline_fraction, g.grains, g.mean_size, g.largest, g.largest_fraction
            );
        }
        println!(
            "best: seed {}  phi {:.12}  ({} disks, {}, E = {})",
            out.best.seed, out.best.phi, out.best.n, best.packing.container, plan.params.rate
        );
        if let Some(r) = plan.reference {
            println!("reference phi {r:.12}  difference {:+.3e}", out.best.phi - r);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The drawing area of a packing's pictures: the container outline, the
/// map from container to pixel coordinates, and the periodic images drawn.
struct Canvas {
    container: Container,
    /// Bounding box of the outline.
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// Pixels per unit length.
    scale: f64,
    /// The outline as an SVG element (no style).
    shape: String,
    /// Lattice vectors of the images drawn: the 3×3 neighbourhood in
    /// periodic directions.
    shifts: Vec<[f64; 2]>,
}

/// Margin around the drawing, pixels.
const PAD: f64 = 10.0;

/// Height of a caption line under a drawing, pixels.
const CAPTION_LINE: f64 = 20.0;

impl Canvas {
    fn new(c: Container) -> Canvas {
        let frame = c.frame();
        let outline: Vec<[f64; 2]> = match c {
            Container::Torus { aspect } | Container::Strip { aspect } => {
                vec![[0.0, 0.0], [1.0, 0.0], [1.0, aspect], [0.0, aspect]]
            }
            Container::Hexagon => (0..6)
                .map(|k| {
                    let a = std::f64::consts::PI / 6.0 + k as f64 * std::f64::consts::PI / 3.0;
                    [a.cos(), a.sin()]
                })
                .collect(),
            Container::Square => vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            Container::Circle => vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]],
            Container::Triangle => vec![[0.0, 0.0], [1.0, 0.0], [0.5, 3f64.sqrt() / 2.0]],
        };
        let (x0, x1) =
            outline.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| (a.0.min(q[0]), a.1.max(q[0])));
        let (y0, y1) =
            outline.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| (a.0.min(q[1]), a.1.max(q[1])));
        let scale = 800.0 / (x1 - x0);
        let mut canvas =
            Canvas { container: c, x0, x1, y0, y1, scale, shape: String::new(), shifts: Vec::new() };
        canvas.shape = if c == Container::Circle {
            format!(r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}"/>"#, canvas.tx(0.0), canvas.ty(0.0), scale)
        } else {
            let pts: Vec<String> =
                outline.iter().map(|q| format!("{:.3},{:.3}", canvas.tx(q[0]), canvas.ty(q[1]))).collect();
            format!(r#"<polygon points="{}"/>"#, pts.join(" "))
        };
        let r0: &[f64] = if frame.periodic[0] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
        let r1: &[f64] = if frame.periodic[1] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
        for &a in r0 {
            for &b in r1 {
                canvas.shifts.push([
                    a * frame.basis[0][0] + b * frame.basis[1][0],
                    a * frame.basis[0][1] + b * frame.basis[1][1],
                ]);
            }
        }
        canvas
    }

    fn tx(&self, x: f64) -> f64 {
        PAD + (x - self.x0) * self.scale
    }

    fn ty(&self, y: f64) -> f64 {
        PAD + (self.y1 - y) * self.scale
    }

    /// Height of the drawing (without a caption), pixels.
    fn height(&self) -> f64 {
        (self.y1 - self.y0) * self.scale + 2.0 * PAD
    }

    /// Opens the document (with room for `caption_lines` lines under the
    /// drawing), a white background and the group clipped to the container.
    fn open(&self, out: &mut String, title: &str, caption_lines: usize) {
        let caption_h = if caption_lines > 0 { CAPTION_LINE * caption_lines as f64 + 16.0 } else { 0.0 };
        let (w, h) = ((self.x1 - self.x0) * self.scale + 2.0 * PAD, self.height() + caption_h);
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#
        );
        let _ = writeln!(out, r#"<defs><clipPath id="cell">{}</clipPath></defs>"#, self.shape);
        let _ = writeln!(out, "<title>{}</title>", crate::plot::xml(title));
        let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(out, r#"<g clip-path="url(#cell)">"#);
    }

    /// Closes the clipped group, draws the outline (dashed where periodic)
    /// and the caption lines under the drawing, and closes the document.
    fn close(&self, out: &mut String, caption: &[&str]) {
        let _ = writeln!(out, "</g>");
        let dash = if self.container.is_periodic() { r#" stroke-dasharray="6,4""# } else { "" };
        let outline =
            self.shape.replace("/>", &format!(r#" fill="none" stroke="black" stroke-width="1.5"{dash}/>"#));
        let _ = writeln!(out, "{outline}");
        for (k, line) in caption.iter().enumerate() {
            let _ = writeln!(
                out,
                r#"<text x="{PAD}" y="{:.0}" font-family="DejaVu Sans, sans-serif" font-size="14">{}</text>"#,
                self.height() + 18.0 + CAPTION_LINE * k as f64,
                crate::plot::xml(line)
            );
        }
        out.push_str("</svg>\n");
    }

    /// Draws the images of disk `d` that reach into the bounding box.
    fn disk(&self, out: &mut String, d: &Disk, fill: &str) {
        for s in &self.shifts {
            let (x, y) = (d.x + s[0], d.y + s[1]);
            if x + d.r < self.x0 || x - d.r > self.x1 || y + d.r < self.y0 || y - d.r > self.y1 {
                continue;
            }
            let _ = writeln!(
                out,
                r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}" fill="{fill}" stroke="black" stroke-width="0.8"/>"#,
                self.tx(x),
                self.ty(y),
                d.r * self.scale
            );
        }
    }
}

/// The paper's picture: disks (rattlers unshaded), contact segments between
/// centres, triangles of mutually touching disks shaded, dots at wall
/// contacts. Periodic containers show the images that reach into the cell.
fn svg(p: &Packing) -> String {
    let c = p.container;
    let frame = c.frame();
    let canvas = Canvas::new(c);
    let (tx, ty) = (|x| canvas.tx(x), |y| canvas.ty(y));
    let mut out = String::new();
    let title = format!(
        "{} disks, {}, phi = {:.12}, {} contacts, {} rattlers",
        p.disks.len(),
        c,
        p.phi,
        p.contacts.len(),
        p.rattlers.len()
    );
    canvas.open(&mut out, &title, 0);
    let pos: Vec<[f64; 2]> = p.disks.iter().map(|d| [d.x, d.y]).collect();
    let rattler: Vec<bool> = {
        let mut v = vec![false; pos.len()];
        p.rattlers.iter().for_each(|&i| v[i] = true);
        v
    };
    // Contact graph with displacement vectors (minimum image).
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); pos.len()];
    let disp = |i: usize, j: usize| frame.min_image([pos[j][0] - pos[i][0], pos[j][1] - pos[i][1]]);
    for ct in &p.contacts {
        if let ContactKind::Pair { j, .. } = ct.kind {
            adj[ct.i].push(j);
            adj[j].push(ct.i);
        }
    }
    for (i, d) in p.disks.iter().enumerate() {
        canvas.disk(&mut out, d, if rattler[i] { "white" } else { "#c8d4e8" });
    }
    // Contact triangles.
    for i in 0..pos.len() {
        for &j in adj[i].iter().filter(|&&j| j > i) {
            for &k in adj[j].iter().filter(|&&k| k > j) {
                if !adj[i].contains(&k) {
                    continue;
                }
                let (a, b) = (disp(i, j), disp(i, k));
                for s in &canvas.shifts {
                    let q = [pos[i][0] + s[0], pos[i][1] + s[1]];
                    let _ = writeln!(
                        out,
                        r##"<polygon points="{:.3},{:.3} {:.3},{:.3} {:.3},{:.3}" fill="#5a6f96" fill-opacity="0.6"/>"##,
                        tx(q[0]),
                        ty(q[1]),
                        tx(q[0] + a[0]),
                        ty(q[1] + a[1]),
                        tx(q[0] + b[0]),
                        ty(q[1] + b[1])
                    );
                }
            }
        }
    }
    // Contact segments and wall-contact dots.
    let walls = c.walls();
    for ct in &p.contacts {
        let q0 = pos[ct.i];
        match ct.kind {
            ContactKind::Pair { j, .. } => {
                let a = disp(ct.i, j);
                for s in &canvas.shifts {
                    let _ = writeln!(
                        out,
                        r#"<line x1="{:.3}" y1="{:.3}" x2="{:.3}" y2="{:.3}" stroke="black" stroke-width="1.2"/>"#,
                        tx(q0[0] + s[0]),
                        ty(q0[1] + s[1]),
                        tx(q0[0] + s[0] + a[0]),
                        ty(q0[1] + s[1] + a[1])
                    );
                }
            }
            ContactKind::Wall { wall } => {
                let w = walls[wall];
                let r = p.disks[ct.i].r;
                let q = [q0[0] - r * w.normal[0], q0[1] - r * w.normal[1]];
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.3}" cy="{:.3}" r="2.5" fill="black"/>"#,
                    tx(q[0]),
                    ty(q[1])
                );
            }
            ContactKind::Circle => {
                let l = (q0[0] * q0[0] + q0[1] * q0[1]).sqrt().max(1e-300);
                let q = [q0[0] / l, q0[1] / l];
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.3}" cy="{:.3}" r="2.5" fill="black"/>"#,
                    tx(q[0]),
                    ty(q[1])
                );
            }
        }
    }
    canvas.close(&mut out, &[]);
    out
}

/// Fill of disks that are not crystalline in the grain picture.
const DISORDERED_FILL: &str = "#b4b4b4";

/// `#rrggbb` of hue `h` (turns, any real) at HSL saturation `s` and lightness `l`.
fn hsl(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let h6 = h.rem_euclid(1.0) * 6.0;
    let x = c * (1.0 - (h6.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

/// The grain picture: crystalline disks coloured by their lattice
/// orientation `arg ψ6 / 6` (the hue goes once round over 60°), those in
/// counted grains strongly, those in smaller crystalline patches pale;
/// disks that are not crystalline grey. A caption gives the statistics.
fn grains_svg(p: &Packing, rate: f64) -> String {
    let g = p.grains();
    let stats = grain_stats(&g);
    let canvas = Canvas::new(p.container);
    let title = format!("{} disks, {}, E = {rate}, phi = {:.12}", p.disks.len(), p.container, p.phi);
    let summary = format!(
        "crystalline {:.3}, {} grains of >= {} disks, mean {:.1}, largest {} ({:.3} of n)",
        stats.crystalline_fraction,
        stats.grains,
        g.thresholds.min_grain,
        stats.mean_size,
        stats.largest,
        stats.largest_fraction
    );
    let mut out = String::new();
    canvas.open(&mut out, &format!("{title}: {summary}"), 3);
    for (i, d) in p.disks.iter().enumerate() {
        let [re, im] = g.psi6[i];
        let hue = (im.atan2(re) / std::f64::consts::TAU).rem_euclid(1.0);
        let fill = match (g.crystalline[i], g.grain[i]) {
            (false, _) => DISORDERED_FILL.to_string(),
            (true, Some(_)) => hsl(hue, 0.85, 0.5),
            (true, None) => hsl(hue, 0.6, 0.8),
        };
        canvas.disk(&mut out, d, &fill);
    }
    let legend =
        "colour: lattice orientation arg(psi6)/6, the hue once round over 60 degrees; grey: not crystalline";
    canvas.close(&mut out, &[&title, &summary, legend]);
    out
}
