//! `densest lattice`: the densest packing of one aligned body per site of a
//! fixed lattice, as a function of the aspect ratio (Ras, Schilling & Weigel 2011).
//!
//! One point (`--aspect X`) prints φ, the optimal orientation and the contacts;
//! a sweep (`--aspect-range A:B:N`) computes the points in parallel and writes
//! `lattice.csv`, `singular.csv` and a plot `lattice.svg` (φ(X) above, the
//! orientation below, local maxima and minima marked) into `--out DIR`.

use crate::packing_file::write_atomic;
use crate::plot::{nice_ticks, trim, xml, y_ticks};
use crate::shape_file::{load_shape, parse_sets};
use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use densest_lattice::{
    Body2, Ellipse, Lattice2, Lattice3, LatticeKind, Rectangle, ShapeBody, plane_packing, spheroid_packing,
};
use rayon::prelude::*;
use serde_json::json;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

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

/// The body being packed.
enum Body {
    Ellipse,
    Rectangle,
    Spheroid,
    File { name: String, body: ShapeBody },
}

impl Body {
    fn name(&self) -> &str {
        match self {
            Body::Ellipse => "ellipse",
            Body::Rectangle => "rectangle",
            Body::Spheroid => "spheroid",
            Body::File { name, .. } => name,
        }
    }
    fn dim(&self) -> usize {
        if matches!(self, Body::Spheroid) { 3 } else { 2 }
    }
    fn has_aspect(&self) -> bool {
        !matches!(self, Body::File { .. })
    }
}

/// The optimal orientation.
#[derive(Clone, Copy, Debug)]
enum Orientation {
    /// Angle ω of the body's long (x) axis to the lattice x axis, radians in [0, π).
    Angle(f64),
    /// Unit vector along the spheroid's symmetry axis.
    Axis([f64; 3]),
}

/// One computed point.
#[derive(Clone, Debug)]
struct Point {
    aspect: f64,
    phi: f64,
    scale: f64,
    orientation: Orientation,
    contacts: Vec<Vec<f64>>,
}

impl Point {
    /// The orientation as one number for plots: ω in degrees, or the polar
    /// angle of the axis from the lattice z axis in degrees.
    fn orientation_deg(&self) -> f64 {
        match self.orientation {
            Orientation::Angle(w) => w.to_degrees(),
            Orientation::Axis(a) => a[2].clamp(-1.0, 1.0).acos().to_degrees(),
        }
    }

    fn json(&self) -> serde_json::Value {
        let mut v = json!({
            "aspect": self.aspect,
            "phi": self.phi,
            "scale": self.scale,
            "contacts": self.contacts.len(),
            "contact_vectors": self.contacts,
        });
        match self.orientation {
            Orientation::Angle(w) => {
                v["orientation"] = json!(w);
                v["orientation_deg"] = json!(w.to_degrees());
            }
            Orientation::Axis(a) => {
                v["orientation"] = json!(a);
                v["axis_polar_deg"] = json!(a[2].clamp(-1.0, 1.0).acos().to_degrees());
                v["axis_azimuth_deg"] = json!(a[1].atan2(a[0]).to_degrees());
            }
        }
        v
    }
}

enum AnyLattice {
    Plane(Lattice2),
    Space(Lattice3),
}

/// Parses a positive number, also as a fraction `p/q`.
fn parse_number(text: &str, what: &str) -> Result<f64> {
    let t = text.trim();
    let value = if let Some((p, q)) = t.split_once('/') {
        let p: f64 = p.trim().parse().map_err(|_| anyhow!("{what} {text:?}: {p:?} is not a number"))?;
        let q: f64 = q.trim().parse().map_err(|_| anyhow!("{what} {text:?}: {q:?} is not a number"))?;
        p / q
    } else {
        t.parse().map_err(|_| anyhow!("{what} {text:?} is not a number"))?
    };
    if !(value.is_finite() && value > 0.0) {
        bail!("{what} {text:?}: must be a positive finite number");
    }
    Ok(value)
}

