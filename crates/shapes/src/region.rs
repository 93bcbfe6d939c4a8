//! [`Region`]: the inside of a closed boundary, for exact point-in-shape
//! tests and distances to the boundary.

use crate::edge::{Edge, Vec2};
use std::f64::consts::PI;

/// A y-monotone piece of the boundary, used for exact point-in-shape tests.
#[derive(Clone, Copy, Debug)]
enum MonotonePiece {
    /// A segment.
    Segment(Vec2, Vec2),
    /// Part of a circle on one side of its vertical diameter; `side` is +1
    /// for the right half, −1 for the left half.
    Arc { start: Vec2, end: Vec2, center: Vec2, radius: f64, side: f64 },
}

/// A closed counter-clockwise boundary and its y-monotone pieces.
#[derive(Clone, Debug)]
pub(crate) struct Region {
    boundary: Vec<Edge>,
    pieces: Vec<MonotonePiece>,
}

impl Region {
    /// The region bounded by a closed, simple boundary.
    pub(crate) fn new(boundary: Vec<Edge>) -> Region {
        let pieces = monotone_pieces(&boundary);
        Region { boundary, pieces }
    }

    /// The boundary edges.
    pub(crate) fn boundary(&self) -> &[Edge] {
        &self.boundary
    }

    /// Whether `p` (body frame) lies inside the boundary. Exact for points off
    /// the boundary; points on it may go either way.
    pub(crate) fn contains(&self, p: Vec2) -> bool {
        let mut inside = false;
        for piece in &self.pieces {
            let (a, b) = match *piece {
                MonotonePiece::Segment(a, b) => (a, b),
                MonotonePiece::Arc { start, end, .. } => (start, end),
            };
            if (a.y <= p.y) == (b.y <= p.y) {
                continue;
            }
            let x = match *piece {
                MonotonePiece::Segment(a, b) => a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y),
                MonotonePiece::Arc { center, radius, side, .. } => {
                    let dy = p.y - center.y;
                    center.x + side * (radius * radius - dy * dy).max(0.0).sqrt()
                }
            };
            if x > p.x {
                inside = !inside;
            }
        }
        inside
    }

    /// Distance from `p` (body frame) to the boundary, spikes not included.
    pub(crate) fn boundary_distance(&self, p: Vec2) -> f64 {
        self.boundary.iter().map(|e| e.distance_to(p)).fold(f64::INFINITY, f64::min)
    }
}

/// Splits the boundary into y-monotone pieces: arcs are cut where they pass
/// the top or bottom of their circle.
fn monotone_pieces(boundary: &[Edge]) -> Vec<MonotonePiece> {
    let mut out = Vec::new();
    for e in boundary {
        match e {
            Edge::Segment(s) => out.push(MonotonePiece::Segment(s.from, s.to)),
            Edge::Spike(_) => {}
            Edge::Arc(a) => {
                let c = a.center;
                let r = a.radius;
                let top = c + Vec2::new(0.0, r);
                let bottom = c - Vec2::new(0.0, r);
                // Walk from `from` to `to`, visiting the extreme points in order.
                let u0 = a.from - c;
                let start = u0.y.atan2(u0.x);
                let mut cuts: Vec<(f64, Vec2)> = Vec::new();
                for (ang, p) in [(PI / 2.0, top), (-PI / 2.0, bottom)] {
                    // parameter along the sweep at which the extreme point is met
                    let mut dt = ang - start;
                    if a.sweep > 0.0 {
                        dt = dt.rem_euclid(2.0 * PI);
                    } else {
                        dt = -(-dt).rem_euclid(2.0 * PI);
                    }
                    let frac = dt / a.sweep;
                    if frac > 0.0 && frac < 1.0 {
                        cuts.push((frac, p));
                    }
                }
                cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
                let mut prev = a.from;
                let mut pts: Vec<Vec2> = cuts.iter().map(|c| c.1).collect();
                pts.push(a.to);
                for p in pts {
                    // Side of the piece: a y-monotone piece of a circle
                    // travelled counter-clockwise rises on the right half
                    // and falls on the left (clockwise the other way round).
                    // (Not from its chord's midpoint: a half-circle piece
                    // from top to bottom has it on the vertical diameter.)
                    let side = if (p.y > prev.y) == a.ccw { 1.0 } else { -1.0 };
                    out.push(MonotonePiece::Arc { start: prev, end: p, center: c, radius: r, side });
                    prev = p;
                }
            }
        }
    }
    out
}
