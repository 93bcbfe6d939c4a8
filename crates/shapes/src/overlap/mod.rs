//! The overlap predicate, as a tree: primitives at the bottom (placed
//! edges, their crossings, fans of directions, rectangles, the solid of the
//! edge searches), proofs above them that each read only primitives, and
//! here the [`Body`] of a shape (everything the test reads of it) and the
//! dispatcher that picks the proofs for a pair.
//!
//! [`crate::overlaps`] is true exactly when the interiors of two placed
//! shapes (or a spike of one and anything of the other) intersect by more
//! than [`CONTACT_TOLERANCE`] times the larger circumradius. Touching is not
//! overlap. The steps, cheapest first:
//!
//! 1. bounding circles apart → no overlap; inscribed circles about the
//!    centroids intersect → overlap;
//! 2. two convex polygons → separating axes, only those near the direction
//!    of the offset ([`sat`]); two fat crosses → their rectangles in closed
//!    form ([`rectangles`]); other unions of convex pieces → separating axes
//!    per pair of pieces;
//! 3. two round convex shapes with arcs (curved triangles with k > 0,
//!    Reuleaux; polygons with them) → the largest gap over the support
//!    features within the inradius cone ([`convex_arcs`]);
//! 4. anything else: two shapes with polygonal hulls (concave and spiked
//!    curved triangles, the fat cross, convex polygons) or a crescent's
//!    circular segment, centroids far apart → apart if the hulls are, along
//!    the direction of either that faces the other ([`hull`]); then
//!    a corner of either shape (vertex or spike tip) deeper than the
//!    tolerance inside the other, for shapes whose interior has a closed
//!    form (fat cross, convex polygons, concave curved triangles, crescents:
//!    [`interior`]) → overlap; then every pair of edges (segment,
//!    arc, spike) whose bounding circles and chord rectangles meet is
//!    tested for a proper crossing ([`general`]; by parts for two spiked
//!    shapes, [`spiked`]); a crossing within the tolerance of an edge's end
//!    is resolved by testing how deep those end points lie in the other
//!    shape; with no crossing, one shape may still contain the other, which
//!    a point-in-shape test settles ([`solid`]).
//!
//! Every fast path decides as the general one does outside the tolerance
//! band (the oracle tests and the `counts` bench's `decide` mode check it).

mod convex_arcs;
mod crossing;
mod fan;
mod general;
mod hull;
mod interior;
mod placed;
mod rect;
mod rectangles;
mod sat;
mod solid;
mod spiked;
mod star;

use crate::edge::{Edge, Segment, Vec2};
use crate::motion::Motion;
use crate::properties::Properties;
use crate::region::Region;
use convex_arcs::{ConvexArcs, convex_arcs_overlap};
use general::edge_pairs_overlap;
use hull::{Hull, hulls_apart};
use interior::{Interior, corner_inside};
use rect::RectStar;
use rectangles::{rect_rect_overlap, rect_star_overlap};
pub use sat::ConvexPolygon;
use sat::sat_overlap;
pub(crate) use solid::Solid;
use spiked::{Spiked, spiked_overlap};
use star::{Star, stars_overlap};

/// The touching tolerance ([`densest_space::CONTACT_TOLERANCE`], where its
/// size is justified), re-exported so that every user of shapes has it.
pub use densest_space::CONTACT_TOLERANCE;

/// Fraction of the sum of circumradii below which the centroid distance
/// skips the hull test ([`crate::hull`]): on the bench's uniform poses of the
/// concave and spiked curved triangles 94–95% of the poses whose hulls are
/// apart lie beyond it, and 86–87% of the near-contact poses (whose hulls
/// always overlap) within it, where the test would only add its cost.
const HULL_TEST_REACH: f64 = 0.7;

/// How the overlap test treats a shape: the fastest exact method it admits.
#[derive(Clone, Debug)]
pub enum Collider {
    /// A convex polygon: separating axes.
    ConvexPolygon(ConvexPolygon),
    /// A polygon given as a union of convex pieces: separating axes per
    /// piece pair.
    PolygonUnion(Vec<ConvexPolygon>),
    /// Anything else: edge-pair crossings, then containment.
    General,
}

