//! Convex shapes bounded by segments and arcs: overlap from support
//! functions.
//!
//! The support function of a convex shape made of segments and arcs is, over
//! each range of outward normal directions, that of one *feature*: a vertex
//! (`p·u`) or an arc (`c·u + r`). For `a` and `b` placed at `t` with rotation
//! `R`, the gap between them along a unit direction `u` is
//! `f(u) = (t + R p_b − p_a)·u − r_a − r_b` for the features active at `u`
//! in `a` and at `−Rᵀu` in `b`, and they are apart (by the same rule as the
//! polygons' separating axes) when `max_u f(u) ≥ −tol`. Over one range where
//! both features stay the same, the largest `w·u` is `|w|` if `w` points into
//! the range and the larger end value otherwise. Since every support is at
//! least the inradius, `f(u) ≤ u·t − floor_a − floor_b`, so only directions
//! within the cone `u·t ≥ floor_a + floor_b − tol` need looking at: the walk
//! goes through the merged feature ranges of both shapes across that cone.

use crate::edge::{Edge, Vec2, cross};
use crate::motion::Motion;

/// One support feature: a point `p` and radius `r` (zero for a vertex),
/// active for outward normals from `start` (unit) to the next feature's.
#[derive(Clone, Copy, Debug)]
struct Feature {
    p: Vec2,
    r: f64,
    start: Vec2,
}

/// A convex shape as its support features, counter-clockwise, each spanning
/// at most a quarter turn of normals.
#[derive(Clone, Debug)]
pub(crate) struct ConvexArcs {
    /// The features, followed by a copy of the first (so that the next
    /// start of the last one is at hand).
    features: Vec<Feature>,
    /// For equally spaced pseudo-angles, a feature whose range holds that
    /// direction or is next to it.
    fan: Vec<u16>,
    /// A lower bound of the support function over all directions.
    floor: f64,
}

fn angle_between(u: Vec2, v: Vec2) -> f64 {
    cross(u, v).atan2(u.dot(&v)).rem_euclid(std::f64::consts::TAU)
}

fn rotate(u: Vec2, angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * u.x - s * u.y, s * u.x + c * u.y)
}

/// The direction of the `s`-th of `steps` equally spaced pseudo-angles.
fn fan_direction(s: usize, steps: usize) -> Vec2 {
    super::fan::pseudo_angle_direction(4.0 * s as f64 / steps as f64).normalize()
}

/// For each of `steps` equally spaced pseudo-angles, the feature whose range,
/// measured from its start, holds that direction (the one whose start is the
/// nearest behind it, counter-clockwise). The directions and the features'
/// starts both turn counter-clockwise, so the feature only moves forward:
/// one sweep, O(steps + features).
fn feature_fan(features: &[Feature], steps: usize) -> Vec<u16> {
    let k = features.len();
    let behind = |i: usize, d: Vec2| angle_between(features[i].start, d);
    let first = fan_direction(0, steps);
    let mut best = (0..k).min_by(|&i, &j| behind(i, first).total_cmp(&behind(j, first))).unwrap_or(0);
    (0..steps)
        .map(|s| {
            let d = fan_direction(s, steps);
            for _ in 0..k {
                let next = if best + 1 == k { 0 } else { best + 1 };
                if behind(next, d) < behind(best, d) {
                    best = next;
                } else {
                    break;
                }
            }
            best as u16
        })
        .collect()
}

