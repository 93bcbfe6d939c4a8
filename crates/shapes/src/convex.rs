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
//! [`rect_rect_overlap`].

use crate::edge::{Vec2, cross};

/// A rectangle: centre, unit axis `u` (the other axis is `u` turned by a
/// right angle) and half extents along `u` and along the other axis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub center: Vec2,
    pub u: Vec2,
    pub half: Vec2,
}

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
        let steps = (32 * n).next_power_of_two();
        let fan = (0..steps)
            .map(|k| {
                let d = pseudo_angle_direction(4.0 * k as f64 / steps as f64);
                (0..n).max_by(|&i, &j| normals[i].dot(&d).total_cmp(&normals[j].dot(&d))).unwrap_or(0) as u32
            })
            .collect();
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

/// 2^52: added to a non-negative number below 2^51, it leaves the nearest
/// integer in the low bits of the sum.
const ROUNDER: f64 = 4_503_599_627_370_496.0;

/// The entry of a fan of `steps` (a power of two) equally spaced
/// pseudo-angles nearest to the direction `d`: by adding 2^52, which rounds
/// to an integer in the low bits; a pseudo-angle close to 4 wraps to 0.
#[inline(always)]
pub(crate) fn fan_index(d: Vec2, steps: usize) -> usize {
    ((pseudo_angle(d) * (steps as f64 * 0.25) + ROUNDER).to_bits() as usize) & (steps - 1)
}

/// A monotone stand-in for the polar angle of `d`, in `[0, 4)`: quarter
/// turns counted by the integer part, `y/(|x| + |y|)` within them.
#[inline(always)]
fn pseudo_angle(d: Vec2) -> f64 {
    let r = d.y / (d.x.abs() + d.y.abs());
    if d.x < 0.0 {
        2.0 - r
    } else if d.y < 0.0 {
        4.0 + r
    } else {
        r
    }
}

/// A direction with the given pseudo-angle (the inverse of [`pseudo_angle`]).
pub(crate) fn pseudo_angle_direction(p: f64) -> Vec2 {
    match p {
        p if p < 1.0 => Vec2::new(1.0 - p, p),
        p if p < 2.0 => Vec2::new(1.0 - p, 2.0 - p),
        p if p < 3.0 => Vec2::new(p - 3.0, 2.0 - p),
        p => Vec2::new(p - 3.0, p - 4.0),
    }
}

/// The rectangle with these counter-clockwise vertices, if they form one
/// (to rounding of unit-size coordinates).
fn as_rect(v: &[Vec2]) -> Option<Rect> {
    if v.len() != 4 {
        return None;
    }
    let e0 = v[1] - v[0];
    let e1 = v[2] - v[1];
    let scale = e0.norm_squared() + e1.norm_squared();
    let opposite = (v[2] - v[3] - e0).norm_squared() + (v[3] - v[0] - e1).norm_squared();
    if e0.dot(&e1).abs() > 1e-14 * scale || opposite > 1e-28 * scale {
        return None;
    }
    let center = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    Some(Rect { center, u: e0.normalize(), half: Vec2::new(0.5 * e0.norm(), 0.5 * e1.norm()) })
}

/// Two rectangles sharing one centre and one pair of axes (the fat cross's
/// arms): each piece pair is four closed-form axis tests on projections that
/// all pairs share.
#[derive(Clone, Debug)]
pub(crate) struct RectStar {
    center: Vec2,
    u: Vec2,
    /// Half extents of each rectangle along `u` and along `u` turned left.
    halves: [Vec2; 2],
}

impl RectStar {
    /// The star of these pieces, if they are two rectangles about the same
    /// centre with axes along the first one's (to rounding).
    pub(crate) fn new(pieces: &[ConvexPolygon]) -> Option<RectStar> {
        if pieces.len() != 2 {
            return None;
        }
        let first = pieces[0].rect?;
        let size = pieces.iter().map(|p| p.radius + p.center.norm()).fold(0.0, f64::max);
        let v0 = Vec2::new(-first.u.y, first.u.x);
        let mut halves = Vec::new();
        for p in pieces {
            let r = p.rect?;
            if (r.center - first.center).norm() > 1e-14 * size {
                return None;
            }
            let (along, across) = (r.u.dot(&first.u).abs(), r.u.dot(&v0).abs());
            if (along - 1.0).abs() <= 1e-14 && across <= 1e-14 {
                halves.push(r.half);
            } else if (across - 1.0).abs() <= 1e-14 && along <= 1e-14 {
                halves.push(Vec2::new(r.half.y, r.half.x));
            } else {
                return None;
            }
        }
        Some(RectStar { center: first.center, u: first.u, halves: [halves[0], halves[1]] })
    }

