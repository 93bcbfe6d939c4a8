//! `densest lattice`: the densest packing of one aligned body per site of a
//! fixed lattice, as a function of the aspect ratio (Ras, Schilling & Weigel 2011).
//!
//! One point (`--aspect X`) prints φ, the optimal orientation and the contacts;
//! a sweep (`--aspect-range A:B:N`) computes the points in parallel and writes
//! `lattice.csv`, `singular.csv` and a plot `lattice.svg` (φ(X) above, the
//! orientation below, local maxima and minima marked) into `--out DIR`.
//!
//! Aspect ratios are taken from [`MIN_ASPECT`] to [`MAX_ASPECT`] (a shape
//! file's circumradius over inradius at most [`MAX_ASPECT`]), and a sweep
//! holds at most [`MAX_SWEEP_POINTS`] points: the search visits every
//! lattice vector within a few body lengths, whose number grows with the
//! aspect ratio (at 1e-3 or 1e3 a point takes up to a few seconds).

use crate::input::numbers::{Range, parse_positive};
use crate::input::shape_file::{load_shape, parse_sets};
use crate::output::{check_outputs, prepare_dir, write_atomic};
use crate::render::lattice_plot::{CurvePoint as PlotPoint, Extremum, LatticePlot, lattice_plot};
use crate::seeds::{self, Bar, run_items};
use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use densest::formats::lattice_json::{point_json, single_point_json};
use densest_lattice::{
    AnyLattice, Body2, CurveBody, CurvePoint as Point, LatticeKind, Orientation, ShapeBody, curve_point,
    extremum_brackets, refine_extremum,
};
use serde_json::json;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Smallest aspect ratio accepted.
pub const MIN_ASPECT: f64 = 1e-3;

/// Largest aspect ratio accepted.
pub const MAX_ASPECT: f64 = 1e3;

/// Most points of one sweep.
pub const MAX_SWEEP_POINTS: usize = 10_000_000;

/// Refuses an aspect ratio outside [`MIN_ASPECT`], [`MAX_ASPECT`].
fn check_aspect(x: f64, what: &str) -> Result<()> {
    if !(MIN_ASPECT..=MAX_ASPECT).contains(&x) {
        bail!(
            "{what}: aspect ratio {x:e} is outside the supported range {MIN_ASPECT:e} to {MAX_ASPECT:e} (the search time grows with the aspect ratio)"
        );
    }
    Ok(())
}

/// Arguments of `densest lattice`.
#[derive(Args, Debug)]
pub struct LatticeArgs {
    /// The body: `ellipse`, `rectangle` (2D), `spheroid` (3D), or a shape file
    /// (TOML) of a convex, centrally symmetric 2D shape.
    #[arg(long)]
    shape: String,
    /// The lattice: `square`, `hexagonal` (2D), `sc`, `bcc`, `fcc` (3D).
    #[arg(long)]
    lattice: String,
    /// Aspect ratio X = length / width (e.g. `4.39`, `1/2`). Ellipse: semi-axes
    /// X and 1; rectangle: sides X and 1; spheroid: semi-axis X along the axis, 1 across.
    #[arg(long, value_name = "X", conflicts_with = "aspect_range", allow_hyphen_values = true)]
    aspect: Option<String>,
    /// A sweep of N aspect ratios from A to B (e.g. `1/100:100:2000`).
    #[arg(long, value_name = "A:B:N", allow_hyphen_values = true)]
    aspect_range: Option<String>,
    /// Spacing of the sweep points (default: log for spheroids, linear in 2D).
    #[arg(long, value_enum)]
    spacing: Option<Spacing>,
    /// Directory for the sweep's files.
    #[arg(long, value_name = "DIR", default_value = "lattice-sweep")]
    out: PathBuf,
    /// Override a parameter of a shape file, e.g. `--set sides=8`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// How the sweep's aspect ratios are spaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Spacing {
    /// Equal steps in X.
    Linear,
    /// Equal ratios in X.
    Log,
}

