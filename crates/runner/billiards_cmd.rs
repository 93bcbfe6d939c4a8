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
    ContactKind, Container, Observer, Packing, Params, Progress, Start, StopReason, pack, start,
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
    description: Option<String>,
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
}

#[derive(Serialize)]
struct Output {
    best: PackingOut,
    runs: Vec<RunOut>,
    reference: Option<f64>,
    elapsed_s: f64,
}

/// Everything a run needs, resolved from the file and the flags.
struct Plan {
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

fn plan(args: &BilliardsArgs) -> Result<Plan> {
    let file: RunFile = match &args.file {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            toml::from_str(&text).with_context(|| format!("parsing run file {}", p.display()))?
        }
        None => RunFile::default(),
    };
    let _ = &file.description;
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

struct Reporter {
    seed: u64,
    verbose: bool,
}

impl Observer for Reporter {
    fn progress(&mut self, p: &Progress) -> bool {
        if self.verbose {
            eprintln!(
                "seed {}: {} collisions, phi {:.12}, growth {:.2e}, t {:.4}",
                self.seed, p.collisions, p.phi, p.rel_growth, p.time
            );
        }
        true
    }
}

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Jammed => "jammed",
        StopReason::CollisionLimit => "collision limit",
        StopReason::Observer => "observer",
    }
}

fn to_out(p: &Packing, plan: &Plan, seed: u64, elapsed_s: f64) -> PackingOut {
    let aspect = match p.container {
        Container::Torus { aspect } | Container::Strip { aspect } => Some(aspect),
        _ => None,
    };
    PackingOut {
        phi: p.phi,
        n: p.disks.len(),
        container: p.container.name().to_string(),
        aspect,
        seed,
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
        elapsed_s,
        polished: p.polished,
        phi_dynamics: p.phi_dynamics,
        stop: stop_name(p.stop),
    }
}

