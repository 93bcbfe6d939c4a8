//! A proof of overlap for shapes whose spikes point straight away from the
//! centroid (the spiked curved triangles): each spike continued inward to
//! the centroid by a segment through the body, its *core*, that stays
//! farther than a known depth from the boundary.
//!
//! The lines of a spike of each shape meet in one point `x` (unless they are
//! nearly parallel). If `x` lies on one shape's core, it is deeper than that
//! depth inside that shape; if it lies also on the other's core or spike,
//! the shapes overlap. If it lies inside both spikes, with each spike's ends
//! more than twice the tolerance off the other's line, the spikes cross as
//! the general search's proper crossing does. Where the lines meet follows
//! from three cross products and a division. Of the nine pairs of spikes of
//! two shapes with three, five are tried: the two spikes facing the other
//! shape's centroid most, then each of them with the other's other spikes.
//! On the bench's uniform poses of the spiked curved triangle with centroids
//! closer than 0.45 of the sum of circumradii (and not within the inscribed
//! circles' reach) this settles 718 of the 728 overlapping ones, which the
//! edge-pair search settles only at its first proper crossing.

use crate::edge::{Edge, Segment, Vec2, cross};
use crate::intersect::edge_distance;
use crate::motion::Motion;

/// How far short of the spike's base (a fraction of the base's distance)
/// the core ends: the body may narrow to nothing there (a cusp).
const CORE_SHORTFALL: f64 = 0.01;

/// Fraction of the sum of the shapes' reaches (their tips' largest distance
/// from the centroid) below which the centroid distance tries the proof:
/// farther out it seldom succeeds, and near-contact poses, which it cannot
/// settle but by two spikes crossing, lie mostly beyond it (on the bench's
/// poses of the spiked curved triangle, 1.5 % of the near-contact poses and
/// 20 % of the uniform ones lie within it).
const STAR_TEST_REACH: f64 = 0.45;

/// Smallest `|sin|` of the angle between two spikes whose lines' meeting
/// point is trusted (nearly parallel lines meet far off, inaccurately).
const MIN_SINE: f64 = 1e-6;

/// One spike along the unit direction `v` from the centroid: its core runs
/// from the centroid to `core·v`, the spike from `base·v` to `tip·v`.
#[derive(Clone, Copy, Debug)]
struct Ray {
    v: Vec2,
    core: f64,
    base: f64,
    tip: f64,
}

/// The spikes of a shape with one to three spikes, all pointing away from
/// the centroid, whose cores lie inside the body (the last spike repeated to
/// fill the array, which changes no outcome), in three orders: `orders[k]`
/// starts at spike `k`.
#[derive(Clone, Debug)]
pub(crate) struct Star {
    orders: [[Ray; 3]; 3],
    /// Smallest distance from a core to the boundary.
    depth: f64,
    /// Distance of the farthest tip from the centroid.
    reach: f64,
}

impl Star {
    /// The star of a shape with this boundary and these spikes (centroid at
    /// the origin, `inside`: whether the centroid lies inside the boundary),
    /// when it has one.
    pub(crate) fn new(boundary: &[Edge], spikes: &[Segment], inside: bool) -> Option<Star> {
        if spikes.is_empty() || spikes.len() > 3 || !inside {
            return None;
        }
        let size = spikes.iter().map(|s| s.to.norm()).fold(0.0, f64::max);
        let mut depth = f64::INFINITY;
        let mut rays = Vec::with_capacity(3);
        for s in spikes {
            let (base, tip) = (s.from.norm(), s.to.norm());
            let v = (s.to - s.from) / (tip - base);
            // Straight away from the centroid, to rounding.
            if !(base > 0.0 && tip > base)
                || (s.from - base * v).norm() > 1e-14 * size
                || (s.to - tip * v).norm() > 1e-14 * size
            {
                return None;
            }
            let core = base * (1.0 - CORE_SHORTFALL);
            let segment = Edge::Segment(Segment { from: Vec2::zeros(), to: core * v });
            depth = boundary.iter().map(|e| edge_distance(&segment, e)).fold(depth, f64::min);
            rays.push(Ray { v, core, base, tip });
        }
        if depth <= 0.0 {
            return None;
        }
        let last = rays[rays.len() - 1];
        let rays: [Ray; 3] = std::array::from_fn(|i| *rays.get(i).unwrap_or(&last));
        Some(Star {
            orders: std::array::from_fn(|k| std::array::from_fn(|i| rays[(k + i) % 3])),
            depth,
            reach: size,
        })
    }

