//! The convex hull of a shape, when it is a polygon (no boundary arc bulges
//! outward: the concave and spiked curved triangles, the fat cross, convex
//! polygons) or a circular segment (a crescent: its outer arc closed by the
//! chord), and a cheap proof that two shapes are apart.
//!
//! With no counter-clockwise arc, a shape lies in the convex hull of its
//! vertices and spike tips (an inward arc stays on the inner side of its
//! chord); a crescent lies in the segment its outer arc cuts off the disk.
//! Two shapes are apart when their hulls are, by at least the touching
//! tolerance, along a direction; one is tried per hull: the polygon's edge
//! normal that faces the other's centroid most, or for a circular segment
//! the direction from its circle's centre to the other's centroid when that
//! direction meets the arc, else its chord's normal. Any direction that
//! separates is a proof; these are cheap ones. Polygons of up to eight
//! vertices are kept in fixed arrays, centrally symmetric ones (the octagon,
//! the fat cross's octagon) by half.

use crate::edge::{Edge, Vec2, cross};
use crate::motion::Motion;

/// A convex region containing a shape.
#[derive(Clone, Debug)]
pub(crate) enum Hull {
    /// A triangle.
    Triangle(Polygon<3>),
    /// A convex polygon of four to eight vertices.
    Polygon(Polygon<8>),
    /// A centrally symmetric convex polygon of four to eight vertices.
    Symmetric(Symmetric),
    /// A circular segment.
    Segment(Cap),
}

/// A convex polygon of at most `N` vertices, counter-clockwise (the last
/// repeated to fill the arrays, which changes no support), and its edges'
/// outward unit normals `n` with offsets `h` (`n·p ≤ h` over the polygon).
/// Fixed sizes, so that the loops over them unroll.
#[derive(Clone, Debug)]
pub(crate) struct Polygon<const N: usize> {
    vertices: [Vec2; N],
    normals: [Vec2; N],
    offsets: [f64; N],
}

/// A centrally symmetric convex polygon by its first half (the other half
/// is the negation): half the work.
#[derive(Clone, Debug)]
pub(crate) struct Symmetric(Polygon<4>);

/// The part of a disk on one side of a chord: the convex hull of the
/// counter-clockwise arc from `from` to `to` about `center`, whose
/// directions from the centre run from `from − center` to `to − center`;
/// `normal` is the chord's outward unit normal and `offset` its support.
#[derive(Clone, Debug)]
pub(crate) struct Cap {
    center: Vec2,
    radius: f64,
    from: Vec2,
    to: Vec2,
    normal: Vec2,
    offset: f64,
}

/// What the separation test reads of a hull.
trait Support {
    /// The direction `n` to try against a shape whose centroid is at `t`,
    /// and the hull's support `h` along it (`n·p ≤ h` over the hull).
    fn facing(&self, t: Vec2) -> (Vec2, f64);
    /// Smallest `w·p` over the hull (`w` a unit vector).
    fn lowest(&self, w: Vec2) -> f64;
}

impl<const N: usize> Polygon<N> {
    /// The first `count` vertices of the counter-clockwise convex polygon
    /// `vertices` and the normals of the edges from them, if they fit.
    fn new(vertices: &[Vec2], count: usize) -> Option<Polygon<N>> {
        let n = vertices.len();
        if count > N {
            return None;
        }
        let at = |i: usize| vertices[i.min(count - 1)];
        let normals = std::array::from_fn(|i| {
            let d = vertices[(i.min(count - 1) + 1) % n] - at(i);
            Vec2::new(d.y, -d.x).normalize()
        });
        let offsets =
            normals.map(|n: Vec2| vertices.iter().map(|v| n.dot(v)).fold(f64::NEG_INFINITY, f64::max));
        Some(Polygon { vertices: std::array::from_fn(at), normals, offsets })
    }
}

impl<const N: usize> Support for Polygon<N> {
    /// The plane maximising `n·t − h` (found by index, so that the choice
    /// compiles to conditional moves: it is as good as random).
    #[inline(always)]
    fn facing(&self, t: Vec2) -> (Vec2, f64) {
        let mut best = 0;
        let mut best_gap = f64::NEG_INFINITY;
        for i in 0..N {
            let gap = self.normals[i].x * t.x + self.normals[i].y * t.y - self.offsets[i];
            best = if gap > best_gap { i } else { best };
            best_gap = if gap > best_gap { gap } else { best_gap };
        }
        (self.normals[best], self.offsets[best])
    }