/// Everything the overlap test reads of one shape (centroid at the origin):
/// the solid of the edge searches and the data of each proof that applies.
#[derive(Clone, Debug)]
pub(crate) struct Body {
    /// Edges, inside, circumradius and area.
    pub solid: Solid,
    /// Radius of the largest disk about the centroid inside the shape.
    pub inradius: f64,
    /// The method for polygons.
    pub collider: Collider,
    /// The convex pieces as rectangles about one centre, when they are.
    pub rect_star: Option<RectStar>,
    /// A convex shape's support features.
    pub convex_arcs: Option<ConvexArcs>,
    /// A convex polygon or circular segment containing the shape.
    pub hull: Option<Hull>,
    /// The interior in closed form, when the shape has one.
    pub interior: Option<Interior>,
    /// Corners for the proof of [`interior`]: the convex boundary vertices
    /// other than spike bases, and the spike tips, farthest from the
    /// centroid first. (Reflex vertices and spike bases also prove overlap
    /// when deep inside another shape, but seldom alone: testing them cost
    /// more than it saved on the bench's shapes.)
    pub corners: Vec<Vec2>,
    /// Radial spikes and their cores, for the proof of [`star`].
    pub star: Option<Star>,
    /// A small body and up to three spikes, in the form of [`spiked`].
    pub spiked: Option<Spiked>,
}

impl Body {
    /// The body of a shape bounded by `region` with these spikes (attached,
    /// pointing outward), optionally given as a union of convex pieces
    /// (counter-clockwise vertex lists), of this area and these properties;
    /// all centred on the area centroid.
    pub(crate) fn new(
        region: Region,
        spikes: &[Segment],
        pieces: Option<Vec<Vec<Vec2>>>,
        area: f64,
        properties: &Properties,
    ) -> Body {
        let boundary = region.boundary();
        let spike_edges: Vec<Edge> = spikes.iter().map(|s| Edge::Spike(*s)).collect();
        let hull = Hull::new(boundary, &spike_edges);
        let spiked = Spiked::new(boundary, spikes);
        let star = Star::new(boundary, spikes, region.contains(Vec2::zeros()));
        let (circumradius, inradius, convex) =
            (properties.circumradius, properties.inradius, properties.convex);
        // The support walk covers the cone of directions allowed by the
        // inradii, so it pays for round shapes with several edges; with only
        // two (moons) the edge pairs are fewer than the walk's steps
        // (measured on the bench's shapes).
        let convex_arcs = if convex && boundary.len() >= 3 && inradius >= 0.5 * circumradius {
            ConvexArcs::new(boundary, inradius)
        } else {
            None
        };
        let polygon = boundary.iter().all(|e| matches!(e, Edge::Segment(_))) && spikes.is_empty();
        let pieces: Option<Vec<ConvexPolygon>> =
            pieces.map(|ps| ps.into_iter().map(ConvexPolygon::new).collect());
        let (collider, rect_star) = if polygon && convex {
            (Collider::ConvexPolygon(ConvexPolygon::new(boundary.iter().map(Edge::from).collect())), None)
        } else if let Some(p) = pieces {
            let rects: Vec<_> = p.iter().map(|q| q.rect).collect();
            let size = p.iter().map(|q| q.radius + q.center.norm()).fold(0.0, f64::max);
            let star = RectStar::new(&rects, size);
            (Collider::PolygonUnion(p), star)
        } else {
            (Collider::General, None)
        };
        // A spiked shape's body is small and its spikes have no inside: as
        // an interior for other shapes' corners it cost more than it saved
        // (measured on the spiked curved triangle).
        let interior = if spikes.is_empty() { Interior::new(boundary, rect_star.as_ref()) } else { None };
        let corners = corners(boundary, spikes);
        Body {
            solid: Solid::new(region, spikes, area, circumradius),
            inradius,
            collider,
            rect_star,
            convex_arcs,
            hull,
            interior,
            corners,
            star,
            spiked,
        }
    }
}