/// The body being packed, with the name the outputs give it.
struct Body {
    name: String,
    curve: CurveBody,
}

/// Parses `A:B:N` into the sweep's aspect ratios.
fn parse_range(text: &str, spacing: Spacing) -> Result<Vec<f64>> {
    let range =
        Range::parse(text, MAX_SWEEP_POINTS, "1/100:100:2000").map_err(|e| anyhow!("--aspect-range: {e}"))?;
    if range.start <= 0.0 {
        bail!("--aspect-range {text:?}: the aspect ratios must be positive");
    }
    check_aspect(range.start, &format!("--aspect-range {text:?}"))?;
    check_aspect(range.end, &format!("--aspect-range {text:?}"))?;
    Ok(match spacing {
        Spacing::Linear => range.linear(),
        Spacing::Log => range.log(),
    })
}

/// Runs the subcommand.
pub fn run(args: LatticeArgs) -> Result<ExitCode> {
    let start = Instant::now();
    let kind = LatticeKind::parse(&args.lattice)?;
    let body = match args.shape.as_str() {
        "ellipse" => Body { name: "ellipse".into(), curve: CurveBody::Ellipse },
        "rectangle" => Body { name: "rectangle".into(), curve: CurveBody::Rectangle },
        "spheroid" => Body { name: "spheroid".into(), curve: CurveBody::Spheroid },
        file => {
            let path = Path::new(file);
            if !path.exists() {
                bail!("--shape {file:?}: not ellipse, rectangle or spheroid, and no such shape file");
            }
            let sets = parse_sets(&args.sets)?;
            let loaded = load_shape(path, &sets)?;
            let body = ShapeBody::new(&loaded.shape).with_context(|| format!("{}", path.display()))?;
            let spread = body.circumradius() / body.inradius();
            if !spread.is_finite() || spread > MAX_ASPECT {
                bail!(
                    "{}: circumradius / inradius = {spread:.3e} is above {MAX_ASPECT:e}, the largest aspect the search supports",
                    path.display()
                );
            }
            Body { name: path.display().to_string(), curve: CurveBody::Shape(Box::new(body)) }
        }
    };
    if !args.sets.is_empty() && body.curve.has_aspect() {
        bail!("--set applies to shape files only; {} takes --aspect", body.name);
    }
    if kind.dim() != body.curve.dim() {
        bail!(
            "{} is a {}-dimensional body but the {} lattice is {}-dimensional (2D: square, hexagonal; 3D: sc, bcc, fcc)",
            body.name,
            body.curve.dim(),
            kind.name(),
            kind.dim()
        );
    }
    let lattice = AnyLattice::of_kind(kind);
    if let Some(range) = &args.aspect_range {
        if !body.curve.has_aspect() {
            bail!(
                "--aspect-range needs a family with an aspect ratio (ellipse, rectangle, spheroid); a shape file fixes its own shape"
            );
        }
        let spacing =
            args.spacing.unwrap_or(if body.curve.dim() == 3 { Spacing::Log } else { Spacing::Linear });
        let xs = parse_range(range, spacing)?;
        return sweep(&args, &body, kind, &lattice, &xs, spacing, start);
    }
    let x = match (&args.aspect, body.curve.has_aspect()) {
        (Some(a), true) => {
            let x = parse_positive(a, "--aspect")?;
            check_aspect(x, "--aspect")?;
            x
        }
        (None, true) => bail!("{} needs --aspect X or --aspect-range A:B:N", body.name),
        (Some(_), false) => bail!(
            "--aspect applies to ellipse, rectangle and spheroid; a shape file fixes its own shape (use --set to change its parameter)"
        ),
        (None, false) => 1.0,
    };
    let p = curve_point(&body.curve, &lattice, x)?;
    if args.json {
        let v = single_point_json(
            &p,
            &body.name,
            kind.name(),
            body.curve.has_aspect(),
            start.elapsed().as_secs_f64(),
        );
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("shape        {}", body.name);
        println!("lattice      {}", kind.name());
        if body.curve.has_aspect() {
            println!("aspect       {}", p.aspect);
        }
        println!("phi          {:.15}", p.phi);
        match p.orientation {
            Orientation::Angle(w) => println!("orientation  ω = {w:.15} rad = {:.10}°", w.to_degrees()),
            Orientation::Axis(a) => println!(
                "orientation  axis ({:.12}, {:.12}, {:.12}), polar {:.8}°, azimuth {:.8}°",
                a[0],
                a[1],
                a[2],
                a[2].clamp(-1.0, 1.0).acos().to_degrees(),
                a[1].atan2(a[0]).to_degrees()
            ),
        }
        println!("scale        {:.15}", p.scale);
        let list: Vec<String> = p
            .contacts
            .iter()
            .map(|c| format!("({})", c.iter().map(|x| fmt_coord(*x)).collect::<Vec<_>>().join(", ")))
            .collect();
        println!("contacts     {}: {}", p.contacts.len(), list.join(" "));
    }
    Ok(ExitCode::SUCCESS)
}

