//! `densest.lattice`: the densest packing of one aligned body per site of a
//! fixed lattice (densest-lattice, after Ras, Schilling & Weigel 2011), at
//! one aspect ratio or along a sweep with its extrema refined, with the
//! inputs, limits and JSON of `densest lattice` (mirrored from the runner's
//! `cmd/lattice.rs`: the runner is a binary, not a library).

use crate::watch::{Value, Watch, watched};
use crate::{PyShape, value_error};
use densest_lattice::{
    Body2, Ellipse, Lattice2, Lattice3, LatticeKind, Rectangle, ShapeBody, plane_packing, spheroid_packing,
};
use pyo3::prelude::*;
use rayon::prelude::*;
use serde_json::json;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Smallest aspect ratio accepted.
const MIN_ASPECT: f64 = 1e-3;

/// Largest aspect ratio accepted (and largest circumradius over inradius
/// of a shape).
const MAX_ASPECT: f64 = 1e3;

/// Most points of one sweep.
const MAX_SWEEP_POINTS: usize = 10_000_000;

fn check_aspect(x: f64, what: &str) -> PyResult<()> {
    if !(MIN_ASPECT..=MAX_ASPECT).contains(&x) {
        return Err(value_error(format!(
            "{what}: aspect ratio {x:e} is outside the supported range {MIN_ASPECT:e} to {MAX_ASPECT:e} (the search time grows with the aspect ratio)"
        )));
    }
    Ok(())
}

/// The body being packed.
enum Body {
    Ellipse,
    Rectangle,
    Spheroid,
    Shape { name: String, body: Box<ShapeBody> },
}

impl Body {
    fn name(&self) -> &str {
        match self {
            Body::Ellipse => "ellipse",
            Body::Rectangle => "rectangle",
            Body::Spheroid => "spheroid",
            Body::Shape { name, .. } => name,
        }
    }
    fn dim(&self) -> usize {
        if matches!(self, Body::Spheroid) { 3 } else { 2 }
    }
    fn has_aspect(&self) -> bool {
        !matches!(self, Body::Shape { .. })
    }
}

enum AnyLattice {
    Plane(Lattice2),
    Space(Lattice3),
}

/// The body: `ellipse`, `rectangle`, `spheroid`, or a shape (named `name`).
fn body_of(body: &Bound<'_, PyAny>, name: Option<String>) -> PyResult<Body> {
    if let Ok(shape) = body.extract::<PyRef<'_, PyShape>>() {
        let b = ShapeBody::new(&shape.shape).map_err(value_error)?;
        let name = name.unwrap_or_else(|| shape.family.clone());
        let spread = b.circumradius() / b.inradius();
        if !spread.is_finite() || spread > MAX_ASPECT {
            return Err(value_error(format!(
                "{name}: circumradius / inradius = {spread:.3e} is above {MAX_ASPECT:e}, the largest aspect the search supports"
            )));
        }
        return Ok(Body::Shape { name, body: Box::new(b) });
    }
    let text: String =
        body.extract().map_err(|_| value_error("shape: ellipse, rectangle, spheroid or a Shape"))?;
    match text.as_str() {
        "ellipse" => Ok(Body::Ellipse),
        "rectangle" => Ok(Body::Rectangle),
        "spheroid" => Ok(Body::Spheroid),
        other => {
            Err(value_error(format!("shape {other:?}: not ellipse, rectangle or spheroid (or a Shape)")))
        }
    }
}

/// The lattice and its kind, refused when its dimension is not the body's.
fn lattice_of(name: &str, body: &Body) -> PyResult<(LatticeKind, AnyLattice)> {
    let kind = LatticeKind::parse(name).map_err(value_error)?;
    if kind.dim() != body.dim() {
        return Err(value_error(format!(
            "{} is a {}-dimensional body but the {} lattice is {}-dimensional (2D: square, hexagonal; 3D: sc, bcc, fcc)",
            body.name(),
            body.dim(),
            kind.name(),
            kind.dim()
        )));
    }
    let lattice = match kind {
        LatticeKind::Square => AnyLattice::Plane(Lattice2::square()),
        LatticeKind::Hexagonal => AnyLattice::Plane(Lattice2::hexagonal()),
        LatticeKind::SimpleCubic => AnyLattice::Space(Lattice3::simple_cubic()),
        LatticeKind::BodyCentredCubic => AnyLattice::Space(Lattice3::body_centred_cubic()),
        LatticeKind::FaceCentredCubic => AnyLattice::Space(Lattice3::face_centred_cubic()),
    };
    Ok((kind, lattice))
}

/// One computed point: its φ and the point's JSON object.
struct Point {
    phi: f64,
    json: serde_json::Value,
}

