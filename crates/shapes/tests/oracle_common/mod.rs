//! The geo-based overlap oracle shared by the oracle and record tests.
//!
//! It never calls the predicate's code: it brackets each shape's exact
//! boundary between an inner polygon (inside the exact shape) and an outer one
//! (containing it), and decides overlap, apart or undecided with geo's DE-9IM
//! `relate`, refining the arc pieces near a contact. `tests/oracle.rs`
//! describes the construction in full.

use densest_shapes::{Edge, Pose, Shape, Vec2};
use geo::coordinate_position::CoordPos;
use geo::dimensions::Dimensions;
use geo::{BoundingRect, Coord, CoordinatePosition, Line, LineString, Polygon, PreparedGeometry, Relate};

/// Largest sweep of an arc piece at the first level (radians).
pub const MAX_PIECE_SWEEP: f64 = 0.1;
/// Pieces are split until inner and outer are this close (times the larger
/// circumradius of the pair).
pub const BAND_TARGET: f64 = 1e-10;
/// Extra push of every approximating vertex away from the exact boundary
/// (times the shape's circumradius): covers rounding in the construction and
/// in the rigid motion.
pub const ETA: f64 = 1e-14;
/// Refinement levels before a pose is left undecided.
pub const MAX_LEVELS: usize = 16;
/// Bisections of the pieces near the contact per level.
pub const SPLITS_PER_LEVEL: usize = 3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Overlap,
    Apart,
    Undecided,
}

/// A piece of an arc: centre, radius, start angle and signed sweep, with its
/// end points. `first` marks the piece that starts the arc (its `from` is a
/// vertex shared with the previous edge).
#[derive(Clone, Copy, Debug)]
pub struct ArcPiece {
    pub center: Vec2,
    pub radius: f64,
    pub start: f64,
    pub sweep: f64,
    pub from: Vec2,
    pub to: Vec2,
    pub first: bool,
}

pub fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

impl ArcPiece {
    pub fn half(&self) -> f64 {
        0.5 * self.sweep.abs()
    }

    /// Distance between the chord's and the tangents' polylines at the
    /// middle of the piece: the width of the band it leaves undecided.
    pub fn band(&self) -> f64 {
        let h = self.half();
        self.radius * (1.0 / h.cos() - h.cos())
    }

    /// Counter-clockwise pieces bulge outward (the interior is on the
    /// centre's side); clockwise pieces are dents.
    pub fn convex(&self) -> bool {
        self.sweep > 0.0
    }

