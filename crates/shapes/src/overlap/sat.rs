//! Convex polygons and their separating-axis overlap test.
//!
//! Two convex polygons are apart exactly when an edge normal `n` of one
//! separates them: `n·t ≥ h_a(n) + h_b(−n)` with `t` the offset of `b` and
//! `h` the support functions. Every support function is at least the
//! polygon's inradius about its own origin (the shape's centroid), so an
//! axis can only separate when `n·t − h_a(n)` reaches the other polygon's
//! inradius. For the near-contact poses that get past the circle tests
//! (`|t|` between the sums of inradii and circumradii) that leaves one or two
//! axes per polygon near the direction of `t`, and only those need the other
//! polygon's support; the rest cost one dot product each. Rectangles (the
//! pieces of the fat cross) also have closed-form supports, used by
//! [`super::rectangles`].

use super::fan::{fan_index, pseudo_angle_direction};
use super::rect::{Rect, as_rect};
use crate::edge::Vec2;
use crate::motion::Motion;

/// A convex polygon with counter-clockwise vertices, unit outward edge
/// normals and support offsets (`normal[i] · vertex[i]`).
#[derive(Clone, Debug)]
pub struct ConvexPolygon {
    vertices: Vec<Vec2>,
    normals: Vec<Vec2>,
    offsets: Vec<f64>,
    /// A lower bound of the support function over all directions (the
    /// inradius about the origin, less rounding), or −∞ when the origin is
    /// not inside.
    support_floor: f64,
    /// Smallest support offset.
    lowest_offset: f64,
    /// For `fan.len()` equally spaced pseudo-angles of directions, the
    /// normal closest to each: where the search for the normal closest to a
    /// direction starts.
    fan: Vec<u32>,
    /// The same polygon as a rectangle, when it is one.
    pub(crate) rect: Option<Rect>,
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
        let offsets: Vec<f64> = (0..n).map(|i| normals[i].dot(&vertices[i])).collect();
        let center = vertices.iter().sum::<Vec2>() / n as f64;
        let radius = vertices.iter().map(|v| (v - center).norm()).fold(0.0, f64::max);
        let size = vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let lowest = offsets.iter().copied().fold(f64::INFINITY, f64::min);
        // Rounding of the supports computed per call is a few ulps of the
        // size; the floor stays well below that.
        let support_floor = if lowest > 0.0 { lowest - 1e-12 * size } else { f64::NEG_INFINITY };
        let rect = as_rect(&vertices);
        let fan = normal_fan(&normals, (32 * n).next_power_of_two());
        ConvexPolygon {
            vertices,
            normals,
            offsets,
            support_floor,
            lowest_offset: lowest,
            fan,
            rect,
            center,
            radius,
        }
    }

    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Index of a normal with the largest dot product with `d`: from the
    /// fan's guess, uphill (`n_i·d` is unimodal around a convex polygon).
    /// Returns the index, its dot product, and those of the next and the
    /// previous normal.
    #[inline(always)]
    fn closest_normal(&self, d: Vec2) -> (usize, f64, f64, f64) {
        let n = self.normals.len();
        let steps = self.fan.len();
        let k = fan_index(d, steps);
        let mut i = self.fan[k] as usize;
        let dot = |i: usize| self.normals[i].dot(&d);
        let mut best = dot(i);
        for _ in 0..n {
            let j = if i + 1 == n { 0 } else { i + 1 };
            let h = if i == 0 { n - 1 } else { i - 1 };
            let (dj, dh) = (dot(j), dot(h));
            if dj > best {
                (i, best) = (j, dj);
            } else if dh > best {
                (i, best) = (h, dh);
            } else {
                return (i, best, dj, dh);
            }
        }
        let (j, h) = ((i + 1) % n, (i + n - 1) % n);
        (i, best, dot(j), dot(h))
    }
}

/// For each of `steps` equally spaced pseudo-angles, the index of the normal
/// with the largest dot product with that direction (the last such index on
/// ties). The directions turn counter-clockwise and so do the normals, so
/// the best index only moves forward: one sweep, O(steps + n).
fn normal_fan(normals: &[Vec2], steps: usize) -> Vec<u32> {
    let n = normals.len();
    if n == 0 {
        return vec![0; steps];
    }
    let dot = |i: usize, d: Vec2| normals[i].dot(&d);
    let first = pseudo_angle_direction(0.0);
    let mut best = (0..n).max_by(|&i, &j| dot(i, first).total_cmp(&dot(j, first))).unwrap_or(0);
    (0..steps)
        .map(|k| {
            let d = pseudo_angle_direction(4.0 * k as f64 / steps as f64);
            let mut moves = 0;
            loop {
                let next = if best + 1 == n { 0 } else { best + 1 };
                let (here, there) = (dot(best, d), dot(next, d));
                // Forward while the next is better, or as good and later.
                if moves < n && (there > here || (there == here && next > best)) {
                    best = next;
                    moves += 1;
                } else {
                    break;
                }
            }
            best as u32
        })
        .collect()
}

/// Whether the polygons' interiors overlap by more than `tol`: true exactly
/// when no edge normal of either separates them with a gap above `−tol`.
/// `m` places `b` in `a`'s frame.
#[inline]
pub(crate) fn sat_overlap(a: &ConvexPolygon, b: &ConvexPolygon, m: &Motion, tol: f64) -> bool {
    // Axes of a: b rotated by (c, s), offset by m.offset.
    if separated_on_own_axes(a, b, m.cos, m.sin, m.offset, tol) {
        return false;
    }
    // Axes of b: a in b's frame.
    let inv = m.inverse();
    !separated_on_own_axes(b, a, inv.cos, inv.sin, inv.offset, tol)
}

