//! [`Shape`]: a checked, centred boundary with its exact properties and the
//! data the overlap test needs.

use crate::convex::{ConvexPolygon, RectStar};
use crate::convex_arcs::ConvexArcs;
use crate::edge::{Arc, Edge, Segment, Vec2, cross};
use crate::error::ShapeError;
use crate::hull::Hull;
use crate::interior::Interior;
use crate::intersect::{edge_distance, edge_intersections};
use crate::placed::Placed;
use crate::spiked::Spiked;
use crate::star::Star;
use std::f64::consts::PI;

/// Relative tolerance for closure and on-circle checks when a boundary is
/// built: the end of one edge and the start of the next may differ by this
/// much times the boundary's size (they are then snapped together).
pub const CLOSURE_TOLERANCE: f64 = 1e-9;

/// Relative size below which an edge counts as zero-length and two edges of
/// one boundary count as touching (rounding error of unit-size geometry).
pub const DEGENERATE_TOLERANCE: f64 = 1e-12;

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

/// A y-monotone piece of the boundary, used for exact point-in-shape tests.
#[derive(Clone, Copy, Debug)]
pub(crate) enum MonotonePiece {
    /// A segment.
    Segment(Vec2, Vec2),
    /// Part of a circle on one side of its vertical diameter; `side` is +1
    /// for the right half, −1 for the left half.
    Arc { start: Vec2, end: Vec2, center: Vec2, radius: f64, side: f64 },
}

/// A hard particle: a closed counter-clockwise boundary of segments and arcs
/// (plus optional spikes), with its area centroid at the origin.
#[derive(Clone, Debug)]
pub struct Shape {
    label: String,
    boundary: Vec<Edge>,
    spikes: Vec<Segment>,
    area: f64,
    perimeter: f64,
    circumradius: f64,
    inradius: f64,
    convex: bool,
    centrally_symmetric: bool,
    pub(crate) collider: Collider,
    /// Boundary edges followed by spikes, with a bounding circle each.
    pub(crate) all_edges: Vec<(Edge, Vec2, f64)>,
    /// The same edges in the form the crossing tests read, those reaching
    /// farthest from the centroid first.
    pub(crate) placed: Vec<Placed>,
    pub(crate) pieces: Vec<MonotonePiece>,
    pub(crate) deep_point: Vec2,
    /// The convex pieces as rectangles about one centre, when they are.
    pub(crate) rect_star: Option<RectStar>,
    /// A convex shape's support features.
    pub(crate) convex_arcs: Option<ConvexArcs>,
    /// A convex polygon or circular segment containing the shape.
    pub(crate) hull: Option<Hull>,
    /// The interior in closed form, when the shape has one.
    pub(crate) interior: Option<Interior>,
    /// Radial spikes and their cores, for the overlap proof of
    /// [`crate::star`].
    pub(crate) star: Option<Star>,
    /// A small body and up to three spikes, in the form of [`crate::spiked`].
    pub(crate) spiked: Option<Spiked>,
    /// Corners for the overlap proof of [`crate::interior`]: the convex
    /// boundary vertices other than spike bases, and the spike tips,
    /// farthest from the centroid first. (Reflex vertices and spike bases
    /// also prove overlap when deep inside another shape, but seldom alone:
    /// testing them cost more than it saved on the bench's shapes.)
    pub(crate) corners: Vec<Vec2>,
}

impl Shape {
    /// Checks a boundary against the contract (closed, finite, no zero-length
    /// edge, arcs consistent with their circles, simple, counter-clockwise;
    /// spikes attached and pointing outward), shifts it so that its area
    /// centroid is the origin and computes its properties.
    pub fn new(
        label: impl Into<String>,
        boundary: Vec<Edge>,
        spikes: Vec<Segment>,
    ) -> Result<Shape, ShapeError> {
        Shape::build(label.into(), boundary, spikes, None)
    }

