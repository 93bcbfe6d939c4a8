//! [`Properties`]: the exact properties of a checked outline, computed in
//! closed form.

use crate::edge::{Edge, Segment, Vec2, cross};
use crate::error::ShapeError;
use crate::outline::{MAX_SCALE_SPREAD, Outline, finite};
use crate::region::Region;
use std::f64::consts::PI;

/// Perimeter, circumradius, inradius, convexity and central symmetry of a
/// shape centred on its area centroid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Properties {
    /// Length of the boundary (spikes not included).
    pub perimeter: f64,
    /// Largest distance from the centroid to any point, spikes included.
    pub circumradius: f64,
    /// Radius of the largest disk about the centroid inside the shape (zero
    /// when the centroid lies outside it).
    pub inradius: f64,
    /// Convex (spiked shapes never are).
    pub convex: bool,
    /// Equal to its reflection through the centroid.
    pub centrally_symmetric: bool,
}

impl Properties {
    /// The properties of an outline, or why they are unusable: not finite,
    /// or a circumradius more than [`MAX_SCALE_SPREAD`] times the shortest
    /// edge or spike.
    pub(crate) fn of(outline: &Outline) -> Result<Properties, ShapeError> {
        let (region, spikes) = (&outline.region, &outline.spikes);
        let boundary = region.boundary();
        let circumradius = boundary
            .iter()
            .copied()
            .chain(spikes.iter().map(|s| Edge::Spike(*s)))
            .map(|e| e.max_distance_from_origin())
            .fold(0.0, f64::max);
        let inradius =
            if region.contains(Vec2::zeros()) { region.boundary_distance(Vec2::zeros()) } else { 0.0 };
        let smallest_edge = boundary
            .iter()
            .map(Edge::length)
            .chain(spikes.iter().map(|s| (s.to - s.from).norm()))
            .fold(f64::INFINITY, f64::min);
        // (Before the finiteness checks: a circumradius that overflows is
        // a spread too.)
        if circumradius > MAX_SCALE_SPREAD * smallest_edge {
            return Err(ShapeError::ScaleSpread { circumradius, smallest_edge, limit: MAX_SCALE_SPREAD });
        }
        let perimeter = finite("perimeter", boundary.iter().map(Edge::length).sum())?;
        finite("circumradius", circumradius)?;
        finite("inradius", inradius)?;
        Ok(Properties {
            perimeter,
            circumradius,
            inradius,
            convex: spikes.is_empty() && is_convex(boundary),
            centrally_symmetric: is_centrally_symmetric(region, spikes, outline.tolerance),
        })
    }
}

/// Convex: every arc turns left and no corner turns right.
fn is_convex(boundary: &[Edge]) -> bool {
    let n = boundary.len();
    let arcs_left = boundary.iter().all(|e| match e {
        Edge::Arc(a) => a.ccw,
        _ => true,
    });
    if !arcs_left {
        return false;
    }
    let mut turning = 0.0;
    for i in 0..n {
        let t_in = boundary[i].tangent_at_end();
        let t_out = boundary[(i + 1) % n].tangent_at_start();
        let c = cross(t_in, t_out);
        if c < -1e-12 {
            return false;
        }
        turning += c.atan2(t_in.dot(&t_out));
        if let Edge::Arc(a) = &boundary[(i + 1) % n] {
            turning += a.sweep;
        }
    }
    // A simple closed convex curve turns exactly once.
    (turning - 2.0 * PI).abs() < 1e-9
}

/// Central symmetry: points spread along each edge, reflected through the
/// centroid, all land on the boundary.
fn is_centrally_symmetric(region: &Region, spikes: &[Segment], tol: f64) -> bool {
    if !spikes.is_empty() {
        let tips_ok = spikes.iter().all(|s| {
            spikes
                .iter()
                .any(|t| (s.to + t.to).norm() <= 10.0 * tol && (s.from + t.from).norm() <= 10.0 * tol)
        });
        if !tips_ok {
            return false;
        }
    }
    let boundary = region.boundary();
    let n = boundary.len();
    // The edge the last reflected point landed on: where the next one is
    // looked for first (for a symmetric boundary, it or a neighbour), so
    // that the test is linear in the edges unless it fails.
    let mut last = n / 2;
    boundary.iter().all(|e| {
        (0..=8).all(|k| {
            let p = -point_along(e, k as f64 / 8.0);
            match edge_within(boundary, p, 10.0 * tol, last) {
                Some(j) => {
                    last = j;
                    true
                }
                None => false,
            }
        })
    })
}

/// An edge of `boundary` within `distance` of `p`, looked for from edge
/// `start` outward both ways around.
fn edge_within(boundary: &[Edge], p: Vec2, distance: f64, start: usize) -> Option<usize> {
    let n = boundary.len();
    (0..n)
        .map(|k| if k % 2 == 0 { (start + k / 2) % n } else { (start + n - k.div_ceil(2)) % n })
        .find(|&j| boundary[j].distance_to(p) <= distance)
}

/// The point a fraction `t` of the way along an edge.
pub(crate) fn point_along(e: &Edge, t: f64) -> Vec2 {
    match e {
        Edge::Segment(s) | Edge::Spike(s) => s.from + t * (s.to - s.from),
        Edge::Arc(a) => {
            let u = a.from - a.center;
            let ang = u.y.atan2(u.x) + t * a.sweep;
            a.center + a.radius * Vec2::new(ang.cos(), ang.sin())
        }
    }
}