    #[inline(always)]
    fn lowest(&self, w: Vec2) -> f64 {
        let mut low = f64::INFINITY;
        for v in &self.vertices {
            let d = w.x * v.x + w.y * v.y;
            low = if d < low { d } else { low };
        }
        low
    }
}

impl Support for Symmetric {
    /// The plane `(±n, h)` maximising `±n·t − h`.
    #[inline(always)]
    fn facing(&self, t: Vec2) -> (Vec2, f64) {
        let p = &self.0;
        let mut best = 0;
        let mut best_gap = f64::NEG_INFINITY;
        for i in 0..4 {
            let gap = (p.normals[i].x * t.x + p.normals[i].y * t.y).abs() - p.offsets[i];
            best = if gap > best_gap { i } else { best };
            best_gap = if gap > best_gap { gap } else { best_gap };
        }
        // The sign by its bit, not by a branch that would go either way.
        let n = p.normals[best];
        (n * 1f64.copysign(n.dot(&t)), p.offsets[best])
    }

    #[inline(always)]
    fn lowest(&self, w: Vec2) -> f64 {
        let mut high = 0.0f64;
        for v in &self.0.vertices {
            let d = (w.x * v.x + w.y * v.y).abs();
            high = if d > high { d } else { high };
        }
        -high
    }
}

impl Support for Cap {
    /// Towards `t` from the centre if that direction meets the arc, else the
    /// chord's normal.
    #[inline(always)]
    fn facing(&self, t: Vec2) -> (Vec2, f64) {
        let v = t - self.center;
        if cross(self.from - self.center, v) > 0.0 && cross(v, self.to - self.center) > 0.0 {
            let u = v.normalize();
            (u, u.dot(&self.center) + self.radius)
        } else {
            (self.normal, self.offset)
        }
    }

    /// The arc's point along `−w` if the arc has it, else an end.
    #[inline(always)]
    fn lowest(&self, w: Vec2) -> f64 {
        let (a, b) = (self.from - self.center, self.to - self.center);
        if cross(a, w) < 0.0 && cross(w, b) < 0.0 {
            w.dot(&self.center) - self.radius
        } else {
            w.dot(&self.from).min(w.dot(&self.to))
        }
    }
}

impl Hull {
    /// The hull of the shape with these boundary edges and spikes, when it is
    /// one of the forms.
    pub(crate) fn new(boundary: &[Edge], spikes: &[Edge]) -> Option<Hull> {
        if !boundary.iter().any(|e| matches!(e, Edge::Arc(a) if a.ccw)) {
            let vertices =
                convex_hull(boundary.iter().chain(spikes).flat_map(|e| [e.from(), e.to()]).collect());
            let n = vertices.len();
            let size = vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
            let symmetric = n.is_multiple_of(2)
                && (0..n / 2).all(|i| (vertices[i] + vertices[i + n / 2]).norm() <= 1e-12 * size);
            return match n {
                0..=2 => None,
                3 => Polygon::new(&vertices, n).map(Hull::Triangle),
                _ if symmetric => Polygon::new(&vertices, n / 2).map(|p| Hull::Symmetric(Symmetric(p))),
                _ => Polygon::new(&vertices, n).map(Hull::Polygon),
            };
        }
        // One counter-clockwise arc of at most a half turn, closed by its
        // chord or by a clockwise arc of at most a half turn that bulges
        // into the segment (its midpoint inside it).
        let ([Edge::Arc(outer), closing] | [closing, Edge::Arc(outer)]) = boundary else { return None };
        if !spikes.is_empty() || !outer.ccw || outer.sweep > std::f64::consts::PI {
            return None;
        }
        let d = outer.from - outer.to;
        let normal = Vec2::new(d.y, -d.x).normalize();
        let offset = normal.dot(&outer.from);
        let inside = match closing {
            Edge::Segment(_) => true,
            Edge::Arc(inner) => {
                let mid = inner.midpoint();
                !inner.ccw
                    && inner.sweep.abs() <= std::f64::consts::PI
                    && normal.dot(&mid) < offset
                    && (mid - outer.center).norm() < outer.radius
            }
            Edge::Spike(_) => false,
        };
        inside.then_some(Hull::Segment(Cap {
            center: outer.center,
            radius: outer.radius,
            from: outer.from,
            to: outer.to,
            normal,
            offset,
        }))
    }
}