/// Parses `A:B:N`.
fn parse_range(text: &str, spacing: Spacing) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        bail!("--aspect-range {text:?}: expected A:B:N (e.g. 1/100:100:2000)");
    }
    let a = parse_number(parts[0], "--aspect-range start")?;
    let b = parse_number(parts[1], "--aspect-range end")?;
    let n: usize = parts[2]
        .trim()
        .parse()
        .map_err(|_| anyhow!("--aspect-range {text:?}: N = {:?} is not a count", parts[2]))?;
    if n < 2 {
        bail!("--aspect-range {text:?}: N must be at least 2");
    }
    if n > 10_000_000 {
        bail!("--aspect-range {text:?}: N = {n} is too many points");
    }
    if a >= b {
        bail!("--aspect-range {text:?}: the start must be below the end");
    }
    Ok((0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            match spacing {
                Spacing::Linear => a + (b - a) * s,
                Spacing::Log => a * (b / a).powf(s),
            }
        })
        .collect())
}

fn compute(body: &Body, lattice: &AnyLattice, x: f64) -> Result<Point> {
    fn plane<B: Body2>(b: &B, l: &Lattice2, x: f64) -> Point {
        let p = plane_packing(b, l);
        Point {
            aspect: x,
            phi: p.phi,
            scale: p.scale,
            orientation: Orientation::Angle(p.omega),
            contacts: p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0]).collect(),
        }
    }
    Ok(match (body, lattice) {
        (Body::Ellipse, AnyLattice::Plane(l)) => plane(&Ellipse::with_aspect(x)?, l, x),
        (Body::Rectangle, AnyLattice::Plane(l)) => plane(&Rectangle::with_aspect(x)?, l, x),
        (Body::File { body, .. }, AnyLattice::Plane(l)) => plane(body, l, x),
        (Body::Spheroid, AnyLattice::Space(l)) => {
            let p = spheroid_packing(x, l);
            Point {
                aspect: x,
                phi: p.phi,
                scale: p.scale,
                orientation: Orientation::Axis([p.axis.x, p.axis.y, p.axis.z]),
                contacts: p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0, v.z + 0.0]).collect(),
            }
        }
        _ => bail!("internal error: body and lattice dimensions differ"),
    })
}

