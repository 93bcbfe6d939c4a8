//! `densest._densest`: the Rust half of the `densest` Python package. It
//! builds shapes (densest-shapes), runs the ASC search over basis sizes
//! (densest-asc, the same seeds and schedule as `densest run` on a shape
//! file), says what a packing is and counts overlaps with the exact
//! predicate. The Python half (`python/densest/`) wraps it in `Shape` and
//! `Packing` with numpy arrays, JSON, GSD and SVG.
//!
//! `billiards` (densest-billiards) and `lattice` (densest-lattice) do the
//! same for `densest billiards` and `densest lattice`; `watch` runs their
//! work on rayon's threads while the calling thread serves the callback.
//!
//! Packings cross the boundary as the packing-file JSON text (docs/FILES.md);
//! the small writer here mirrors the runner's `PackingJson::new` field for
//! field (the runner is a binary, not a library).

mod billiards;
mod lattice;
mod watch;

use densest_asc::{
    Control, Neighbourhood, Observer, Packing, Progress, Schedule, SeedSearch, StructureTolerances,
    structure, supercell_starts,
};
use densest_shapes::{Arc, Edge, Segment, Shape, Vec2, families, overlaps};
use nalgebra::Matrix2;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// Density of the random starts, as `densest run` on a shape file.
const START_DENSITY: f64 = 0.2;

/// How often the progress callback is called at most.
const CALLBACK_EVERY: Duration = Duration::from_millis(200);

/// A hard particle: a closed boundary of segments and circular arcs, centred
/// on its area centroid.
#[pyclass(name = "RustShape", module = "densest._densest", frozen)]
struct PyShape {
    shape: Shape,
    family: String,
    params: Vec<(String, f64)>,
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn param(params: &[(String, f64)], key: &str, family: &str) -> PyResult<f64> {
    params
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| *v)
        .ok_or_else(|| value_error(format!("family {family:?} needs the parameter {key}")))
}

fn edge_json(e: &Edge) -> Value {
    let p = |v: Vec2| json!([v.x, v.y]);
    match e {
        Edge::Segment(s) => json!({"kind": "segment", "from": p(s.from), "to": p(s.to)}),
        Edge::Spike(s) => json!({"kind": "spike", "from": p(s.from), "to": p(s.to)}),
        Edge::Arc(a) => {
            json!({"kind": "arc", "center": p(a.center), "radius": a.radius, "from": p(a.from), "to": p(a.to), "ccw": a.ccw})
        }
    }
}

fn edge_from_json(v: &Value, i: usize) -> PyResult<Edge> {
    let bad = || value_error(format!("edges[{i}]: expected a segment, arc or spike as in a packing file"));
    let point = |key: &str| -> PyResult<Vec2> {
        let a = v[key].as_array().filter(|a| a.len() == 2).ok_or_else(bad)?;
        Ok(Vec2::new(a[0].as_f64().ok_or_else(bad)?, a[1].as_f64().ok_or_else(bad)?))
    };
    let seg = || -> PyResult<Segment> { Ok(Segment { from: point("from")?, to: point("to")? }) };
    match v["kind"].as_str() {
        Some("segment") => Ok(Edge::Segment(seg()?)),
        Some("spike") => Ok(Edge::Spike(seg()?)),
        Some("arc") => {
            let radius = v["radius"].as_f64().ok_or_else(bad)?;
            let ccw = v["ccw"].as_bool().ok_or_else(bad)?;
            Ok(Edge::Arc(Arc::new(point("center")?, radius, point("from")?, point("to")?, ccw)))
        }
        _ => Err(bad()),
    }
}

