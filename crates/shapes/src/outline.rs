//! [`Outline`]: a boundary checked against the shape contract (closed,
//! finite, no zero-length edge, arcs consistent with their circles, simple,
//! counter-clockwise; spikes attached and pointing outward) and centred on
//! its area centroid.

use crate::edge::{Arc, Edge, Segment, Vec2, cross};
use crate::error::ShapeError;
use crate::intersect::{edge_distance, edge_intersections};
use crate::region::Region;
use std::f64::consts::PI;

/// Relative tolerance for closure and on-circle checks when a boundary is
/// built: the end of one edge and the start of the next may differ by this
/// much times the boundary's size (they are then snapped together).
pub const CLOSURE_TOLERANCE: f64 = 1e-9;

/// Relative size below which an edge counts as zero-length and two edges of
/// one boundary count as touching (rounding error of unit-size geometry).
pub const DEGENERATE_TOLERANCE: f64 = 1e-12;

/// Most boundary edges a shape may have: every per-shape precomputation is
/// O(n log n) or linear with a bounded factor, and this keeps a shape's
/// memory and construction time small (about a tenth of a second).
pub const MAX_EDGES: usize = 10_000;

/// Most spikes a shape may have (each is checked against every boundary
/// edge).
pub const MAX_SPIKES: usize = 1_000;

/// Largest ratio of the circumradius to the shortest edge or spike: the
/// contact tolerance is a fraction (1e-12) of the circumradius, so beyond
/// this it would no longer be small next to the smallest features.
pub const MAX_SCALE_SPREAD: f64 = 1e9;

/// Largest ratio of the sum of the edges' absolute area terms (about a point
/// of the boundary) to twice the area: beyond it the boundary nearly doubles
/// back on itself (a crescent thinner than about 1e-6 of its size) and
/// rounding (about 1e-16 of the terms) reaches 1e-10 of the area.
pub const MAX_AREA_CONDITION: f64 = 1e6;

/// A checked boundary with its spikes and optional convex pieces, shifted
/// so that the area centroid is the origin.
#[derive(Clone, Debug)]
pub(crate) struct Outline {
    /// The inside of the boundary.
    pub region: Region,
    /// The spikes.
    pub spikes: Vec<Segment>,
    /// Convex pieces whose union is the shape (counter-clockwise vertex
    /// lists), when given.
    pub pieces: Option<Vec<Vec<Vec2>>>,
    /// The area.
    pub area: f64,
    /// The closure tolerance at the boundary's size.
    pub tolerance: f64,
}

impl Outline {
    /// Checks `boundary` and `spikes` (and shifts them, with `pieces`, to
    /// the area centroid), or says what is wrong.
    pub(crate) fn new(
        mut boundary: Vec<Edge>,
        spikes: Vec<Segment>,
        pieces: Option<Vec<Vec<Vec2>>>,
    ) -> Result<Outline, ShapeError> {
        let n = boundary.len();
        if n < 2 {
            return Err(ShapeError::TooFewEdges(n));
        }
        if n > MAX_EDGES {
            return Err(ShapeError::TooManyEdges { count: n, limit: MAX_EDGES });
        }
        if spikes.len() > MAX_SPIKES {
            return Err(ShapeError::TooManySpikes { count: spikes.len(), limit: MAX_SPIKES });
        }
        check_finite(&boundary)?;
        let size = boundary
            .iter()
            .flat_map(|e| [e.from().norm(), e.to().norm()])
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        finite("largest distance of a vertex from the origin", size)?;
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
        finite("area", area)?;
        if area <= 0.0 {
            return Err(ShapeError::Clockwise { area });
        }
        // The terms about a point of the boundary: how much of them the area
        // keeps does not depend on where the caller put the origin.
        let corner = boundary[0].from();
        let local = boundary.iter().map(|e| e.transformed(1.0, 0.0, -corner).twice_area_term());
        let (terms, local_area) = local.fold((0.0, 0.0), |(t, a), x| (t + x.abs(), a + x));
        if terms > MAX_AREA_CONDITION * local_area {
            return Err(ShapeError::AreaLostToRounding {
                area,
                terms: 0.5 * terms,
                limit: MAX_AREA_CONDITION,
            });
        }
        let moment: Vec2 = boundary.iter().map(Edge::first_moment_term).sum();
        let centroid = moment / area;
        finite("centroid", centroid.x)?;
        finite("centroid", centroid.y)?;
        let shift = |p: Vec2| p - centroid;
        let region = Region::new(boundary.iter().map(|e| e.transformed(1.0, 0.0, -centroid)).collect());
        let spikes: Vec<Segment> =
            spikes.iter().map(|s| Segment { from: shift(s.from), to: shift(s.to) }).collect();
        let pieces = pieces.map(|ps| {
            ps.into_iter().map(|vs| vs.into_iter().map(shift).collect::<Vec<_>>()).collect::<Vec<_>>()
        });
        for (k, s) in spikes.iter().enumerate() {
            check_spike(&region, k + 1, s, tol)?;
        }
        Ok(Outline { region, spikes, pieces, area, tolerance: tol })
    }
}

