//! `overlaps` against an independent oracle.
//!
//! The oracle never calls the predicate's code. It reads each shape's exact
//! boundary (segments, arcs, spikes) and brackets it between two polygons:
//!
//! - an INNER polygon inside the exact shape: convex (counter-clockwise) arcs
//!   replaced by inscribed chords, concave (clockwise) arcs by tangent lines,
//!   which for a dent lie inside the shape;
//! - an OUTER polygon containing the exact shape: convex arcs replaced by
//!   tangent lines, concave arcs by chords.
//!
//! Segments and spikes are kept exact in both. Every approximating vertex is
//! pushed a further `ETA` to its side, so rounding in the construction cannot
//! move a polygon across the exact boundary. At a cusp (two dents meeting
//! tangentially, curved triangles with k <= -1/sqrt3) the inner polygon cuts
//! the tip off and keeps the cut-off tangent segment as an "axis" inside the
//! shape. geo's DE-9IM `relate` then decides:
//!
//! - OVERLAP if the inner polygons' interiors meet, or a spike's or axis's
//!   interior meets the other inner polygon's interior or the other shape's
//!   spike or axis;
//! - APART if neither the outer polygons' interiors nor any spike meets them;
//! - UNDECIDED otherwise (the pose lies in the tolerance band).
//!
//! Cheap certificates on the same polygons come first and only ever settle a
//! pose one way when it is provably so: a point deep inside one inner polygon
//! strictly inside the other (geo's point-in-polygon), or a line with every
//! outer vertex (and spike end) of one shape strictly on one side and every
//! one of the other's on the other side (a polygon lies in the convex hull of
//! its vertices). Only what they leave open goes to `relate`.
//!
//! An undecided pose is retried after bisecting the arc pieces whose bands
//! meet the other shape's, until every such piece brackets its arc within
//! `BAND_TARGET` of the larger circumradius (1e-10); the band is then far
//! below the 1e-7..1e-6 near-contact offsets. The refinement only chooses
//! which pieces to split; a verdict is sound at every level.
//!
//! The oracle reads touching as not overlapping through geo's exact
//! orientation tests; the predicate's own `CONTACT_TOLERANCE` (1e-12) is far
//! below every tested separation (random poses land that close to contact with
//! probability ~1e-12; near-contact poses sit 1e-7 to 1e-6 from it).
//!
//! The CI tests run 2e4 uniform poses and 125 near-contact directions (500
//! poses) per pair; `cargo test -p densest-shapes --test oracle -- --ignored`
//! runs 1e5 uniform poses and 1500 directions (6000 poses) per pair.

use densest_shapes::families::{self, INV_SQRT3};
use densest_shapes::{Edge, Pose, Shape, Vec2, overlaps};
use geo::coordinate_position::CoordPos;
use geo::dimensions::Dimensions;
use geo::{
    Area, BoundingRect, Coord, CoordinatePosition, Line, LineString, Polygon, PreparedGeometry, Relate,
    Validation,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Largest sweep of an arc piece at the first level (radians).
const MAX_PIECE_SWEEP: f64 = 0.1;
/// Pieces are split until inner and outer are this close (times the larger
/// circumradius of the pair).
const BAND_TARGET: f64 = 1e-10;
/// Extra push of every approximating vertex away from the exact boundary
/// (times the shape's circumradius): covers rounding in the construction and
/// in the rigid motion.
const ETA: f64 = 1e-14;
/// Refinement levels before a pose is left undecided.
const MAX_LEVELS: usize = 16;
/// Bisections of the pieces near the contact per level.
const SPLITS_PER_LEVEL: usize = 3;
/// Largest fraction of near-contact poses the oracle may leave undecided.
const MAX_UNDECIDED_NEAR: f64 = 0.01;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    Overlap,
    Apart,
    Undecided,
}

/// A piece of an arc: centre, radius, start angle and signed sweep, with its
/// end points. `first` marks the piece that starts the arc (its `from` is a
/// vertex shared with the previous edge).
#[derive(Clone, Copy, Debug)]
struct ArcPiece {
    center: Vec2,
    radius: f64,
    start: f64,
    sweep: f64,
    from: Vec2,
    to: Vec2,
    first: bool,
}

fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

impl ArcPiece {
    fn half(&self) -> f64 {
        0.5 * self.sweep.abs()
    }

    /// Distance between the chord's and the tangents' polylines at the
    /// middle of the piece: the width of the band it leaves undecided.
    fn band(&self) -> f64 {
        let h = self.half();
        self.radius * (1.0 / h.cos() - h.cos())
    }

    /// Counter-clockwise pieces bulge outward (the interior is on the
    /// centre's side); clockwise pieces are dents.
    fn convex(&self) -> bool {
        self.sweep > 0.0
    }

    fn split(&self) -> [ArcPiece; 2] {
        let s = 0.5 * self.sweep;
        let mid_angle = self.start + s;
        let mid = self.center + self.radius * unit(mid_angle);
        [
            ArcPiece { sweep: s, to: mid, ..*self },
            ArcPiece { start: mid_angle, sweep: s, from: mid, first: false, ..*self },
        ]
    }
}

#[derive(Clone, Copy, Debug)]
enum Part {
    Straight(Vec2, Vec2),
    Arc(ArcPiece),
}

/// A shape's boundary as pieces that can be refined, plus its spikes.
#[derive(Clone, Debug)]
struct Approx {
    parts: Vec<Part>,
    spikes: Vec<(Vec2, Vec2)>,
    scale: f64,
}