/// The edge from `a` to `b` with DXF bulge `tan(θ/4)` (θ the signed sweep).
fn bulge_edge(a: Vec2, b: Vec2, bulge: f64) -> Edge {
    if bulge == 0.0 {
        return Edge::Segment(Segment { from: a, to: b });
    }
    let sweep = 4.0 * bulge.atan();
    let chord = b - a;
    let len = chord.norm();
    let radius = len / (2.0 * (0.5 * sweep).sin().abs());
    let left = if len > 0.0 { Vec2::new(-chord.y, chord.x) / len } else { Vec2::zeros() };
    let center = 0.5 * (a + b) + left * (0.5 * len / (0.5 * sweep).tan());
    let mut arc = Arc::new(center, radius, a, b, sweep > 0.0);
    arc.sweep = sweep;
    Edge::Arc(arc)
}

#[pymethods]
impl PyShape {
    /// A shape of one of the families: `regular_polygon` (sides),
    /// `fat_cross` (w), `curved_triangle` (k), `moon` (k).
    #[staticmethod]
    fn family(name: &str, params: Vec<(String, f64)>) -> PyResult<PyShape> {
        let known: &[&str] = match name {
            "regular_polygon" => &["sides"],
            "fat_cross" => &["w"],
            "curved_triangle" | "moon" => &["k"],
            other => {
                return Err(value_error(format!(
                    "unknown family {other:?} (regular_polygon, fat_cross, curved_triangle, moon; \
                     Shape.spheropolygon and Shape.polygon for the others)"
                )));
            }
        };
        if let Some((k, _)) = params.iter().find(|(k, _)| !known.contains(&k.as_str())) {
            return Err(value_error(format!(
                "family {name:?}: unknown parameter {k:?} (expected {})",
                known.join(", ")
            )));
        }
        let shape = match name {
            "regular_polygon" => {
                let n = param(&params, "sides", name)?;
                if n.fract() != 0.0 || n < 3.0 {
                    return Err(value_error(format!("sides = {n}: an integer >= 3")));
                }
                families::regular_polygon(n as usize)
            }
            "fat_cross" => families::fat_cross(param(&params, "w", name)?),
            "curved_triangle" => families::curved_triangle(param(&params, "k", name)?),
            _ => families::moon(param(&params, "k", name)?),
        }
        .map_err(value_error)?;
        Ok(PyShape { shape, family: name.to_string(), params })
    }

    /// A polygon through `vertices` (counter-clockwise), each edge straight
    /// or, with `bulges`, a circular arc of bulge `tan(θ/4)`.
    #[staticmethod]
    #[pyo3(signature = (vertices, bulges=None))]
    fn polygon(vertices: Vec<(f64, f64)>, bulges: Option<Vec<f64>>) -> PyResult<PyShape> {
        let n = vertices.len();
        let bulges = bulges.unwrap_or_else(|| vec![0.0; n]);
        if bulges.len() != n {
            return Err(value_error(format!("{} bulges for {n} vertices (one per vertex)", bulges.len())));
        }
        let v: Vec<Vec2> = vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let edges = (0..n).map(|i| bulge_edge(v[i], v[(i + 1) % n], bulges[i])).collect();
        let shape = Shape::new("custom", edges, Vec::new()).map_err(value_error)?;
        Ok(PyShape { shape, family: "custom".into(), params: Vec::new() })
    }

    /// Every point within `sweep_radius` of the convex polygon `vertices`.
    #[staticmethod]
    fn spheropolygon(vertices: Vec<(f64, f64)>, sweep_radius: f64) -> PyResult<PyShape> {
        let v: Vec<Vec2> = vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let shape = families::spheropolygon(&v, sweep_radius).map_err(value_error)?;
        Ok(PyShape {
            shape,
            family: "spheropolygon".into(),
            params: vec![("sweep_radius".into(), sweep_radius)],
        })
    }