    /// Like [`Shape::new`] for a polygon that is the union of the given convex
    /// pieces (counter-clockwise vertex lists, in the same frame as the
    /// boundary); the overlap test then works piece by piece.
    pub fn with_convex_pieces(
        label: impl Into<String>,
        boundary: Vec<Edge>,
        pieces: Vec<Vec<Vec2>>,
    ) -> Result<Shape, ShapeError> {
        Shape::build(label.into(), boundary, Vec::new(), Some(pieces))
    }

    fn build(
        label: String,
        mut boundary: Vec<Edge>,
        spikes: Vec<Segment>,
        pieces: Option<Vec<Vec<Vec2>>>,
    ) -> Result<Shape, ShapeError> {
        let n = boundary.len();
        if n < 2 {
            return Err(ShapeError::TooFewEdges(n));
        }
        check_finite(&boundary)?;
        let size = boundary
            .iter()
            .flat_map(|e| [e.from().norm(), e.to().norm()])
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let tol = CLOSURE_TOLERANCE * size;
        let degenerate = DEGENERATE_TOLERANCE * size;
        for (i, e) in boundary.iter().enumerate() {
            check_edge(i + 1, e, tol, degenerate)?;
        }
        // Closure: each edge ends where the next begins; snap them together.
        for i in 0..n {
            let j = (i + 1) % n;
            let end = boundary[i].to();
            let start = boundary[j].from();
            let gap = (end - start).norm();
            if gap > tol {
                return Err(ShapeError::Open { edge: i + 1, next: j + 1, x: end.x, y: end.y, gap });
            }
            boundary[j] = with_start(&boundary[j], end);
        }
        check_simple(&boundary, degenerate)?;
        let twice_area: f64 = boundary.iter().map(Edge::twice_area_term).sum();
        let area = 0.5 * twice_area;
        if area <= 0.0 {
            return Err(ShapeError::Clockwise { area });
        }
        let moment: Vec2 = boundary.iter().map(Edge::first_moment_term).sum();
        let centroid = moment / area;
        let shift = |p: Vec2| p - centroid;
        let boundary: Vec<Edge> = boundary.iter().map(|e| e.transformed(1.0, 0.0, -centroid)).collect();
        let spikes: Vec<Segment> =
            spikes.iter().map(|s| Segment { from: shift(s.from), to: shift(s.to) }).collect();
        let pieces = pieces.map(|ps| {
            ps.into_iter()
                .map(|vs| ConvexPolygon::new(vs.into_iter().map(shift).collect()))
                .collect::<Vec<_>>()
        });

        let mut shape = Shape {
            label,
            perimeter: boundary.iter().map(Edge::length).sum(),
            boundary,
            spikes,
            area,
            circumradius: 0.0,
            inradius: 0.0,
            convex: false,
            centrally_symmetric: false,
            collider: Collider::General,
            all_edges: Vec::new(),
            placed: Vec::new(),
            pieces: Vec::new(),
            deep_point: Vec2::zeros(),
            rect_star: None,
            convex_arcs: None,
            hull: None,
            interior: None,
            star: None,
            spiked: None,
            corners: Vec::new(),
        };
        shape.pieces = monotone_pieces(&shape.boundary);
        for (k, s) in shape.spikes.iter().enumerate() {
            check_spike(&shape, k + 1, s, tol)?;
        }
        shape.all_edges = shape
            .boundary
            .iter()
            .copied()
            .chain(shape.spikes.iter().map(|s| Edge::Spike(*s)))
            .map(|e| {
                let (c, r) = e.bounding_circle();
                (e, c, r)
            })
            .collect();
        // Edges reaching farthest out first (spikes before the body): they
        // are the likeliest to cross another shape's, and the search stops
        // at the first proper crossing. (The outcome does not depend on the
        // order.)
        shape.placed = shape.all_edges.iter().map(|(e, _, _)| Placed::new(e)).collect();
        shape.placed.sort_by(|p, q| p.reach().total_cmp(&q.reach()).reverse());
        shape.hull = Hull::new(
            &shape.boundary,
            &shape.all_edges[shape.boundary.len()..].iter().map(|(e, _, _)| *e).collect::<Vec<_>>(),
        );
        shape.circumradius =
            shape.all_edges.iter().map(|(e, _, _)| e.max_distance_from_origin()).fold(0.0, f64::max);
        shape.inradius =
            if shape.contains(Vec2::zeros()) { shape.boundary_distance(Vec2::zeros()) } else { 0.0 };
        shape.spiked = Spiked::new(&shape.boundary, &shape.spikes);
        shape.star = Star::new(&shape.boundary, &shape.spikes, shape.contains(Vec2::zeros()));
        shape.convex = shape.spikes.is_empty() && is_convex(&shape.boundary);
        shape.centrally_symmetric = is_centrally_symmetric(&shape, tol);
        shape.deep_point = deepest_sample(&shape);
        // The support walk covers the cone of directions allowed by the
        // inradii, so it pays for round shapes with several edges; with only
        // two (moons) the edge pairs are fewer than the walk's steps
        // (measured on the bench's shapes).
        if shape.convex && shape.boundary.len() >= 3 && shape.inradius >= 0.5 * shape.circumradius {
            shape.convex_arcs = ConvexArcs::new(&shape.boundary, shape.inradius);
        }
        let polygon = shape.boundary.iter().all(|e| matches!(e, Edge::Segment(_))) && shape.spikes.is_empty();
        shape.collider = if polygon && shape.convex {
            Collider::ConvexPolygon(ConvexPolygon::new(shape.boundary.iter().map(Edge::from).collect()))
        } else if let Some(p) = pieces {
            shape.rect_star = RectStar::new(&p);
            Collider::PolygonUnion(p)
        } else {
            Collider::General
        };
        // A spiked shape's body is small and its spikes have no inside: as
        // an interior for other shapes' corners it cost more than it saved
        // (measured on the spiked curved triangle).
        if shape.spikes.is_empty() {
            shape.interior = Interior::new(&shape.boundary, shape.rect_star.as_ref());
        }
        let n = shape.boundary.len();
        shape.corners = (0..n)
            .filter(|&i| {
                let (before, after) = (&shape.boundary[(i + n - 1) % n], &shape.boundary[i]);
                cross(tangent_at_end(before), tangent_at_start(after)) > 0.0
            })
            .map(|i| shape.boundary[i].from())
            .filter(|v| !shape.spikes.iter().any(|s| s.from == *v))
            .chain(shape.spikes.iter().map(|s| s.to))
            .collect();
        shape.corners.sort_by(|p, q| p.norm().total_cmp(&q.norm()).reverse());
        Ok(shape)
    }