fn approx(shape: &Shape) -> Approx {
    let mut parts = Vec::new();
    for e in shape.boundary() {
        match e {
            Edge::Segment(s) => parts.push(Part::Straight(s.from, s.to)),
            Edge::Arc(a) => {
                let n = (a.sweep.abs() / MAX_PIECE_SWEEP).ceil().max(1.0) as usize;
                let u0 = a.from - a.center;
                let start = u0.y.atan2(u0.x);
                let step = a.sweep / n as f64;
                for i in 0..n {
                    let s0 = start + step * i as f64;
                    let from = if i == 0 { a.from } else { a.center + a.radius * unit(s0) };
                    let to = if i + 1 == n { a.to } else { a.center + a.radius * unit(s0 + step) };
                    parts.push(Part::Arc(ArcPiece {
                        center: a.center,
                        radius: a.radius,
                        start: s0,
                        sweep: step,
                        from,
                        to,
                        first: i == 0,
                    }));
                }
            }
            Edge::Spike(_) => panic!("{}: a spike among the boundary edges", shape.label()),
        }
    }
    let spikes = shape.spikes().iter().map(|s| (s.from, s.to)).collect();
    Approx { parts, spikes, scale: shape.circumradius() }
}

/// The rigid motion of a pose: `x ↦ R x + d`.
fn place(pose: &Pose, p: Vec2) -> Vec2 {
    Vec2::new(pose.cos * p.x - pose.sin * p.y, pose.sin * p.x + pose.cos * p.y) + pose.offset
}

impl Approx {
    fn placed(&self, pose: &Pose) -> Approx {
        let turn = pose.sin.atan2(pose.cos);
        let parts = self
            .parts
            .iter()
            .map(|p| match *p {
                Part::Straight(a, b) => Part::Straight(place(pose, a), place(pose, b)),
                Part::Arc(a) => Part::Arc(ArcPiece {
                    center: place(pose, a.center),
                    start: a.start + turn,
                    from: place(pose, a.from),
                    to: place(pose, a.to),
                    ..a
                }),
            })
            .collect();
        let spikes = self.spikes.iter().map(|&(a, b)| (place(pose, a), place(pose, b))).collect();
        Approx { parts, spikes, scale: self.scale }
    }
}

/// Direction of travel at the start (`at_end == false`) or end of a piece.
fn tangent(a: &ArcPiece, at_end: bool) -> Vec2 {
    let u = ((if at_end { a.to } else { a.from }) - a.center) / a.radius;
    if a.convex() { Vec2::new(-u.y, u.x) } else { Vec2::new(u.y, -u.x) }
}

/// At the start of part `i`: the cusp's vertex and the direction from it
/// into the cusp, when two dents meet there tangentially (the boundary turns
/// back on itself).
fn cusp_at(parts: &[Part], i: usize) -> Option<(Vec2, Vec2)> {
    let prev = &parts[(i + parts.len() - 1) % parts.len()];
    match (prev, &parts[i]) {
        (Part::Arc(p), Part::Arc(q)) if q.first && !p.convex() && !q.convex() => {
            let d_in = tangent(p, true);
            let d_out = tangent(q, false);
            let turned_back = (d_in.x * d_out.y - d_in.y * d_out.x).abs() < 1e-6 && d_in.dot(&d_out) < 0.0;
            turned_back.then(|| (q.from, (d_out - d_in).normalize()))
        }
        _ => None,
    }
}

/// A polygon's vertices, and for inner rings the cut-off axes of cusps.
struct Ring {
    vertices: Vec<Vec2>,
    axes: Vec<(Vec2, Vec2)>,
}

/// The inner (`outer == false`) or outer polygon's vertices.
///
/// Inner rings leave the tip of a cusp out: the apexes on either side lie on
/// the common tangent into the cusp, and are put exactly on it (without the
/// `eta` push, which would cross them over) at a common distance when they
/// are equally far. The tangent from the cusp's vertex to the nearer apex
/// lies inside the exact shape and is returned as an axis: a segment whose
/// interior meeting the other shape's inner interior proves an overlap (the
/// tip of a cusp is thinner than any polygon can follow).
fn ring(parts: &[Part], outer: bool, eta: f64) -> Ring {
    let n = parts.len();
    let cusps: Vec<Option<(Vec2, Vec2)>> =
        (0..n).map(|i| if outer { None } else { cusp_at(parts, i) }).collect();
    let mut out = Vec::with_capacity(2 * n);
    let mut axes = Vec::new();
    let on_tangent = |apex: Vec2, (v, t): (Vec2, Vec2), other: f64| {
        let d = (apex - v).dot(&t);
        let d = if (d - other).abs() <= 1e-9 * d { d.min(other) } else { d };
        v + d * t
    };
    let apex = |a: &ArcPiece| a.center + (a.radius / a.half().cos() + eta) * unit(a.start + 0.5 * a.sweep);
    for (i, p) in parts.iter().enumerate() {
        match p {
            Part::Straight(a, _) => out.push(*a),
            Part::Arc(a) => {
                // Inner: chords of bulges, tangents of dents; outer: the reverse.
                let chord = a.convex() != outer;
                if chord {
                    out.push(if a.first { a.from } else { a.center + (a.radius - eta) * unit(a.start) });
                    continue;
                }
                let x = apex(a);
                let before = cusps[i];
                let after = cusps[(i + 1) % n];
                let partner = |j: usize| match parts[j % n] {
                    Part::Arc(b) => apex(&b),
                    Part::Straight(..) => unreachable!("a cusp joins two arcs"),
                };
                if let Some(c) = before {
                    let other = (partner(i + n - 1) - c.0).dot(&c.1);
                    let here = on_tangent(x, c, other);
                    let d = (here - c.0).dot(&c.1).min(other);
                    axes.push((c.0, c.0 + d * c.1));
                    out.push(here);
                } else if let Some(c) = after {
                    if a.first {
                        out.push(a.from);
                    }
                    let other = (partner(i + 1) - c.0).dot(&c.1);
                    out.push(on_tangent(x, c, other));
                } else {
                    if a.first {
                        out.push(a.from);
                    }
                    out.push(x);
                }
            }
        }
    }
    Ring { vertices: clean(out, eta), axes }
}