/// Whether some edge normal `n` of `p` separates `q` placed by `(c, s, t)`:
/// `n·t + min_j n·(R q_j) ≥ offset − tol`. The minimum is at most `−floor`
/// of `q`, so an axis can only separate when `n·t − offset ≥ floor − tol`,
/// hence only when `n·t ≥ lowest offset + floor − tol`: those axes form one
/// run of consecutive normals around the one closest to `t`, and only they
/// are looked at.
#[inline(always)]
fn separated_on_own_axes(p: &ConvexPolygon, q: &ConvexPolygon, c: f64, s: f64, t: Vec2, tol: f64) -> bool {
    let cut = q.support_floor - tol;
    let reach = p.lowest_offset + cut;
    let n = p.normals.len();
    let separates = |i: usize, nt: f64| {
        let g = nt - p.offsets[i];
        if g < cut {
            return false;
        }
        // n·(R v) = (Rᵀ n)·v
        let nv = p.normals[i];
        let w = Vec2::new(c * nv.x + s * nv.y, c * nv.y - s * nv.x);
        let mut lowest = f64::INFINITY;
        for v in &q.vertices {
            let d = w.x * v.x + w.y * v.y;
            lowest = if d < lowest { d } else { lowest };
        }
        lowest + g >= -tol
    };
    let (top, nt, nt_next, nt_prev) = p.closest_normal(t);
    if nt < reach {
        return false;
    }
    if separates(top, nt) {
        return true;
    }
    // The run of normals with n·t ≥ reach, forward then backward from `top`
    // (the first step each way reuses the dot products of the search).
    let mut seen = 1;
    let (mut i, mut nt) = (top, nt_next);
    while seen < n && nt >= reach {
        i = if i + 1 == n { 0 } else { i + 1 };
        if separates(i, nt) {
            return true;
        }
        seen += 1;
        let j = if i + 1 == n { 0 } else { i + 1 };
        nt = p.normals[j].dot(&t);
    }
    let (mut i, mut nt) = (top, nt_prev);
    while seen < n && nt >= reach {
        i = if i == 0 { n - 1 } else { i - 1 };
        if separates(i, nt) {
            return true;
        }
        seen += 1;
        let h = if i == 0 { n - 1 } else { i - 1 };
        nt = p.normals[h].dot(&t);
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
        let m = Motion { cos: 1.0, sin: 0.0, offset: Vec2::new(2.0, 0.3) };
        assert!(!sat_overlap(&a, &a, &m, 1e-12));
        let m = Motion { cos: 1.0, sin: 0.0, offset: Vec2::new(2.0 - 1e-9, 0.3) };
        assert!(sat_overlap(&a, &a, &m, 1e-12));
    }

    #[test]
    fn rotated_square_corner_into_face() {
        let a = square();
        let (s, c) = std::f64::consts::FRAC_PI_4.sin_cos();
        let reach = 1.0 + 2f64.sqrt();
        let m = Motion { cos: c, sin: s, offset: Vec2::new(reach + 1e-9, 0.0) };
        assert!(!sat_overlap(&a, &a, &m, 1e-12));
        let m = Motion { cos: c, sin: s, offset: Vec2::new(reach - 1e-9, 0.0) };
        assert!(sat_overlap(&a, &a, &m, 1e-12));
    }

    #[test]
    fn normal_fan_matches_a_full_scan() {
        let polygons = (3..=40).map(|n| {
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * i as f64 / n as f64;
                    Vec2::new(a.cos(), a.sin())
                })
                .collect::<Vec<_>>()
        });
        let arm = [(-1.0, -0.3), (1.0, -0.3), (1.0, 0.3), (-1.0, 0.3)].map(|(x, y)| Vec2::new(x, y));
        let square = square().vertices().to_vec();
        for vertices in polygons.chain([arm.to_vec(), square]) {
            let poly = ConvexPolygon::new(vertices);
            let n = poly.normals.len();
            let steps = (32 * n).next_power_of_two();
            for (k, &entry) in poly.fan.iter().enumerate() {
                let d = pseudo_angle_direction(4.0 * k as f64 / steps as f64);
                let scan = (0..n)
                    .max_by(|&i, &j| poly.normals[i].dot(&d).total_cmp(&poly.normals[j].dot(&d)))
                    .unwrap();
                assert_eq!(entry as usize, scan, "n = {n}, k = {k}");
            }
        }
    }

    #[test]
    fn closest_normal_matches_a_full_scan() {
        for n in [3, 4, 5, 8, 13] {
            let poly = ConvexPolygon::new(
                (0..n)
                    .map(|i| {
                        let a = 0.3 + std::f64::consts::TAU * i as f64 / n as f64;
                        Vec2::new(a.cos(), 0.7 * a.sin())
                    })
                    .collect(),
            );
            for k in 0..997 {
                let a = std::f64::consts::TAU * k as f64 / 997.0;
                let d = Vec2::new(a.cos(), a.sin()) * (0.5 + k as f64 / 997.0);
                let best = poly.normals.iter().map(|m| m.dot(&d)).fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(poly.closest_normal(d).1, best, "n = {n}, k = {k}");
                let (i, _, next, prev) = poly.closest_normal(d);
                assert_eq!(next, poly.normals[(i + 1) % n].dot(&d));
                assert_eq!(prev, poly.normals[(i + n - 1) % n].dot(&d));
            }
        }
    }
}
