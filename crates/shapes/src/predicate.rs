//! The overlap predicate and the gap between two placed shapes: the tests of
//! [`crate::overlap`] applied to the shapes' bodies.

use crate::intersect::edge_distance;
use crate::motion::Pose;
use crate::overlap::{CONTACT_TOLERANCE, decide};
use crate::shape::Shape;

/// Whether `b`, placed at `b_in_a` in `a`'s body frame, overlaps `a`: true
/// exactly when their interiors (or a spike of one and anything of the
/// other) intersect by more than [`CONTACT_TOLERANCE`] times the larger
/// circumradius. Touching is not overlap.
///
/// # Example
/// ```
/// use densest_shapes::{families, overlaps, Pose};
/// let square = families::fat_cross(1.0).unwrap(); // side 2
/// assert!(!overlaps(&square, &square, &Pose::new(2.0, 0.5, 0.0))); // faces touch
/// assert!(overlaps(&square, &square, &Pose::new(1.999, 0.5, 0.0)));
/// ```
#[inline]
pub fn overlaps(a: &Shape, b: &Shape, b_in_a: &Pose) -> bool {
    overlaps_within(a, b, b_in_a, CONTACT_TOLERANCE)
}

/// [`overlaps`] with another touching tolerance (relative to the larger
/// circumradius): `densest verify` re-checks packings read back from text
/// with a little more than the search's own tolerance, since contacts the
/// search left exactly at [`CONTACT_TOLERANCE`] move by rounding when
/// positions are converted.
#[inline]
pub fn overlaps_within(a: &Shape, b: &Shape, b_in_a: &Pose, relative_tolerance: f64) -> bool {
    decide(&a.body, &b.body, b_in_a, relative_tolerance)
}

/// Smallest distance between the boundaries (and spikes) of two placed
/// shapes; zero when they meet. Meaningful for shapes that do not overlap.
pub fn gap(a: &Shape, b: &Shape, b_in_a: &Pose) -> f64 {
    let m = b_in_a;
    let mut best = f64::INFINITY;
    for eb in b.edges() {
        let eb = eb.transformed(m.cos, m.sin, m.offset);
        for ea in a.edges() {
            best = best.min(edge_distance(&ea, &eb));
        }
    }
    best
}
