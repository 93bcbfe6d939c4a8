//! The overlap predicate.
//!
//! [`overlaps`] is true exactly when the interiors of two placed shapes (or a
//! spike of one and anything of the other) intersect by more than
//! [`CONTACT_TOLERANCE`] times the larger circumradius. Touching is not
//! overlap. The steps, cheapest first:
//!
//! 1. bounding circles apart → no overlap; inscribed circles about the
//!    centroids intersect → overlap;
//! 2. two convex polygons → separating axes, only those near the direction
//!    of the offset (see [`crate::convex`]); two fat crosses → their
//!    rectangles in closed form; other unions of convex pieces → separating
//!    axes per pair of pieces;
//! 3. two round convex shapes with arcs (curved triangles with k > 0,
//!    Reuleaux; polygons with them) → the largest gap over the support
//!    features within the inradius cone ([`crate::convex_arcs`]);
//! 4. anything else: two shapes with polygonal hulls (concave and spiked
//!    curved triangles, the fat cross, convex polygons) or a crescent's
//!    circular segment, centroids far apart → apart if the hulls are, along
//!    the direction of either that faces the other ([`crate::hull`]); then
//!    a corner of either shape (vertex or spike tip) deeper than the
//!    tolerance inside the other, for shapes whose interior has a closed
//!    form (fat cross, convex polygons, concave curved triangles, crescents:
//!    [`crate::interior`]) → overlap; then every pair of edges (segment,
//!    arc, spike) whose bounding circles and chord rectangles meet is
//!    tested for a proper crossing; a crossing within the tolerance of an edge's end is
//!    resolved by testing how deep those end points lie in the other shape;
//!    with no crossing, one shape may still contain the other, which a
//!    point-in-shape test settles.
//!
//! Every fast path decides as the general one does outside the tolerance
//! band (the oracle tests and the `counts` bench's `decide` mode check it).

use crate::convex::{Motion, rect_rect_overlap, rect_star_overlap, sat_overlap};
use crate::convex_arcs::convex_arcs_overlap;
use crate::edge::{Vec2, cross};
use crate::hull::hulls_apart;
use crate::interior::corner_inside;
use crate::intersect::edge_distance;
use crate::placed::Placed;
use crate::shape::{Collider, Shape};
use crate::spiked::spiked_overlap;

/// Touching tolerance, relative to the larger circumradius of the pair.
///
/// Two shapes whose boundaries interpenetrate by less than this (times the
/// size) count as touching, not overlapping. It sits a few thousand ulps above
/// the rounding error of the closed-form tests for unit-size shapes (about
/// 1e-15 per operation) so that exactly jammed contacts are accepted, and far
/// below the 1e-9 gaps that the optimizer resolves.
pub const CONTACT_TOLERANCE: f64 = 1e-12;

/// Fraction of the sum of circumradii below which the centroid distance
/// skips the hull test ([`crate::hull`]): on the bench's uniform poses of the
/// concave and spiked curved triangles 94–95% of the poses whose hulls are
/// apart lie beyond it, and 86–87% of the near-contact poses (whose hulls
/// always overlap) within it, where the test would only add its cost.
const HULL_TEST_REACH: f64 = 0.7;

/// Where shape `b` sits in the body frame of shape `a`: its centroid offset
/// and its rotation relative to `a`, with the cosine and sine kept so that
/// poses can be composed without trigonometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Centroid of `b` in `a`'s frame.
    pub offset: Vec2,
    /// `cos` of the relative angle.
    pub cos: f64,
    /// `sin` of the relative angle.
    pub sin: f64,
}

impl Pose {
    /// Pose from an offset and an angle (radians).
    pub fn new(dx: f64, dy: f64, angle: f64) -> Pose {
        let (sin, cos) = angle.sin_cos();
        Pose { offset: Vec2::new(dx, dy), cos, sin }
    }

