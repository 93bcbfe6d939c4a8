//! Billiards run files (`runs/billiards_*.toml`): the options of `densest
//! billiards`, under the same names as its flags, and the resolved plan of
//! a run (flags given on the command line win over the file).

use crate::input::read_text;
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
pub use densest::formats::containers::parse_container;
use densest_billiards::{BilliardsError, Container, Params, Restarts, Start, start};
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
    /// Number of disks, 1 to 10,000,000 (about 400 bytes of memory each; a
    /// million reach their first collision in seconds, but need some 10^10
    /// collisions to jam at E = 0.001, more than the default --max-collisions)
    #[arg(long)]
    pub n: Option<usize>,
    /// Number of seeds (run in parallel); the best packing is reported
    /// (default: 16 up to 64 disks, else 1).
    #[arg(long)]
    pub seeds: Option<u64>,
    /// First seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Expansion rate E (diameter growth per unit time, in mean spacings);
    /// default: up to 64 disks each seed takes one of 1, 0.1, 0.01, 0.001 in
    /// turn (seed mod 4), else 0.001.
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
    /// Restarts per seed from its shaken densest packing (default: 3 up to
    /// 64 disks, else 0).
    #[arg(long)]
    pub restarts: Option<usize>,
    /// Largest displacement of a centre when a packing is shaken for a
    /// restart, in disk radii.
    #[arg(long, allow_negative_numbers = true)]
    pub shake: Option<f64>,
    /// `false` skips the final polishing step (the flag: `--no-polish`).
    #[arg(skip)]
    pub polish: Option<bool>,
    /// Density of the best known packing, reported beside the result.
    #[arg(skip)]
    pub reference_phi: Option<f64>,
}

/// Reads a billiards run file.
pub fn load(path: &Path) -> Result<Options> {
    let text = read_text(path).with_context(|| format!("{}: cannot read", path.display()))?;
    if let Some(kind) = crate::input::explicit_kind(path, &text)? {
        crate::input::expect_kind(path, kind, &[crate::input::Kind::Billiards])?;
    }
    toml::from_str(&text).map_err(|e| anyhow!("{}: {}", path.display(), e.to_string().trim_end()))
}

/// Most seeds of one run.
pub const MAX_SEEDS: u64 = 100_000;

/// Largest number of disks for which the defaults search: several seeds on
/// the rate ladder, each with restarts ([`SMALL_SEEDS`], [`SMALL_RESTARTS`]).
pub const SMALL_N: usize = 64;

/// Default number of seeds up to [`SMALL_N`] disks (else 1).
pub const SMALL_SEEDS: u64 = 16;

/// Default number of restarts per seed up to [`SMALL_N`] disks (else 0).
pub const SMALL_RESTARTS: usize = 3;

/// Default displacement of a shake, in disk radii.
pub const SHAKE: f64 = 0.25;

/// The shaken disks regrow from this fraction of the largest radius their
/// centres allow.
pub const REGROW_FROM: f64 = 0.8;

/// Everything a run needs, resolved from the file and the flags.
pub struct Plan {
    /// The simulation's parameters.
    pub params: Params,
    /// Whether each seed takes its rate from the rate ladder
    /// (`densest_billiards::ladder_rate`): no rate given, at most
    /// [`SMALL_N`] disks.
    pub ladder: bool,
    /// Each seed's restarts.
    pub restarts: Restarts,
    /// Number of seeds.
    pub seeds: u64,
    /// The first seed; seeds run from it up.
    pub first_seed: u64,
    /// Best known density, if the file gives one.
    pub reference: Option<f64>,
}

/// Names an option in messages: the file's key when the file gave it,
/// else the flag (`--max-collisions`).
struct Namer {
    file: Option<String>,
}

impl Namer {
    fn name(&self, key: &str, from_flag: bool) -> String {
        match (&self.file, from_flag) {
            (Some(file), false) => format!("{file}: {key}"),
            _ => format!("--{}", key.replace('_', "-")),
        }
    }
}