impl ConvexArcs {
    /// The features of a convex counter-clockwise boundary (segments and
    /// counter-clockwise arcs) whose inradius about the origin is `inradius`.
    pub(crate) fn new(boundary: &[Edge], inradius: f64) -> Option<ConvexArcs> {
        let n = boundary.len();
        let normals = |e: &Edge| -> Option<(Vec2, Vec2)> {
            match e {
                Edge::Segment(s) => {
                    let d = (s.to - s.from).normalize();
                    Some((Vec2::new(d.y, -d.x), Vec2::new(d.y, -d.x)))
                }
                Edge::Arc(a) if a.ccw => Some(((a.from - a.center) / a.radius, (a.to - a.center) / a.radius)),
                _ => None,
            }
        };
        // (point, radius, start normal, end normal) in boundary order.
        let mut raw: Vec<(Vec2, f64, Vec2, Vec2)> = Vec::new();
        for i in 0..n {
            let e = &boundary[i];
            let (s0, s1) = normals(e)?;
            if let Edge::Arc(a) = e {
                raw.push((a.center, a.radius, s0, s1));
            }
            let (next0, _) = normals(&boundary[(i + 1) % n])?;
            raw.push((e.to(), 0.0, s1, next0));
        }
        let mut features = Vec::new();
        let mut total = 0.0;
        for (p, r, s0, s1) in raw {
            let span = angle_between(s0, s1);
            // A range of (nearly) a full turn means a zero one read the
            // wrong way round (smooth joints).
            let span = if span > 6.0 { 0.0 } else { span };
            total += span;
            if span <= 1e-12 {
                continue;
            }
            let pieces = (span / std::f64::consts::FRAC_PI_2).ceil() as usize;
            for k in 0..pieces {
                let start = if k == 0 { s0 } else { rotate(s0, span * k as f64 / pieces as f64) };
                features.push(Feature { p, r, start });
            }
        }
        if features.len() < 2
            || (total - std::f64::consts::TAU).abs() > 1e-9
            || features.len() > u16::MAX as usize
        {
            return None;
        }
        let fan = feature_fan(&features, (32 * features.len()).next_power_of_two());
        features.push(features[0]);
        let size = boundary.iter().map(|e| e.max_distance_from_origin()).fold(0.0, f64::max);
        Some(ConvexArcs { features, fan, floor: inradius - 1e-12 * size })
    }

    fn len(&self) -> usize {
        self.features.len() - 1
    }

    /// The feature active for the unit direction `u`, with `rot` turning
    /// this shape's frame into the frame `u` is given in.
    #[inline(always)]
    fn locate(&self, u: Vec2, rot: impl Fn(Vec2) -> Vec2) -> usize {
        let k = self.len();
        let steps = self.fan.len();
        let mut i = super::fan::fan_index(u, steps);
        i = self.fan[i] as usize;
        // Back while u is before the start, forward while past the end.
        for _ in 0..k {
            if cross(rot(self.features[i].start), u) < 0.0 {
                i = if i == 0 { k - 1 } else { i - 1 };
            } else if cross(rot(self.features[i + 1].start), u) >= 0.0 {
                i = if i + 1 == k { 0 } else { i + 1 };
            } else {
                break;
            }
        }
        i
    }
}

/// Whether the convex shapes `a` and `b` (placed by `m`) overlap by more
/// than `tol`.
pub(crate) fn convex_arcs_overlap(a: &ConvexArcs, b: &ConvexArcs, m: &Motion, tol: f64) -> bool {
    let t = m.offset;
    let d = t.norm();
    if d == 0.0 {
        return true;
    }
    // b's normal ranges as seen in a's frame: u with −Rᵀu in the range.
    let b_dir = |v: Vec2| -m.rotate(v);
    let dir = t / d;
    let reach = (a.floor + b.floor - tol) / d;
    let (ka, kb) = (a.len(), b.len());
    // The cone of directions that can separate, from `lo` to `end`; the
    // whole turn when it is that wide.
    let (mut lo, end, mut budget) = if reach > 0.0 {
        let cos = reach.min(1.0);
        let sin = (1.0 - cos * cos).sqrt();
        let lo = Vec2::new(cos * dir.x + sin * dir.y, cos * dir.y - sin * dir.x);
        let end = Vec2::new(cos * dir.x - sin * dir.y, cos * dir.y + sin * dir.x);
        (lo, Some(end), ka + kb + 2)
    } else {
        (dir, None, ka + kb + 2)
    };
    let mut i = a.locate(lo, |v| v);
    let mut j = b.locate(-Vec2::new(m.cos * lo.x + m.sin * lo.y, -m.sin * lo.x + m.cos * lo.y), |v| v);
    loop {
        let fa = &a.features[i];
        let fb = &b.features[j];
        let a_next = a.features[i + 1].start;
        let b_next = b_dir(b.features[j + 1].start);
        // Which range ends first; the selects below compile without
        // branches (these outcomes are as good as random).
        let a_first = cross(a_next, b_next) >= 0.0;
        let mut hi =
            Vec2::new(if a_first { a_next.x } else { b_next.x }, if a_first { a_next.y } else { b_next.y });
        budget -= 1;
        let mut last = budget == 0;
        if let Some(end) = end {
            let past = cross(end, hi) >= 0.0;
            hi = Vec2::new(if past { end.x } else { hi.x }, if past { end.y } else { hi.y });
            last |= past;
        }
        // Largest gap over directions from lo to hi.
        let w = t + m.rotate(fb.p) - fa.p;
        let inside = (cross(lo, w) >= 0.0) & (cross(w, hi) >= 0.0) & (w.dot(&(lo + hi)) >= 0.0);
        let (wl, wh) = (w.dot(&lo), w.dot(&hi));
        let ends = if wl > wh { wl } else { wh };
        let best = if inside { w.norm() } else { ends };
        if best - fa.r - fb.r >= -tol {
            return false;
        }
        if last {
            return true;
        }
        let (ni, nj) = (i + a_first as usize, j + !a_first as usize);
        i = if ni == ka { 0 } else { ni };
        j = if nj == kb { 0 } else { nj };
        lo = hi;
    }
}

