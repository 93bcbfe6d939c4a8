//! The expanding polytope (van den Bergen, J. Graphics Tools, 2001) inside
//! the Minkowski difference, when GJK ends with a tetrahedron that holds the
//! origin too near a face to certify the overlap.
//!
//! Every face of the polytope is a triangle of points of D = B − A, so the
//! smallest face distance from the origin is a lower bound of the
//! penetration depth, and the support value h_D(n) along a face normal an
//! upper bound (s(−n) = −h_D(n) is a separation value). The polytope grows
//! towards its nearest face until one bound certifies: depth > tol
//! (overlap) or some h_D(n) ≤ tol (apart). For polytopes it converges in a
//! few steps, because the supports are vertices of D. A fixed capacity
//! keeps it allocation-free; running out of room, or into a sliver face,
//! leaves the pair undecided.

use super::gjk::Verdict;
use super::support::Placed;
use crate::Vec3;

/// Room for the polytope's points and faces (dead faces are not reused).
const MAX_POINTS: usize = 48;
const MAX_FACES: usize = 192;
const MAX_HORIZON: usize = 96;

#[derive(Clone, Copy)]
struct Face {
    corners: [usize; 3],
    normal: Vec3,
    distance: f64,
    alive: bool,
}

const DEAD: Face = Face { corners: [0; 3], normal: Vec3::new(0.0, 0.0, 0.0), distance: 0.0, alive: false };

/// The face of corners `corners` (outward: counter-clockwise seen from
/// outside), or `None` for a sliver or a face the origin is not inside of.
fn face(points: &[Vec3], corners: [usize; 3], margin: f64) -> Option<Face> {
    let [a, b, c] = corners.map(|i| points[i]);
    let cross = (b - a).cross(&(c - a));
    let length = cross.norm();
    if length == 0.0 {
        return None;
    }
    let normal = cross / length;
    let distance = normal.dot(&a);
    (distance >= -margin).then_some(Face { corners, normal, distance, alive: true })
}

/// Grows a polytope from the tetrahedron `start` (which holds the origin)
/// until a certificate at `tol`, with rounding bound `margin`.
pub(crate) fn expand(pair: &Placed, start: &[Vec3; 4], tol: f64, margin: f64) -> Verdict {
    grow(pair, start, &[[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], tol, margin)
}

/// When GJK's simplex is a triangle through the origin (within rounding):
/// the bipyramid over it, apexes the supports along both of its normals,
/// holds the origin; a support within `tol` of the plane proves *apart*.
pub(crate) fn expand_flat(pair: &Placed, triangle: &[Vec3; 3], tol: f64, margin: f64) -> Verdict {
    let [a, b, c] = *triangle;
    let normal = (b - a).cross(&(c - a));
    let length = normal.norm();
    if length == 0.0 {
        return Verdict::Undecided(Vec3::z());
    }
    let n = normal / length;
    let (up, down) = (pair.support(&n), pair.support(&-n));
    if up.dot(&n) <= tol - margin {
        return Verdict::Apart(-n);
    }
    if -down.dot(&n) <= tol - margin {
        return Verdict::Apart(n);
    }
    let faces = [[0, 1, 3], [1, 2, 3], [2, 0, 3], [1, 0, 4], [2, 1, 4], [0, 2, 4]];
    grow(pair, &[a, b, c, up, down], &faces, tol, margin)
}

/// Grows the convex polytope of points `start` and triangles `triangles`
/// (which holds the origin; any orientation) until a certificate. Out of
/// line: its fixed-capacity polytope is a large stack frame that the GJK
/// steps before it should not set up.
#[inline(never)]
fn grow(pair: &Placed, start: &[Vec3], triangles: &[[usize; 3]], tol: f64, margin: f64) -> Verdict {
    let mut points = [Vec3::zeros(); MAX_POINTS];
    points[..start.len()].copy_from_slice(start);
    let mut count = start.len();
    let inside = start.iter().sum::<Vec3>() / count as f64;
    let mut faces = [DEAD; MAX_FACES];
    let mut face_count = 0;
    for &corners in triangles {
        let [a, b, c] = corners.map(|i| points[i]);
        let inward = (b - a).cross(&(c - a)).dot(&(inside - a)) > 0.0;
        let corners = if inward { [corners[0], corners[2], corners[1]] } else { corners };
        let Some(f) = face(&points, corners, margin) else { return Verdict::Undecided(Vec3::z()) };
        faces[face_count] = f;
        face_count += 1;
    }
    loop {
        let Some(nearest) = (0..face_count)
            .filter(|&i| faces[i].alive)
            .min_by(|&i, &j| faces[i].distance.total_cmp(&faces[j].distance))
        else {
            return Verdict::Undecided(Vec3::z());
        };
        let Face { normal, distance, .. } = faces[nearest];
        if distance > tol + margin {
            return Verdict::Overlap;
        }
        let w = pair.support(&normal);
        let height = w.dot(&normal);
        if height <= tol - margin {
            return Verdict::Apart(-normal);
        }
        if height - distance <= margin || count == MAX_POINTS {
            return Verdict::Undecided(-normal);
        }
        points[count] = w;
        let new = count;
        count += 1;
        // The faces w sees go; the edges they do not share form the horizon.
        let mut horizon = [[0usize; 2]; MAX_HORIZON];
        let mut edges = 0;
        for f in faces[..face_count].iter_mut().filter(|f| f.alive) {
            if f.normal.dot(&(w - points[f.corners[0]])) <= 0.0 {
                continue;
            }
            f.alive = false;
            for k in 0..3 {
                let edge = [f.corners[k], f.corners[(k + 1) % 3]];
                if let Some(shared) = horizon[..edges].iter().position(|e| *e == [edge[1], edge[0]]) {
                    horizon[shared] = horizon[edges - 1];
                    edges -= 1;
                } else if edges < MAX_HORIZON {
                    horizon[edges] = edge;
                    edges += 1;
                } else {
                    return Verdict::Undecided(-normal);
                }
            }
        }
        for [a, b] in &horizon[..edges] {
            let Some(f) = face(&points, [*a, *b, new], margin) else { return Verdict::Undecided(-normal) };
            if face_count == MAX_FACES {
                return Verdict::Undecided(-normal);
            }
            faces[face_count] = f;
            face_count += 1;
        }
    }
}