/// Drops repeated vertices and zero-width reversals.
fn clean(mut v: Vec<Vec2>, eta: f64) -> Vec<Vec2> {
    loop {
        let n = v.len();
        let mut drop = None;
        for i in 0..n {
            let prev = v[(i + n - 1) % n];
            let cur = v[i];
            let next = v[(i + 1) % n];
            let a = cur - prev;
            let b = next - cur;
            let reversal = (a.x * b.y - a.y * b.x).abs() <= 1e-12 * a.norm() * b.norm() && a.dot(&b) < 0.0;
            if a.norm() <= eta || reversal {
                drop = Some(i);
                break;
            }
        }
        match drop {
            Some(i) => {
                v.remove(i);
            }
            None => return v,
        }
    }
}

fn polygon(v: &[Vec2]) -> Polygon<f64> {
    Polygon::new(LineString::from(v.iter().map(|p| Coord { x: p.x, y: p.y }).collect::<Vec<_>>()), vec![])
}

fn line(s: &(Vec2, Vec2)) -> Line<f64> {
    Line::new(Coord { x: s.0.x, y: s.0.y }, Coord { x: s.1.x, y: s.1.y })
}

/// Whether the interiors of two geometries meet (DE-9IM `II` not empty).
fn interiors_meet(a: &impl Relate<f64>, b: &impl Relate<f64>) -> bool {
    a.relate(b).get(CoordPos::Inside, CoordPos::Inside) != Dimensions::Empty
}

fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + t * ab - p).norm()
}

/// A capsule around a piece of boundary: every point within `w` of the
/// segment `p`–`q`, inside the disk about `c` of radius `rho`. An arc piece's
/// cell (between chord and tangents) lies within its band of the chord.
#[derive(Clone, Copy, Debug)]
struct Capsule {
    p: Vec2,
    q: Vec2,
    w: f64,
    c: Vec2,
    rho: f64,
}

fn capsule(p: Vec2, q: Vec2, w: f64) -> Capsule {
    Capsule { p, q, w, c: 0.5 * (p + q), rho: 0.5 * (q - p).norm() + w }
}

fn part_capsule(part: &Part, eta: f64) -> Capsule {
    match part {
        Part::Straight(p, q) => capsule(*p, *q, 0.0),
        Part::Arc(a) => capsule(a.from, a.to, a.band() + eta),
    }
}

fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Distance between segments `a`–`b` and `c`–`d`.
fn segments_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    let crossing = orient(a, b, c) * orient(a, b, d) < 0.0 && orient(c, d, a) * orient(c, d, b) < 0.0;
    if crossing {
        return 0.0;
    }
    segment_distance(a, c, d)
        .min(segment_distance(b, c, d))
        .min(segment_distance(c, a, b))
        .min(segment_distance(d, a, b))
}

/// The other shape's boundary as seen by the refinement: a capsule per
/// edge, spike and arc piece, and a box around them all.
struct Neighbourhood {
    capsules: Vec<Capsule>,
    lo: Vec2,
    hi: Vec2,
}

fn neighbourhood(a: &Approx) -> Neighbourhood {
    let eta = ETA * a.scale;
    let capsules: Vec<Capsule> = a
        .parts
        .iter()
        .map(|p| part_capsule(p, eta))
        .chain(a.spikes.iter().map(|s| capsule(s.0, s.1, 0.0)))
        .collect();
    let lo = capsules.iter().fold(Vec2::repeat(f64::INFINITY), |m, k| m.inf(&(k.c - Vec2::repeat(k.rho))));
    let hi =
        capsules.iter().fold(Vec2::repeat(f64::NEG_INFINITY), |m, k| m.sup(&(k.c + Vec2::repeat(k.rho))));
    Neighbourhood { capsules, lo, hi }
}

impl Neighbourhood {
    /// Only the capsules that reach into the box of `other`.
    fn within(&self, other: &Neighbourhood) -> Neighbourhood {
        let capsules = self
            .capsules
            .iter()
            .filter(|k| {
                k.c.x + k.rho >= other.lo.x
                    && k.c.x - k.rho <= other.hi.x
                    && k.c.y + k.rho >= other.lo.y
                    && k.c.y - k.rho <= other.hi.y
            })
            .copied()
            .collect();
        Neighbourhood { capsules, lo: self.lo, hi: self.hi }
    }
}

/// Whether an arc piece's cell may meet the other shape's boundary band:
/// their capsules meet.
fn near(p: &ArcPiece, eta: f64, other: &Neighbourhood) -> bool {
    let k = capsule(p.from, p.to, p.band() + eta);
    other.capsules.iter().any(|o| {
        (k.c - o.c).norm_squared() < (k.rho + o.rho) * (k.rho + o.rho)
            && segments_distance(k.p, k.q, o.p, o.q) < k.w + o.w
    })
}

/// Splits the arc pieces of `mine` that are coarser than `target` and near
/// `other`; returns whether any was split.
fn refine(mine: &mut Approx, other: &Neighbourhood, target: f64) -> bool {
    let eta = ETA * mine.scale;
    let other = other.within(&neighbourhood(mine));
    let mut changed = false;
    let mut parts = Vec::with_capacity(mine.parts.len() + 16);
    for p in &mine.parts {
        match p {
            Part::Arc(a) if a.band() > target && near(a, eta, &other) => {
                changed = true;
                parts.extend(a.split().map(Part::Arc));
            }
            _ => parts.push(*p),
        }
    }
    mine.parts = parts;
    changed
}

/// The bracketing polygons of one shape at one level, with the cusp axes
/// (segments inside the exact shape) of the inner one.
struct Bracket<G> {
    inner: G,
    outer: G,
    axes: Vec<Line<f64>>,
}

fn bracket(a: &Approx) -> Bracket<Polygon<f64>> {
    let eta = ETA * a.scale;
    let inner = ring(&a.parts, false, eta);
    let outer = ring(&a.parts, true, eta);
    Bracket {
        inner: polygon(&inner.vertices),
        outer: polygon(&outer.vertices),
        axes: inner.axes.iter().map(line).collect(),
    }
}

fn placed_polygon(p: &Polygon<f64>, pose: &Pose) -> Polygon<f64> {
    let v: Vec<Coord<f64>> = p
        .exterior()
        .0
        .iter()
        .map(|c| {
            let q = place(pose, Vec2::new(c.x, c.y));
            Coord { x: q.x, y: q.y }
        })
        .collect();
    Polygon::new(LineString::from(v), vec![])
}

