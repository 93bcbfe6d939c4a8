//! The edge-pair search of [`super::general`] for two shapes that are a
//! small body (up to three boundary edges) and up to three spikes (the
//! spiked curved triangles), by parts.
//!
//! A spike can meet the other's body only if its bounding circle reaches the
//! disk about the other's centroid that holds the body, and the bodies only
//! if those disks meet; distances between a centroid and the other's spike
//! centres are the same in either frame, so these filters move nothing. Each
//! spike of one shape is tested against the other's spikes and, past that
//! filter, its body, after the general search's bounding-circle test, the
//! spike moved into the other's frame once; then, if the bodies' disks meet,
//! the body edges as the general search pairs them. The decision is the
//! general one: a proper crossing, else a vertex contact with a vertex
//! deeper than the tolerance, else containment, which with the bodies'
//! disks apart cannot be. On the bench's uniform poses of the spiked curved
//! triangle that reach the search, two thirds have their bodies apart, which
//! leaves six spike pairs and up to eighteen spike and body pairs of the
//! general search's thirty-six.

use super::crossing::{Crossing, crossing, segment_arc, segment_segment};
use super::placed::Placed;
use super::solid::{Solid, containment, vertex_contact_overlaps};
use crate::edge::{Edge, Segment, Vec2};
use crate::motion::Motion;

/// A shape of one to three boundary edges and one to three spikes, each
/// list's last repeated to fill its array (which changes no outcome).
#[derive(Clone, Debug)]
pub(crate) struct Spiked {
    spikes: [Placed; 3],
    body: [Placed; 3],
    /// Radius of the disk about the centroid that holds the boundary.
    body_reach: f64,
}

impl Spiked {
    /// The parts of a shape with this boundary and these spikes, when it has
    /// the form.
    pub(crate) fn new(boundary: &[Edge], spikes: &[Segment]) -> Option<Spiked> {
        if spikes.is_empty() || spikes.len() > 3 || boundary.len() > 3 {
            return None;
        }
        let fill =
            |edges: Vec<Placed>| -> [Placed; 3] { std::array::from_fn(|i| edges[i.min(edges.len() - 1)]) };
        Some(Spiked {
            spikes: fill(spikes.iter().map(|s| Placed::new(&Edge::Spike(*s))).collect()),
            body: fill(boundary.iter().map(Placed::new).collect()),
            body_reach: boundary.iter().map(Edge::max_distance_from_origin).fold(0.0, f64::max),
        })
    }
}

/// A spike moved into the other shape's frame: what the crossing tests read
/// of it.
struct Stick {
    from: Vec2,
    to: Vec2,
    u: Vec2,
    len: f64,
}

impl Stick {
    #[inline(always)]
    fn moved(s: &Placed, m: &Motion) -> Stick {
        Stick { from: m.apply(s.from), to: m.apply(s.to), u: m.rotate(s.box_u), len: s.len }
    }

    /// The general search's crossing of an edge `e` of the other shape and
    /// this spike (`first`: the spike belongs to the search's first shape).
    #[inline(always)]
    fn crossing(&self, e: &Placed, first: bool, tol: f64) -> Crossing {
        if e.arc {
            segment_arc(self.from, self.u, self.len, e, tol)
        } else if first {
            segment_segment(self.from, self.to, e.from, e.to, tol)
        } else {
            segment_segment(e.from, e.to, self.from, self.to, tol)
        }
    }
}

/// Folds the crossing of `stick` and each of `edges` whose bounding circle
/// meets the stick's (centre `c`, radius `rb` with the tolerance) into
/// `near_end`; true at a proper crossing. (Out of line: inlined, the loads
/// of the edges were hoisted out of the spike loops into a long prologue.)
#[inline(never)]
fn crosses(
    stick: &Stick,
    c: Vec2,
    rb: f64,
    edges: &[Placed],
    first: bool,
    tol: f64,
    near_end: &mut bool,
) -> bool {
    for e in edges {
        let r = e.bound_radius + rb;
        if (e.bound_center - c).norm_squared() < r * r {
            match stick.crossing(e, first, tol) {
                Crossing::Proper => return true,
                Crossing::NearEnd => *near_end = true,
                Crossing::None => {}
            }
        }
    }
    false
}

