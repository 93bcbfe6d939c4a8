//! The separating-axis test for two convex polyhedra: the largest
//! separation over A's face normals, B's face normals and the cross
//! products of the edge pairs that bound the Minkowski difference (those
//! whose arcs on the Gauss map cross).
//!
//! Those axes hold every facet normal of the Minkowski difference, so when
//! the polyhedra meet the largest separation over them is exactly −(the
//! penetration depth), and when they do not it is positive. Face values
//! are lower bounds of δ; an edge pair's gap is one only if its arcs really
//! cross, so a gap that could prove *apart* is recomputed from the vertex
//! extents, which makes it a lower bound for its own (rounded) axis. The
//! test can therefore only err towards overlap: for edge pairs within about
//! 1e-8 rad of parallel, whose cross product has no accurate direction, or
//! whose arcs cross within rounding of their ends.

use nalgebra::Matrix3;

use crate::{Polyhedron, Vec3};

/// Below this squared length an edge × edge cross product has no direction
/// at all (parallel edges); their facet is covered by the face normals.
const PARALLEL: f64 = 1e-30;

/// Edge-pair values above the apart threshold minus this (relative to the
/// size) are recomputed from the vertex extents: far above the arcs test's
/// rounding, far below any gap that matters for the speed.
const RECHECK: f64 = 1e-8;

/// The largest separation over the complete axis set, and its unit axis
/// (from A towards B), stopping early once it exceeds `enough`.
pub(crate) fn max_separation(
    a: &Polyhedron,
    b: &Polyhedron,
    rotation: &Matrix3<f64>,
    offset: &Vec3,
    enough: f64,
) -> (f64, Vec3) {
    let scale = a.circumradius() + b.circumradius();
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
    // Edge pairs: only those whose Gauss-map arcs cross (A's normals against
    // B's negated ones) bound the Minkowski difference (Gregorius, GDC 2013).
    for arc_b in b.arcs() {
        let (c, d) = (-(rotation * arc_b.first), -(rotation * arc_b.second));
        let d_x_c = d.cross(&c);
        let vector_b = rotation * arc_b.vector;
        let start_b = offset + rotation * arc_b.start;
        for arc_a in a.arcs() {
            let (cba, dba) = (c.dot(&arc_a.second_x_first), d.dot(&arc_a.second_x_first));
            if cba * dba >= 0.0 {
                continue;
            }
            let (adc, bdc) = (arc_a.first.dot(&d_x_c), arc_a.second.dot(&d_x_c));
            if adc * bdc >= 0.0 || cba * bdc <= 0.0 {
                continue;
            }
            let cross = arc_a.vector.cross(&vector_b);
            let length = cross.norm_squared();
            if length < PARALLEL * arc_a.vector.norm_squared() * vector_b.norm_squared() {
                continue;
            }
            let mut n = cross / length.sqrt();
            if n.dot(&arc_a.start) < 0.0 {
                n = -n;
            }
            // The edges' gap along n; an upper bound of s(n) if the arcs
            // test erred, so a value that could prove "apart" is recomputed
            // from the extents (a lower bound).
            let mut s = n.dot(&(start_b - arc_a.start));
            if s > enough.min(0.0) - RECHECK * scale {
                let (_, high_a) = a.extent(&n);
                let (low_b, _) = b.extent(&rotation.tr_mul(&n));
                s = n.dot(offset) + low_b - high_a;
            }
            if consider(s, n) {
                return best;
            }
        }
    }
    best
}
