//! `densest.lattice`: the densest packing of one aligned body per site of a
//! fixed lattice (densest-lattice, after Ras, Schilling & Weigel 2011), at
//! one aspect ratio or along a sweep with its extrema refined, with the
//! inputs, limits and JSON of `densest lattice` (the curve is
//! densest-lattice's, the point JSON the command's library's; the input
//! checks mirror the command's `cmd/lattice.rs`).

use crate::watch::{Value, Watch, watched};
use crate::{PyShape, value_error};
use densest::formats::lattice_json::{point_json, single_point_json};
use densest_lattice::{
    AnyLattice, Body2, CurveBody, CurvePoint, Lattice2, Lattice3, LatticeKind, ShapeBody, curve_point,
    extremum_brackets, refine_extremum,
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

/// The body being packed, with the name the JSON gives it.
struct Body {
    name: String,
    curve: CurveBody,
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
        return Ok(Body { name, curve: CurveBody::Shape(Box::new(b)) });
    }
    let text: String =
        body.extract().map_err(|_| value_error("shape: ellipse, rectangle, spheroid or a Shape"))?;
    match text.as_str() {
        "ellipse" => Ok(Body { name: text, curve: CurveBody::Ellipse }),
        "rectangle" => Ok(Body { name: text, curve: CurveBody::Rectangle }),
        "spheroid" => Ok(Body { name: text, curve: CurveBody::Spheroid }),
        other => {
            Err(value_error(format!("shape {other:?}: not ellipse, rectangle or spheroid (or a Shape)")))
        }
    }
}

/// The lattice and its kind, refused when its dimension is not the body's.
fn lattice_of(name: &str, body: &Body) -> PyResult<(LatticeKind, AnyLattice)> {
    let kind = LatticeKind::parse(name).map_err(value_error)?;
    if kind.dim() != body.curve.dim() {
        return Err(value_error(format!(
            "{} is a {}-dimensional body but the {} lattice is {}-dimensional (2D: square, hexagonal; 3D: sc, bcc, fcc)",
            body.name,
            body.curve.dim(),
            kind.name(),
            kind.dim()
        )));
    }
    Ok((kind, AnyLattice::of_kind(kind)))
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
    let x = match (aspect, body.curve.has_aspect()) {
        (Some(x), true) => {
            if !(x.is_finite() && x > 0.0) {
                return Err(value_error(format!("aspect {x}: must be a positive finite number")));
            }
            check_aspect(x, "aspect")?;
            x
        }
        (None, true) => return Err(value_error(format!("{} needs an aspect ratio (aspect=X)", body.name))),
        (Some(_), false) => {
            return Err(value_error(
                "aspect applies to ellipse, rectangle and spheroid; a Shape fixes its own shape",
            ));
        }
        (None, false) => 1.0,
    };
    let p = py.detach(|| curve_point(&body.curve, &lattice, x)).map_err(value_error)?;
    let v = single_point_json(
        &p,
        &body.name,
        kind.name(),
        body.curve.has_aspect(),
        start.elapsed().as_secs_f64(),
    );
    serde_json::to_string_pretty(&v).map_err(value_error)
}

/// A sweep's points and its refined extrema (`max` or `min`).
type Sweep = (Vec<CurvePoint>, Vec<(&'static str, CurvePoint)>);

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
    if !body.curve.has_aspect() {
        return Err(value_error(
            "a sweep needs a family with an aspect ratio (ellipse, rectangle, spheroid); a Shape fixes its own shape",
        ));
    }
    let log = match spacing {
        None => body.curve.dim() == 3,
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
        let points: Vec<Option<PyResult<CurvePoint>>> = xs
            .par_iter()
            .map(|&x| {
                if watch.stopped() {
                    return None;
                }
                let p = curve_point(&body.curve, &lattice, x).map_err(value_error);
                report("points");
                Some(p)
            })
            .collect();
        let points: Vec<CurvePoint> = match points.into_iter().collect::<Option<PyResult<Vec<_>>>>()? {
            Ok(p) => p,
            Err(e) => return Some(Err(e)),
        };
        let phis: Vec<f64> = points.iter().map(|p| p.phi).collect();
        let brackets = extremum_brackets(&xs, &phis);
        done.store(0, Ordering::Relaxed);
        let refined: Vec<Option<PyResult<(&'static str, CurvePoint)>>> = brackets
            .par_iter()
            .map(|&(is_max, lo, hi)| {
                if watch.stopped() {
                    return None;
                }
                let p = refine_extremum(&body.curve, &lattice, lo, hi, is_max, log)
                    .map(|p| (if is_max { "max" } else { "min" }, p))
                    .map_err(value_error);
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
        "shape": body.name,
        "lattice": kind.name(),
        "points": points.iter().map(point_json).collect::<Vec<_>>(),
        "singular": singular.iter().map(|(k, p)| { let mut v = point_json(p); v["kind"] = json!(k); v }).collect::<Vec<_>>(),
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