/// The decision of [`super::general_overlap`] for `b` placed by `m`
/// against `a`, both of the form.
#[inline(never)]
pub(crate) fn spiked_overlap(a: &Solid, b: &Solid, sa: &Spiked, sb: &Spiked, m: &Motion, tol: f64) -> bool {
    let t = m.offset;
    let bodies = sa.body_reach + sb.body_reach + 4.0 * tol;
    let apart = t.norm_squared() > bodies * bodies;
    let mut near_end = false;
    // a's centroid in b's frame.
    let o = m.rotate_back(-t);
    let ra = a.circumradius + tol;
    // b's spikes against a's spikes and body, in a's frame.
    for s in &sb.spikes {
        let rb = s.bound_radius + tol;
        let reach = ra + s.bound_radius;
        let d2 = (s.bound_center - o).norm_squared();
        if d2 >= reach * reach {
            continue;
        }
        let c = m.apply(s.bound_center);
        let stick = Stick::moved(s, m);
        let body = sa.body_reach + s.bound_radius + 4.0 * tol;
        if crosses(&stick, c, rb, &sa.spikes, false, tol, &mut near_end)
            || (d2 < body * body && crosses(&stick, c, rb, &sa.body, false, tol, &mut near_end))
        {
            return true;
        }
    }
    // a's spikes against b's body, in b's frame.
    let inv = m.inverse();
    for s in &sa.spikes {
        let rb = s.bound_radius + tol;
        let body = sb.body_reach + s.bound_radius + 4.0 * tol;
        if (s.bound_center - t).norm_squared() >= body * body {
            continue;
        }
        let stick = Stick::moved(s, &inv);
        if crosses(&stick, inv.apply(s.bound_center), rb, &sb.body, true, tol, &mut near_end) {
            return true;
        }
    }
    // The bodies, if their disks meet.
    if !apart {
        for eb in &sb.body {
            let cb = m.apply(eb.bound_center);
            let (box_center, box_u) = eb.moved_box(m);
            let rb = eb.bound_radius + tol;
            let mut moved = None;
            for ea in &sa.body {
                let r = ea.bound_radius + rb;
                if (ea.bound_center - cb).norm_squared() >= r * r
                    || ea.boxes_apart(box_center, box_u, eb.box_half, tol)
                {
                    continue;
                }
                let eb = moved.get_or_insert_with(|| eb.moved(m, cb, box_center, box_u));
                match crossing(ea, eb, tol) {
                    Crossing::Proper => return true,
                    Crossing::NearEnd => near_end = true,
                    Crossing::None => {}
                }
            }
        }
        return near_end && vertex_contact_overlaps(a, b, m, tol) || containment(a, b, m);
    }
    // Each shape's body lies in its disk, away from the other's: neither
    // holds the other's deep point, so the containment test is false.
    near_end && vertex_contact_overlaps(a, b, m, tol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::curved_triangle;
    use crate::overlap::CONTACT_TOLERANCE;
    use crate::overlap::general::edge_pairs_overlap;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn decides_as_the_edge_pair_search() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for (ka, kb) in [(-1.0, -1.0), (-0.8, -5.0), (-5.0, -1.0)] {
            let (a, b) = (curved_triangle(ka).unwrap(), curved_triangle(kb).unwrap());
            let (sa, sb) = (a.body.spiked.as_ref().unwrap(), b.body.spiked.as_ref().unwrap());
            let (a, b) = (&a.body.solid, &b.body.solid);
            let reach = a.circumradius + b.circumradius;
            let tol = CONTACT_TOLERANCE * a.circumradius.max(b.circumradius);
            let mut overlapping = 0;
            for _ in 0..20_000 {
                let m = crate::motion::random_within(&mut rng, reach);
                let outcome = spiked_overlap(a, b, sa, sb, &m, tol);
                assert_eq!(outcome, edge_pairs_overlap(a, b, &m, tol), "k={ka}, {kb}: {m:?}");
                overlapping += outcome as usize;
            }
            assert!(overlapping > 1000, "k={ka}, {kb}: {overlapping} overlap");
        }
    }
}