/// The convex corners of a boundary that are not spike bases, and the spike
/// tips, farthest from the centroid first.
fn corners(boundary: &[Edge], spikes: &[Segment]) -> Vec<Vec2> {
    let n = boundary.len();
    let mut corners: Vec<Vec2> = (0..n)
        .filter(|&i| {
            let (before, after) = (&boundary[(i + n - 1) % n], &boundary[i]);
            crate::edge::cross(before.tangent_at_end(), after.tangent_at_start()) > 0.0
        })
        .map(|i| boundary[i].from())
        .filter(|v| !spikes.iter().any(|s| s.from == *v))
        .chain(spikes.iter().map(|s| s.to))
        .collect();
    corners.sort_by(|p, q| p.norm().total_cmp(&q.norm()).reverse());
    corners
}

/// Whether `b`, placed by `m` in `a`'s body frame, overlaps `a` by more than
/// `relative_tolerance` times the larger circumradius.
#[inline]
pub(crate) fn decide(a: &Body, b: &Body, m: &Motion, relative_tolerance: f64) -> bool {
    let d2 = m.offset.norm_squared();
    let reach = a.solid.circumradius + b.solid.circumradius;
    if d2 >= reach * reach {
        return false;
    }
    let tol = relative_tolerance * a.solid.circumradius.max(b.solid.circumradius);
    let inner = a.inradius + b.inradius - tol;
    if inner > 0.0 && d2 < inner * inner {
        return true;
    }
    // Hulls are tested only for centroids this far apart (see HULL_TEST_REACH).
    let far = HULL_TEST_REACH * reach;
    match (&a.collider, &b.collider) {
        (Collider::ConvexPolygon(p), Collider::ConvexPolygon(q)) => sat_overlap(p, q, m, tol),
        (Collider::PolygonUnion(ps), Collider::PolygonUnion(qs)) => match (&a.rect_star, &b.rect_star) {
            (Some(x), Some(y)) => rect_star_overlap(x, y, m, tol),
            _ => pieces_overlap(ps, qs, m, tol),
        },
        (Collider::PolygonUnion(ps), Collider::ConvexPolygon(q)) => {
            pieces_overlap(ps, std::slice::from_ref(q), m, tol)
        }
        (Collider::ConvexPolygon(p), Collider::PolygonUnion(qs)) => {
            pieces_overlap(std::slice::from_ref(p), qs, m, tol)
        }
        (Collider::General, _) | (_, Collider::General) => match (&a.convex_arcs, &b.convex_arcs) {
            (Some(x), Some(y)) => convex_arcs_overlap(x, y, m, tol),
            _ => match (&a.hull, &b.hull) {
                (Some(x), Some(y)) if d2 >= far * far && hulls_apart(x, y, m, tol) => false,
                _ => deep_corner(a, b, m, tol, d2) || general_overlap(a, b, m, tol),
            },
        },
    }
}

fn pieces_overlap(ps: &[ConvexPolygon], qs: &[ConvexPolygon], m: &Motion, tol: f64) -> bool {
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

/// Whether a corner of `b` (placed by `m`) lies deeper than `tol` inside
/// `a`, or one of `a` inside `b`; either proves overlap. Two shapes with
/// stars (which have no interior) get the proof of [`star`] instead, their
/// centroids `d2` apart squared.
#[inline]
fn deep_corner(a: &Body, b: &Body, m: &Motion, tol: f64, d2: f64) -> bool {
    if let Some(ia) = &a.interior {
        // a's centroid in b's frame.
        let inv = m.inverse();
        if corner_inside(ia, &b.corners, m, inv.offset, tol) {
            return true;
        }
    } else if let (Some(sa), Some(sb)) = (&a.star, &b.star) {
        return sa.within_reach(sb, d2) && stars_overlap(sa, sb, m, tol);
    }
    if let Some(ib) = &b.interior {
        let inv = m.inverse();
        if corner_inside(ib, &a.corners, &inv, m.offset, tol) {
            return true;
        }
    }
    false
}

/// The edge-pair search, by parts for two spiked shapes.
pub(crate) fn general_overlap(a: &Body, b: &Body, m: &Motion, tol: f64) -> bool {
    if let (Some(x), Some(y)) = (&a.spiked, &b.spiked) {
        return spiked_overlap(&a.solid, &b.solid, x, y, m, tol);
    }
    edge_pairs_overlap(&a.solid, &b.solid, m, tol)
}