    /// Relative pose of body `b` seen from body `a`, both given in a common
    /// frame by centroid and `(cos, sin)` of their angles.
    #[inline]
    pub fn relative(pa: Vec2, ca: f64, sa: f64, pb: Vec2, cb: f64, sb: f64) -> Pose {
        let d = pb - pa;
        Pose {
            offset: Vec2::new(ca * d.x + sa * d.y, -sa * d.x + ca * d.y),
            cos: ca * cb + sa * sb,
            sin: ca * sb - sa * cb,
        }
    }

    fn motion(&self) -> Motion {
        Motion { c: self.cos, s: self.sin, t: self.offset }
    }
}

/// Whether `b`, placed at `b_in_a` in `a`'s body frame, overlaps `a`.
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
    let d2 = b_in_a.offset.norm_squared();
    let reach = a.circumradius() + b.circumradius();
    if d2 >= reach * reach {
        return false;
    }
    let tol = relative_tolerance * a.circumradius().max(b.circumradius());
    let inner = a.inradius() + b.inradius() - tol;
    if inner > 0.0 && d2 < inner * inner {
        return true;
    }
    let m = b_in_a.motion();
    // Hulls are tested only for centroids this far apart (see HULL_TEST_REACH).
    let far = HULL_TEST_REACH * reach;
    match (&a.collider, &b.collider) {
        (Collider::ConvexPolygon(p), Collider::ConvexPolygon(q)) => sat_overlap(p, q, &m, tol),
        (Collider::PolygonUnion(ps), Collider::PolygonUnion(qs)) => match (&a.rect_star, &b.rect_star) {
            (Some(x), Some(y)) => rect_star_overlap(x, y, &m, tol),
            _ => pieces_overlap(ps, qs, &m, tol),
        },
        (Collider::PolygonUnion(ps), Collider::ConvexPolygon(q)) => {
            pieces_overlap(ps, std::slice::from_ref(q), &m, tol)
        }
        (Collider::ConvexPolygon(p), Collider::PolygonUnion(qs)) => {
            pieces_overlap(std::slice::from_ref(p), qs, &m, tol)
        }
        (Collider::General, _) | (_, Collider::General) => match (&a.convex_arcs, &b.convex_arcs) {
            (Some(x), Some(y)) => convex_arcs_overlap(x, y, &m, tol),
            _ => match (&a.hull, &b.hull) {
                (Some(x), Some(y)) if d2 >= far * far && hulls_apart(x, y, &m, tol) => false,
                _ => corner_inside(a, b, &m, tol, d2) || general_overlap(a, b, &m, tol),
            },
        },
    }
}

fn pieces_overlap(
    ps: &[crate::convex::ConvexPolygon],
    qs: &[crate::convex::ConvexPolygon],
    m: &Motion,
    tol: f64,
) -> bool {
    for q in qs {
        let qc = m.apply(q.center);
        for p in ps {
            let hit = match (&p.rect, &q.rect) {
                (Some(pr), Some(qr)) => rect_rect_overlap(pr, qr, m, tol),
                _ => {
                    let r = p.radius + q.radius;
                    (qc - p.center).norm_squared() < r * r && sat_overlap(p, q, m, tol)
                }
            };
            if hit {
                return true;
            }
        }
    }
    false
}

/// Outcome of testing one pair of edges.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Crossing {
    /// They do not meet (or only touch tangentially).
    None,
    /// They cross transversally away from both edges' ends.
    Proper,
    /// They meet within the tolerance of an edge's end: a vertex contact
    /// that the depth of the vertices involved decides.
    NearEnd,
}

pub(crate) fn general_overlap(a: &Shape, b: &Shape, m: &Motion, tol: f64) -> bool {
    if let (Some(x), Some(y)) = (&a.spiked, &b.spiked) {
        return spiked_overlap(a, b, x, y, m, tol);
    }
    edge_pairs_overlap(a, b, m, tol)
}