fn placed_line(l: &Line<f64>, pose: &Pose) -> Line<f64> {
    line(&(place(pose, Vec2::new(l.start.x, l.start.y)), place(pose, Vec2::new(l.end.x, l.end.y))))
}

/// What the oracle keeps of one shape, in its own frame: the refinable
/// pieces, the first-level bracket (plain and prepared for repeated
/// `relate`), the spikes, and a few points deep inside the inner polygon.
struct ShapeData {
    approx: Approx,
    level0: Bracket<Polygon<f64>>,
    prepared: Bracket<PreparedGeometry<'static, Polygon<f64>>>,
    spikes: Vec<Line<f64>>,
    deep: Vec<Vec2>,
}

impl ShapeData {
    fn new(shape: &Shape) -> ShapeData {
        let approx = approx(shape);
        let level0 = bracket(&approx);
        let prepared = Bracket {
            inner: PreparedGeometry::from(level0.inner.clone()),
            outer: PreparedGeometry::from(level0.outer.clone()),
            axes: level0.axes.clone(),
        };
        let spikes = approx.spikes.iter().map(line).collect();
        // A grid of points inside the inner polygon by a clear margin (the
        // four neighbours 1e-6 away are inside too).
        let r = approx.scale;
        let inside =
            |p: Vec2| level0.inner.coordinate_position(&Coord { x: p.x, y: p.y }) == CoordPos::Inside;
        let mut deep = Vec::new();
        let m = 9;
        for i in 0..m {
            for j in 0..m {
                let p = Vec2::new(
                    r * (2.0 * i as f64 / (m - 1) as f64 - 1.0),
                    r * (2.0 * j as f64 / (m - 1) as f64 - 1.0),
                );
                let h = 1e-6 * r;
                let ok = [(0.0, 0.0), (h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)]
                    .iter()
                    .all(|&(dx, dy)| inside(p + Vec2::new(dx, dy)));
                if ok {
                    deep.push(p);
                }
            }
        }
        ShapeData { approx, level0, prepared, spikes, deep }
    }
}

/// The oracle for an ordered pair: `b` placed in `a`'s frame.
struct Oracle {
    a: ShapeData,
    b: ShapeData,
}

impl Oracle {
    fn new(a: &Shape, b: &Shape) -> Oracle {
        Oracle { a: ShapeData::new(a), b: ShapeData::new(b) }
    }

    /// Whether `b`, placed at `pose` in `a`'s frame, overlaps `a`.
    fn verdict(&self, pose: &Pose) -> Verdict {
        let (a, b) = (&self.a, &self.b);
        let b_spikes: Vec<Line<f64>> = b.spikes.iter().map(|l| placed_line(l, pose)).collect();
        if a.spikes.iter().any(|sa| b_spikes.iter().any(|sb| interiors_meet(sa, sb))) {
            return Verdict::Overlap;
        }
        // A deep point of one inside the other's inner polygon: overlap.
        let inv = inverse(pose);
        let inside = |poly: &Polygon<f64>, p: Vec2| {
            poly.coordinate_position(&Coord { x: p.x, y: p.y }) == CoordPos::Inside
        };
        if b.deep.iter().any(|&p| inside(&a.level0.inner, place(pose, p)))
            || a.deep.iter().any(|&p| inside(&b.level0.inner, place(&inv, p)))
        {
            return Verdict::Overlap;
        }
        // First level: `a` prepared, `b`'s polygons moved into place.
        let b0 = Bracket {
            inner: placed_polygon(&b.level0.inner, pose),
            outer: placed_polygon(&b.level0.outer, pose),
            axes: b.level0.axes.iter().map(|l| placed_line(l, pose)).collect(),
        };
        if separated(&a.level0.outer, &a.spikes, &b0.outer, &b_spikes, pose.offset, a.approx.scale) {
            return Verdict::Apart;
        }
        let v = decide(&a.prepared, &a.spikes, &b0, &b_spikes);
        if v != Verdict::Undecided {
            return v;
        }
        // Undecided: split the pieces near the contact, level by level.
        let target = BAND_TARGET * a.approx.scale.max(b.approx.scale);
        let mut pa = a.approx.clone();
        let mut pb = b.approx.placed(pose);
        for _ in 0..MAX_LEVELS {
            // Three rounds of splitting (the band shrinks 64-fold) between
            // verdicts: the `relate` calls cost far more than the splitting.
            let mut changed = false;
            for _ in 0..SPLITS_PER_LEVEL {
                let around_a = neighbourhood(&pa);
                let changed_a = refine(&mut pa, &neighbourhood(&pb), target);
                let changed_b = refine(&mut pb, &around_a, target);
                changed |= changed_a || changed_b;
            }
            if !changed {
                return Verdict::Undecided;
            }
            let (ba, bb) = (bracket(&pa), bracket(&pb));
            if separated(&ba.outer, &a.spikes, &bb.outer, &b_spikes, pose.offset, a.approx.scale)
                || separated_by_edge_normal(&ba.outer, &a.spikes, &bb.outer, &b_spikes, a.approx.scale)
            {
                return Verdict::Apart;
            }
            if vertex_inside(&ba.inner, &bb.inner) || vertex_inside(&bb.inner, &ba.inner) {
                return Verdict::Overlap;
            }
            let v = decide(&ba, &a.spikes, &bb, &b_spikes);
            if v != Verdict::Undecided {
                return v;
            }
        }
        Verdict::Undecided
    }
}

/// The vertices of an outer polygon and the end points of its spikes.
fn outer_points(p: &Polygon<f64>, spikes: &[Line<f64>]) -> Vec<Coord<f64>> {
    p.exterior().0.iter().copied().chain(spikes.iter().flat_map(|l| [l.start, l.end])).collect()
}