/// The plan from a run file (if any) and the flags `args`, which win over it;
/// `no_polish` is the `--no-polish` flag. Every error names the file and
/// key, or the flag, that gave the refused value.
pub fn plan(file: Option<&Path>, args: &Options, no_polish: bool) -> Result<Plan> {
    let namer = Namer { file: file.map(|p| p.display().to_string()) };
    let name = |key: &str, from_flag: bool| namer.name(key, from_flag);
    let file = match file {
        Some(p) => load(p)?,
        None => Options::default(),
    };
    let container_name = match (&args.container, &file.container) {
        (Some(c), _) => c.clone(),
        (None, Some(c)) => c.clone(),
        (None, None) => match &namer.file {
            Some(f) => bail!("{f}: no `container`: give it in the file or with --container"),
            None => bail!("give --container (or a run file)"),
        },
    };
    let container = parse_container(&container_name, args.aspect.or(file.aspect)).map_err(|e| {
        let aspect_given = args.aspect.is_some() || file.aspect.is_some();
        let key = if e.to_string().starts_with("unknown") || !aspect_given { "container" } else { "aspect" };
        let from_flag = if key == "container" { args.container.is_some() } else { args.aspect.is_some() };
        anyhow!("{}: {e}", name(key, from_flag))
    })?;
    let hex = args.hex.clone().or(file.hex);
    let hex_name = name("hex", args.hex.is_some());
    let mut n = args.n.or(file.n);
    let start = match &hex {
        None => Start::Random,
        Some(spec) => {
            let positions = if container == Container::Hexagon {
                let k: usize = spec.trim().parse().with_context(|| format!("{hex_name} {spec:?}: want K"))?;
                if k == 0 || k > 2000 {
                    bail!("{hex_name}: K must be between 1 and 2000, got {k}");
                }
                start::hexagon_lattice(k)
            } else {
                let (r, c) = spec
                    .split_once(['x', 'X'])
                    .with_context(|| format!("{hex_name} {spec:?}: want ROWSxPER_ROW"))?;
                let rows: usize =
                    r.trim().parse().with_context(|| format!("{hex_name} {spec:?}: bad row count"))?;
                let per: usize =
                    c.trim().parse().with_context(|| format!("{hex_name} {spec:?}: bad per-row count"))?;
                if rows == 0 || per == 0 || rows.saturating_mul(per) > 10_000_000 {
                    bail!(
                        "{hex_name} {spec:?}: rows and per-row counts must be positive (and at most 1e7 disks)"
                    );
                }
                if matches!(container, Container::Circle | Container::Triangle) {
                    bail!("{hex_name}: ROWSxPER_ROW is for the torus, strip and square");
                }
                start::hex_rows(&container, rows, per)
            };
            match n {
                Some(k) if k != positions.len() => bail!(
                    "{}: {k} does not match the hexagonal start's {} disks",
                    name("n", args.n.is_some()),
                    positions.len()
                ),
                _ => n = Some(positions.len()),
            }
            Start::Positions { positions, shrink: args.shrink.or(file.shrink).unwrap_or(0.999) }
        }
    };
    let Some(n) = n else {
        match &namer.file {
            Some(f) => bail!("{f}: no `n`: give the number of disks in the file or with --n"),
            None => bail!("give --n (or a run file)"),
        }
    };
    let mut params = Params::new(container, n);
    params.start = start;
    let small = n <= SMALL_N;
    let rate = args.rate.or(file.rate);
    if let Some(r) = rate {
        params.rate = r;
    }
    let ladder = small && rate.is_none();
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
    if let Err(e) = params.validate() {
        let BilliardsError::InvalidParameter { name: key, reason } = &e else { return Err(e.into()) };
        let from_flag = match *key {
            "aspect" => args.aspect.is_some(),
            "n" => args.n.is_some() || args.hex.is_some(),
            "rate" => args.rate.is_some(),
            "stop" => args.stop.is_some(),
            "max_collisions" => args.max_collisions.is_some(),
            "enlarge" => args.enlarge.is_some(),
            "shrink" => args.shrink.is_some(),
            _ => true,
        };
        bail!("{}: {reason}", name(key, from_flag));
    }
    let count = args.restarts.or(file.restarts).unwrap_or(if small { SMALL_RESTARTS } else { 0 });
    let shake = args.shake.or(file.shake).unwrap_or(SHAKE);
    if !(shake.is_finite() && shake > 0.0 && shake <= 10.0) {
        bail!("{}: must be in (0, 10] disk radii, got {shake}", name("shake", args.shake.is_some()));
    }
    if count > 1000 {
        bail!("{}: at most 1000, got {count}", name("restarts", args.restarts.is_some()));
    }
    let restarts = Restarts { count, shake, shrink: REGROW_FROM };
    let seeds = args.seeds.or(file.seeds).unwrap_or(if small { SMALL_SEEDS } else { 1 });
    if seeds == 0 || seeds > MAX_SEEDS {
        bail!("{}: must be between 1 and {MAX_SEEDS}, got {seeds}", name("seeds", args.seeds.is_some()));
    }
    let first_seed = args.seed.or(file.seed).unwrap_or(0);
    if first_seed.checked_add(seeds).is_none() {
        bail!(
            "{}: {first_seed} leaves no room for {seeds} seeds below 2^64",
            name("seed", args.seed.is_some())
        );
    }
    Ok(Plan { params, ladder, restarts, seeds, first_seed, reference: file.reference_phi })
}
