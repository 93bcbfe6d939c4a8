//! The committed record packings (every `file` of `runs/records/records.csv`)
//! re-checked by an independent route: the geo-based oracle of
//! `tests/oracle.rs`.
//!
//! For every record the shape is rebuilt from its family and parameters with
//! `densest_shapes::families` (the file's edges and area must agree with it).
//! Every pair of particles `(i, j)`, `i = j` included, is placed at every
//! lattice image `n1·a + n2·b` whose centroid lies within twice the
//! circumradius (the integer ranges are derived from the Lagrange-reduced
//! lattice, so they provably cover every such image; farther images cannot
//! touch). The files' contacts overlap by up to ~1e-12 of the centroid
//! distances (within the tolerance `densest verify` accepts), which the
//! oracle resolves, so the packing is checked as written (contacts: every
//! pose not decided apart, matching the file's contacts per particle) and
//! dilated by [`DILATION`], where an overlap the oracle decides must be one
//! that a shift of the second body by [`SHIFT`] circumradii separates (its
//! penetration depth is below that; as written too). A
//! pose it leaves undecided lies within its bracket band of contact: there
//! the first-level inner polygons (which lie inside the exact shapes, so
//! meeting interiors would prove an overlap) must not meet.
//! The packing fraction is recomputed from the rebuilt shape's exact area and
//! the lattice, and the records that beat the published value the CSV names
//! (`published_phi`) must still beat it after the dilation.

mod oracle_common;

use densest_shapes::{Edge, Pose, Shape, Vec2, families};
use oracle_common::{Oracle, Verdict, approx, bracket, interiors_meet, placed_polygon};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// One row of `records.csv`: the packing file (from `runs/records`), its
/// φ as tabulated there, and the published φ it is compared with.
struct Row {
    file: String,
    phi: f64,
    published: Option<f64>,
}

/// The rows of `runs/records/records.csv` (no field there is quoted).
fn records() -> Vec<Row> {
    let path = workspace_root().join("runs/records/records.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col =
        |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (file, phi, published) = (col("file"), col("phi"), col("published_phi"));
    lines
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), header.len(), "{line}");
            Row {
                file: f[file].to_string(),
                phi: f[phi].parse().unwrap(),
                published: (!f[published].is_empty()).then(|| f[published].parse().unwrap()),
            }
        })
        .collect()
}

/// Relative dilation of every record before the overlap check must pass.
/// The files' contacts overlap by up to ~1e-12 of the centroid distances
/// (within the contact tolerance `densest verify` accepts), which the oracle,
/// exact on segments and bracketing arcs to ~1e-14, resolves; the dilated
/// packing, its density lower by ~2e-11 relative, must have no overlap.
const DILATION: f64 = 1e-11;

/// A pose the oracle still calls overlapping after the dilation must come
/// apart when the second body is moved by this much (relative to the
/// circumradius) in one of [`SHIFT_DIRECTIONS`] directions: its penetration
/// depth is then below it. Dilation moves bodies apart along the line of
/// their centroids, which for nested non-convex bodies (thin crescents, whose
/// centroid lies outside the body) can close a contact instead of opening it.
const SHIFT: f64 = 1e-11;
const SHIFT_DIRECTIONS: usize = 72;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn vec2(v: &Value) -> Vec2 {
    let a = v.as_array().expect("a point is [x, y]");
    assert_eq!(a.len(), 2);
    Vec2::new(a[0].as_f64().unwrap(), a[1].as_f64().unwrap())
}

fn param(shape: &Value, key: &str) -> f64 {
    shape["params"][key].as_f64().unwrap_or_else(|| panic!("shape parameter {key} missing"))
}