/// Whether a line perpendicular to the centre-to-centre direction `d`, or to
/// a direction up to 40° from it, has every vertex of `a`'s outer polygon
/// and spikes strictly on one side and every vertex of `b`'s on the other.
/// A polygon lies in the convex hull of its vertices, so that proves the
/// outer polygons (and so the shapes) apart.
fn separated(
    a: &Polygon<f64>,
    a_sp: &[Line<f64>],
    b: &Polygon<f64>,
    b_sp: &[Line<f64>],
    d: Vec2,
    scale: f64,
) -> bool {
    let len = d.norm();
    if len == 0.0 {
        return false;
    }
    let (pa, pb) = (outer_points(a, a_sp), outer_points(b, b_sp));
    let base = d.y.atan2(d.x);
    [0.0f64, 0.35, -0.35, 0.7, -0.7].iter().any(|&turn| apart_along(&pa, &pb, unit(base + turn), scale))
}

/// Whether every point of `pa` projects onto `u` strictly below every point
/// of `pb` (by more than 1e-13 of `scale`).
fn apart_along(pa: &[Coord<f64>], pb: &[Coord<f64>], u: Vec2, scale: f64) -> bool {
    let hi_a = pa.iter().map(|c| u.x * c.x + u.y * c.y).fold(f64::NEG_INFINITY, f64::max);
    let lo_b = pb.iter().map(|c| u.x * c.x + u.y * c.y).fold(f64::INFINITY, f64::min);
    lo_b - hi_a > 1e-13 * scale
}

/// The projection certificate of [`separated`] tried on the normal of every
/// edge of either outer polygon that lies in the other's bounding box (at a
/// convex contact one of them is nearly the contact normal).
fn separated_by_edge_normal(
    a: &Polygon<f64>,
    a_sp: &[Line<f64>],
    b: &Polygon<f64>,
    b_sp: &[Line<f64>],
    scale: f64,
) -> bool {
    let (Some(ra), Some(rb)) = (a.bounding_rect(), b.bounding_rect()) else { return false };
    let (pa, pb) = (outer_points(a, a_sp), outer_points(b, b_sp));
    let in_rect = |c: Coord<f64>, r: &geo::Rect<f64>| {
        c.x >= r.min().x && c.x <= r.max().x && c.y >= r.min().y && c.y <= r.max().y
    };
    let gap_along = |u: Vec2| apart_along(&pa, &pb, u, scale);
    // Outward normal of a counter-clockwise edge is (dy, -dx); for `a` it
    // points towards `b`, for `b` away from `a`.
    let try_edges = |p: &Polygon<f64>, r: &geo::Rect<f64>, sign: f64| {
        p.exterior().lines().any(|l| {
            let mid = Coord { x: 0.5 * (l.start.x + l.end.x), y: 0.5 * (l.start.y + l.end.y) };
            let (dx, dy) = (l.end.x - l.start.x, l.end.y - l.start.y);
            let len = (dx * dx + dy * dy).sqrt();
            in_rect(mid, r) && len > 0.0 && gap_along(Vec2::new(sign * dy / len, -sign * dx / len))
        })
    };
    try_edges(a, &rb, 1.0) || try_edges(b, &ra, -1.0)
}

/// Whether a vertex of `p` lies strictly inside `q` (geo's point-in-polygon
/// test): every neighbourhood of a vertex holds interior points of `p`, so
/// the interiors meet.
fn vertex_inside(p: &Polygon<f64>, q: &Polygon<f64>) -> bool {
    let Some(bq) = q.bounding_rect() else { return false };
    p.exterior().0.iter().any(|c| {
        c.x > bq.min().x
            && c.x < bq.max().x
            && c.y > bq.min().y
            && c.y < bq.max().y
            && q.coordinate_position(c) == CoordPos::Inside
    })
}

/// One level's verdict from the bracketing polygons, cusp axes and spikes.
/// The outer test comes first: most poses that reach it are apart.
fn decide<G: Relate<f64>>(
    a: &Bracket<G>,
    a_spikes: &[Line<f64>],
    b: &Bracket<Polygon<f64>>,
    b_spikes: &[Line<f64>],
) -> Verdict {
    let outer = interiors_meet(&a.outer, &b.outer)
        || a_spikes.iter().any(|s| interiors_meet(s, &b.outer))
        || b_spikes.iter().any(|s| interiors_meet(s, &a.outer));
    if !outer {
        return Verdict::Apart;
    }
    let a_segs = || a_spikes.iter().chain(&a.axes);
    let b_segs = || b_spikes.iter().chain(&b.axes);
    let inner = interiors_meet(&a.inner, &b.inner)
        || a_segs().any(|s| interiors_meet(s, &b.inner))
        || b_segs().any(|s| interiors_meet(s, &a.inner))
        || a_segs().any(|s| b_segs().any(|t| interiors_meet(s, t)));
    if inner { Verdict::Overlap } else { Verdict::Undecided }
}

/// A named shape of the test set.
struct Named {
    name: &'static str,
    shape: Shape,
}

fn named(name: &'static str, shape: Shape) -> Named {
    Named { name, shape }
}

fn regular_polygons() -> Vec<Named> {
    vec![
        named("pentagon", families::regular_polygon(5).unwrap()),
        named("octagon", families::regular_polygon(8).unwrap()),
    ]
}

fn fat_crosses() -> Vec<Named> {
    vec![
        named("cross w=0.1", families::fat_cross(0.1).unwrap()),
        named("cross w=0.3", families::fat_cross(0.3).unwrap()),
        named("cross w=0.6", families::fat_cross(0.6).unwrap()),
    ]
}

fn curved_triangles() -> Vec<Named> {
    vec![
        named("ctri k=0.3", families::curved_triangle(0.3).unwrap()),
        named("ctri k=1/sqrt3", families::curved_triangle(INV_SQRT3).unwrap()),
        named("ctri k=1", families::curved_triangle(1.0).unwrap()),
        named("ctri k=0", families::curved_triangle(0.0).unwrap()),
        named("ctri k=-0.3", families::curved_triangle(-0.3).unwrap()),
        named("ctri k=-1/sqrt3", families::curved_triangle(-INV_SQRT3).unwrap()),
        named("ctri k=-1", families::curved_triangle(-1.0).unwrap()),
        named("ctri k=-5", families::curved_triangle(-5.0).unwrap()),
    ]
}