    /// Whether the proof is worth trying for this star and `other`'s, their
    /// centroids `d2` apart squared.
    #[inline(always)]
    pub(crate) fn within_reach(&self, other: &Star, d2: f64) -> bool {
        let near = STAR_TEST_REACH * (self.reach + other.reach);
        d2 < near * near
    }
}

/// Whether the stars of `a` and of `b` (placed by `m`) prove that the shapes
/// overlap by more than `tol`. (On the bench's poses, the four pairs left
/// out prove no overlap that these five do not.)
#[inline(never)]
pub(crate) fn stars_overlap(a: &Star, b: &Star, m: &Motion, tol: f64) -> bool {
    let t = m.offset;
    // Deeper than twice the tolerance, so that rounding where the lines
    // meet cannot matter.
    if 2.0 * tol >= a.depth.min(b.depth) {
        return false;
    }
    // a's centroid in b's frame.
    let o = m.rotate_back(-t);
    let ra = &a.orders[facing(a.orders[0].map(|r| r.v.dot(&t)))];
    let rb = &b.orders[facing(b.orders[0].map(|r| r.v.dot(&o)))];
    // b's directions in a's frame.
    let w = rb.map(|r| m.rotate(r.v));
    let pair = |i: usize, j: usize| rays_overlap(&ra[i], &rb[j], w[j], t, tol);
    pair(0, 0) || pair(0, 1) || pair(0, 2) || pair(1, 0) || pair(2, 0)
}

/// The index of the largest of three.
#[inline(always)]
fn facing(x: [f64; 3]) -> usize {
    let first = if x[1] > x[0] { 1 } else { 0 };
    if x[2] > x[first] { 2 } else { first }
}

/// Whether ray `ra` of the first shape and `rb` of the second (direction `w`
/// in the first's frame, from its centroid `t`) prove overlap.
#[inline(always)]
fn rays_overlap(ra: &Ray, rb: &Ray, w: Vec2, t: Vec2, tol: f64) -> bool {
    // x = s·v = t + σ·w: s = (t × w)/(v × w), σ = (t × v)/(v × w).
    let den = cross(ra.v, w);
    let s = cross(t, w) / den;
    let sigma = cross(t, ra.v) / den;
    if !(den.abs() > MIN_SINE && s >= 0.0 && s <= ra.tip && sigma >= 0.0 && sigma <= rb.tip) {
        return false;
    }
    let (core_a, core_b) = (s <= ra.core, sigma <= rb.core);
    let (spike_a, spike_b) = (s >= ra.base, sigma >= rb.base);
    if (core_a && (core_b || spike_b)) || (core_b && spike_a) {
        return true;
    }
    // Both spikes: each one's ends off the other's line by more than twice
    // the tolerance (|v × w| turns distances along one into distances from
    // the other).
    let g = den.abs();
    let margin = 2.0 * tol;
    spike_a
        && spike_b
        && (s - ra.base) * g > margin
        && (ra.tip - s) * g > margin
        && (sigma - rb.base) * g > margin
        && (rb.tip - sigma) * g > margin
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::{curved_triangle, fat_cross};
    use crate::overlap::CONTACT_TOLERANCE;
    use crate::overlap::general::edge_pairs_overlap;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn spiked_curved_triangles_have_stars_and_others_none() {
        for k in [-0.8, -1.0, -5.0] {
            let star = curved_triangle(k).unwrap().body.star.expect("a star");
            assert!(star.depth > 1e-9, "k={k}: depth {}", star.depth);
        }
        for shape in [curved_triangle(-0.3).unwrap(), curved_triangle(0.3).unwrap(), fat_cross(0.3).unwrap()]
        {
            assert!(shape.body.star.is_none(), "{}", shape.label());
        }
    }

    #[test]
    fn a_proof_is_an_overlap_of_the_general_search() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (ka, kb) in [(-1.0, -1.0), (-0.8, -5.0), (-5.0, -5.0)] {
            let (a, b) = (curved_triangle(ka).unwrap(), curved_triangle(kb).unwrap());
            let (sa, sb) = (a.body.star.as_ref().unwrap(), b.body.star.as_ref().unwrap());
            let reach = a.circumradius() + b.circumradius();
            let tol = CONTACT_TOLERANCE * a.circumradius().max(b.circumradius());
            let mut proofs = 0;
            for _ in 0..20_000 {
                let m = crate::motion::random_within(&mut rng, reach);
                if stars_overlap(sa, sb, &m, tol) {
                    proofs += 1;
                    assert!(edge_pairs_overlap(&a.body.solid, &b.body.solid, &m, tol), "k={ka}, {kb}: {m:?}");
                }
            }
            assert!(proofs > 1000, "k={ka}, {kb}: {proofs} proofs");
        }
    }
}