/// Runs the subcommand.
pub fn run(args: BilliardsArgs) -> Result<ExitCode> {
    let plan = plan(&args)?;
    let t0 = Instant::now();
    let seeds: Vec<u64> = (0..plan.seeds).map(|k| plan.first_seed + k).collect();
    let work = || -> Vec<Result<(u64, Packing, f64)>> {
        seeds
            .par_iter()
            .map(|&seed| {
                let t = Instant::now();
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut rep = Reporter { seed, verbose: args.verbose };
                let p = pack(&plan.params, &mut rng, &mut rep).with_context(|| format!("seed {seed}"))?;
                Ok((seed, p, t.elapsed().as_secs_f64()))
            })
            .collect()
    };
    let results = match args.threads {
        Some(0) => bail!("--threads must be at least 1"),
        Some(k) => rayon::ThreadPoolBuilder::new().num_threads(k).build()?.install(work),
        None => work(),
    };
    let results: Vec<(u64, Packing, f64)> = results.into_iter().collect::<Result<_>>()?;
    let best = results
        .iter()
        .max_by(|a, b| a.1.phi.total_cmp(&b.1.phi).then(b.0.cmp(&a.0)))
        .context("no seed finished")?;
    let elapsed = t0.elapsed().as_secs_f64();
    let out = Output {
        best: to_out(&best.1, &plan, best.0, best.2),
        runs: results
            .iter()
            .map(|(seed, p, e)| RunOut {
                seed: *seed,
                phi: p.phi,
                contacts: p.contacts.len(),
                rattlers: p.rattlers.len(),
                collisions: p.collisions,
                elapsed_s: *e,
                polished: p.polished,
            })
            .collect(),
        reference: plan.reference,
        elapsed_s: elapsed,
    };
    let json = serde_json::to_string_pretty(&out)?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        write_atomic(&dir.join("best.json"), json.as_bytes())?;
        let picture = svg(&best.1);
        write_atomic(&dir.join("best.svg"), picture.as_bytes())?;
        write_atomic(&dir.join("best.png"), &crate::picture::png(&picture)?)?;
    }
    if let Some(path) = &args.svg {
        write_atomic(path, svg(&best.1).as_bytes())?;
    }
    if args.json {
        println!("{json}");
    } else {
        for r in &out.runs {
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
        }
        println!(
            "best: seed {}  phi {:.12}  ({} disks, {}, E = {})",
            out.best.seed, out.best.phi, out.best.n, best.1.container, plan.params.rate
        );
        if let Some(r) = plan.reference {
            println!("reference phi {r:.12}  difference {:+.3e}", out.best.phi - r);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The paper's picture: disks (rattlers unshaded), contact segments between
/// centres, triangles of mutually touching disks shaded, dots at wall
/// contacts. Periodic containers show the images that reach into the cell.
fn svg(p: &Packing) -> String {
    let c = p.container;
    let frame = c.frame();
    // Bounding box of the container outline.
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
    let width_px = 800.0;
    let scale = width_px / (x1 - x0);
    let pad = 10.0;
    let height_px = (y1 - y0) * scale;
    let tx = |x: f64| pad + (x - x0) * scale;
    let ty = |y: f64| pad + (y1 - y) * scale;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#,
        w = width_px + 2.0 * pad,
        h = height_px + 2.0 * pad
    );
    let shape_path = if c == Container::Circle {
        format!(r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}"/>"#, tx(0.0), ty(0.0), scale)
    } else {
        let pts: Vec<String> = outline.iter().map(|q| format!("{:.3},{:.3}", tx(q[0]), ty(q[1]))).collect();
        format!(r#"<polygon points="{}"/>"#, pts.join(" "))
    };
    let _ = writeln!(out, r#"<defs><clipPath id="cell">{shape_path}</clipPath></defs>"#);
    let _ = writeln!(
        out,
        r#"<title>{} disks, {}, phi = {:.12}, {} contacts, {} rattlers</title>"#,
        p.disks.len(),
        c,
        p.phi,
        p.contacts.len(),
        p.rattlers.len()
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    // Images to draw: the 3×3 neighbourhood in periodic directions.
    let mut shifts = Vec::new();
    let r0: &[f64] = if frame.periodic[0] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
    let r1: &[f64] = if frame.periodic[1] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
    for &a in r0 {
        for &b in r1 {
            shifts.push([
                a * frame.basis[0][0] + b * frame.basis[1][0],
                a * frame.basis[0][1] + b * frame.basis[1][1],
            ]);
        }
    }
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
    let _ = writeln!(out, r#"<g clip-path="url(#cell)">"#);
    // Disks.
    for (i, d) in p.disks.iter().enumerate() {
        let fill = if rattler[i] { "white" } else { "#c8d4e8" };
        for s in &shifts {
            let (x, y) = (d.x + s[0], d.y + s[1]);
            if x + d.r < x0 || x - d.r > x1 || y + d.r < y0 || y - d.r > y1 {
                continue;
            }
            let _ = writeln!(
                out,
                r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}" fill="{fill}" stroke="black" stroke-width="0.8"/>"#,
                tx(x),
                ty(y),
                d.r * scale
            );
        }
    }
    // Contact triangles.
    for i in 0..pos.len() {
        for &j in adj[i].iter().filter(|&&j| j > i) {
            for &k in adj[j].iter().filter(|&&k| k > j) {
                if !adj[i].contains(&k) {
                    continue;
                }
                let (a, b) = (disp(i, j), disp(i, k));
                for s in &shifts {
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
                for s in &shifts {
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
    let _ = writeln!(out, "</g>");
    let dash = if c.is_periodic() { r#" stroke-dasharray="6,4""# } else { "" };
    let outline_el =
        shape_path.replace("/>", &format!(r#" fill="none" stroke="black" stroke-width="1.5"{dash}/>"#));
    let _ = writeln!(out, "{outline_el}");
    out.push_str("</svg>\n");
    out
}