    /// The same shape under another label.
    pub fn with_label(mut self, label: impl Into<String>) -> Shape {
        self.label = label.into();
        self
    }

    /// A short description (family and parameter, or the file's name).
    pub fn label(&self) -> &str {
        &self.label
    }
    /// Boundary edges in counter-clockwise order, centroid at the origin.
    pub fn boundary(&self) -> &[Edge] {
        &self.boundary
    }
    /// Spikes (zero-width hard segments), centroid frame.
    pub fn spikes(&self) -> &[Segment] {
        &self.spikes
    }
    /// Every edge, boundary then spikes (spikes as [`Edge::Spike`]).
    pub fn edges(&self) -> impl Iterator<Item = Edge> + '_ {
        self.all_edges.iter().map(|(e, _, _)| *e)
    }
    /// Exact area.
    pub fn area(&self) -> f64 {
        self.area
    }
    /// Exact perimeter of the boundary (spikes not included).
    pub fn perimeter(&self) -> f64 {
        self.perimeter
    }
    /// Largest distance from the centroid to any point of the shape,
    /// spikes included.
    pub fn circumradius(&self) -> f64 {
        self.circumradius
    }
    /// Radius of the largest disk about the centroid inside the shape (zero
    /// when the centroid lies outside it).
    pub fn inradius(&self) -> f64 {
        self.inradius
    }
    /// Whether the shape is convex (spiked shapes never are).
    pub fn is_convex(&self) -> bool {
        self.convex
    }
    /// Whether the shape equals its reflection through the centroid.
    pub fn is_centrally_symmetric(&self) -> bool {
        self.centrally_symmetric
    }
    /// Whether the area centroid, recomputed from the stored boundary, is the
    /// origin (to rounding error).
    pub fn centroid_is_origin(&self) -> bool {
        let m: Vec2 = self.boundary.iter().map(Edge::first_moment_term).sum();
        (m / self.area).norm() <= 1e-12 * self.circumradius
    }

    /// Which overlap method applies.
    pub fn collider(&self) -> &Collider {
        &self.collider
    }

    /// Whether `p` (body frame) lies inside the boundary. Exact for points off
    /// the boundary; points on it may go either way.
    pub fn contains(&self, p: Vec2) -> bool {
        let mut inside = false;
        for piece in &self.pieces {
            let (a, b) = match *piece {
                MonotonePiece::Segment(a, b) => (a, b),
                MonotonePiece::Arc { start, end, .. } => (start, end),
            };
            if (a.y <= p.y) == (b.y <= p.y) {
                continue;
            }
            let x = match *piece {
                MonotonePiece::Segment(a, b) => a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y),
                MonotonePiece::Arc { center, radius, side, .. } => {
                    let dy = p.y - center.y;
                    center.x + side * (radius * radius - dy * dy).max(0.0).sqrt()
                }
            };
            if x > p.x {
                inside = !inside;
            }
        }
        inside
    }

    /// Distance from `p` (body frame) to the boundary, spikes not included.
    pub fn boundary_distance(&self, p: Vec2) -> f64 {
        self.boundary.iter().map(|e| e.distance_to(p)).fold(f64::INFINITY, f64::min)
    }

    /// Whether `p` lies inside with more than `margin` to spare.
    pub(crate) fn contains_with_clearance(&self, p: Vec2, margin: f64) -> bool {
        p.norm() < self.circumradius && self.contains(p) && self.boundary_distance(p) > margin
    }
}