fn moons() -> Vec<Named> {
    vec![
        named("moon k=0.5", families::moon(0.5).unwrap()),
        named("moon k=0", families::moon(0.0).unwrap()),
        named("moon k=-0.5", families::moon(-0.5).unwrap()),
        named("moon k=-0.9", families::moon(-0.9).unwrap()),
    ]
}

/// Every unordered pair of a family, each shape with itself included.
fn within(shapes: Vec<Named>) -> Vec<(Named, Named)> {
    let mut out = Vec::new();
    for i in 0..shapes.len() {
        for j in i..shapes.len() {
            let a = &shapes[i];
            let b = &shapes[j];
            out.push((named(a.name, a.shape.clone()), named(b.name, b.shape.clone())));
        }
    }
    out
}

/// Pairs across families: representatives (octagon, cross w=0.3, the convex
/// and the spiked curved triangle, the crescent k=-0.5), each with every
/// representative of another family.
fn across() -> Vec<(Named, Named)> {
    let reps: Vec<(u8, fn() -> Named)> = vec![
        (0, || named("octagon", families::regular_polygon(8).unwrap())),
        (1, || named("cross w=0.3", families::fat_cross(0.3).unwrap())),
        (2, || named("ctri k=0.3", families::curved_triangle(0.3).unwrap())),
        (2, || named("ctri k=-1", families::curved_triangle(-1.0).unwrap())),
        (3, || named("moon k=-0.5", families::moon(-0.5).unwrap())),
    ];
    let mut out = Vec::new();
    for i in 0..reps.len() {
        for j in i + 1..reps.len() {
            if reps[i].0 != reps[j].0 {
                out.push((reps[i].1(), reps[j].1()));
            }
        }
    }
    out
}

/// Counts for one pair.
#[derive(Clone, Debug, Default)]
struct Tally {
    uniform: usize,
    uniform_overlap: usize,
    uniform_undecided: usize,
    near: usize,
    near_overlap: usize,
    near_undecided: usize,
    near_skipped_dirs: usize,
    disagreements: usize,
    examples: Vec<String>,
    uniform_secs: f64,
    near_secs: f64,
}

fn inverse(p: &Pose) -> Pose {
    let (c, s, d) = (p.cos, p.sin, p.offset);
    Pose { offset: Vec2::new(-c * d.x - s * d.y, s * d.x - c * d.y), cos: c, sin: -s }
}

/// Compares both argument orders with the oracle at one pose.
fn compare(
    a: &Named,
    b: &Named,
    oracle: &Oracle,
    pose: (f64, f64, f64),
    near_contact: bool,
    tally: &mut Tally,
) {
    let p = Pose::new(pose.0, pose.1, pose.2);
    let v = oracle.verdict(&p);
    let ab = overlaps(&a.shape, &b.shape, &p);
    let ba = overlaps(&b.shape, &a.shape, &inverse(&p));
    let (count, overlapping, undecided) = if near_contact {
        (&mut tally.near, &mut tally.near_overlap, &mut tally.near_undecided)
    } else {
        (&mut tally.uniform, &mut tally.uniform_overlap, &mut tally.uniform_undecided)
    };
    *count += 1;
    match v {
        Verdict::Undecided => *undecided += 1,
        Verdict::Overlap | Verdict::Apart => {
            let truth = v == Verdict::Overlap;
            *overlapping += truth as usize;
            if ab != truth || ba != truth {
                tally.disagreements += 1;
                if tally.examples.len() < 8 {
                    tally.examples.push(format!(
                        "{} vs {}: Pose::new({:?}, {:?}, {:?}) oracle {:?}, overlaps(a,b)={ab}, overlaps(b,a,inv)={ba}{}",
                        a.name,
                        b.name,
                        pose.0,
                        pose.1,
                        pose.2,
                        v,
                        if near_contact { " (near contact)" } else { "" }
                    ));
                }
            }
        }
    }
}

/// Offsets (relative to the touching distance) of the near-contact poses,
/// each taken on both sides.
const NEAR_OFFSETS: [f64; 2] = [1e-6, 1e-7];

fn check_pair(a: &Named, b: &Named, n_uniform: usize, n_dirs: usize, seed: u64) -> Tally {
    let oracle = Oracle::new(&a.shape, &b.shape);
    let reach = a.shape.circumradius() + b.shape.circumradius();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = Tally::default();
    let clock = std::time::Instant::now();
    for _ in 0..n_uniform {
        let r = reach * rng.random::<f64>().sqrt();
        let phi = TAU * rng.random::<f64>();
        let theta = TAU * rng.random::<f64>();
        compare(a, b, &oracle, (r * phi.cos(), r * phi.sin(), theta), false, &mut tally);
    }
    tally.uniform_secs = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    for _ in 0..n_dirs {
        let phi = TAU * rng.random::<f64>();
        let theta = TAU * rng.random::<f64>();
        let (ux, uy) = (phi.cos(), phi.sin());
        let hits = |t: f64| overlaps(&a.shape, &b.shape, &Pose::new(t * ux, t * uy, theta));
        // Outermost contact along the ray: scan inward, then bisect.
        let steps = 64;
        let mut hi = reach;
        let mut lo = None;
        for k in 1..=steps {
            let t = reach * (1.0 - k as f64 / steps as f64);
            if hits(t) {
                lo = Some(t);
                break;
            }
            hi = t;
        }
        let Some(mut lo) = lo else {
            tally.near_skipped_dirs += 1;
            continue;
        };
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if hits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let t_star = 0.5 * (lo + hi);
        for d in NEAR_OFFSETS {
            for t in [t_star * (1.0 - d), t_star * (1.0 + d)] {
                compare(a, b, &oracle, (t * ux, t * uy, theta), true, &mut tally);
            }
        }
    }
    tally.near_secs = clock.elapsed().as_secs_f64();
    tally
}