fn compute(body: &Body, lattice: &AnyLattice, x: f64) -> PyResult<Point> {
    fn plane<B: Body2>(b: &B, l: &Lattice2, x: f64) -> Point {
        let p = plane_packing(b, l);
        let contacts: Vec<Vec<f64>> = p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0]).collect();
        Point {
            phi: p.phi,
            json: json!({
                "aspect": x, "phi": p.phi, "scale": p.scale, "contacts": contacts.len(),
                "contact_vectors": contacts, "orientation": p.omega, "orientation_deg": p.omega.to_degrees(),
            }),
        }
    }
    Ok(match (body, lattice) {
        (Body::Ellipse, AnyLattice::Plane(l)) => plane(&Ellipse::with_aspect(x).map_err(value_error)?, l, x),
        (Body::Rectangle, AnyLattice::Plane(l)) => {
            plane(&Rectangle::with_aspect(x).map_err(value_error)?, l, x)
        }
        (Body::Shape { body, .. }, AnyLattice::Plane(l)) => plane(body.as_ref(), l, x),
        (Body::Spheroid, AnyLattice::Space(l)) => {
            let p = spheroid_packing(x, l);
            let a = [p.axis.x, p.axis.y, p.axis.z];
            let contacts: Vec<Vec<f64>> =
                p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0, v.z + 0.0]).collect();
            Point {
                phi: p.phi,
                json: json!({
                    "aspect": x, "phi": p.phi, "scale": p.scale, "contacts": contacts.len(),
                    "contact_vectors": contacts, "orientation": a,
                    "axis_polar_deg": a[2].clamp(-1.0, 1.0).acos().to_degrees(),
                    "axis_azimuth_deg": a[1].atan2(a[0]).to_degrees(),
                }),
            }
        }
        _ => return Err(value_error("body and lattice dimensions differ")),
    })
}

/// The densest packing of one copy of `shape` (`ellipse`, `rectangle`,
/// `spheroid`, or a convex centrally symmetric `Shape`, called `name`) per
/// site of `lattice` (`square`, `hexagonal`, `sc`, `bcc`, `fcc`) at aspect
/// ratio `aspect` (not for a Shape), as the JSON text `densest lattice
/// --json` prints. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (shape, lattice, aspect=None, name=None))]
fn lattice_point(
    py: Python<'_>,
    shape: &Bound<'_, PyAny>,
    lattice: &str,
    aspect: Option<f64>,
    name: Option<String>,
) -> PyResult<String> {
    let start = Instant::now();
    let body = body_of(shape, name)?;
    let (kind, lattice) = lattice_of(lattice, &body)?;
    let x = match (aspect, body.has_aspect()) {
        (Some(x), true) => {
            if !(x.is_finite() && x > 0.0) {
                return Err(value_error(format!("aspect {x}: must be a positive finite number")));
            }
            check_aspect(x, "aspect")?;
            x
        }
        (None, true) => return Err(value_error(format!("{} needs an aspect ratio (aspect=X)", body.name()))),
        (Some(_), false) => {
            return Err(value_error(
                "aspect applies to ellipse, rectangle and spheroid; a Shape fixes its own shape",
            ));
        }
        (None, false) => 1.0,
    };
    let p = py.detach(|| compute(&body, &lattice, x))?;
    let mut v = p.json;
    v["shape"] = json!(body.name());
    v["lattice"] = json!(kind.name());
    if !body.has_aspect() {
        v["aspect"] = serde_json::Value::Null;
    }
    v["elapsed_s"] = json!(start.elapsed().as_secs_f64());
    serde_json::to_string_pretty(&v).map_err(value_error)
}