#[cfg(test)]
mod tests {
    use crate::edge::Vec2;
    use crate::families::{INV_SQRT3, curved_triangle, regular_polygon};
    use crate::motion::Motion;
    use crate::overlap::general::edge_pairs_overlap;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn feature_fan_matches_a_full_scan() {
        let shapes = [
            curved_triangle(0.3).unwrap(),
            curved_triangle(INV_SQRT3).unwrap(),
            curved_triangle(1.0).unwrap(),
            regular_polygon(8).unwrap(),
            regular_polygon(37).unwrap(),
        ];
        for shape in &shapes {
            let arcs = super::ConvexArcs::new(shape.boundary(), shape.inradius()).unwrap();
            let features = &arcs.features[..arcs.len()];
            let steps = arcs.fan.len();
            for (s, &entry) in arcs.fan.iter().enumerate() {
                let d = super::fan_direction(s, steps);
                let behind = |i: usize| super::angle_between(features[i].start, d);
                let scan = (0..features.len()).min_by(|&i, &j| behind(i).total_cmp(&behind(j))).unwrap();
                assert_eq!(entry as usize, scan, "{}: s = {s}", shape.label());
            }
        }
    }

    /// The support walk and the edge-crossing path agree on random poses,
    /// near-touching ones included (bisected to 1e-9 of contact).
    #[test]
    fn support_walk_agrees_with_edge_crossings() {
        let shapes =
            [curved_triangle(0.3).unwrap(), curved_triangle(INV_SQRT3).unwrap(), regular_polygon(8).unwrap()];
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let tol = 1e-12;
        for a in &shapes {
            for b in &shapes {
                let (x, y) = (a.body.convex_arcs.as_ref().unwrap(), b.body.convex_arcs.as_ref().unwrap());
                for k in 0..4000 {
                    let (s, c) = (std::f64::consts::TAU * rng.random::<f64>()).sin_cos();
                    let phi = std::f64::consts::TAU * rng.random::<f64>();
                    let dir = Vec2::new(phi.cos(), phi.sin());
                    let reach = a.circumradius() + b.circumradius();
                    let at = |r: f64| Motion { cos: c, sin: s, offset: dir * r };
                    let r = if k % 2 == 0 {
                        reach * rng.random::<f64>()
                    } else {
                        // Bisect the touching distance, then step 1e-9 off.
                        let (mut lo, mut hi) = (0.0, reach);
                        for _ in 0..60 {
                            let mid = 0.5 * (lo + hi);
                            if edge_pairs_overlap(&a.body.solid, &b.body.solid, &at(mid), tol) {
                                lo = mid
                            } else {
                                hi = mid
                            }
                        }
                        hi * (1.0 + if k % 4 == 1 { 1e-9 } else { -1e-9 })
                    };
                    let m = at(r);
                    assert_eq!(
                        super::convex_arcs_overlap(x, y, &m, tol),
                        edge_pairs_overlap(&a.body.solid, &b.body.solid, &m, tol),
                        "{} / {}: r = {r}, angle = {}",
                        a.label(),
                        b.label(),
                        s.atan2(c)
                    );
                }
            }
        }
    }
}