    /// Whether `p` lies inside one of the rectangles by more than `tol` on
    /// both axes (then more than `tol` from the union's boundary).
    #[inline(always)]
    pub(crate) fn contains_deep(&self, p: Vec2, tol: f64) -> bool {
        let d = p - self.center;
        let x = d.dot(&self.u).abs() + tol;
        let y = cross(self.u, d).abs() + tol;
        let [p0, p1] = self.halves;
        (x < p0.x && y < p0.y) | (x < p1.x && y < p1.y)
    }
}

/// Whether some rectangle of `a` overlaps some rectangle of `b` (placed by
/// `m`) by more than `tol`: [`rect_rect_overlap`] with the projections of the
/// centre offset and the axis angles computed once.
#[inline]
pub(crate) fn rect_star_overlap(a: &RectStar, b: &RectStar, m: &Motion, tol: f64) -> bool {
    let d = m.apply(b.center) - a.center;
    let (ua, va) = (a.u, Vec2::new(-a.u.y, a.u.x));
    let ub = m.rotate(b.u);
    let vb = Vec2::new(-ub.y, ub.x);
    let ac = ua.dot(&ub).abs();
    let as_ = va.dot(&ub).abs();
    let (dx, dy) = (d.dot(&ua).abs() + tol, d.dot(&va).abs() + tol);
    let (ex, ey) = (d.dot(&ub).abs() + tol, d.dot(&vb).abs() + tol);
    let pair = |p: Vec2, q: Vec2| {
        (dx < p.x + q.x * ac + q.y * as_)
            & (dy < p.y + q.x * as_ + q.y * ac)
            & (ex < q.x + p.x * ac + p.y * as_)
            & (ey < q.y + p.x * as_ + p.y * ac)
    };
    let [p0, p1] = a.halves;
    let [q0, q1] = b.halves;
    pair(p0, q0) | pair(p0, q1) | pair(p1, q0) | pair(p1, q1)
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
    /// A random motion for tests: offset uniform over the disk of radius
    /// `reach`, angle uniform.
    #[cfg(test)]
    pub(crate) fn random_within(rng: &mut impl rand::Rng, reach: f64) -> Motion {
        use std::f64::consts::TAU;
        let (r, phi, theta) =
            (reach * rng.random::<f64>().sqrt(), TAU * rng.random::<f64>(), TAU * rng.random::<f64>());
        Motion { c: theta.cos(), s: theta.sin(), t: Vec2::new(r * phi.cos(), r * phi.sin()) }
    }
    #[inline(always)]
    pub fn apply(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.c * p.x - self.s * p.y + self.t.x, self.s * p.x + self.c * p.y + self.t.y)
    }
    /// Rotates by the rotation (no translation).
    #[inline(always)]
    pub fn rotate(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.c * p.x - self.s * p.y, self.s * p.x + self.c * p.y)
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
    // Axes of a: b rotated by (c, s), offset by m.t.
    if separated_on_own_axes(a, b, m.c, m.s, m.t, tol) {
        return false;
    }
    // Axes of b: a in b's frame.
    let inv = m.inverse();
    !separated_on_own_axes(b, a, inv.c, inv.s, inv.t, tol)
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

/// Closed-form separating axes for two rectangles, `m` placing `q` in `p`'s
/// frame: apart when the centre offset projected on an axis of either reaches
/// the sum of their half widths along it, less `tol`.
#[inline(always)]
pub(crate) fn rect_rect_overlap(p: &Rect, q: &Rect, m: &Motion, tol: f64) -> bool {
    let d = m.apply(q.center) - p.center;
    let uq = m.rotate(q.u);
    let (up, vp) = (p.u, Vec2::new(-p.u.y, p.u.x));
    let vq = Vec2::new(-uq.y, uq.x);
    // |cos| and |sin| of the angle between the rectangles' axes.
    let ac = up.dot(&uq).abs();
    let as_ = vp.dot(&uq).abs();
    let apart_p = (d.dot(&up).abs() >= p.half.x + q.half.x * ac + q.half.y * as_ - tol)
        | (d.dot(&vp).abs() >= p.half.y + q.half.x * as_ + q.half.y * ac - tol);
    let apart_q = (d.dot(&uq).abs() >= q.half.x + p.half.x * ac + p.half.y * as_ - tol)
        | (d.dot(&vq).abs() >= q.half.y + p.half.x * as_ + p.half.y * ac - tol);
    !(apart_p | apart_q)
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

    #[test]
    fn pseudo_angle_is_monotone_and_inverted() {
        let mut last = -1.0;
        for k in 0..1000 {
            let a = std::f64::consts::TAU * k as f64 / 1000.0;
            let p = pseudo_angle(Vec2::new(a.cos(), a.sin()));
            assert!((0.0..4.0).contains(&p) && p > last, "{k}: {p}");
            last = p;
            let d = pseudo_angle_direction(p);
            assert!((pseudo_angle(d) - p).abs() < 1e-12, "{k}");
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