/// Runs the subcommand.
pub fn run(args: LatticeArgs) -> Result<ExitCode> {
    let start = Instant::now();
    let kind = LatticeKind::parse(&args.lattice)?;
    let body = match args.shape.as_str() {
        "ellipse" => Body::Ellipse,
        "rectangle" => Body::Rectangle,
        "spheroid" => Body::Spheroid,
        file => {
            let path = Path::new(file);
            if !path.exists() {
                bail!("--shape {file:?}: not ellipse, rectangle or spheroid, and no such shape file");
            }
            let sets = parse_sets(&args.sets)?;
            let loaded = load_shape(path, &sets)?;
            let body = ShapeBody::new(&loaded.shape).with_context(|| format!("{}", path.display()))?;
            Body::File { name: path.display().to_string(), body }
        }
    };
    if !args.sets.is_empty() && body.has_aspect() {
        bail!("--set applies to shape files only; {} takes --aspect", body.name());
    }
    if kind.dim() != body.dim() {
        bail!(
            "{} is a {}-dimensional body but the {} lattice is {}-dimensional (2D: square, hexagonal; 3D: sc, bcc, fcc)",
            body.name(),
            body.dim(),
            kind.name(),
            kind.dim()
        );
    }
    let lattice = match kind {
        LatticeKind::Square => AnyLattice::Plane(Lattice2::square()),
        LatticeKind::Hexagonal => AnyLattice::Plane(Lattice2::hexagonal()),
        LatticeKind::SimpleCubic => AnyLattice::Space(Lattice3::simple_cubic()),
        LatticeKind::BodyCentredCubic => AnyLattice::Space(Lattice3::body_centred_cubic()),
        LatticeKind::FaceCentredCubic => AnyLattice::Space(Lattice3::face_centred_cubic()),
    };
    if let Some(range) = &args.aspect_range {
        if !body.has_aspect() {
            bail!(
                "--aspect-range needs a family with an aspect ratio (ellipse, rectangle, spheroid); a shape file fixes its own shape"
            );
        }
        let spacing = args.spacing.unwrap_or(if body.dim() == 3 { Spacing::Log } else { Spacing::Linear });
        let xs = parse_range(range, spacing)?;
        return sweep(&args, &body, kind, &lattice, &xs, spacing, start);
    }
    let x = match (&args.aspect, body.has_aspect()) {
        (Some(a), true) => parse_number(a, "--aspect")?,
        (None, true) => bail!("{} needs --aspect X or --aspect-range A:B:N", body.name()),
        (Some(_), false) => bail!(
            "--aspect applies to ellipse, rectangle and spheroid; a shape file fixes its own shape (use --set to change its parameter)"
        ),
        (None, false) => 1.0,
    };
    let p = compute(&body, &lattice, x)?;
    if args.json {
        let mut v = p.json();
        v["shape"] = json!(body.name());
        v["lattice"] = json!(kind.name());
        if !body.has_aspect() {
            v["aspect"] = serde_json::Value::Null;
        }
        v["elapsed_s"] = json!(start.elapsed().as_secs_f64());
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("shape        {}", body.name());
        println!("lattice      {}", kind.name());
        if body.has_aspect() {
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
    let points: Vec<Point> = xs.par_iter().map(|&x| compute(body, lattice, x)).collect::<Result<_>>()?;
    // Local maxima and minima of the sampled curve, refined between their neighbours.
    let mut brackets = Vec::new();
    for i in 1..points.len().saturating_sub(1) {
        let (a, b, c) = (points[i - 1].phi, points[i].phi, points[i + 1].phi);
        if b > a && b >= c {
            brackets.push((true, xs[i - 1], xs[i + 1]));
        } else if b < a && b <= c {
            brackets.push((false, xs[i - 1], xs[i + 1]));
        }
    }
    let singular: Vec<Singular> = brackets
        .par_iter()
        .map(|&(is_max, lo, hi)| {
            let point = golden(body, lattice, lo, hi, is_max, spacing)?;
            Ok(Singular { kind: if is_max { "max" } else { "min" }, point })
        })
        .collect::<Result<_>>()?;

    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut csv = String::new();
    let dim = body.dim();
    if dim == 2 {
        csv.push_str("aspect,phi,contacts,omega_rad,omega_deg\n");
    } else {
        csv.push_str("aspect,phi,contacts,axis_x,axis_y,axis_z,axis_polar_deg\n");
    }
    for p in &points {
        csv_row(&mut csv, p);
    }
    let csv_path = args.out.join("lattice.csv");
    write_atomic(&csv_path, csv.as_bytes())?;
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
    write_atomic(&sing_path, sing.as_bytes())?;
    let svg = plot(body, kind, &points, &singular, spacing == Spacing::Log);
    let svg_path = args.out.join("lattice.svg");
    write_atomic(&svg_path, svg.as_bytes())?;
    let elapsed = start.elapsed().as_secs_f64();
    if args.json {
        let v = json!({
            "shape": body.name(),
            "lattice": kind.name(),
            "points": points.iter().map(Point::json).collect::<Vec<_>>(),
            "singular": singular.iter().map(|s| { let mut v = s.point.json(); v["kind"] = json!(s.kind); v }).collect::<Vec<_>>(),
            "csv": csv_path,
            "svg": svg_path,
            "elapsed_s": elapsed,
        });
        println!("{}", serde_json::to_string(&v)?);
    } else {
        let best = points.iter().max_by(|a, b| a.phi.total_cmp(&b.phi)).expect("at least 2 points");
        let worst = points.iter().min_by(|a, b| a.phi.total_cmp(&b.phi)).expect("at least 2 points");
        println!("{} on {}: {} points in {elapsed:.2} s", body.name(), kind.name(), points.len());
        println!("  max phi {:.12} at X = {:.10}", best.phi, best.aspect);
        println!("  min phi {:.12} at X = {:.10}", worst.phi, worst.aspect);
        println!(
            "  {} local maxima, {} local minima",
            singular.iter().filter(|s| s.kind == "max").count(),
            singular.iter().filter(|s| s.kind == "min").count()
        );
        println!("  wrote {}, {}, {}", csv_path.display(), sing_path.display(), svg_path.display());
    }
    Ok(ExitCode::SUCCESS)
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

/// Golden-section search for the extremum of φ in `[lo, hi]` (in log X
/// when the sweep is logarithmic).
fn golden(
    body: &Body,
    lattice: &AnyLattice,
    lo: f64,
    hi: f64,
    is_max: bool,
    spacing: Spacing,
) -> Result<Point> {
    let log = spacing == Spacing::Log;
    let (to, from) =
        (move |x: f64| if log { x.ln() } else { x }, move |y: f64| if log { y.exp() } else { y });
    let score = |p: &Point| if is_max { p.phi } else { -p.phi };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (to(lo), to(hi));
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let mut pc = compute(body, lattice, from(c))?;
    let mut pd = compute(body, lattice, from(d))?;
    for _ in 0..60 {
        if (b - a).abs() <= 1e-9 * (1.0 + a.abs()) {
            break;
        }
        if score(&pc) >= score(&pd) {
            b = d;
            d = c;
            pd = pc;
            c = b - g * (b - a);
            pc = compute(body, lattice, from(c))?;
        } else {
            a = c;
            c = d;
            pc = pd;
            d = a + g * (b - a);
            pd = compute(body, lattice, from(d))?;
        }
    }
    Ok(if score(&pc) >= score(&pd) { pc } else { pd })
}

/// An SVG plot in the style of the paper's Figs. 2 and 4: φ(X) above, the
/// orientation below; local maxima (red crosses) and minima (blue circles).
fn plot(body: &Body, kind: LatticeKind, points: &[Point], singular: &[Singular], log_x: bool) -> String {
    let (w, h) = (900.0, 640.0);
    let (left, right) = (80.0, 870.0);
    let (top1, bot1) = (40.0, 400.0);
    let (top2, bot2) = (450.0, 590.0);
    let xs: Vec<f64> = points.iter().map(|p| if log_x { p.aspect.log10() } else { p.aspect }).collect();
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let mut refs: Vec<(f64, &str)> = Vec::new();
    match body {
        Body::Ellipse => refs.push((PI / 12f64.sqrt(), "π/√12")),
        Body::Rectangle => refs.push((1.0, "1")),
        Body::Spheroid => {
            refs.push((PI / 18f64.sqrt(), "π/√18"));
            refs.push((PI / 6.0, "π/6"));
        }
        Body::File { .. } => {}
    }
    let lo = points.iter().map(|p| p.phi).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(|p| p.phi).chain(refs.iter().map(|r| r.0)).fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.05 * (hi - lo).max(1e-6);
    let (y0, y1) = (lo - pad, hi + pad);
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * (right - left);
    let sy = |y: f64| bot1 - (y - y0) / (y1 - y0) * (bot1 - top1);
    let omax = if body.dim() == 2 { 180.0 } else { 90.0 };
    let so = |o: f64| bot2 - o / omax * (bot2 - top2);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{} on the {} lattice: densest φ(X), one body per site</text>"#,
        0.5 * (left + right),
        xml(body.name()),
        kind.name()
    );
    for (t, b) in [(top1, bot1), (top2, bot2)] {
        let _ = writeln!(
            s,
            r#"<rect x="{left}" y="{t}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            right - left,
            b - t
        );
    }
    // X ticks.
    let ticks: Vec<(f64, String)> = if log_x {
        (x0.floor() as i64..=x1.ceil() as i64)
            .map(|e| e as f64)
            .filter(|&e| e >= x0 - 1e-9 && e <= x1 + 1e-9)
            .map(|e| (e, format!("10^{e}")))
            .collect()
    } else {
        nice_ticks(x0, x1).into_iter().map(|t| (t, trim(t))).collect()
    };
    for (t, label) in &ticks {
        let x = sx(*t);
        for (_, b) in [(top1, bot1), (top2, bot2)] {
            let _ =
                writeln!(s, r#"<line x1="{x:.2}" y1="{b}" x2="{x:.2}" y2="{}" stroke="black"/>"#, b + 5.0);
            let _ = writeln!(s, r#"<text x="{x:.2}" y="{}" text-anchor="middle">{label}</text>"#, b + 18.0);
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">aspect ratio X{}</text>"#,
        0.5 * (left + right),
        bot2 + 38.0,
        if log_x { " (log scale)" } else { "" }
    );
    y_ticks(&mut s, y0, y1, left, sy);
    let _ = writeln!(
        s,
        r#"<text x="20" y="{}" transform="rotate(-90 20 {})" text-anchor="middle">φ</text>"#,
        0.5 * (top1 + bot1),
        0.5 * (top1 + bot1)
    );
    for o in [0.0, omax / 2.0, omax] {
        let y = so(o);
        let _ = writeln!(s, r#"<text x="{}" y="{:.2}" text-anchor="end">{o}°</text>"#, left - 8.0, y + 4.0);
    }
    let _ = writeln!(
        s,
        r#"<text x="20" y="{}" transform="rotate(-90 20 {})" text-anchor="middle">{}</text>"#,
        0.5 * (top2 + bot2),
        0.5 * (top2 + bot2),
        if body.dim() == 2 { "ω" } else { "axis polar angle" }
    );
    for (v, label) in &refs {
        let y = sy(*v);
        let _ = writeln!(
            s,
            r#"<line x1="{left}" y1="{y:.2}" x2="{right}" y2="{y:.2}" stroke="gray" stroke-dasharray="5,4"/><text x="{}" y="{:.2}" fill="gray">{label}</text>"#,
            right - 40.0,
            y - 4.0
        );
    }
    let path: Vec<String> =
        points.iter().zip(&xs).map(|(p, &x)| format!("{:.2},{:.2}", sx(x), sy(p.phi))).collect();
    let _ = writeln!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#1f4fbf" stroke-width="1.3"/>"##,
        path.join(" ")
    );
    for (p, &x) in points.iter().zip(&xs) {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="1.2" fill="#1f4fbf"/>"##,
            sx(x),
            so(p.orientation_deg())
        );
    }
    for sg in singular {
        let x = sx(if log_x { sg.point.aspect.log10() } else { sg.point.aspect });
        let y = sy(sg.point.phi);
        if sg.kind == "max" {
            let _ = writeln!(
                s,
                r##"<path d="M{:.2},{:.2}l8,8m0,-8l-8,8" stroke="#c00" stroke-width="1.5"><title>max X={} φ={} contacts={}</title></path>"##,
                x - 4.0,
                y - 4.0,
                sg.point.aspect,
                sg.point.phi,
                sg.point.contacts.len()
            );
        } else {
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.2}" cy="{y:.2}" r="3.5" fill="none" stroke="#080" stroke-width="1.3"><title>min X={} φ={} contacts={}</title></circle>"##,
                sg.point.aspect,
                sg.point.phi,
                sg.point.contacts.len()
            );
        }
    }
    let _ = writeln!(
        s,
        r##"<text x="{left}" y="{}" fill="#444">red ×: local maxima, green ○: local minima (golden-section refined); lower panel: optimal orientation</text>"##,
        h - 8.0
    );
    s.push_str("</svg>\n");
    s
}