fn check_finite(boundary: &[Edge]) -> Result<(), ShapeError> {
    for (i, e) in boundary.iter().enumerate() {
        let edge = i + 1;
        let pts = [("from", e.from()), ("to", e.to())];
        for (field, p) in pts {
            if !p.x.is_finite() || !p.y.is_finite() {
                return Err(ShapeError::NonFinite { edge, field });
            }
        }
        if let Edge::Arc(a) = e {
            if !a.center.x.is_finite() || !a.center.y.is_finite() {
                return Err(ShapeError::NonFinite { edge, field: "center" });
            }
            if !a.radius.is_finite() {
                return Err(ShapeError::NonFinite { edge, field: "radius" });
            }
        }
    }
    Ok(())
}

fn check_edge(edge: usize, e: &Edge, tol: f64, degenerate: f64) -> Result<(), ShapeError> {
    let chord = (e.to() - e.from()).norm();
    if let Edge::Arc(a) = e {
        if a.radius <= 0.0 {
            return Err(ShapeError::BadRadius { edge, radius: a.radius });
        }
        if chord > 2.0 * a.radius + tol {
            return Err(ShapeError::ChordTooLong { edge, radius: a.radius, chord });
        }
        for (which, p) in [("from", a.from), ("to", a.to)] {
            let distance = (p - a.center).norm();
            if (distance - a.radius).abs() > tol.max(CLOSURE_TOLERANCE * a.radius) {
                return Err(ShapeError::OffCircle { edge, which, distance, radius: a.radius });
            }
        }
        if a.sweep.abs() * a.radius <= degenerate {
            return Err(ShapeError::ZeroLength { edge });
        }
    } else if chord <= degenerate {
        return Err(ShapeError::ZeroLength { edge });
    }
    Ok(())
}