/// A sweep's points and its refined extrema (`max` or `min`).
type Sweep = (Vec<Point>, Vec<(&'static str, Point)>);

/// Golden-section search for the extremum of φ in `[lo, hi]` (in log X
/// when `log`), as the command refines a sweep's extrema.
fn golden(body: &Body, lattice: &AnyLattice, lo: f64, hi: f64, is_max: bool, log: bool) -> PyResult<Point> {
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

/// A sweep of `count` aspect ratios from `start` to `end` (`spacing`
/// `linear` or `log`; default log for spheroids, else linear), with every
/// local maximum and minimum refined by golden-section search, as the JSON
/// text `densest lattice --aspect-range A:B:N --json` prints (without the
/// paths of the files the command writes). Points run in parallel with the
/// GIL released; `callback(dict)` hears how many are done about five
/// times a second, and returning `False` (or Ctrl-C) stops the sweep, which
/// then raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (shape, lattice, start, end, count, spacing=None, name=None, callback=None))]
#[allow(clippy::too_many_arguments)]
fn lattice_sweep(
    py: Python<'_>,
    shape: &Bound<'_, PyAny>,
    lattice: &str,
    start: f64,
    end: f64,
    count: usize,
    spacing: Option<&str>,
    name: Option<String>,
    callback: Option<Py<PyAny>>,
) -> PyResult<String> {
    let t0 = Instant::now();
    let body = body_of(shape, name)?;
    let (kind, lattice) = lattice_of(lattice, &body)?;
    if !body.has_aspect() {
        return Err(value_error(
            "a sweep needs a family with an aspect ratio (ellipse, rectangle, spheroid); a Shape fixes its own shape",
        ));
    }
    let log = match spacing {
        None => body.dim() == 3,
        Some("log") => true,
        Some("linear") => false,
        Some(other) => return Err(value_error(format!("spacing {other:?}: linear or log"))),
    };
    if !(start.is_finite() && end.is_finite() && start < end) {
        return Err(value_error(format!("aspect range {start}..{end}: need finite start < end")));
    }
    if !(2..=MAX_SWEEP_POINTS).contains(&count) {
        return Err(value_error(format!(
            "aspect range: between 2 and {MAX_SWEEP_POINTS} points, got {count}"
        )));
    }
    if start <= 0.0 {
        return Err(value_error("aspect range: the aspect ratios must be positive"));
    }
    check_aspect(start, "aspect range")?;
    check_aspect(end, "aspect range")?;
    let steps = (count - 1) as f64;
    let xs: Vec<f64> = (0..count)
        .map(|i| {
            let t = i as f64 / steps;
            if log { start * (end / start).powf(t) } else { start + (end - start) * t }
        })
        .collect();
    let watch = Watch::default();
    let done = AtomicU64::new(0);
    let total = count as u64;
    let work = || -> Option<PyResult<Sweep>> {
        let report = |stage: &'static str| {
            watch.report(vec![
                ("done", Value::Int(done.fetch_add(1, Ordering::Relaxed) + 1)),
                ("total", Value::Int(total)),
                ("stage", Value::Int(u64::from(stage == "extrema"))),
            ])
        };
        let points: Vec<Option<PyResult<Point>>> = xs
            .par_iter()
            .map(|&x| {
                if watch.stopped() {
                    return None;
                }
                let p = compute(&body, &lattice, x);
                report("points");
                Some(p)
            })
            .collect();
        let points: Vec<Point> = match points.into_iter().collect::<Option<PyResult<Vec<_>>>>()? {
            Ok(p) => p,
            Err(e) => return Some(Err(e)),
        };
        let mut brackets = Vec::new();
        for i in 1..points.len().saturating_sub(1) {
            let (a, b, c) = (points[i - 1].phi, points[i].phi, points[i + 1].phi);
            if b > a && b >= c {
                brackets.push((true, xs[i - 1], xs[i + 1]));
            } else if b < a && b <= c {
                brackets.push((false, xs[i - 1], xs[i + 1]));
            }
        }
        done.store(0, Ordering::Relaxed);
        let refined: Vec<Option<PyResult<(&'static str, Point)>>> = brackets
            .par_iter()
            .map(|&(is_max, lo, hi)| {
                if watch.stopped() {
                    return None;
                }
                let p = golden(&body, &lattice, lo, hi, is_max, log)
                    .map(|p| (if is_max { "max" } else { "min" }, p));
                report("extrema");
                Some(p)
            })
            .collect();
        let singular = match refined.into_iter().collect::<Option<PyResult<Vec<_>>>>()? {
            Ok(s) => s,
            Err(e) => return Some(Err(e)),
        };
        Some(Ok((points, singular)))
    };
    let (result, _, error) = watched(py, callback.as_ref(), &watch, work);
    if let Some(e) = error {
        return Err(e);
    }
    let (points, singular) =
        result.ok_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("sweep stopped"))??;
    let v = json!({
        "shape": body.name(),
        "lattice": kind.name(),
        "points": points.iter().map(|p| p.json.clone()).collect::<Vec<_>>(),
        "singular": singular.iter().map(|(k, p)| { let mut v = p.json.clone(); v["kind"] = json!(k); v }).collect::<Vec<_>>(),
        "elapsed_s": t0.elapsed().as_secs_f64(),
    });
    serde_json::to_string(&v).map_err(value_error)
}

/// The lattice's basis vectors as rows (the lattice before the body is
/// scaled to touch).
#[pyfunction]
fn lattice_basis(lattice: &str) -> PyResult<Vec<Vec<f64>>> {
    let kind = LatticeKind::parse(lattice).map_err(value_error)?;
    Ok(match kind {
        LatticeKind::Square | LatticeKind::Hexagonal => {
            let b =
                if kind == LatticeKind::Square { Lattice2::square() } else { Lattice2::hexagonal() }.basis;
            (0..2).map(|j| vec![b[(0, j)], b[(1, j)]]).collect()
        }
        _ => {
            let b = match kind {
                LatticeKind::SimpleCubic => Lattice3::simple_cubic(),
                LatticeKind::BodyCentredCubic => Lattice3::body_centred_cubic(),
                _ => Lattice3::face_centred_cubic(),
            }
            .basis;
            (0..3).map(|j| vec![b[(0, j)], b[(1, j)], b[(2, j)]]).collect()
        }
    })
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(lattice_point, m)?)?;
    m.add_function(wrap_pyfunction!(lattice_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(lattice_basis, m)?)?;
    Ok(())
}