    pub fn split(&self) -> [ArcPiece; 2] {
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
pub enum Part {
    Straight(Vec2, Vec2),
    Arc(ArcPiece),
}

/// A shape's boundary as pieces that can be refined, plus its spikes.
#[derive(Clone, Debug)]
pub struct Approx {
    pub parts: Vec<Part>,
    pub spikes: Vec<(Vec2, Vec2)>,
    pub scale: f64,
}

pub fn approx(shape: &Shape) -> Approx {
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
pub fn place(pose: &Pose, p: Vec2) -> Vec2 {
    Vec2::new(pose.cos * p.x - pose.sin * p.y, pose.sin * p.x + pose.cos * p.y) + pose.offset
}

impl Approx {
    pub fn placed(&self, pose: &Pose) -> Approx {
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
pub fn tangent(a: &ArcPiece, at_end: bool) -> Vec2 {
    let u = ((if at_end { a.to } else { a.from }) - a.center) / a.radius;
    if a.convex() { Vec2::new(-u.y, u.x) } else { Vec2::new(u.y, -u.x) }
}

/// At the start of part `i`: the cusp's vertex and the direction from it
/// into the cusp, when two dents meet there tangentially (the boundary turns
/// back on itself).
pub fn cusp_at(parts: &[Part], i: usize) -> Option<(Vec2, Vec2)> {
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
pub struct Ring {
    pub vertices: Vec<Vec2>,
    pub axes: Vec<(Vec2, Vec2)>,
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
pub fn ring(parts: &[Part], outer: bool, eta: f64) -> Ring {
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
pub fn clean(mut v: Vec<Vec2>, eta: f64) -> Vec<Vec2> {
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

pub fn polygon(v: &[Vec2]) -> Polygon<f64> {
    Polygon::new(LineString::from(v.iter().map(|p| Coord { x: p.x, y: p.y }).collect::<Vec<_>>()), vec![])
}

pub fn line(s: &(Vec2, Vec2)) -> Line<f64> {
    Line::new(Coord { x: s.0.x, y: s.0.y }, Coord { x: s.1.x, y: s.1.y })
}

/// Whether the interiors of two geometries meet (DE-9IM `II` not empty).
pub fn interiors_meet(a: &impl Relate<f64>, b: &impl Relate<f64>) -> bool {
    a.relate(b).get(CoordPos::Inside, CoordPos::Inside) != Dimensions::Empty
}

pub fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + t * ab - p).norm()
}

/// A capsule around a piece of boundary: every point within `w` of the
/// segment `p`–`q`, inside the disk about `c` of radius `rho`. An arc piece's
/// cell (between chord and tangents) lies within its band of the chord.
#[derive(Clone, Copy, Debug)]
pub struct Capsule {
    pub p: Vec2,
    pub q: Vec2,
    pub w: f64,
    pub c: Vec2,
    pub rho: f64,
}

pub fn capsule(p: Vec2, q: Vec2, w: f64) -> Capsule {
    Capsule { p, q, w, c: 0.5 * (p + q), rho: 0.5 * (q - p).norm() + w }
}

pub fn part_capsule(part: &Part, eta: f64) -> Capsule {
    match part {
        Part::Straight(p, q) => capsule(*p, *q, 0.0),
        Part::Arc(a) => capsule(a.from, a.to, a.band() + eta),
    }
}

pub fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Distance between segments `a`–`b` and `c`–`d`.
pub fn segments_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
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
pub struct Neighbourhood {
    pub capsules: Vec<Capsule>,
    pub lo: Vec2,
    pub hi: Vec2,
}

pub fn neighbourhood(a: &Approx) -> Neighbourhood {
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
    pub fn within(&self, other: &Neighbourhood) -> Neighbourhood {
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
pub fn near(p: &ArcPiece, eta: f64, other: &Neighbourhood) -> bool {
    let k = capsule(p.from, p.to, p.band() + eta);
    other.capsules.iter().any(|o| {
        (k.c - o.c).norm_squared() < (k.rho + o.rho) * (k.rho + o.rho)
            && segments_distance(k.p, k.q, o.p, o.q) < k.w + o.w
    })
}

/// Splits the arc pieces of `mine` that are coarser than `target` and near
/// `other`; returns whether any was split.
pub fn refine(mine: &mut Approx, other: &Neighbourhood, target: f64) -> bool {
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
pub struct Bracket<G> {
    pub inner: G,
    pub outer: G,
    pub axes: Vec<Line<f64>>,
}

pub fn bracket(a: &Approx) -> Bracket<Polygon<f64>> {
    let eta = ETA * a.scale;
    let inner = ring(&a.parts, false, eta);
    let outer = ring(&a.parts, true, eta);
    Bracket {
        inner: polygon(&inner.vertices),
        outer: polygon(&outer.vertices),
        axes: inner.axes.iter().map(line).collect(),
    }
}

pub fn placed_polygon(p: &Polygon<f64>, pose: &Pose) -> Polygon<f64> {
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

pub fn placed_line(l: &Line<f64>, pose: &Pose) -> Line<f64> {
    line(&(place(pose, Vec2::new(l.start.x, l.start.y)), place(pose, Vec2::new(l.end.x, l.end.y))))
}

/// What the oracle keeps of one shape, in its own frame: the refinable
/// pieces, the first-level bracket (plain and prepared for repeated
/// `relate`), the spikes, and a few points deep inside the inner polygon.
pub struct ShapeData {
    pub approx: Approx,
    pub level0: Bracket<Polygon<f64>>,
    pub prepared: Bracket<PreparedGeometry<'static, Polygon<f64>>>,
    pub spikes: Vec<Line<f64>>,
    pub deep: Vec<Vec2>,
}

impl ShapeData {
    pub fn new(shape: &Shape) -> ShapeData {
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
pub struct Oracle {
    pub a: ShapeData,
    pub b: ShapeData,
}

impl Oracle {
    pub fn new(a: &Shape, b: &Shape) -> Oracle {
        Oracle { a: ShapeData::new(a), b: ShapeData::new(b) }
    }

    /// Whether `b`, placed at `pose` in `a`'s frame, overlaps `a`.
    pub fn verdict(&self, pose: &Pose) -> Verdict {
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
pub fn outer_points(p: &Polygon<f64>, spikes: &[Line<f64>]) -> Vec<Coord<f64>> {
    p.exterior().0.iter().copied().chain(spikes.iter().flat_map(|l| [l.start, l.end])).collect()
}

/// Whether a line perpendicular to the centre-to-centre direction `d`, or to
/// a direction up to 40° from it, has every vertex of `a`'s outer polygon
/// and spikes strictly on one side and every vertex of `b`'s on the other.
/// A polygon lies in the convex hull of its vertices, so that proves the
/// outer polygons (and so the shapes) apart.
pub fn separated(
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
pub fn apart_along(pa: &[Coord<f64>], pb: &[Coord<f64>], u: Vec2, scale: f64) -> bool {
    let hi_a = pa.iter().map(|c| u.x * c.x + u.y * c.y).fold(f64::NEG_INFINITY, f64::max);
    let lo_b = pb.iter().map(|c| u.x * c.x + u.y * c.y).fold(f64::INFINITY, f64::min);
    lo_b - hi_a > 1e-13 * scale
}

/// The projection certificate of [`separated`] tried on the normal of every
/// edge of either outer polygon that lies in the other's bounding box (at a
/// convex contact one of them is nearly the contact normal).
pub fn separated_by_edge_normal(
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
pub fn vertex_inside(p: &Polygon<f64>, q: &Polygon<f64>) -> bool {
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
pub fn decide<G: Relate<f64>>(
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

pub fn inverse(p: &Pose) -> Pose {
    let (c, s, d) = (p.cos, p.sin, p.offset);
    Pose { offset: Vec2::new(-c * d.x - s * d.y, s * d.x - c * d.y), cos: c, sin: -s }
}