fn with_start(e: &Edge, start: Vec2) -> Edge {
    match e {
        Edge::Segment(s) => Edge::Segment(Segment { from: start, to: s.to }),
        Edge::Spike(s) => Edge::Spike(Segment { from: start, to: s.to }),
        Edge::Arc(a) => {
            let sweep = a.sweep;
            let mut b = Arc::new(a.center, a.radius, start, a.to, a.ccw);
            // Keep a full-turn-adjacent sweep stable against tiny snapping.
            if (b.sweep - sweep).abs() > PI {
                b.sweep = sweep;
            }
            Edge::Arc(b)
        }
    }
}

/// Non-adjacent edges must not meet; adjacent ones only at their shared end.
fn check_simple(boundary: &[Edge], tol: f64) -> Result<(), ShapeError> {
    let n = boundary.len();
    for i in 0..n {
        for j in i + 1..n {
            let adjacent_ij = j == i + 1;
            let adjacent_ji = i == 0 && j == n - 1;
            let (a, b) = (&boundary[i], &boundary[j]);
            if !adjacent_ij && !adjacent_ji {
                if edge_distance(a, b) <= tol {
                    return Err(ShapeError::SelfIntersecting { a: i + 1, b: j + 1 });
                }
                continue;
            }
            if n == 2 {
                // Two edges share both end points.
                let ends = [a.from(), a.to()];
                if folds_back(a, b) {
                    return Err(ShapeError::SelfIntersecting { a: i + 1, b: j + 1 });
                }
                for p in edge_intersections(a, b) {
                    if ends.iter().all(|q| (p - q).norm() > tol) {
                        return Err(ShapeError::SelfIntersecting { a: i + 1, b: j + 1 });
                    }
                }
                continue;
            }
            let shared = if adjacent_ij { a.to() } else { a.from() };
            let (first, second) = if adjacent_ij { (a, b) } else { (b, a) };
            if folds_back(first, second) {
                return Err(ShapeError::SelfIntersecting { a: i + 1, b: j + 1 });
            }
            if let Some(p) = second_meeting_point(a, b, shared) {
                let scale = tol.max(DEGENERATE_TOLERANCE * edge_radius(a).max(edge_radius(b)));
                let on_both = a.distance_to(p) <= scale && b.distance_to(p) <= scale;
                if on_both && (p - shared).norm() > scale {
                    return Err(ShapeError::SelfIntersecting { a: i + 1, b: j + 1 });
                }
            }
        }
    }
    Ok(())
}

/// Radius of curvature of an edge (zero for straight ones).
fn edge_radius(e: &Edge) -> f64 {
    match e {
        Edge::Arc(a) => a.radius,
        _ => 0.0,
    }
}

/// Where the curves of two edges that share the point `v` meet again, in a
/// form that stays accurate for nearly straight arcs: the second meeting of
/// two circles through `v` is `v` reflected in their line of centres; of a
/// line through `v` and a circle, `v + t u` with `t = −2 (v − c)·u`.
fn second_meeting_point(a: &Edge, b: &Edge, v: Vec2) -> Option<Vec2> {
    let line_dir = |e: &Edge| (e.to() - e.from()).normalize();
    match (a, b) {
        (Edge::Arc(p), Edge::Arc(q)) => {
            let d = q.center - p.center;
            if d.norm() == 0.0 {
                return None;
            }
            let u = d.normalize();
            let w = v - p.center;
            let foot = p.center + u * w.dot(&u);
            Some(2.0 * foot - v)
        }
        (Edge::Arc(p), line) | (line, Edge::Arc(p)) => {
            let u = line_dir(line);
            Some(v - 2.0 * (v - p.center).dot(&u) * u)
        }
        _ => None,
    }
}