    /// A shape from a packing file's `shape` object (JSON text).
    #[staticmethod]
    fn from_packing_shape(text: &str) -> PyResult<PyShape> {
        let v: Value = serde_json::from_str(text).map_err(value_error)?;
        let edges = v["edges"].as_array().ok_or_else(|| value_error("shape.edges is not a list"))?;
        let (mut boundary, mut spikes) = (Vec::new(), Vec::new());
        for (i, e) in edges.iter().enumerate() {
            match edge_from_json(e, i)? {
                Edge::Spike(s) => spikes.push(s),
                e => boundary.push(e),
            }
        }
        let family = v["family"].as_str().unwrap_or("custom").to_string();
        let params = v["params"]
            .as_object()
            .map(|m| m.iter().filter_map(|(k, x)| Some((k.clone(), x.as_f64()?))).collect())
            .unwrap_or_default();
        let shape = Shape::new(family.clone(), boundary, spikes).map_err(value_error)?;
        Ok(PyShape { shape, family, params })
    }

    /// Exact area.
    #[getter]
    fn area(&self) -> f64 {
        self.shape.area()
    }

    /// Largest distance from the centroid to the boundary.
    #[getter]
    fn circumradius(&self) -> f64 {
        self.shape.circumradius()
    }

    /// Radius of the largest disk about the centroid inside the shape.
    #[getter]
    fn inradius(&self) -> f64 {
        self.shape.inradius()
    }

    /// Exact perimeter.
    #[getter]
    fn perimeter(&self) -> f64 {
        self.shape.perimeter()
    }

    /// Whether the shape is convex.
    #[getter]
    fn convex(&self) -> bool {
        self.shape.is_convex()
    }

    /// Family name (`custom` for polygons).
    #[getter]
    fn family_name(&self) -> String {
        self.family.clone()
    }

    /// The packing file's `shape` object, as JSON text.
    fn shape_json(&self) -> String {
        shape_value(self).to_string()
    }

    /// The outline as a polygon for display: vertices in boundary order,
    /// each arc sampled within `tolerance` circumradii.
    #[pyo3(signature = (tolerance=2e-5))]
    fn outline(&self, tolerance: f64) -> Vec<(f64, f64)> {
        let tol = tolerance.max(1e-9) * self.shape.circumradius();
        let mut out = Vec::new();
        for edge in self.shape.boundary() {
            match edge {
                Edge::Arc(a) => {
                    let step = if tol < a.radius { 2.0 * (1.0 - tol / a.radius).acos() } else { 0.1 };
                    let n = (a.sweep.abs() / step.min(0.1)).ceil().max(1.0) as usize;
                    let start = (a.from.y - a.center.y).atan2(a.from.x - a.center.x);
                    for i in 0..n {
                        let t = start + a.sweep * i as f64 / n as f64;
                        out.push((a.center.x + a.radius * t.cos(), a.center.y + a.radius * t.sin()));
                    }
                }
                e => out.push((e.from().x, e.from().y)),
            }
        }
        out
    }
}