/// Whether the hulls of `a` and of `b` (placed by `m`) are apart by at least
/// `tol` along the direction of either that faces the other's centroid; then
/// the shapes do not overlap. (One test per pair of forms, each compiled
/// apart; two triangles, the concave and spiked curved-triangle pairs,
/// inline in the caller.)
#[inline(always)]
pub(crate) fn hulls_apart(a: &Hull, b: &Hull, m: &Motion, tol: f64) -> bool {
    if let (Hull::Triangle(p), Hull::Triangle(q)) = (a, b) {
        return apart(p, q, m, tol);
    }
    hulls_apart_mixed(a, b, m, tol)
}

/// [`hulls_apart`] for the other pairs of forms, out of line (inlined,
/// their code slowed every caller down).
#[inline(never)]
fn hulls_apart_mixed(a: &Hull, b: &Hull, m: &Motion, tol: f64) -> bool {
    match a {
        Hull::Triangle(p) => apart_from(p, b, m, tol),
        Hull::Polygon(p) => apart_from(p, b, m, tol),
        Hull::Symmetric(p) => apart_from(p, b, m, tol),
        Hull::Segment(p) => apart_from(p, b, m, tol),
    }
}

#[inline(always)]
fn apart_from(a: &impl Support, b: &Hull, m: &Motion, tol: f64) -> bool {
    match b {
        Hull::Triangle(q) => apart(a, q, m, tol),
        Hull::Polygon(q) => apart(a, q, m, tol),
        Hull::Symmetric(q) => apart(a, q, m, tol),
        Hull::Segment(q) => apart(a, q, m, tol),
    }
}

#[inline(always)]
fn apart(a: &impl Support, b: &impl Support, m: &Motion, tol: f64) -> bool {
    // On a's direction n: b's points sit at n·(R v + t) = (Rᵀn)·v + n·t.
    let (n, h) = a.facing(m.offset);
    let gap_a = b.lowest(m.rotate_back(n)) + n.dot(&m.offset) - h;
    // On b's direction n (b's frame), turned into a's frame: a's points sit
    // at (R n)·(p − t).
    let (n, h) = b.facing(m.inverse().offset);
    let w = m.rotate(n);
    let gap_b = a.lowest(w) - w.dot(&m.offset) - h;
    // One branch for both (the first alone would mispredict as often).
    (gap_a >= tol) | (gap_b >= tol)
}

/// Counter-clockwise convex hull of points (Andrew's monotone chain),
/// without repeated or collinear vertices.
fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(points.len() + 1);
    // Lower chain left to right, then upper chain right to left.
    for &p in &points {
        push_turning_left(&mut hull, p, 2);
    }
    let lower = hull.len();
    for &p in points.iter().rev().skip(1) {
        push_turning_left(&mut hull, p, lower + 1);
    }
    hull.pop();
    hull
}