/// Runs every pair on all cores, prints a table and asserts agreement.
fn check_pairs(label: &str, pairs: Vec<(Named, Named)>, n_uniform: usize, n_dirs: usize) {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Tally)>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(pairs.len());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((a, b)) = pairs.get(i) else { break };
                    let seed = 0x0dd5_eed0 ^ ((i as u64 + 1) << 20) ^ label.len() as u64;
                    let t = check_pair(a, b, n_uniform, n_dirs, seed);
                    results.lock().unwrap().push((i, t));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    println!("oracle check `{label}`: {} pairs, both argument orders each", pairs.len());
    println!(
        "{:<34} {:>8} {:>8} {:>6} {:>7} {:>7} {:>6} {:>5} {:>6}",
        "pair", "uniform", "overlap", "undec", "near", "overlap", "undec", "skip", "disagr"
    );
    let mut total = Tally::default();
    for (i, t) in &results {
        let (a, b) = &pairs[*i];
        println!(
            "{:<34} {:>8} {:>8} {:>6} {:>7} {:>7} {:>6} {:>5} {:>6}",
            format!("{} / {}", a.name, b.name),
            t.uniform,
            t.uniform_overlap,
            t.uniform_undecided,
            t.near,
            t.near_overlap,
            t.near_undecided,
            t.near_skipped_dirs,
            t.disagreements
        );
        for e in &t.examples {
            println!("    DISAGREEMENT {e}");
        }
        total.uniform += t.uniform;
        total.uniform_undecided += t.uniform_undecided;
        total.near += t.near;
        total.near_undecided += t.near_undecided;
        total.disagreements += t.disagreements;
        total.uniform_secs += t.uniform_secs;
        total.near_secs += t.near_secs;
    }
    println!(
        "total: {} uniform ({} undecided), {} near-contact ({} undecided), {} disagreements; \
         thread time {:.1} s uniform, {:.1} s near contact",
        total.uniform,
        total.uniform_undecided,
        total.near,
        total.near_undecided,
        total.disagreements,
        total.uniform_secs,
        total.near_secs
    );
    for (i, t) in &results {
        let (a, b) = &pairs[*i];
        assert_eq!(t.uniform, n_uniform);
        assert!(
            t.uniform_undecided * 1000 <= t.uniform,
            "{} / {}: too many undecided uniform poses",
            a.name,
            b.name
        );
        assert!(
            t.near as f64 >= 0.5 * (4 * n_dirs) as f64,
            "{} / {}: too few near-contact poses ({})",
            a.name,
            b.name,
            t.near
        );
        assert!(
            t.near_undecided as f64 <= MAX_UNDECIDED_NEAR * t.near as f64,
            "{} / {}: {} of {} near-contact poses undecided",
            a.name,
            b.name,
            t.near_undecided,
            t.near
        );
        // Near-contact poses straddle a contact: both verdicts must occur.
        assert!(
            t.near_overlap > 0 && t.near_overlap < t.near,
            "{} / {}: one-sided near poses",
            a.name,
            b.name
        );
    }
    assert_eq!(total.disagreements, 0, "the predicate disagrees with the oracle");
}

const CI_UNIFORM: usize = 20_000;
const CI_DIRS: usize = 125;
const FULL_UNIFORM: usize = 100_000;
const FULL_DIRS: usize = 1500;

#[test]
fn regular_polygons_and_crosses_agree_with_oracle() {
    let mut pairs = within(regular_polygons());
    pairs.extend(within(fat_crosses()));
    check_pairs("polygons", pairs, CI_UNIFORM, CI_DIRS);
}

#[test]
fn curved_triangles_agree_with_oracle() {
    check_pairs("curved triangles", within(curved_triangles()), CI_UNIFORM, CI_DIRS);
}

#[test]
fn moons_and_mixed_pairs_agree_with_oracle() {
    let mut pairs = within(moons());
    pairs.extend(across());
    check_pairs("moons and mixed", pairs, CI_UNIFORM, CI_DIRS);
}

#[test]
#[ignore = "full run, about 4 minutes on 2 busy cores: cargo test -p densest-shapes --test oracle -- --ignored"]
fn full_oracle_run() {
    let mut pairs = within(regular_polygons());
    pairs.extend(within(fat_crosses()));
    pairs.extend(within(curved_triangles()));
    pairs.extend(within(moons()));
    pairs.extend(across());
    check_pairs("full", pairs, FULL_UNIFORM, FULL_DIRS);
}

// ---- the oracle's own checks -------------------------------------------

fn all_shapes() -> Vec<Named> {
    let mut v = regular_polygons();
    v.extend(fat_crosses());
    v.extend(curved_triangles());
    v.extend(moons());
    v
}

/// Points on the exact arcs, evenly spread along each. (Points on segments
/// would only test rounding: segments are kept exact.)
fn arc_samples(shape: &Shape, per_arc: usize) -> Vec<Vec2> {
    let mut out = Vec::new();
    for e in shape.boundary() {
        if let Edge::Arc(a) = e {
            let u0 = a.from - a.center;
            for i in 0..per_arc {
                let t = (i as f64 + 0.5) / per_arc as f64;
                out.push(a.center + a.radius * unit(u0.y.atan2(u0.x) + t * a.sweep));
            }
        }
    }
    out
}

/// Splits every arc piece `levels` times.
fn refined_everywhere(a: &Approx, levels: usize) -> Approx {
    let mut a = a.clone();
    for _ in 0..levels {
        a.parts = a
            .parts
            .iter()
            .flat_map(|p| match p {
                Part::Arc(q) => q.split().map(Part::Arc).to_vec(),
                Part::Straight(..) => vec![*p],
            })
            .collect();
    }
    a
}

/// Splits a random third of the arc pieces, six times over, as the
/// adaptive refinement does near a contact (unevenly).
fn refined_randomly(a: &Approx, rng: &mut ChaCha8Rng) -> Approx {
    let mut a = a.clone();
    for _ in 0..6 {
        a.parts = a
            .parts
            .iter()
            .flat_map(|p| match p {
                Part::Arc(q) if rng.random::<f64>() < 0.33 => q.split().map(Part::Arc).to_vec(),
                _ => vec![*p],
            })
            .collect();
    }
    a
}

