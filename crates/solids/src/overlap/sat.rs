//! The separating-axis test for two convex polyhedra: the largest
//! separation over A's face normals, B's face normals and the cross
//! products of their edge directions.
//!
//! Those axes hold every facet normal of the Minkowski difference, so when
//! the polyhedra meet the largest separation over them is exactly −(the
//! penetration depth), and when they do not it is positive. Each value is a
//! lower bound of δ for its own (rounded) axis, so the test can only err
//! towards overlap: for edge pairs within about 1e-8 rad of parallel, whose
//! cross product has no accurate direction.

use nalgebra::Matrix3;

use crate::{Polyhedron, Vec3};

/// Below this squared length an edge × edge cross product has no direction
/// at all (parallel edges); their facet is covered by the face normals.
const PARALLEL: f64 = 1e-30;

/// The largest separation over the complete axis set, and its unit axis
/// (from A towards B), stopping early once it exceeds `enough`.
pub(crate) fn max_separation(
    a: &Polyhedron,
    b: &Polyhedron,
    rotation: &Matrix3<f64>,
    offset: &Vec3,
    enough: f64,
) -> (f64, Vec3) {
    let mut best = (f64::NEG_INFINITY, Vec3::z());
    let mut consider = |s: f64, n: Vec3| {
        if s > best.0 {
            best = (s, n);
        }
        best.0 > enough
    };
    for (n, offset_a) in a.face_normals().iter().zip(a.face_offsets()) {
        let (low_b, _) = b.extent(&rotation.tr_mul(n));
        if consider(n.dot(offset) + low_b - offset_a, *n) {
            return best;
        }
    }
    for (m, offset_b) in b.face_normals().iter().zip(b.face_offsets()) {
        let n = rotation * m;
        let (low_a, _) = a.extent(&n);
        if consider(low_a - n.dot(offset) - offset_b, -n) {
            return best;
        }
    }
    for e_b in b.edge_directions() {
        let e_b = rotation * e_b;
        for e_a in a.edge_directions() {
            let c = e_a.cross(&e_b);
            let length = c.norm_squared();
            if length < PARALLEL {
                continue;
            }
            let n = c / length.sqrt();
            let (low_a, high_a) = a.extent(&n);
            let (low_b, high_b) = b.extent(&rotation.tr_mul(&n));
            let shift = n.dot(offset);
            if consider(shift + low_b - high_a, n) || consider(low_a - shift - high_b, -n) {
                return best;
            }
        }
    }
    best
}