/// The shape rebuilt from the file's family and parameters only.
fn rebuild(shape: &Value) -> Shape {
    let family = shape["family"].as_str().expect("shape family");
    match family {
        "regular_polygon" => {
            let sides = param(shape, "sides");
            assert_eq!(sides.fract(), 0.0, "sides {sides} is not a whole number");
            families::regular_polygon(sides as usize)
        }
        "fat_cross" => families::fat_cross(param(shape, "w")),
        "curved_triangle" if shape["params"].get("k_prime").is_some() => {
            families::curved_triangle_k_from_k_prime(param(shape, "k_prime"))
                .and_then(families::curved_triangle)
        }
        "curved_triangle" => families::curved_triangle(param(shape, "k")),
        "moon" => families::moon(param(shape, "k")),
        other => panic!("unknown shape family {other}"),
    }
    .unwrap_or_else(|e| panic!("{family}: {e}"))
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

fn close_points(p: Vec2, q: Vec2, scale: f64) -> bool {
    (p - q).norm() <= 1e-12 * scale
}

/// Asserts the file's edges and area are the rebuilt shape's.
fn assert_same_shape(name: &str, file: &Value, shape: &Shape) {
    let r = shape.circumradius();
    let area = file["area"].as_f64().expect("shape area");
    assert!(close(area, shape.area(), shape.area()), "{name}: area {area} vs {}", shape.area());
    let edges = file["edges"].as_array().expect("shape edges");
    assert_eq!(edges.len(), shape.boundary().len() + shape.spikes().len(), "{name}: edge count");
    for (k, (e, exact)) in edges.iter().zip(shape.edges()).enumerate() {
        let from = close_points(vec2(&e["from"]), exact.from(), r);
        let to = close_points(vec2(&e["to"]), exact.to(), r);
        let same = match (e["kind"].as_str(), exact) {
            (Some("segment"), Edge::Segment(_)) | (Some("spike"), Edge::Spike(_)) => from && to,
            (Some("arc"), Edge::Arc(a)) => {
                from && to
                    && close_points(vec2(&e["center"]), a.center, r)
                    && close(e["radius"].as_f64().unwrap(), a.radius, a.radius)
                    && e["ccw"].as_bool() == Some(a.ccw)
            }
            _ => false,
        };
        assert!(same, "{name}: edge {k} {e} differs from the rebuilt {exact:?}");
    }
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Lagrange–Gauss reduction: a basis of the same lattice with `|a| <= |b|`
/// and `|a·b| <= |a|²/2`.
fn reduced(mut a: Vec2, mut b: Vec2) -> (Vec2, Vec2) {
    loop {
        if b.norm_squared() < a.norm_squared() {
            std::mem::swap(&mut a, &mut b);
        }
        let m = (a.dot(&b) / a.norm_squared()).round();
        if m == 0.0 {
            return (a, b);
        }
        b -= m * a;
        if b.norm_squared() >= a.norm_squared() {
            return (a, b);
        }
    }
}

/// Integers `n` with `|n + c| <= r`, widened by a rounding margin.
fn covering(c: f64, r: f64) -> std::ops::RangeInclusive<i64> {
    let r = r * (1.0 + 1e-9) + 1e-9;
    ((-c - r).ceil() as i64)..=((-c + r).floor() as i64)
}

/// What the oracle found for one record at one dilation. Pairs are ordered:
/// each contact is counted twice.
#[derive(Debug, Default)]
struct Outcome {
    apart: usize,
    undecided: usize,
    overlapping: usize,
    /// Of the overlapping poses, those a shift by [`SHIFT`] separates.
    shallow: usize,
    beyond_reach: usize,
}

/// Whether moving the second body of `(x, y, theta)` by [`SHIFT`] circumradii
/// in one of [`SHIFT_DIRECTIONS`] directions separates the pair.
fn shallow(oracle: &Oracle, inner: &geo::Polygon<f64>, radius: f64, (x, y, theta): (f64, f64, f64)) -> bool {
    (0..SHIFT_DIRECTIONS).any(|k| {
        let (s, c) = (k as f64 * std::f64::consts::TAU / SHIFT_DIRECTIONS as f64).sin_cos();
        let moved = Pose::new(x + SHIFT * radius * c, y + SHIFT * radius * s, theta);
        match oracle.verdict(&moved) {
            Verdict::Apart => true,
            Verdict::Undecided => !interiors_meet(inner, &placed_polygon(inner, &moved)),
            Verdict::Overlap => false,
        }
    })
}

/// Every pair of particles at every lattice image within reach, through the
/// oracle, with every centroid-to-centroid vector (lattice included) scaled
/// by `1 + dilation`. Undecided poses must have disjoint inner polygons.
fn check_images(
    name: &str,
    shape: &Shape,
    lattice: (Vec2, Vec2),
    particles: &[(Vec2, f64)],
    dilation: f64,
) -> Outcome {
    let oracle = Oracle::new(shape, shape);
    let inner = bracket(&approx(shape)).inner;
    let reach = 2.0 * shape.circumradius();
    let (a, b) = reduced(lattice.0, lattice.1);
    let det = cross(a, b);
    assert!(det.abs() > 0.0, "{name}: degenerate lattice");
    // w = d + n1 a + n2 b has n1 = (w×b − d×b)/det, n2 = (a×w − a×d)/det,
    // and |w×b| <= |w||b|, |a×w| <= |a||w|; the dilation only moves images
    // away, so the undilated ranges cover.
    let (r1, r2) = (reach * b.norm() / det.abs(), reach * a.norm() / det.abs());
    let mut out = Outcome::default();
    for (i, &(pi, ti)) in particles.iter().enumerate() {
        let (si, ci) = ti.sin_cos();
        for (j, &(pj, tj)) in particles.iter().enumerate() {
            let d = pj - pi;
            for n1 in covering(cross(d, b) / det, r1) {
                for n2 in covering(cross(a, d) / det, r2) {
                    if i == j && n1 == 0 && n2 == 0 {
                        continue;
                    }
                    let w = (1.0 + dilation) * (d + n1 as f64 * a + n2 as f64 * b);
                    if w.norm() >= reach * (1.0 + 1e-12) {
                        out.beyond_reach += 1;
                        continue;
                    }
                    // Particle j's image seen from particle i's frame.
                    let placed = (ci * w.x + si * w.y, -si * w.x + ci * w.y, tj - ti);
                    let pose = Pose::new(placed.0, placed.1, placed.2);
                    match oracle.verdict(&pose) {
                        Verdict::Apart => out.apart += 1,
                        Verdict::Overlap => {
                            out.overlapping += 1;
                            if shallow(&oracle, &inner, shape.circumradius(), placed) {
                                out.shallow += 1;
                            }
                        }
                        Verdict::Undecided => {
                            assert!(
                                !interiors_meet(&inner, &placed_polygon(&inner, &pose)),
                                "{name}: inner polygons of {i} and {j} at image ({n1}, {n2}) overlap"
                            );
                            out.undecided += 1;
                        }
                    }
                }
            }
        }
    }
    out
}

#[test]
fn records_have_no_overlaps_and_their_phi() {
    let clock = std::time::Instant::now();
    let dir = workspace_root().join("runs/records");
    let rows = records();
    assert!(!rows.is_empty(), "no records in records.csv");
    let mut beats = 0;
    for row in &rows {
        let name = row.file.as_str();
        let path = dir.join(name);
        let record: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let shape = rebuild(&record["shape"]);
        assert_same_shape(name, &record["shape"], &shape);
        let rows = record["lattice"].as_array().expect("lattice rows");
        assert_eq!(rows.len(), 2);
        let lattice = (vec2(&rows[0]), vec2(&rows[1]));
        let particles: Vec<(Vec2, f64)> = record["particles"]
            .as_array()
            .expect("particles")
            .iter()
            .map(|p| {
                (Vec2::new(p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()), p["theta"].as_f64().unwrap())
            })
            .collect();
        assert_eq!(record["basis"].as_u64(), Some(particles.len() as u64), "{name}: basis");

        let phi_file = record["phi"].as_f64().unwrap();
        let phi = particles.len() as f64 * shape.area() / cross(lattice.0, lattice.1).abs();
        assert!(close(phi, phi_file, phi_file), "{name}: phi {phi} recomputed, {phi_file} in the file");
        assert!((phi - row.phi).abs() <= 5e-13, "{name}: phi {phi}, {} in records.csv", row.phi);

        let t = std::time::Instant::now();
        let as_is = check_images(name, &shape, lattice, &particles, 0.0);
        let dilated = check_images(name, &shape, lattice, &particles, DILATION);
        let n = particles.len();
        println!(
            "{name}: N = {n}, phi = {phi:.12}; as written: {} contacts ({:.1} per particle), of them {} \
             overlapping by less than the dilation, {} images apart, {} beyond reach; dilated by {DILATION:e}: \
             {} overlapping (all shallower than {SHIFT:e}), {} contacts; {:.2} s",
            (as_is.undecided + as_is.overlapping) / 2,
            (as_is.undecided + as_is.overlapping) as f64 / n as f64,
            as_is.overlapping / 2,
            as_is.apart,
            as_is.beyond_reach,
            dilated.overlapping,
            dilated.undecided / 2,
            t.elapsed().as_secs_f64()
        );
        assert!(as_is.apart + as_is.undecided + as_is.overlapping > 0, "{name}: no image within reach");
        let per_particle = record["structure"]["contacts_per_particle"].as_f64();
        assert_eq!(
            per_particle,
            Some((as_is.undecided + as_is.overlapping) as f64 / n as f64),
            "{name}: contacts per particle differ from the file's structure"
        );
        assert_eq!(
            dilated.overlapping, dilated.shallow,
            "{name}: overlaps deeper than {SHIFT:e} circumradii left after dilating by {DILATION:e}"
        );
        assert_eq!(as_is.overlapping, as_is.shallow, "{name}: overlaps deeper than {SHIFT:e} circumradii");
        let phi_dilated = phi / ((1.0 + DILATION) * (1.0 + DILATION));

        // A record above its published value by more than the CSV's rounding beats it.
        if let Some(published) = row.published.filter(|p| row.phi > p + 1e-9) {
            assert!(phi_dilated > published, "{name}: phi {phi_dilated} (dilated) does not beat {published}");
            println!("{name}: beats the published {published} by {:.3e} (dilated)", phi_dilated - published);
            beats += 1;
        }
    }
    println!(
        "{} records checked, {beats} beat a published value, in {:.1} s",
        rows.len(),
        clock.elapsed().as_secs_f64()
    );
}