/// Bracket polygons (first level, three levels everywhere, uneven random
/// levels) are valid, have areas on either side of the exact area within
/// band times perimeter, and sit on the right side of points on and near
/// the exact arcs.
#[test]
fn oracle_polygons_bracket_the_exact_boundary() {
    for s in all_shapes() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for levels in [0, 3, 100] {
            let a = if levels == 100 {
                refined_randomly(&approx(&s.shape), &mut rng)
            } else {
                refined_everywhere(&approx(&s.shape), levels)
            };
            let b = bracket(&a);
            assert!(
                b.inner.is_valid(),
                "{} level {levels}: inner polygon invalid: {:?}",
                s.name,
                b.inner.validation_errors()
            );
            assert!(b.outer.is_valid(), "{} level {levels}: outer polygon invalid", s.name);
            let (ai, ao, exact) = (b.inner.unsigned_area(), b.outer.unsigned_area(), s.shape.area());
            assert!(ai < exact || a.parts.iter().all(|p| matches!(p, Part::Straight(..))), "{}", s.name);
            assert!(
                ai <= exact * (1.0 + 1e-14) && exact <= ao * (1.0 + 1e-14),
                "{}: {ai} {exact} {ao}",
                s.name
            );
            let band =
                a.parts.iter().map(|p| if let Part::Arc(q) = p { q.band() } else { 0.0 }).fold(0.0, f64::max);
            assert!(ao - ai <= 1.01 * band * s.shape.perimeter() + 1e-13, "{}: band too wide", s.name);
            for p in arc_samples(&s.shape, 97) {
                let c = Coord { x: p.x, y: p.y };
                assert_ne!(
                    b.outer.coordinate_position(&c),
                    CoordPos::Outside,
                    "{}: {p:?} outside outer",
                    s.name
                );
                assert_ne!(
                    b.inner.coordinate_position(&c),
                    CoordPos::Inside,
                    "{}: {p:?} inside inner",
                    s.name
                );
            }
            // Points a little more than the band off the arcs: inside ones
            // must be inside the inner polygon, outside ones outside the outer.
            let delta = 2.0 * band;
            for e in s.shape.boundary() {
                let Edge::Arc(arc) = e else { continue };
                let u0 = arc.from - arc.center;
                for i in 0..50 {
                    let u = unit(u0.y.atan2(u0.x) + (i as f64 + 0.5) / 50.0 * arc.sweep);
                    let towards_centre = arc.center + (arc.radius - delta) * u;
                    let away = arc.center + (arc.radius + delta) * u;
                    let (inside, outside) =
                        if arc.ccw { (towards_centre, away) } else { (away, towards_centre) };
                    let clear = |q: Vec2| s.shape.boundary_distance(q) > 0.99 * delta;
                    if clear(inside) && s.shape.contains(inside) {
                        let c = Coord { x: inside.x, y: inside.y };
                        assert_eq!(
                            b.inner.coordinate_position(&c),
                            CoordPos::Inside,
                            "{}: {inside:?}",
                            s.name
                        );
                    }
                    if clear(outside) && !s.shape.contains(outside) {
                        let c = Coord { x: outside.x, y: outside.y };
                        assert_eq!(
                            b.outer.coordinate_position(&c),
                            CoordPos::Outside,
                            "{}: {outside:?}",
                            s.name
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn oracle_decides_known_contacts() {
    let square = families::fat_cross(1.0).unwrap();
    let disk = families::curved_triangle(1.0).unwrap();
    let spiked = families::curved_triangle(-5.0).unwrap();
    let o_sq = Oracle::new(&square, &square);
    assert_eq!(o_sq.verdict(&Pose::new(2.0 + 1e-9, 0.3, 0.0)), Verdict::Apart);
    assert_eq!(o_sq.verdict(&Pose::new(2.0 - 1e-9, 0.3, 0.0)), Verdict::Overlap);
    assert_eq!(o_sq.verdict(&Pose::new(2.0, 0.3, 0.0)), Verdict::Apart, "touching faces");
    // Two unit disks (three arcs each) at distance 2 (1 ± 1e-7).
    let o_d = Oracle::new(&disk, &disk);
    assert!((disk.circumradius() - 1.0).abs() < 1e-12);
    for angle in [0.0f64, 0.7, 2.0] {
        let (c, s) = (angle.cos(), angle.sin());
        let d = 2.0 * (1.0 + 1e-7);
        assert_eq!(o_d.verdict(&Pose::new(d * c, d * s, 0.3)), Verdict::Apart);
        let d = 2.0 * (1.0 - 1e-7);
        assert_eq!(o_d.verdict(&Pose::new(d * c, d * s, 0.3)), Verdict::Overlap);
    }
    // The spiked triangle's spike along +y reaching 0.1 into the square's
    // bottom face is an overlap though the arcs are far away; the square
    // 1e-9 above the tip is apart.
    let tip = spiked.spikes()[0].to;
    let o_sp = Oracle::new(&spiked, &square);
    assert_eq!(o_sp.verdict(&Pose::new(tip.x, tip.y + 0.9, 0.0)), Verdict::Overlap);
    assert_eq!(o_sp.verdict(&Pose::new(tip.x, tip.y + 1.0 + 1e-9, 0.0)), Verdict::Apart);
    // The cusp of the k = -1/sqrt3 triangle (vertex on +y) 1e-7 into the
    // square's face: the horn there is ~1e-14 wide, so only the cusp axis
    // decides it.
    let cusped = families::curved_triangle(-INV_SQRT3).unwrap();
    let top = cusped.boundary()[0].from();
    let o_c = Oracle::new(&cusped, &square);
    assert_eq!(o_c.verdict(&Pose::new(top.x + 0.3, top.y + 1.0 - 1e-7, 0.0)), Verdict::Overlap);
    assert_eq!(o_c.verdict(&Pose::new(top.x + 0.3, top.y + 1.0 + 1e-7, 0.0)), Verdict::Apart);
}
