//! Exact intersection points and distances between edges.
//!
//! These are the careful, allocation-free but not speed-critical routines used
//! to validate boundaries and to measure gaps between particles. The overlap
//! predicate has its own tolerance-aware crossing tests (`overlap::crossing`).

use crate::edge::{Arc, Edge, Vec2, cross, point_segment_distance};
use smallvec::SmallVec;

/// Relative distance below which a line or circle counts as tangent to a
/// circle (rounding error of the closed forms, a few ulps of unit size).
const TANGENT_SNAP: f64 = 1e-13;

/// Up to two intersection points of two edges.
pub type Points = SmallVec<[Vec2; 2]>;

/// Points where two edges meet, found from their curves in closed form.
///
/// Collinear overlapping segments and arcs on the same circle report the end
/// points of their common part.
pub fn edge_intersections(e1: &Edge, e2: &Edge) -> Points {
    match (e1, e2) {
        (Edge::Arc(a), Edge::Arc(b)) => arc_arc(a, b),
        (Edge::Arc(a), other) | (other, Edge::Arc(a)) => segment_arc(other.from(), other.to(), a),
        _ => segment_segment(e1.from(), e1.to(), e2.from(), e2.to()),
    }
}

fn segment_segment(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2) -> Points {
    let mut out = Points::new();
    let d = p2 - p1;
    let e = q2 - q1;
    let den = cross(d, e);
    let scale = d.norm() * e.norm();
    if den.abs() <= 1e-14 * scale {
        // Parallel: only collinear ones can meet.
        if cross(d, q1 - p1).abs() > 1e-14 * d.norm() * (q1 - p1).norm().max(d.norm()) {
            return out;
        }
        let dd = d.norm_squared();
        let t0 = (q1 - p1).dot(&d) / dd;
        let t1 = (q2 - p1).dot(&d) / dd;
        let lo = t0.min(t1).max(0.0);
        let hi = t0.max(t1).min(1.0);
        if lo <= hi {
            out.push(p1 + lo * d);
            if hi > lo {
                out.push(p1 + hi * d);
            }
        }
        return out;
    }
    let t = cross(q1 - p1, e) / den;
    let u = cross(q1 - p1, d) / den;
    if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
        out.push(p1 + t * d);
    }
    out
}

fn segment_arc(p1: Vec2, p2: Vec2, a: &Arc) -> Points {
    let mut out = Points::new();
    let d = p2 - p1;
    let len = d.norm();
    let u = d / len;
    let w = a.center - p1;
    let tc = w.dot(&u);
    let h = cross(u, w);
    let snap = TANGENT_SNAP * a.radius;
    if h.abs() > a.radius + snap {
        return out;
    }
    // A line tangent to rounding error meets the circle in one point.
    let half =
        if (h.abs() - a.radius).abs() <= snap { 0.0 } else { (a.radius * a.radius - h * h).max(0.0).sqrt() };
    for t in [tc - half, tc + half] {
        if (0.0..=len).contains(&t) {
            let x = p1 + t * u;
            if a.contains_direction(x - a.center) && !out.iter().any(|q: &Vec2| (q - x).norm() == 0.0) {
                out.push(x);
            }
        }
    }
    out
}

fn arc_arc(a: &Arc, b: &Arc) -> Points {
    let mut out = Points::new();
    let dc = b.center - a.center;
    let d = dc.norm();
    if d == 0.0 {
        if a.radius != b.radius {
            return out;
        }
        // Same circle: the common part's end points.
        for p in [b.from, b.to] {
            if a.contains_direction(p - a.center) {
                out.push(p);
            }
        }
        for p in [a.from, a.to] {
            if out.len() < 2 && b.contains_direction(p - b.center) && !out.contains(&p) {
                out.push(p);
            }
        }
        return out;
    }
    let snap = TANGENT_SNAP * (a.radius + b.radius);
    if d > a.radius + b.radius + snap || d < (a.radius - b.radius).abs() - snap {
        return out;
    }
    let along = (d * d + a.radius * a.radius - b.radius * b.radius) / (2.0 * d);
    // Circles tangent to rounding error meet in one point.
    let tangent = (d - a.radius - b.radius).abs() <= snap || (d - (a.radius - b.radius).abs()).abs() <= snap;
    let h = if tangent { 0.0 } else { (a.radius * a.radius - along * along).max(0.0).sqrt() };
    let e = dc / d;
    let base = a.center + along * e;
    let perp = Vec2::new(-e.y, e.x) * h;
    for x in [base + perp, base - perp] {
        if a.contains_direction(x - a.center) && b.contains_direction(x - b.center) && !out.contains(&x) {
            out.push(x);
        }
        if h == 0.0 {
            break;
        }
    }
    out
}

/// Smallest distance between two edges (zero when they meet).
pub fn edge_distance(e1: &Edge, e2: &Edge) -> f64 {
    if !edge_intersections(e1, e2).is_empty() {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for p in [e1.from(), e1.to()] {
        best = best.min(e2.distance_to(p));
    }
    for p in [e2.from(), e2.to()] {
        best = best.min(e1.distance_to(p));
    }
    // Interior-to-interior closest pairs involving an arc.
    match (e1, e2) {
        (Edge::Arc(a), Edge::Arc(b)) => {
            let dc = b.center - a.center;
            let d = dc.norm();
            if d > 0.0 {
                let e = dc / d;
                for sa in [1.0, -1.0] {
                    for sb in [1.0, -1.0] {
                        let pa = a.center + sa * a.radius * e;
                        let pb = b.center + sb * b.radius * e;
                        if a.contains_direction(sa * e) && b.contains_direction(sb * e) {
                            best = best.min((pa - pb).norm());
                        }
                    }
                }
            }
        }
        (Edge::Arc(a), other) | (other, Edge::Arc(a)) => {
            let (p, q) = (other.from(), other.to());
            let d = q - p;
            let t = ((a.center - p).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            let foot = p + t * d;
            let v = foot - a.center;
            let n = v.norm();
            if n > 0.0 && a.contains_direction(v) {
                let on_circle = a.center + v * (a.radius / n);
                best = best.min(point_segment_distance(on_circle, p, q));
            }
        }
        _ => {}
    }
    best
}