fn fmt_coord(x: f64) -> String {
    if (x - x.round()).abs() < 1e-12 { format!("{}", x.round()) } else { format!("{x:.6}") }
}

/// A local extremum of φ(X) along the sweep, located by golden-section search.
struct Singular {
    kind: &'static str,
    point: Point,
}

fn sweep(
    args: &LatticeArgs,
    body: &Body,
    kind: LatticeKind,
    lattice: &AnyLattice,
    xs: &[f64],
    spacing: Spacing,
    start: Instant,
) -> Result<ExitCode> {
    prepare_dir(&args.out)?;
    let files = ["lattice.csv", "singular.csv", "lattice.svg"].map(|f| args.out.join(f));
    check_outputs(&files.each_ref().map(PathBuf::as_path), &[])?;
    seeds::install_stop_handler();
    let bar = Bar::new(xs.len() as u64, "aspect ratios");
    let computed = run_items(xs, &bar, |&x| curve_point(&body.curve, lattice, x));
    bar.finish();
    let points: Vec<Point> = computed.into_iter().flatten().collect::<Result<_, _>>()?;
    let csv_path = args.out.join("lattice.csv");
    let csv = points_csv(body.curve.dim(), &points);
    if seeds::stop_requested() {
        write_atomic(&csv_path, csv.as_bytes())?;
        println!(
            "interrupted: wrote the {} of {} aspect ratios computed before the stop to {}",
            points.len(),
            xs.len(),
            csv_path.display()
        );
        return Ok(seeds::stopped_exit_code());
    }
    // Local maxima and minima of the sampled curve, refined between their neighbours.
    let phis: Vec<f64> = points.iter().map(|p| p.phi).collect();
    let brackets = extremum_brackets(xs, &phis);
    let bar = Bar::new(brackets.len() as u64, "extrema");
    let refined = run_items(&brackets, &bar, |&(is_max, lo, hi)| {
        let point = refine_extremum(&body.curve, lattice, lo, hi, is_max, spacing == Spacing::Log)?;
        Ok(Singular { kind: if is_max { "max" } else { "min" }, point })
    });
    bar.finish();
    if seeds::stop_requested() {
        write_atomic(&csv_path, csv.as_bytes())?;
        println!("interrupted while refining the extrema: wrote {} only", csv_path.display());
        return Ok(seeds::stopped_exit_code());
    }
    let singular: Vec<Singular> = refined.into_iter().flatten().collect::<Result<_>>()?;

    let dim = body.curve.dim();
    let mut sing = String::from("kind,");
    sing.push_str(if dim == 2 {
        "aspect,phi,contacts,omega_rad,omega_deg\n"
    } else {
        "aspect,phi,contacts,axis_x,axis_y,axis_z,axis_polar_deg\n"
    });
    for s in &singular {
        sing.push_str(s.kind);
        sing.push(',');
        csv_row(&mut sing, &s.point);
    }
    let sing_path = args.out.join("singular.csv");
    let svg = lattice_plot(&plot_of(body, kind, &points, &singular, spacing == Spacing::Log));
    let svg_path = args.out.join("lattice.svg");
    let elapsed = start.elapsed().as_secs_f64();
    if args.json {
        let v = json!({
            "shape": body.name,
            "lattice": kind.name(),
            "points": points.iter().map(point_json).collect::<Vec<_>>(),
            "singular": singular.iter().map(|s| { let mut v = point_json(&s.point); v["kind"] = json!(s.kind); v }).collect::<Vec<_>>(),
            "csv": csv_path,
            "svg": svg_path,
            "elapsed_s": elapsed,
        });
        println!("{}", serde_json::to_string(&v)?);
    } else {
        let best = points.iter().max_by(|a, b| a.phi.total_cmp(&b.phi)).expect("at least 2 points");
        let worst = points.iter().min_by(|a, b| a.phi.total_cmp(&b.phi)).expect("at least 2 points");
        println!("{} on {}: {} points in {elapsed:.2} s", body.name, kind.name(), points.len());
        println!("  max phi {:.12} at X = {:.10}", best.phi, best.aspect);
        println!("  min phi {:.12} at X = {:.10}", worst.phi, worst.aspect);
        println!(
            "  {} local maxima, {} local minima",
            singular.iter().filter(|s| s.kind == "max").count(),
            singular.iter().filter(|s| s.kind == "min").count()
        );
    }
    // Written after the summary is printed, so a failed write loses no result.
    write_atomic(&csv_path, csv.as_bytes())?;
    write_atomic(&sing_path, sing.as_bytes())?;
    write_atomic(&svg_path, svg.as_bytes())?;
    if !args.json {
        println!("  wrote {}, {}, {}", csv_path.display(), sing_path.display(), svg_path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `lattice.csv`: one row per point.
fn points_csv(dim: usize, points: &[Point]) -> String {
    let mut csv = String::new();
    if dim == 2 {
        csv.push_str("aspect,phi,contacts,omega_rad,omega_deg\n");
    } else {
        csv.push_str("aspect,phi,contacts,axis_x,axis_y,axis_z,axis_polar_deg\n");
    }
    for p in points {
        csv_row(&mut csv, p);
    }
    csv
}

fn csv_row(out: &mut String, p: &Point) {
    let _ = write!(out, "{},{},{}", p.aspect, p.phi, p.contacts.len());
    match p.orientation {
        Orientation::Angle(w) => {
            let _ = writeln!(out, ",{w},{}", w.to_degrees());
        }
        Orientation::Axis(a) => {
            let _ =
                writeln!(out, ",{},{},{},{}", a[0], a[1], a[2], a[2].clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
}

/// What the plot shows of a sweep.
fn plot_of(
    body: &Body,
    kind: LatticeKind,
    points: &[Point],
    singular: &[Singular],
    log_x: bool,
) -> LatticePlot {
    let curve = |p: &Point| PlotPoint {
        aspect: p.aspect,
        phi: p.phi,
        orientation_deg: p.orientation_deg(),
        contacts: p.contacts.len(),
    };
    let references = match body.curve {
        CurveBody::Ellipse => vec![(PI / 12f64.sqrt(), "π/√12")],
        CurveBody::Rectangle => vec![(1.0, "1")],
        CurveBody::Spheroid => vec![(PI / 18f64.sqrt(), "π/√18"), (PI / 6.0, "π/6")],
        CurveBody::Shape(_) => Vec::new(),
    };
    LatticePlot {
        body: body.name.to_string(),
        lattice: kind.name().to_string(),
        planar: body.curve.dim() == 2,
        points: points.iter().map(curve).collect(),
        extrema: singular
            .iter()
            .map(|s| Extremum { is_max: s.kind == "max", point: curve(&s.point) })
            .collect(),
        references,
        log_x,
    }
}
