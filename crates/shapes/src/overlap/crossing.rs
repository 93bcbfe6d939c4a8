//! Whether two placed edges cross: the tolerance-aware crossing tests of the
//! edge-pair searches, on edges in the form of [`super::placed`].

use super::placed::Placed;
use crate::edge::{Vec2, cross};

/// Outcome of testing one pair of edges.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Crossing {
    /// They do not meet (or only touch tangentially).
    None,
    /// They cross transversally away from both edges' ends.
    Proper,
    /// They meet within the tolerance of an edge's end: a vertex contact
    /// that the depth of the vertices involved decides.
    NearEnd,
}

#[inline]
pub(crate) fn crossing(e1: &Placed, e2: &Placed, tol: f64) -> Crossing {
    match (e1.arc, e2.arc) {
        (true, true) => arc_arc(e1, e2, tol),
        (true, false) => segment_arc(e2.from, e2.box_u, e2.len, e1, tol),
        (false, true) => segment_arc(e1.from, e1.box_u, e1.len, e2, tol),
        (false, false) => segment_segment(e1.from, e1.to, e2.from, e2.to, tol),
    }
}

/// Segment–segment: proper when each segment's ends lie strictly on opposite
/// sides of the other's line, by more than `tol`.
#[inline]
pub(crate) fn segment_segment(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2, tol: f64) -> Crossing {
    let d = p2 - p1;
    let e = q2 - q1;
    let lp = d.norm();
    let lq = e.norm();
    let tp = tol * lp;
    let o1 = cross(d, q1 - p1);
    let o2 = cross(d, q2 - p1);
    if (o1 > tp && o2 > tp) || (o1 < -tp && o2 < -tp) {
        return Crossing::None;
    }
    let tq = tol * lq;
    let o3 = cross(e, p1 - q1);
    let o4 = cross(e, p2 - q1);
    if (o3 > tq && o4 > tq) || (o3 < -tq && o4 < -tq) {
        return Crossing::None;
    }
    let strict_q = (o1 > tp && o2 < -tp) || (o1 < -tp && o2 > tp);
    let strict_p = (o3 > tq && o4 < -tq) || (o3 < -tq && o4 > tq);
    if strict_q && strict_p {
        return Crossing::Proper;
    }
    // One end lies within tol of the other line. Collinear-parallel pieces
    // that do not overlap along the line never meet.
    if o1.abs() <= tp && o2.abs() <= tp {
        let dd = lp * lp;
        let t0 = (q1 - p1).dot(&d) / dd;
        let t1 = (q2 - p1).dot(&d) / dd;
        let slack = tol / lp;
        if t0.max(t1) < -slack || t0.min(t1) > 1.0 + slack {
            return Crossing::None;
        }
    }
    Crossing::NearEnd
}

/// Whether a point `x` on the arc's circle is on the arc: `Some(true)` well
/// inside, `Some(false)` within `tol` of an end, `None` off the arc.
#[inline]
fn on_arc(a: &Placed, x: Vec2, tol: f64) -> Option<bool> {
    let near = (x - a.from).norm_squared() <= tol * tol || (x - a.to).norm_squared() <= tol * tol;
    if near {
        Some(false)
    } else if a.contains_direction(x - a.center) {
        Some(true)
    } else {
        None
    }
}

#[inline]
pub(crate) fn segment_arc(p1: Vec2, u: Vec2, len: f64, a: &Placed, tol: f64) -> Crossing {
    let w = a.center - p1;
    let h = cross(u, w);
    let r = a.radius;
    // Circle off the line, or tangent to it within tol: no crossing.
    if h.abs() >= r - tol {
        return Crossing::None;
    }
    let tc = w.dot(&u);
    let half = (r * r - h * h).sqrt();
    let mut result = Crossing::None;
    for t in [tc - half, tc + half] {
        if t < -tol || t > len + tol {
            continue;
        }
        let x = p1 + t * u;
        match on_arc(a, x, tol) {
            Some(true) if t > tol && t < len - tol => return Crossing::Proper,
            Some(_) => result = Crossing::NearEnd,
            None => {}
        }
    }
    result
}

#[inline]
fn arc_arc(a: &Placed, b: &Placed, tol: f64) -> Crossing {
    let dc = b.center - a.center;
    let d2 = dc.norm_squared();
    let (ra, rb) = (a.radius, b.radius);
    let outer = ra + rb - tol;
    if d2 >= outer * outer {
        return Crossing::None;
    }
    let inner = (ra - rb).abs() + tol;
    if d2 <= inner * inner {
        // Nested or (nearly) the same circle: no transversal crossing; a
        // common stretch of one circle is a contact along it.
        return if d2 <= tol * tol && (ra - rb).abs() <= tol && arcs_share_stretch(a, b) {
            Crossing::NearEnd
        } else {
            Crossing::None
        };
    }
    let d = d2.sqrt();
    let along = (d2 + ra * ra - rb * rb) / (2.0 * d);
    let h = (ra * ra - along * along).max(0.0).sqrt();
    let e = dc / d;
    let base = a.center + along * e;
    let perp = Vec2::new(-e.y, e.x) * h;
    let mut result = Crossing::None;
    for x in [base + perp, base - perp] {
        match (on_arc(a, x, tol), on_arc(b, x, tol)) {
            (Some(true), Some(true)) => return Crossing::Proper,
            (Some(_), Some(_)) => result = Crossing::NearEnd,
            _ => {}
        }
    }
    result
}

/// Whether two arcs of one circle have a common stretch.
#[cold]
fn arcs_share_stretch(a: &Placed, b: &Placed) -> bool {
    a.contains_direction(b.mid - a.center)
        || b.contains_direction(a.mid - b.center)
        || a.contains_direction(b.from - a.center)
        || a.contains_direction(b.to - a.center)
}