fn shape_value(s: &PyShape) -> Value {
    json!({
        "family": s.family,
        "params": s.params.iter().map(|(k, v)| (k.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "area": s.shape.area(),
        "edges": s.shape.edges().map(|e| edge_json(&e)).collect::<Vec<_>>(),
    })
}

/// A packing from its lattice rows, centroids and angles.
fn packing_of(lattice: [[f64; 2]; 2], positions: &[(f64, f64)], angles: &[f64]) -> PyResult<Packing> {
    let [a, b] = lattice;
    let m = Matrix2::new(a[0], b[0], a[1], b[1]);
    let inv = m
        .try_inverse()
        .filter(|_| m.determinant() != 0.0)
        .ok_or_else(|| value_error("the lattice has no area"))?;
    if positions.len() != angles.len() || positions.is_empty() {
        return Err(value_error("positions and angles: one of each per particle, at least one particle"));
    }
    let frac = positions.iter().map(|&(x, y)| densest_asc::wrap_unit(inv * Vec2::new(x, y))).collect();
    Ok(Packing { lattice: m, frac, angle: angles.to_vec() })
}

/// What a packing is, as the packing file's `structure` object.
fn structure_value(shape: &Shape, p: &Packing) -> Value {
    let s = structure(shape, p, &StructureTolerances::default());
    json!({
        "primitive_basis": s.primitive_basis, "group": s.group.name(),
        "centrally_symmetric_basis": s.centrally_symmetric_basis, "convex": s.convex,
        "centrally_symmetric_particle": s.centrally_symmetric_particle,
        "contacts_per_particle": s.contacts_per_particle, "rattlers": s.rattlers,
        "certified": s.certified, "residual": Some(s.residual).filter(|r| r.is_finite()),
    })
}

/// The packing file of `p` (docs/FILES.md), as the runner writes it.
fn packing_value(
    shape: &PyShape,
    p: &Packing,
    seed: Option<u64>,
    settings: Value,
    interrupted: bool,
) -> Value {
    let l = p.lattice;
    let mut v = json!({
        "format": "densest-packing", "format_version": 1,
        "densest_version": env!("CARGO_PKG_VERSION"),
        "phi": p.density(shape.shape.area()),
        "basis": p.len(),
        "lattice": [[l[(0, 0)], l[(1, 0)]], [l[(0, 1)], l[(1, 1)]]],
        "particles": (0..p.len()).map(|i| {
            let c = p.position(i);
            json!({"x": c.x, "y": c.y, "theta": p.angle[i]})
        }).collect::<Vec<_>>(),
        "shape": shape_value(shape),
        "structure": structure_value(&shape.shape, p),
        "settings": settings,
    });
    if let Some(s) = seed {
        v["seed"] = json!(s);
    }
    if interrupted {
        v["interrupted"] = json!(true);
    }
    v
}

/// Calls the Python progress callback now and then, and stops the search
/// on Ctrl-C (or when the callback returns `False`).
struct Callback<'a> {
    callback: Option<&'a Py<PyAny>>,
    label: (usize, u64),
    last: Instant,
    stopped: bool,
    error: Option<PyErr>,
}

impl Observer for Callback<'_> {
    fn cycle(&mut self, progress: &Progress) -> Control {
        if self.last.elapsed() < CALLBACK_EVERY {
            return Control::Continue;
        }
        self.last = Instant::now();
        let outcome = Python::attach(|py| -> PyResult<bool> {
            py.check_signals()?;
            if let Some(cb) = self.callback {
                let info = PyDict::new(py);
                info.set_item("basis", self.label.0)?;
                info.set_item("seed", self.label.1)?;
                info.set_item("phi", progress.phi)?;
                info.set_item("best_phi", progress.best_phi)?;
                info.set_item("cycle", progress.cycle)?;
                info.set_item("max_cycles", progress.max_cycles)?;
                info.set_item("trial_moves", progress.trial_moves)?;
                let r = cb.call1(py, (info,))?;
                return Ok(!r.bind(py).is(pyo3::types::PyBool::new(py, false).as_any()));
            }
            Ok(true)
        });
        match outcome {
            Ok(true) => Control::Continue,
            Ok(false) => {
                self.stopped = true;
                Control::Stop
            }
            Err(e) => {
                self.stopped = true;
                self.error = Some(e);
                Control::Stop
            }
        }
    }
}

/// One search of [`run`]: its basis size, seed and the density it reached.
type SearchRun = (usize, u64, f64);

