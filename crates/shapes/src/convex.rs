//! Convex polygons and their separating-axis overlap test.
//!
//! For each axis (an edge normal of either polygon) the test needs the other
//! polygon's smallest projection. Edge normals of a convex polygon are sorted
//! by angle, so as the axis turns, the vertex attaining that minimum only
//! moves forward: one full scan finds the first, and a forward walk finds the
//! rest, for `O(n + m)` dot products per test instead of `O(n·m)`.

use crate::edge::Vec2;

/// A convex polygon with counter-clockwise vertices, unit outward edge
/// normals and support offsets (`normal[i] · vertex[i]`).
#[derive(Clone, Debug)]
pub struct ConvexPolygon {
    vertices: Vec<Vec2>,
    normals: Vec<Vec2>,
    offsets: Vec<f64>,
    /// Centre of a circle containing the polygon.
    pub(crate) center: Vec2,
    /// Radius of that circle.
    pub(crate) radius: f64,
}

impl ConvexPolygon {
    /// Builds the polygon from counter-clockwise vertices.
    pub fn new(vertices: Vec<Vec2>) -> ConvexPolygon {
        let n = vertices.len();
        let normals: Vec<Vec2> = (0..n)
            .map(|i| {
                let d = vertices[(i + 1) % n] - vertices[i];
                Vec2::new(d.y, -d.x).normalize()
            })
            .collect();
        let offsets = (0..n).map(|i| normals[i].dot(&vertices[i])).collect();
        let center = vertices.iter().sum::<Vec2>() / n as f64;
        let radius = vertices.iter().map(|v| (v - center).norm()).fold(0.0, f64::max);
        ConvexPolygon { vertices, normals, offsets, center, radius }
    }

    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }
}

/// Rotation `[c −s; s c]` and translation `t`: the pose of one body in the
/// frame of another.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Motion {
    pub c: f64,
    pub s: f64,
    pub t: Vec2,
}

impl Motion {
    #[inline(always)]
    pub fn apply(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.c * p.x - self.s * p.y + self.t.x, self.s * p.x + self.c * p.y + self.t.y)
    }
    /// Rotates by the inverse rotation.
    #[inline(always)]
    pub fn rotate_back(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.c * p.x + self.s * p.y, -self.s * p.x + self.c * p.y)
    }
    /// The inverse motion.
    #[inline(always)]
    pub fn inverse(&self) -> Motion {
        let t = self.rotate_back(-self.t);
        Motion { c: self.c, s: -self.s, t }
    }
}

/// Whether the polygons' interiors overlap by more than `tol`: true exactly
/// when no edge normal of either separates them with a gap above `−tol`.
/// `m` places `b` in `a`'s frame.
#[inline]
pub(crate) fn sat_overlap(a: &ConvexPolygon, b: &ConvexPolygon, m: &Motion, tol: f64) -> bool {
    // Axes of a: b's vertices, rotated into a's frame, offset by m.t.
    if separated_on_own_axes(a, b, m.c, m.s, m.t, tol) {
        return false;
    }
    // Axes of b: a's vertices in b's frame.
    let inv = m.inverse();
    !separated_on_own_axes(b, a, inv.c, inv.s, inv.t, tol)
}

/// Whether some edge normal of `p` separates `q` placed by `(c, s, t)`.
#[inline(always)]
fn separated_on_own_axes(p: &ConvexPolygon, q: &ConvexPolygon, c: f64, s: f64, t: Vec2, tol: f64) -> bool {
    let qv = &q.vertices;
    let m = qv.len();
    let place = |v: Vec2| Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y);
    // First axis: full scan for q's vertex with the smallest projection.
    let n0 = p.normals[0];
    let mut j = 0;
    let mut best = n0.dot(&place(qv[0]));
    for (k, v) in qv.iter().enumerate().skip(1) {
        let d = n0.dot(&place(*v));
        if d < best {
            best = d;
            j = k;
        }
    }
    if best + n0.dot(&t) >= p.offsets[0] - tol {
        return true;
    }
    for i in 1..p.normals.len() {
        let n = p.normals[i];
        let mut cur = n.dot(&place(qv[j]));
        loop {
            let nj = if j + 1 == m { 0 } else { j + 1 };
            let d = n.dot(&place(qv[nj]));
            if d < cur {
                cur = d;
                j = nj;
            } else {
                break;
            }
        }
        if cur + n.dot(&t) >= p.offsets[i] - tol {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> ConvexPolygon {
        ConvexPolygon::new(vec![
            Vec2::new(-1.0, -1.0),
            Vec2::new(1.0, -1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(-1.0, 1.0),
        ])
    }

    #[test]
    fn squares_touching_face_to_face_do_not_overlap() {
        let a = square();
        assert_eq!(a.vertices().len(), 4);
        let m = Motion { c: 1.0, s: 0.0, t: Vec2::new(2.0, 0.3) };
        assert!(!sat_overlap(&a, &a, &m, 1e-12));
        let m = Motion { c: 1.0, s: 0.0, t: Vec2::new(2.0 - 1e-9, 0.3) };
        assert!(sat_overlap(&a, &a, &m, 1e-12));
    }

    #[test]
    fn rotated_square_corner_into_face() {
        let a = square();
        let (s, c) = std::f64::consts::FRAC_PI_4.sin_cos();
        let reach = 1.0 + 2f64.sqrt();
        let m = Motion { c, s, t: Vec2::new(reach + 1e-9, 0.0) };
        assert!(!sat_overlap(&a, &a, &m, 1e-12));
        let m = Motion { c, s, t: Vec2::new(reach - 1e-9, 0.0) };
        assert!(sat_overlap(&a, &a, &m, 1e-12));
    }
}