/// Appends `p` to a chain after dropping its last points while the chain,
/// still at least `keep` long, would not turn strictly left at them.
fn push_turning_left(chain: &mut Vec<Vec2>, p: Vec2, keep: usize) {
    while chain.len() >= keep {
        let (q, r) = (chain[chain.len() - 2], chain[chain.len() - 1]);
        if cross(r - q, p - r) > 0.0 {
            break;
        }
        chain.pop();
    }
    chain.push(p);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::{curved_triangle, fat_cross, moon, regular_polygon};
    use crate::properties::point_along;

    impl Hull {
        fn lowest(&self, w: Vec2) -> f64 {
            match self {
                Hull::Triangle(p) => p.lowest(w),
                Hull::Polygon(p) => p.lowest(w),
                Hull::Symmetric(p) => p.lowest(w),
                Hull::Segment(p) => p.lowest(w),
            }
        }
    }

    fn hull_of(s: &crate::Shape) -> Option<Hull> {
        let spikes: Vec<Edge> = s.spikes().iter().map(|g| Edge::Spike(*g)).collect();
        Hull::new(s.boundary(), &spikes)
    }

    #[test]
    fn hulls_of_the_families_contain_them() {
        for (shape, vertices) in [
            (curved_triangle(-0.3).unwrap(), Some(3)),
            (curved_triangle(-1.0).unwrap(), Some(3)),
            (regular_polygon(3).unwrap(), Some(3)),
            (regular_polygon(5).unwrap(), Some(5)),
            (regular_polygon(8).unwrap(), Some(8)),
            (fat_cross(0.3).unwrap(), Some(8)),
            (moon(-0.5).unwrap(), None),
            (moon(-0.9).unwrap(), None),
            (moon(0.0).unwrap(), None),
        ] {
            let hull = hull_of(&shape).unwrap();
            match (&hull, vertices) {
                (Hull::Triangle(_), Some(3)) | (Hull::Segment(_), None) => {}
                (Hull::Polygon(p), Some(n)) => {
                    let distinct = (0..8).filter(|&i| p.vertices[i] != p.vertices[(i + 1) % 8]).count();
                    assert_eq!(distinct, n, "{}", shape.label());
                }
                (Hull::Symmetric(Symmetric(p)), Some(n)) => {
                    let distinct = (0..4).filter(|&i| p.vertices[i] != p.vertices[(i + 1) % 4]).count();
                    assert_eq!(2 * distinct, n, "{}", shape.label());
                }
                _ => panic!("{}: {hull:?}", shape.label()),
            }
            // Every boundary point within the hull's support, in every
            // direction (the polygon's normals among them).
            let mut directions: Vec<Vec2> = (0..256)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 256.0;
                    Vec2::new(a.cos(), a.sin())
                })
                .collect();
            match &hull {
                Hull::Triangle(p) => directions.extend(p.normals),
                Hull::Polygon(p) => directions.extend(p.normals),
                Hull::Symmetric(Symmetric(p)) => directions.extend(p.normals.iter().flat_map(|&n| [n, -n])),
                Hull::Segment(_) => {}
            }
            for u in directions {
                let support = -hull.lowest(-u);
                for e in shape.edges() {
                    for k in 0..=64 {
                        let p = point_along(&e, k as f64 / 64.0);
                        assert!(u.dot(&p) <= support + 1e-14, "{}", shape.label());
                    }
                }
                // ... and the support is reached (to sampling).
                let reached = shape
                    .edges()
                    .flat_map(|e| (0..=4096).map(move |k| point_along(&e, k as f64 / 4096.0)))
                    .map(|p| u.dot(&p))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(reached >= support - 1e-6, "{}", shape.label());
            }
        }
        // Arcs bulging outward elsewhere: none.
        assert!(hull_of(&moon(0.5).unwrap()).is_none());
        assert!(hull_of(&curved_triangle(0.3).unwrap()).is_none());
    }

    #[test]
    fn facing_normal_separates_tips_apart() {
        // Two spiked triangles, one above the other, tip to tip with a gap.
        let s = curved_triangle(-1.0).unwrap();
        let h = hull_of(&s).unwrap();
        let top = -h.lowest(Vec2::new(0.0, -1.0));
        let bottom = h.lowest(Vec2::new(0.0, 1.0));
        let at = |dy: f64| Motion { cos: -1.0, sin: 0.0, offset: Vec2::new(0.0, dy) };
        // Rotated by a half turn, b's lowest point is its tip at −top.
        let touching = top - (-top);
        assert!(hulls_apart(&h, &h, &at(touching + 1e-9), 1e-12));
        assert!(!hulls_apart(&h, &h, &at(touching - 1e-9), 1e-12));
        assert!(bottom < 0.0);
    }

    #[test]
    fn crescents_apart_across_the_chord_and_the_arc() {
        // A crescent, and the same turned by a half turn below it, chord to
        // chord: apart exactly when the chords are.
        let s = moon(-0.5).unwrap();
        let h = hull_of(&s).unwrap();
        let chord = h.lowest(Vec2::new(0.0, 1.0)); // the chord's height
        let flip = |t: Vec2| Motion { cos: -1.0, sin: 0.0, offset: t };
        let below = 2.0 * chord; // b's chord at −chord + dy
        assert!(hulls_apart(&h, &h, &flip(Vec2::new(0.0, below - 1e-9)), 1e-12));
        assert!(!hulls_apart(&h, &h, &flip(Vec2::new(0.0, below + 1e-9)), 1e-12));
        // Side by side, arc to arc: apart with a gap, never when the hulls
        // meet.
        let Hull::Segment(Cap { radius, .. }) = h else { unreachable!() };
        let same = |x: f64| Motion { cos: 1.0, sin: 0.0, offset: Vec2::new(x, 0.0) };
        assert!(hulls_apart(&h, &h, &same(2.4 * radius), 1e-12));
        assert!(!hulls_apart(&h, &h, &same(2.0 * radius * (1.0 - 1e-9)), 1e-12));
    }
}