/// The ASC search over basis sizes, as `densest run` does for a shape file:
/// every size in `basis` and all its divisors, seeds `first_seed ..
/// first_seed + seeds`, each size also quenching from supercells of its
/// divisors' best packings. Returns the best packing's JSON text and one
/// `(basis, seed, phi)` per search. The GIL is released while it runs;
/// `callback(dict)` gets progress about five times a second (returning
/// `False` stops the search, as Ctrl-C does).
#[pyfunction]
#[pyo3(signature = (shape, basis, seeds, first_seed=1, callback=None))]
fn run(
    py: Python<'_>,
    shape: &PyShape,
    basis: Vec<usize>,
    seeds: u64,
    first_seed: u64,
    callback: Option<Py<PyAny>>,
) -> PyResult<(String, Vec<SearchRun>)> {
    if basis.is_empty() || basis.contains(&0) || seeds == 0 {
        return Err(value_error("basis sizes and seeds must be at least 1"));
    }
    let mut sizes: Vec<usize> =
        (1..=*basis.iter().max().unwrap_or(&1)).filter(|d| basis.iter().any(|n| n % d == 0)).collect();
    sizes.dedup();
    let schedule = Schedule::default();
    let settings = json!({"basis": basis, "sizes": sizes, "seeds": seeds, "first_seed": first_seed,
                          "start_density": START_DENSITY, "schedule": "default"});
    let cb = callback.as_ref();
    let result = py.detach(|| {
        let mut bests: Vec<(usize, Packing)> = Vec::new();
        let mut runs = Vec::new();
        let mut best: Option<(f64, usize, u64, Packing)> = None;
        for &n in &sizes {
            let starts = supercell_starts(&bests, n);
            let mut size_best: Option<(f64, Packing)> = None;
            for seed in first_seed..first_seed + seeds {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut observer = Callback {
                    callback: cb,
                    label: (n, seed),
                    last: Instant::now(),
                    stopped: false,
                    error: None,
                };
                let search = SeedSearch::from_random_with_starts(
                    &shape.shape,
                    n,
                    START_DENSITY,
                    &schedule,
                    starts.clone(),
                );
                let out = search.run(&mut rng, &mut observer);
                runs.push((n, seed, out.phi));
                if size_best.as_ref().is_none_or(|(phi, _)| out.phi > *phi) {
                    size_best = Some((out.phi, out.best.clone()));
                }
                if best.as_ref().is_none_or(|(phi, ..)| out.phi > *phi) {
                    best = Some((out.phi, n, seed, out.best));
                }
                if observer.stopped {
                    return (best, runs, true, observer.error);
                }
            }
            if let Some((_, p)) = size_best {
                bests.push((n, p));
            }
        }
        (best, runs, false, None)
    });
    let (best, runs, interrupted, error) = result;
    if let Some(e) = error
        && !e.is_instance_of::<PyKeyboardInterrupt>(py)
    {
        return Err(e);
    }
    let (_, _, seed, packing) = best.ok_or_else(|| value_error("no search finished"))?;
    let v = packing_value(shape, &packing, Some(seed), settings, interrupted);
    Ok((v.to_string(), runs))
}

/// What a packing is (the packing file's `structure`), as JSON text.
#[pyfunction]
fn packing_structure(
    shape: &PyShape,
    lattice: [[f64; 2]; 2],
    positions: Vec<(f64, f64)>,
    angles: Vec<f64>,
) -> PyResult<String> {
    let p = packing_of(lattice, &positions, &angles)?;
    Ok(structure_value(&shape.shape, &p).to_string())
}

/// Overlapping pairs (each unordered pair of images once) of a packing,
/// under the exact predicate: the positions are centroids, the lattice rows
/// λ1 and λ2.
#[pyfunction]
fn overlapping_pairs(
    py: Python<'_>,
    shape: &PyShape,
    lattice: [[f64; 2]; 2],
    positions: Vec<(f64, f64)>,
    angles: Vec<f64>,
) -> PyResult<usize> {
    let p = packing_of(lattice, &positions, &angles)?;
    Ok(py.detach(|| {
        let mut count = 0;
        Neighbourhood::new(&p, shape.shape.circumradius()).for_each_pair(|_, _, pose| {
            count += usize::from(overlaps(&shape.shape, &shape.shape, &pose));
        });
        count
    }))
}

/// The Rust half of the `densest` package.
#[pymodule]
fn _densest(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyShape>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(packing_structure, m)?)?;
    m.add_function(wrap_pyfunction!(overlapping_pairs, m)?)?;
    billiards::register(m)?;
    lattice::register(m)?;
    Ok(())
}
