//! The convex hull of a point set, by gift wrapping over faces.
//!
//! The first face is found by trying planes through the lowest point; every
//! further face is found by pivoting a plane about an edge of a known face
//! until it supports all points. All points within [`HULL_TOLERANCE`] of a
//! supporting plane belong to that face, so coplanar triangles come out as
//! one polygon. The cost is O(n · F), ample for the hundreds of vertices of
//! a particle. The input is validated on the way: every point must be a
//! corner of the hull.

use std::collections::HashSet;

use crate::Vec3;
use crate::error::SolidError;

/// Distance, relative to the size (largest distance from the vertex mean),
/// within which two points coincide or a point lies on a plane. Vertex lists
/// written with 16 significant digits sit some thousand times below it;
/// float32 lists do not, and are refused rather than silently merged.
pub const HULL_TOLERANCE: f64 = 1e-12;

/// The faces of the convex hull of `points`, each a list of indices into
/// `points` in counter-clockwise order seen from outside.
pub(crate) fn convex_hull(points: &[Vec3]) -> Result<Vec<Vec<usize>>, SolidError> {
    let n = points.len();
    if n < 4 {
        return Err(SolidError::TooFewVertices(n));
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(SolidError::NonFinite { vertex: i + 1 });
    }
    let mean = points.iter().sum::<Vec3>() / n as f64;
    let size = points.iter().map(|p| (p - mean).norm()).fold(0.0, f64::max);
    let tol = HULL_TOLERANCE * size;
    for i in 0..n {
        for j in i + 1..n {
            if (points[i] - points[j]).norm() <= tol {
                return Err(SolidError::Duplicate { first: i + 1, second: j + 1 });
            }
        }
    }
    if !spans_space(points, tol) {
        return Err(SolidError::Coplanar(n));
    }
    let first = first_face(points, tol).ok_or(SolidError::Degenerate(1))?;
    let mut faces = vec![face_polygon(points, &first, tol)?];
    let mut edges: HashSet<(usize, usize)> = HashSet::new();
    register_edges(&faces[0], &mut edges);
    let mut next = 0;
    while next < faces.len() {
        let face = faces[next].clone();
        next += 1;
        for k in 0..face.len() {
            let (u, v) = (face[k], face[(k + 1) % face.len()]);
            if edges.contains(&(v, u)) {
                continue;
            }
            let plane = pivot(points, u, v);
            let polygon = face_polygon(points, &plane, tol)?;
            let m = polygon.len();
            if !(0..m).any(|k| polygon[k] == v && polygon[(k + 1) % m] == u) {
                return Err(SolidError::Degenerate(u + 1));
            }
            register_edges(&polygon, &mut edges);
            faces.push(polygon);
        }
    }
    let mut on_hull = vec![false; n];
    for &i in faces.iter().flatten() {
        on_hull[i] = true;
    }
    if let Some(i) = on_hull.iter().position(|&on| !on) {
        return Err(SolidError::NotACorner(i + 1));
    }
    let edge_count = edges.len() / 2;
    if !edges.len().is_multiple_of(2) || n + faces.len() != edge_count + 2 {
        return Err(SolidError::Degenerate(1));
    }
    Ok(faces)
}

/// A plane through `origin` with outward unit `normal`, and the points that
/// define it.
struct Plane {
    origin: Vec3,
    normal: Vec3,
}

/// Whether the points span three dimensions at the tolerance.
fn spans_space(points: &[Vec3], tol: f64) -> bool {
    let a = points[0];
    let far =
        |f: &dyn Fn(&Vec3) -> f64| points.iter().copied().max_by(|p, q| f(p).total_cmp(&f(q))).unwrap_or(a);
    let b = far(&|p| (p - a).norm());
    let line = (b - a).normalize();
    let c = far(&|p| (p - a).cross(&line).norm());
    if (c - a).cross(&line).norm() <= tol {
        return false;
    }
    let normal = (b - a).cross(&(c - a)).normalize();
    let e = far(&|p| (p - a).dot(&normal).abs());
    (e - a).dot(&normal).abs() > tol
}

