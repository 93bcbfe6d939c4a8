//! The convex hull of a shape that has one with three vertices (the concave
//! and spiked curved triangles: the triangle of their tips), and a cheap
//! proof that two such shapes are apart.
//!
//! With no counter-clockwise arc, a shape lies in the convex hull of its
//! vertices and spike tips (an inward arc stays on the inner side of its
//! chord). Two shapes are apart when their hulls are, by at least the
//! touching tolerance, along an edge normal of either hull. Only the normal
//! of each triangle that faces the other's centroid most is tried: for the
//! equilateral triangles of the families and centroids within the sum of
//! circumradii it is the only one that can separate them, and any normal
//! that does is a proof. On the bench's uniform poses this settles about
//! half of the concave and spiked curved-triangle pairs, in place of the
//! edge-pair path. Larger hulls (an octagon, the octagon around a fat cross)
//! are left out: there the test costs more than it saves (measured).

use crate::convex::Motion;
use crate::edge::{Edge, Vec2, cross};

/// A triangle containing a shape: its vertices and its edges' outward unit
/// normals `n` with offsets `h` (`n·p ≤ h` over the triangle).
#[derive(Clone, Debug)]
pub(crate) struct Hull {
    vertices: [Vec2; 3],
    normals: [Vec2; 3],
    offsets: [f64; 3],
}

impl Hull {
    /// The hull of the shape with these boundary edges and spikes, when no
    /// boundary arc bulges outward and the hull is a triangle.
    pub(crate) fn new(boundary: &[Edge], spikes: &[Edge]) -> Option<Hull> {
        if boundary.iter().any(|e| matches!(e, Edge::Arc(a) if a.ccw)) {
            return None;
        }
        let points = convex_hull(boundary.iter().chain(spikes).flat_map(|e| [e.from(), e.to()]).collect());
        let vertices: [Vec2; 3] = points.try_into().ok()?;
        let normals = [0, 1, 2].map(|i| {
            let d = vertices[(i + 1) % 3] - vertices[i];
            Vec2::new(d.y, -d.x).normalize()
        });
        let offsets = normals.map(|n| vertices.iter().map(|v| n.dot(v)).fold(f64::NEG_INFINITY, f64::max));
        Some(Hull { vertices, normals, offsets })
    }

    /// The plane `(n, h)` maximising `n·t − h` (found by index, so that the
    /// choice compiles to conditional moves: it is as good as random).
    #[inline(always)]
    fn facing(&self, t: Vec2) -> (Vec2, f64) {
        let mut best = 0;
        let mut best_gap = f64::NEG_INFINITY;
        for i in 0..3 {
            let gap = self.normals[i].x * t.x + self.normals[i].y * t.y - self.offsets[i];
            best = if gap > best_gap { i } else { best };
            best_gap = if gap > best_gap { gap } else { best_gap };
        }
        (self.normals[best], self.offsets[best])
    }

    /// Smallest `w·v` over the vertices.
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

/// Whether the hulls of `a` and of `b` (placed by `m`) are apart by at least
/// `tol` along the normal of either that faces the other's centroid; then
/// the shapes do not overlap.
#[inline]
pub(crate) fn hulls_apart(a: &Hull, b: &Hull, m: &Motion, tol: f64) -> bool {
    // On a's normal n: b's points sit at n·(R v + t) = (Rᵀn)·v + n·t.
    let (n, h) = a.facing(m.t);
    let gap_a = b.lowest(m.rotate_back(n)) + n.dot(&m.t) - h;
    // On b's normal n (b's frame), turned into a's frame: a's points sit at
    // (R n)·(p − t).
    let (n, h) = b.facing(m.inverse().t);
    let w = Vec2::new(m.c * n.x - m.s * n.y, m.s * n.x + m.c * n.y);
    let gap_b = a.lowest(w) - w.dot(&m.t) - h;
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
    use crate::shape::point_along;

    fn hull_of(s: &crate::Shape) -> Option<Hull> {
        let spikes: Vec<Edge> = s.spikes().iter().map(|g| Edge::Spike(*g)).collect();
        Hull::new(s.boundary(), &spikes)
    }

    #[test]
    fn hulls_of_the_families_contain_them() {
        for shape in
            [curved_triangle(-0.3).unwrap(), curved_triangle(-1.0).unwrap(), regular_polygon(3).unwrap()]
        {
            let hull = hull_of(&shape).unwrap();
            for (&n, &h) in hull.normals.iter().zip(&hull.offsets) {
                for e in shape.edges() {
                    for k in 0..=64 {
                        let p = point_along(&e, k as f64 / 64.0);
                        assert!(n.dot(&p) <= h + 1e-15, "{}", shape.label());
                    }
                }
            }
        }
        // More vertices, or arcs bulging outward: none.
        assert!(hull_of(&fat_cross(0.3).unwrap()).is_none());
        assert!(hull_of(&regular_polygon(8).unwrap()).is_none());
        assert!(hull_of(&moon(-0.5).unwrap()).is_none());
        assert!(hull_of(&curved_triangle(0.3).unwrap()).is_none());
    }

    #[test]
    fn facing_normal_separates_tips_apart() {
        // Two spiked triangles, one above the other, tip to tip with a gap.
        let s = curved_triangle(-1.0).unwrap();
        let h = hull_of(&s).unwrap();
        let top = h.vertices.iter().map(|v| v.y).fold(f64::NEG_INFINITY, f64::max);
        let bottom = h.vertices.iter().map(|v| v.y).fold(f64::INFINITY, f64::min);
        let at = |dy: f64| Motion { c: -1.0, s: 0.0, t: Vec2::new(0.0, dy) };
        // Rotated by a half turn, b's lowest point is its tip at −top.
        let touching = top - (-top);
        assert!(hulls_apart(&h, &h, &at(touching + 1e-9), 1e-12));
        assert!(!hulls_apart(&h, &h, &at(touching - 1e-9), 1e-12));
        assert!(bottom < 0.0);
    }
}
