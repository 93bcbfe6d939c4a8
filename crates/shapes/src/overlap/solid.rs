//! [`Solid`]: what the edge-pair searches read of a shape (its edges in the
//! form of [`super::placed`], its inside, a deep point), and the two
//! decisions that end every such search: a vertex contact, and containment.

use super::placed::Placed;
use crate::edge::{Edge, Segment, Vec2};
use crate::motion::Motion;
use crate::region::Region;

/// The edges and inside of a shape, centroid at the origin, in the form the
/// edge-pair searches read.
#[derive(Clone, Debug)]
pub(crate) struct Solid {
    /// Largest distance from the centroid to any point, spikes included.
    pub circumradius: f64,
    /// Area of the body.
    pub area: f64,
    /// The inside of the boundary.
    pub region: Region,
    /// Boundary edges followed by spikes, with a bounding circle each.
    pub edges: Vec<(Edge, Vec2, f64)>,
    /// The same edges in the form the crossing tests read, those reaching
    /// farthest from the centroid first.
    pub placed: Vec<Placed>,
    /// An interior point far from the boundary, for containment tests.
    pub deep_point: Vec2,
}

impl Solid {
    /// The solid of a region with these spikes (attached, pointing outward),
    /// area and circumradius.
    pub(crate) fn new(region: Region, spikes: &[Segment], area: f64, circumradius: f64) -> Solid {
        let edges: Vec<(Edge, Vec2, f64)> = region
            .boundary()
            .iter()
            .copied()
            .chain(spikes.iter().map(|s| Edge::Spike(*s)))
            .map(|e| {
                let (c, r) = e.bounding_circle();
                (e, c, r)
            })
            .collect();
        // Edges reaching farthest out first (spikes before the body): they
        // are the likeliest to cross another shape's, and the search stops
        // at the first proper crossing. (The outcome does not depend on the
        // order.)
        let mut placed: Vec<Placed> = edges.iter().map(|(e, _, _)| Placed::new(e)).collect();
        placed.sort_by(|p, q| p.reach().total_cmp(&q.reach()).reverse());
        let deep_point = deepest_sample(&region, circumradius);
        Solid { circumradius, area, region, edges, placed, deep_point }
    }

    /// Whether `p` lies inside the boundary.
    #[inline]
    pub(crate) fn contains(&self, p: Vec2) -> bool {
        self.region.contains(p)
    }

    /// Whether `p` lies inside with more than `margin` to spare.
    pub(crate) fn contains_with_clearance(&self, p: Vec2, margin: f64) -> bool {
        p.norm() < self.circumradius && self.region.contains(p) && self.region.boundary_distance(p) > margin
    }
}

/// An interior point far from the boundary, for containment tests: the best
/// of the centroid and a grid of samples over the disk of radius `r`.
fn deepest_sample(region: &Region, r: f64) -> Vec2 {
    let mut best = Vec2::zeros();
    let mut best_d = if region.contains(best) { region.boundary_distance(best) } else { -1.0 };
    let n = 48;
    for i in 0..=n {
        for j in 0..=n {
            let p = Vec2::new(-r + 2.0 * r * i as f64 / n as f64, -r + 2.0 * r * j as f64 / n as f64);
            if region.contains(p) {
                let d = region.boundary_distance(p);
                if d > 1.05 * best_d {
                    best = p;
                    best_d = d;
                }
            }
        }
    }
    best
}

/// After a near-end crossing: overlap if any vertex of either shape (spike
/// tips included) lies deeper than `tol` inside the other.
pub(crate) fn vertex_contact_overlaps(a: &Solid, b: &Solid, m: &Motion, tol: f64) -> bool {
    let inv = m.inverse();
    let a_in_b = a.edges.iter().map(|(e, _, _)| e).flat_map(|e| [e.from(), e.to()]);
    for v in a_in_b {
        if b.contains_with_clearance(inv.apply(v), tol) {
            return true;
        }
    }
    let b_in_a = b.edges.iter().map(|(e, _, _)| e).flat_map(|e| [m.apply(e.from()), m.apply(e.to())]);
    for v in b_in_a {
        if a.contains_with_clearance(v, tol) {
            return true;
        }
    }
    false
}

/// With no boundary crossing, the shapes overlap only if one contains the
/// other. A shape can contain another only if it is at least as large; two
/// shapes of equal area can then only coincide, which puts their centroids
/// together. (Out of line: it is reached only after the edge-pair search.)
#[inline(never)]
pub(crate) fn containment(a: &Solid, b: &Solid, m: &Motion) -> bool {
    let d = m.offset.norm();
    let scale = a.circumradius.max(b.circumradius);
    let same_area = (a.area - b.area).abs() <= 1e-9 * a.area.max(b.area);
    if same_area && d > 1e-6 * scale {
        return false;
    }
    if b.area <= a.area * (1.0 + 1e-9) && d <= a.circumradius && a.contains(m.apply(b.deep_point)) {
        return true;
    }
    let inv = m.inverse();
    a.area <= b.area * (1.0 + 1e-9) && d <= b.circumradius && b.contains(inv.apply(a.deep_point))
}