/// A supporting plane through the point of least x (then y, z), found by
/// trying the planes through it and two more points.
fn first_face(points: &[Vec3], tol: f64) -> Option<Plane> {
    let low = (0..points.len()).min_by(|&i, &j| {
        let (p, q) = (points[i], points[j]);
        p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)).then(p.z.total_cmp(&q.z))
    })?;
    let a = points[low];
    for (j, b) in points.iter().enumerate() {
        for c in &points[j + 1..] {
            let cross = (b - a).cross(&(c - a));
            let length = cross.norm();
            if length <= tol * ((b - a).norm() + (c - a).norm()) {
                continue;
            }
            let normal = cross / length;
            let above = points.iter().any(|p| (p - a).dot(&normal) > tol);
            let below = points.iter().any(|p| (p - a).dot(&normal) < -tol);
            match (above, below) {
                (false, true) => return Some(Plane { origin: a, normal }),
                (true, false) => return Some(Plane { origin: a, normal: -normal }),
                _ => {}
            }
        }
    }
    None
}

/// The supporting plane of the face across the edge `u → v` of a known
/// face: the face that holds `v → u`. One pass of the gift-wrapping pivot
/// (all points lie on one side of the known face, so "beyond" is a total
/// order on the pivot angles).
fn pivot(points: &[Vec3], u: usize, v: usize) -> Plane {
    let (pu, pv) = (points[u], points[v]);
    let axis = pu - pv;
    let off_line = |p: &Vec3| axis.cross(&(p - pv)).norm_squared() > 0.0;
    let mut best = points.iter().copied().find(off_line).unwrap_or(pu);
    for p in points {
        if axis.cross(&(best - pv)).dot(&(p - pv)) > 0.0 && off_line(p) {
            best = *p;
        }
    }
    Plane { origin: pv, normal: axis.cross(&(best - pv)).normalize() }
}

/// The points on a supporting plane, as the corners of their convex polygon
/// counter-clockwise seen from outside (Andrew's monotone chain in the
/// plane); a point on the plane that is not a strict corner is refused, and
/// the plane (refitted to the polygon) must support all points.
fn face_polygon(points: &[Vec3], plane: &Plane, tol: f64) -> Result<Vec<usize>, SolidError> {
    let on: Vec<usize> =
        (0..points.len()).filter(|&i| (points[i] - plane.origin).dot(&plane.normal).abs() <= tol).collect();
    if on.len() < 3 {
        return Err(SolidError::Degenerate(on.first().map_or(1, |i| i + 1)));
    }
    let e1 = (points[on[1]] - points[on[0]]).normalize();
    let e2 = plane.normal.cross(&e1);
    let flat = |i: usize| {
        let p = points[i] - points[on[0]];
        (p.dot(&e1), p.dot(&e2))
    };
    let mut sorted = on.clone();
    sorted.sort_by(|&i, &j| {
        let (a, b) = (flat(i), flat(j));
        a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))
    });
    // Twice the signed area of (o, a, b) in the plane, against a tolerance
    // that scales with the lengths involved.
    let turns_left = |o: usize, a: usize, b: usize| {
        let (po, pa, pb) = (flat(o), flat(a), flat(b));
        let (ux, uy, vx, vy) = (pa.0 - po.0, pa.1 - po.1, pb.0 - po.0, pb.1 - po.1);
        ux * vy - uy * vx > tol * (ux.hypot(uy) + vx.hypot(vy))
    };
    let mut chain: Vec<usize> = Vec::with_capacity(2 * sorted.len());
    for pass in [&sorted[..], &sorted.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let floor = chain.len();
        for &i in pass {
            while chain.len() >= floor + 2 && !turns_left(chain[chain.len() - 2], chain[chain.len() - 1], i) {
                chain.pop();
            }
            chain.push(i);
        }
        chain.pop();
    }
    if let Some(&i) = on.iter().find(|i| !chain.contains(i)) {
        return Err(SolidError::NotACorner(i + 1));
    }
    let centre = chain.iter().map(|&i| points[i]).sum::<Vec3>() / chain.len() as f64;
    let normal = newell(points, &chain).normalize();
    if let Some(i) = (0..points.len()).find(|&i| (points[i] - centre).dot(&normal) > tol) {
        return Err(SolidError::Degenerate(i + 1));
    }
    Ok(chain)
}

/// Newell's vector of a planar polygon: twice its area times its unit normal.
pub(crate) fn newell(points: &[Vec3], polygon: &[usize]) -> Vec3 {
    let m = polygon.len();
    (0..m).map(|k| points[polygon[k]].cross(&points[polygon[(k + 1) % m]])).sum()
}

/// Records the directed edges of a face.
fn register_edges(polygon: &[usize], edges: &mut HashSet<(usize, usize)>) {
    for k in 0..polygon.len() {
        edges.insert((polygon[k], polygon[(k + 1) % polygon.len()]));
    }
}