/// Whether `second` runs back along `first` from their shared point: the
/// tangents are anti-parallel and both edges lie on the same line or circle.
/// (Anti-parallel tangents on different curves form a cusp, which is allowed:
/// the curves separate at once.)
fn folds_back(first: &Edge, second: &Edge) -> bool {
    let t_in = tangent_at_end(first);
    let t_out = tangent_at_start(second);
    if cross(t_in, t_out).abs() > 1e-12 || t_in.dot(&t_out) >= 0.0 {
        return false;
    }
    match (first, second) {
        (Edge::Arc(a), Edge::Arc(b)) => {
            (a.center - b.center).norm() <= 1e-12 * a.radius
                && (a.radius - b.radius).abs() <= 1e-12 * a.radius
        }
        (Edge::Arc(_), _) | (_, Edge::Arc(_)) => false,
        _ => true,
    }
}

fn tangent_at_start(e: &Edge) -> Vec2 {
    match e {
        Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from).normalize(),
        Edge::Arc(a) => {
            let r = (a.from - a.center) / a.radius;
            let t = Vec2::new(-r.y, r.x);
            if a.ccw { t } else { -t }
        }
    }
}

fn tangent_at_end(e: &Edge) -> Vec2 {
    match e {
        Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from).normalize(),
        Edge::Arc(a) => {
            let r = (a.to - a.center) / a.radius;
            let t = Vec2::new(-r.y, r.x);
            if a.ccw { t } else { -t }
        }
    }
}

/// Convex: every arc turns left and no corner turns right.
fn is_convex(boundary: &[Edge]) -> bool {
    let n = boundary.len();
    let arcs_left = boundary.iter().all(|e| match e {
        Edge::Arc(a) => a.ccw,
        _ => true,
    });
    if !arcs_left {
        return false;
    }
    let mut turning = 0.0;
    for i in 0..n {
        let t_in = tangent_at_end(&boundary[i]);
        let t_out = tangent_at_start(&boundary[(i + 1) % n]);
        let c = cross(t_in, t_out);
        if c < -1e-12 {
            return false;
        }
        turning += c.atan2(t_in.dot(&t_out));
        if let Edge::Arc(a) = &boundary[(i + 1) % n] {
            turning += a.sweep;
        }
    }
    // A simple closed convex curve turns exactly once.
    (turning - 2.0 * PI).abs() < 1e-9
}

/// Central symmetry: points spread along each edge, reflected through the
/// centroid, all land on the boundary.
fn is_centrally_symmetric(shape: &Shape, tol: f64) -> bool {
    if !shape.spikes.is_empty() {
        let tips_ok = shape.spikes.iter().all(|s| {
            shape
                .spikes
                .iter()
                .any(|t| (s.to + t.to).norm() <= 10.0 * tol && (s.from + t.from).norm() <= 10.0 * tol)
        });
        if !tips_ok {
            return false;
        }
    }
    shape.boundary.iter().all(|e| {
        (0..=8).all(|k| {
            let p = point_along(e, k as f64 / 8.0);
            shape.boundary_distance(-p) <= 10.0 * tol
        })
    })
}

/// The point a fraction `t` of the way along an edge.
pub(crate) fn point_along(e: &Edge, t: f64) -> Vec2 {
    match e {
        Edge::Segment(s) | Edge::Spike(s) => s.from + t * (s.to - s.from),
        Edge::Arc(a) => {
            let u = a.from - a.center;
            let ang = u.y.atan2(u.x) + t * a.sweep;
            a.center + a.radius * Vec2::new(ang.cos(), ang.sin())
        }
    }
}