/// `value`, a derived property, if it is finite.
pub(crate) fn finite(property: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() { Ok(value) } else { Err(ShapeError::NonFiniteProperty { property, value }) }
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
/// Only pairs whose boxes come within `tol` can fail; they are tested in the
/// order of a loop over all pairs, so that the pair reported is the first.
fn check_simple(boundary: &[Edge], tol: f64) -> Result<(), ShapeError> {
    let n = boundary.len();
    for (i, j) in pairs_near(boundary, tol) {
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
    Ok(())
}

/// The pairs `(i, j)`, `i < j`, of edges whose bounding boxes come within
/// `tol` of each other (every pair that can meet, adjacent ones among them),
/// in lexicographic order: a sweep over the boxes sorted by their left side,
/// O(n log n) plus the pairs found.
fn pairs_near(boundary: &[Edge], tol: f64) -> Vec<(usize, usize)> {
    let boxes: Vec<[f64; 4]> = boundary
        .iter()
        .map(|e| {
            let (c, r) = e.bounding_circle();
            let r = r + 0.5 * tol;
            [c.x - r, c.x + r, c.y - r, c.y + r]
        })
        .collect();
    let mut order: Vec<usize> = (0..boundary.len()).collect();
    order.sort_by(|&a, &b| boxes[a][0].total_cmp(&boxes[b][0]));
    let mut active: Vec<usize> = Vec::new();
    let mut pairs = Vec::new();
    for i in order {
        let [left, _, low, high] = boxes[i];
        active.retain(|&j| boxes[j][1] >= left);
        for &j in &active {
            if boxes[j][2] <= high && low <= boxes[j][3] {
                pairs.push((i.min(j), i.max(j)));
            }
        }
        active.push(i);
    }
    pairs.sort_unstable();
    pairs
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
    let t_in = first.tangent_at_end();
    let t_out = second.tangent_at_start();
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

fn check_spike(region: &Region, spike: usize, s: &Segment, tol: f64) -> Result<(), ShapeError> {
    for p in [s.from, s.to] {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(ShapeError::BadSpike { spike, problem: "a coordinate is not a finite number" });
        }
    }
    if (s.to - s.from).norm() <= tol {
        return Err(ShapeError::BadSpike { spike, problem: "zero length" });
    }
    if region.boundary_distance(s.from) > tol {
        return Err(ShapeError::BadSpike { spike, problem: "its `from` end is not on the boundary" });
    }
    let spike_edge = Edge::Spike(*s);
    for e in region.boundary() {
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
    if region.contains(mid) {
        return Err(ShapeError::BadSpike { spike, problem: "it points into the body instead of outward" });
    }
    Ok(())
}