/// The edge-pair search of [`general_overlap`], for any two shapes.
#[inline(always)]
pub(crate) fn edge_pairs_overlap(a: &Shape, b: &Shape, m: &Motion, tol: f64) -> bool {
    let mut near_end = false;
    // Each edge of b whose bounding circle reaches a's is tested against the
    // edges of a whose circles and rectangles its own meet; it is moved into
    // a's frame in stages, each at most once: circle, rectangle, the rest.
    let ra = a.circumradius() + tol;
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

/// After a near-end crossing: overlap if any vertex of either shape (spike
/// tips included) lies deeper than `tol` inside the other.
pub(crate) fn vertex_contact_overlaps(a: &Shape, b: &Shape, m: &Motion, tol: f64) -> bool {
    let inv = m.inverse();
    let a_in_b = a.all_edges.iter().map(|(e, _, _)| e).flat_map(|e| [e.from(), e.to()]);
    for v in a_in_b {
        if b.contains_with_clearance(inv.apply(v), tol) {
            return true;
        }
    }
    let b_in_a = b.all_edges.iter().map(|(e, _, _)| e).flat_map(|e| [m.apply(e.from()), m.apply(e.to())]);
    for v in b_in_a {
        if a.contains_with_clearance(v, tol) {
            return true;
        }
    }
    false
}

/// With no boundary crossing, the shapes overlap only if one contains the
/// other. A shape can contain another only if it is at least as large; two
/// shapes of equal area can then only coincide, which puts their centroids
/// together. (Out of line: it is reached only after the edge-pair search.)
#[inline(never)]
pub(crate) fn containment(a: &Shape, b: &Shape, m: &Motion) -> bool {
    let d = m.t.norm();
    let scale = a.circumradius().max(b.circumradius());
    let same_area = (a.area() - b.area()).abs() <= 1e-9 * a.area().max(b.area());
    if same_area && d > 1e-6 * scale {
        return false;
    }
    if b.area() <= a.area() * (1.0 + 1e-9) && d <= a.circumradius() && a.contains(m.apply(b.deep_point)) {
        return true;
    }
    let inv = m.inverse();
    a.area() <= b.area() * (1.0 + 1e-9) && d <= b.circumradius() && b.contains(inv.apply(a.deep_point))
}

#[inline]
pub(crate) fn crossing(e1: &Placed, e2: &Placed, tol: f64) -> Crossing {
    match (e1.arc, e2.arc) {
        (true, true) => arc_arc(e1, e2, tol),
        (true, false) => segment_arc(e2.from, e2.box_u, e2.len, e1, tol),
        (false, true) => segment_arc(e1.from, e1.box_u, e1.len, e2, tol),
        (false, false) => segment_segment(e1.from, e1.to, e2.from, e2.to, tol),
    }
}

/// Segment–segment: proper when each segment's ends lie strictly on opposite
/// sides of the other's line, by more than `tol`.
#[inline]
pub(crate) fn segment_segment(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2, tol: f64) -> Crossing {
    let d = p2 - p1;
    let e = q2 - q1;
    let lp = d.norm();
    let lq = e.norm();
    let tp = tol * lp;
    let o1 = cross(d, q1 - p1);
    let o2 = cross(d, q2 - p1);
    if (o1 > tp && o2 > tp) || (o1 < -tp && o2 < -tp) {
        return Crossing::None;
    }
    let tq = tol * lq;
    let o3 = cross(e, p1 - q1);
    let o4 = cross(e, p2 - q1);
    if (o3 > tq && o4 > tq) || (o3 < -tq && o4 < -tq) {
        return Crossing::None;
    }
    let strict_q = (o1 > tp && o2 < -tp) || (o1 < -tp && o2 > tp);
    let strict_p = (o3 > tq && o4 < -tq) || (o3 < -tq && o4 > tq);
    if strict_q && strict_p {
        return Crossing::Proper;
    }
    // One end lies within tol of the other line. Collinear-parallel pieces
    // that do not overlap along the line never meet.
    if o1.abs() <= tp && o2.abs() <= tp {
        let dd = lp * lp;
        let t0 = (q1 - p1).dot(&d) / dd;
        let t1 = (q2 - p1).dot(&d) / dd;
        let slack = tol / lp;
        if t0.max(t1) < -slack || t0.min(t1) > 1.0 + slack {
            return Crossing::None;
        }
    }
    Crossing::NearEnd
}

/// Whether a point `x` on the arc's circle is on the arc: `Some(true)` well
/// inside, `Some(false)` within `tol` of an end, `None` off the arc.
#[inline]
fn on_arc(a: &Placed, x: Vec2, tol: f64) -> Option<bool> {
    let near = (x - a.from).norm_squared() <= tol * tol || (x - a.to).norm_squared() <= tol * tol;
    if near {
        Some(false)
    } else if a.contains_direction(x - a.center) {
        Some(true)
    } else {
        None
    }
}

#[inline]
pub(crate) fn segment_arc(p1: Vec2, u: Vec2, len: f64, a: &Placed, tol: f64) -> Crossing {
    let w = a.center - p1;
    let h = cross(u, w);
    let r = a.radius;
    // Circle off the line, or tangent to it within tol: no crossing.
    if h.abs() >= r - tol {
        return Crossing::None;
    }
    let tc = w.dot(&u);
    let half = (r * r - h * h).sqrt();
    let mut result = Crossing::None;
    for t in [tc - half, tc + half] {
        if t < -tol || t > len + tol {
            continue;
        }
        let x = p1 + t * u;
        match on_arc(a, x, tol) {
            Some(true) if t > tol && t < len - tol => return Crossing::Proper,
            Some(_) => result = Crossing::NearEnd,
            None => {}
        }
    }
    result
}

#[inline]
fn arc_arc(a: &Placed, b: &Placed, tol: f64) -> Crossing {
    let dc = b.center - a.center;
    let d2 = dc.norm_squared();
    let (ra, rb) = (a.radius, b.radius);
    let outer = ra + rb - tol;
    if d2 >= outer * outer {
        return Crossing::None;
    }
    let inner = (ra - rb).abs() + tol;
    if d2 <= inner * inner {
        // Nested or (nearly) the same circle: no transversal crossing; a
        // common stretch of one circle is a contact along it.
        return if d2 <= tol * tol && (ra - rb).abs() <= tol && arcs_share_stretch(a, b) {
            Crossing::NearEnd
        } else {
            Crossing::None
        };
    }
    let d = d2.sqrt();
    let along = (d2 + ra * ra - rb * rb) / (2.0 * d);
    let h = (ra * ra - along * along).max(0.0).sqrt();
    let e = dc / d;
    let base = a.center + along * e;
    let perp = Vec2::new(-e.y, e.x) * h;
    let mut result = Crossing::None;
    for x in [base + perp, base - perp] {
        match (on_arc(a, x, tol), on_arc(b, x, tol)) {
            (Some(true), Some(true)) => return Crossing::Proper,
            (Some(_), Some(_)) => result = Crossing::NearEnd,
            _ => {}
        }
    }
    result
}

/// Whether two arcs of one circle have a common stretch.
#[cold]
fn arcs_share_stretch(a: &Placed, b: &Placed) -> bool {
    a.contains_direction(b.mid - a.center)
        || b.contains_direction(a.mid - b.center)
        || a.contains_direction(b.from - a.center)
        || a.contains_direction(b.to - a.center)
}

/// Smallest distance between the boundaries (and spikes) of two placed
/// shapes; zero when they meet. Meaningful for shapes that do not overlap.
pub fn gap(a: &Shape, b: &Shape, b_in_a: &Pose) -> f64 {
    let m = b_in_a.motion();
    let mut best = f64::INFINITY;
    for (eb, _, _) in &b.all_edges {
        let eb = eb.transformed(m.c, m.s, m.t);
        for (ea, _, _) in &a.all_edges {
            best = best.min(edge_distance(ea, &eb));
        }
    }
    best
}