/// Splits the boundary into y-monotone pieces: arcs are cut where they pass
/// the top or bottom of their circle.
fn monotone_pieces(boundary: &[Edge]) -> Vec<MonotonePiece> {
    let mut out = Vec::new();
    for e in boundary {
        match e {
            Edge::Segment(s) => out.push(MonotonePiece::Segment(s.from, s.to)),
            Edge::Spike(_) => {}
            Edge::Arc(a) => {
                let c = a.center;
                let r = a.radius;
                let top = c + Vec2::new(0.0, r);
                let bottom = c - Vec2::new(0.0, r);
                // Walk from `from` to `to`, visiting the extreme points in order.
                let u0 = a.from - c;
                let start = u0.y.atan2(u0.x);
                let mut cuts: Vec<(f64, Vec2)> = Vec::new();
                for (ang, p) in [(PI / 2.0, top), (-PI / 2.0, bottom)] {
                    // parameter along the sweep at which the extreme point is met
                    let mut dt = ang - start;
                    if a.sweep > 0.0 {
                        dt = dt.rem_euclid(2.0 * PI);
                    } else {
                        dt = -(-dt).rem_euclid(2.0 * PI);
                    }
                    let frac = dt / a.sweep;
                    if frac > 0.0 && frac < 1.0 {
                        cuts.push((frac, p));
                    }
                }
                cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
                let mut prev = a.from;
                let mut pts: Vec<Vec2> = cuts.iter().map(|c| c.1).collect();
                pts.push(a.to);
                for p in pts {
                    let mid = 0.5 * (prev + p);
                    // side of the piece: the midpoint of the chord lies on the
                    // same side of the vertical diameter as the piece itself
                    // (a y-monotone piece never crosses that diameter twice).
                    let mx = if (mid.x - c.x).abs() > 1e-15 * r {
                        mid.x - c.x
                    } else {
                        (prev.x - c.x) + (p.x - c.x)
                    };
                    let side = if mx >= 0.0 { 1.0 } else { -1.0 };
                    out.push(MonotonePiece::Arc { start: prev, end: p, center: c, radius: r, side });
                    prev = p;
                }
            }
        }
    }
    out
}

fn check_spike(shape: &Shape, spike: usize, s: &Segment, tol: f64) -> Result<(), ShapeError> {
    for p in [s.from, s.to] {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(ShapeError::BadSpike { spike, problem: "a coordinate is not a finite number" });
        }
    }
    if (s.to - s.from).norm() <= tol {
        return Err(ShapeError::BadSpike { spike, problem: "zero length" });
    }
    if shape.boundary_distance(s.from) > tol {
        return Err(ShapeError::BadSpike { spike, problem: "its `from` end is not on the boundary" });
    }
    let spike_edge = Edge::Spike(*s);
    for e in &shape.boundary {
        for p in edge_intersections(&spike_edge, e) {
            if (p - s.from).norm() > tol {
                return Err(ShapeError::BadSpike {
                    spike,
                    problem: "it crosses or touches the boundary away from its base",
                });
            }
        }
    }
    let mid = 0.5 * (s.from + s.to);
    if shape.contains(mid) {
        return Err(ShapeError::BadSpike { spike, problem: "it points into the body instead of outward" });
    }
    Ok(())
}

/// An interior point far from the boundary, for containment tests: the best
/// of the centroid and a grid of samples.
fn deepest_sample(shape: &Shape) -> Vec2 {
    let mut best = Vec2::zeros();
    let mut best_d = if shape.contains(best) { shape.boundary_distance(best) } else { -1.0 };
    let r = shape.circumradius;
    let n = 48;
    for i in 0..=n {
        for j in 0..=n {
            let p = Vec2::new(-r + 2.0 * r * i as f64 / n as f64, -r + 2.0 * r * j as f64 / n as f64);
            if shape.contains(p) {
                let d = shape.boundary_distance(p);
                if d > 1.05 * best_d {
                    best = p;
                    best_d = d;
                }
            }
        }
    }
    best
}
