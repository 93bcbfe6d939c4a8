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
//! Packings cross the boundary as the packing-file JSON text (docs/FILES.md).
//! Shape files, packing JSON and GSD files are read and written by the
//! `densest` command's own library ([`densest::formats`]), so the package
//! and the command agree on every file.

mod billiards;
mod lattice;
mod watch;

use densest::formats::gsd_export;
use densest::formats::packing_json::{PackingJson, ShapeJson, StructureJson};
use densest::formats::shape_file::{bulge_edge, hoomd_shape, parse_shape};
use densest_asc::{
    Control, Neighbourhood, Observer, Packing, Progress, Schedule, SeedSearch, supercell_starts,
};
use densest_shapes::{Edge, Shape, Vec2, families, overlaps};
use nalgebra::Matrix2;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::Path;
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
        let stored: ShapeJson = serde_json::from_str(text).map_err(|e| value_error(format!("shape: {e}")))?;
        let shape = stored.to_shape("shape").map_err(value_error)?;
        let params = stored.params.iter().filter_map(|(k, x)| Some((k.clone(), x.as_f64()?))).collect();
        Ok(PyShape { shape, family: stored.family, params })
    }

    /// A shape file as `densest shape` reads it: TOML (a family, a
    /// spheropolygon, a custom boundary of edges or vertices with bulges,
    /// spikes) or JSON with HOOMD's keys; `sets` overrides parameters as
    /// `--set KEY=VALUE` does.
    #[staticmethod]
    #[pyo3(signature = (path, sets=Vec::new()))]
    fn from_file(path: &str, sets: Vec<(String, f64)>) -> PyResult<PyShape> {
        let text =
            std::fs::read_to_string(path).map_err(|e| value_error(format!("{path}: cannot read: {e}")))?;
        let loaded = parse_shape(&text, Path::new(path), &sets).map_err(value_error)?;
        Ok(PyShape { shape: loaded.shape, family: loaded.family, params: loaded.params })
    }

    /// A shape from a HOOMD shape dictionary (JSON text): `Polygon`,
    /// `ConvexPolygon`, `SimplePolygon`, `ConvexSpheropolygon`,
    /// `Sphere`/`Disk`.
    #[staticmethod]
    fn from_hoomd(text: &str) -> PyResult<PyShape> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(value_error)?;
        let (shape, radius) = hoomd_shape(&value).map_err(value_error)?;
        Ok(match radius {
            Some(r) => {
                PyShape { shape, family: "spheropolygon".into(), params: vec![("sweep_radius".into(), r)] }
            }
            None => PyShape { shape, family: "custom".into(), params: Vec::new() },
        })
    }

    /// The outline GSD files carry (`particles/type_shapes`), as the
    /// command writes it: vertices in boundary order, arcs sampled every
    /// 5° and within 2e-5 circumradii, spikes drawn out and back.
    fn display_polygon(&self) -> Vec<[f64; 2]> {
        gsd_export::display_polygon(&self.shape)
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
        json!(ShapeJson::new(&self.shape, &self.family, &self.params)).to_string()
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

/// The packing file of `p` (docs/FILES.md), as `densest run` writes it.
fn packing_json(
    shape: &PyShape,
    p: &Packing,
    seed: Option<u64>,
    settings: serde_json::Value,
    interrupted: bool,
) -> PackingJson {
    let mut json = PackingJson::new(p, &shape.shape, &shape.family, &shape.params, seed);
    json.settings = Some(settings);
    json.interrupted = interrupted;
    json
}

/// A packing file's text as the command reads it: its shape and packing.
fn read_packing(text: &str) -> PyResult<(PackingJson, Shape, Packing)> {
    let json = densest::formats::packing_json::from_text(text, Path::new("packing")).map_err(value_error)?;
    let (shape, packing) = json.to_packing("packing").map_err(value_error)?;
    Ok((json, shape, packing))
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
    let json = packing_json(shape, &packing, Some(seed), settings, interrupted);
    Ok((serde_json::to_string(&json).map_err(value_error)?, runs))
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
    Ok(json!(StructureJson::of(&shape.shape, &p)).to_string())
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

/// Writes a packing file's packing (JSON text) to `path` as the one-frame
/// GSD file `densest convert` writes (HOOMD schema, Lz = 0, box and
/// positions scaled out by the smallest factor found that leaves the
/// float32 values overlap-free, `log/densest/scale`).
#[pyfunction]
fn write_packing_gsd(py: Python<'_>, path: &str, packing: &str) -> PyResult<()> {
    let (json, shape, _) = read_packing(packing)?;
    py.detach(|| gsd_export::write(Path::new(path), &json, &shape)).map_err(value_error)
}

/// The Rust half of the `densest` package.
#[pymodule]
fn _densest(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyShape>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(packing_structure, m)?)?;
    m.add_function(wrap_pyfunction!(overlapping_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(write_packing_gsd, m)?)?;
    billiards::register(m)?;
    lattice::register(m)?;
    Ok(())
}
