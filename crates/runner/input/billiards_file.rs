//! Billiards run files (`runs/billiards_*.toml`): the options of `densest
//! billiards`, under the same names as its flags, and the resolved plan of
//! a run (flags given on the command line win over the file).

use crate::input::read_text;
use anyhow::{Context, Result, bail};
use clap::Args;
use densest_billiards::{Container, Params, Start, start};
use serde::Deserialize;
use std::path::Path;

/// The options of a billiards run, from a run file or from the flags (all
/// optional; the defaults are the crate's).
#[derive(Args, Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// `"billiards"` when given (see [`crate::input::Kind`]).
    #[arg(skip)]
    #[serde(rename = "kind")]
    _kind: Option<String>,
    /// Free text for the reader of the file; not used.
    #[arg(skip)]
    #[serde(rename = "description")]
    _description: Option<String>,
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
    /// `false` skips the final polishing step (the flag: `--no-polish`).
    #[arg(skip)]
    pub polish: Option<bool>,
    /// Density of the best known packing, reported beside the result.
    #[arg(skip)]
    pub reference_phi: Option<f64>,
}

/// Reads a billiards run file.
pub fn load(path: &Path) -> Result<Options> {
    let text = read_text(path).with_context(|| format!("reading {}", path.display()))?;
    if let Some(kind) = crate::input::explicit_kind(path, &text)? {
        crate::input::expect_kind(path, kind, &[crate::input::Kind::Billiards])?;
    }
    toml::from_str(&text).with_context(|| format!("parsing run file {}", path.display()))
}

/// Everything a run needs, resolved from the file and the flags.
pub struct Plan {
    /// The simulation's parameters.
    pub params: Params,
    /// Number of seeds.
    pub seeds: u64,
    /// The first seed; seeds run from it up.
    pub first_seed: u64,
    /// Best known density, if the file gives one.
    pub reference: Option<f64>,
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

/// The plan from a run file (if any) and the flags `args`, which win over it;
/// `no_polish` is the `--no-polish` flag.
pub fn plan(file: Option<&Path>, args: &Options, no_polish: bool) -> Result<Plan> {
    let file = match file {
        Some(p) => load(p)?,
        None => Options::default(),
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
    params.polish = !no_polish && file.polish.unwrap_or(true);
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
