//! The general overlap test: every pair of edges (segment, arc, spike)
//! whose bounding circles and chord rectangles meet is tested for a proper
//! crossing; a crossing within the tolerance of an edge's end is resolved by
//! the depth of the vertices; with no crossing, containment.

use super::crossing::{Crossing, crossing};
use super::solid::{Solid, containment, vertex_contact_overlaps};
use crate::edge::cross;
use crate::motion::Motion;

/// Whether `b`, placed by `m` in `a`'s frame, overlaps `a`: the edge-pair
/// search, for any two shapes.
#[inline(always)]
pub(crate) fn edge_pairs_overlap(a: &Solid, b: &Solid, m: &Motion, tol: f64) -> bool {
    let mut near_end = false;
    // Each edge of b whose bounding circle reaches a's is tested against the
    // edges of a whose circles and rectangles its own meet; it is moved into
    // a's frame in stages, each at most once: circle, rectangle, the rest.
    let ra = a.circumradius + tol;
    for eb in &b.placed {
        let cb = eb.moved_bound_center(m);
        let reach = ra + eb.bound_radius;
        if cb.norm_squared() >= reach * reach {
            continue;
        }
        let (box_center, box_u) = eb.moved_box(m);
        // The rectangle against a's circle: the nearest point of the
        // rectangle to a's centroid, per axis.
        let along = (box_center.dot(&box_u).abs() - eb.box_half.x).max(0.0);
        let across = (cross(box_u, box_center).abs() - eb.box_half.y).max(0.0);
        if along * along + across * across >= ra * ra {
            continue;
        }
        let mut moved = None;
        let rb = eb.bound_radius + tol;
        for ea in &a.placed {
            let r = ea.bound_radius + rb;
            if (ea.bound_center - cb).norm_squared() >= r * r
                || ea.boxes_apart(box_center, box_u, eb.box_half, tol)
            {
                continue;
            }
            let eb = moved.get_or_insert_with(|| eb.moved(m, cb, box_center, box_u));
            match crossing(ea, eb, tol) {
                Crossing::Proper => return true,
                Crossing::NearEnd => near_end = true,
                Crossing::None => {}
            }
        }
    }
    if near_end && vertex_contact_overlaps(a, b, m, tol) {
        return true;
    }
    containment(a, b, m)
}
