//! Closed-form interiors, and a cheap proof of overlap from them: a corner
//! of one shape deeper than the touching tolerance inside the other.
//!
//! Some shapes are a few disks and half-planes combined, so that whether a
//! point lies inside with clearance is a handful of comparisons instead of
//! a walk around the boundary:
//!
//! - the fat cross: the union of its two rectangles;
//! - a convex polygon: its edges' half-planes;
//! - a boundary of clockwise minor arcs only (concave curved triangles;
//!   the bodies of spiked ones too, which the overlap test leaves unused):
//!   the convex polygon of its vertices less
//!   the disks of its arcs (each arc cuts the circular segment off its
//!   chord, and a simple boundary keeps those segments apart);
//! - one counter-clockwise and one clockwise arc between the same two points
//!   (crescent moons): the first circle's disk less the second's, when the
//!   clockwise arc runs inside the first circle and the counter-clockwise one
//!   outside the second.
//!
//! A point deeper than `tol` in such a shape (inside by more than `tol` on
//! every disk and rectangle test, which bounds the distance to the boundary)
//! that is a corner of another shape — a vertex of its boundary or a spike's
//! tip — proves overlap: the general path decides the same through a proper
//! crossing, the depth of that vertex, or containment. On the bench's
//! uniform poses of the fat cross, concave curved triangles and crescents
//! with each other, a corner inside settles nearly every overlapping pose
//! that passes the circle tests, which the edge-pair search would only
//! settle at its first proper crossing.

use super::rect::RectStar;
use crate::edge::{Edge, Vec2, cross};
use crate::motion::Motion;

/// A disk `(centre, radius)`.
type Disk = (Vec2, f64);

/// A shape's interior in closed form, and how far it reaches from the
/// centroid.
#[derive(Clone, Debug)]
pub(crate) struct Interior {
    form: Form,
    reach: f64,
}

/// The closed forms.
#[derive(Clone, Debug)]
enum Form {
    /// Rectangles about one centre with common axes: inside one of them.
    Rects(RectStar),
    /// Inside every half-plane `n·p ≤ h` and the optional disk, outside
    /// every dent (a disk), by more than the tolerance.
    Carved { planes: Vec<(Vec2, f64)>, disk: Option<Disk>, dents: Vec<Disk> },
}

impl Interior {
    /// The interior of a boundary of one of the forms of the module docs
    /// (checked on its edges), or of the rectangles `rects`.
    pub(crate) fn new(boundary: &[Edge], rects: Option<&RectStar>) -> Option<Interior> {
        let reach = boundary.iter().map(Edge::max_distance_from_origin).fold(0.0, f64::max);
        Some(Interior { form: Form::new(boundary, rects)?, reach })
    }

    /// Whether `p` lies inside, more than `tol` from the boundary.
    #[inline]
    pub(crate) fn contains_deep(&self, p: Vec2, tol: f64) -> bool {
        self.form.contains_deep(p, tol)
    }
}

impl Form {
    fn new(boundary: &[Edge], rects: Option<&RectStar>) -> Option<Form> {
        if let Some(r) = rects {
            return Some(Form::Rects(r.clone()));
        }
        // A convex counter-clockwise polygon of the vertices, and its edges'
        // half-planes.
        let n = boundary.len();
        let turns_left = n >= 3
            && (0..n).all(|i| {
                let (p, q, r) = (boundary[i].from(), boundary[i].to(), boundary[(i + 1) % n].to());
                cross(q - p, r - q) > 0.0
            });
        let planes = || {
            boundary
                .iter()
                .map(|e| {
                    let d = e.to() - e.from();
                    let normal = Vec2::new(d.y, -d.x).normalize();
                    (normal, normal.dot(&e.from()))
                })
                .collect()
        };
        if turns_left && boundary.iter().all(|e| matches!(e, Edge::Segment(_))) {
            return Some(Form::Carved { planes: planes(), disk: None, dents: Vec::new() });
        }
        let arcs: Vec<_> =
            boundary.iter().filter_map(|e| if let Edge::Arc(a) = e { Some(*a) } else { None }).collect();
        if arcs.len() != n {
            return None;
        }
        if turns_left && arcs.iter().all(|a| !a.ccw && a.sweep.abs() < std::f64::consts::PI) {
            let dents = arcs.iter().map(|a| (a.center, a.radius)).collect();
            return Some(Form::Carved { planes: planes(), disk: None, dents });
        }
        if let [first, second] = arcs[..] {
            let (outer, inner) = if first.ccw { (first, second) } else { (second, first) };
            let inside = |p: Vec2, a: &crate::edge::Arc| (p - a.center).norm() < a.radius;
            if outer.ccw
                && !inner.ccw
                && inside(inner.midpoint(), &outer)
                && !inside(outer.midpoint(), &inner)
            {
                return Some(Form::Carved {
                    planes: Vec::new(),
                    disk: Some((outer.center, outer.radius)),
                    dents: vec![(inner.center, inner.radius)],
                });
            }
        }
        None
    }

    #[inline(always)]
    fn contains_deep(&self, p: Vec2, tol: f64) -> bool {
        match self {
            Form::Rects(r) => r.contains_deep(p, tol),
            Form::Carved { planes, disk, dents } => {
                if let Some((c, r)) = disk {
                    let r = r - tol;
                    if (p - c).norm_squared() >= r * r {
                        return false;
                    }
                }
                planes.iter().all(|(n, h)| n.dot(&p) < h - tol)
                    && dents.iter().all(|(c, r)| {
                        let r = r + tol;
                        (p - c).norm_squared() > r * r
                    })
            }
        }
    }
}

/// Whether one of `corners` (of another shape, placed in this interior's
/// frame by `m`; `o` is this frame's origin in theirs) lies deeper than
/// `tol` inside; that proves overlap. A corner farther from `o` than the
/// interior reaches (tested in the corner's own frame, since
/// `|R v + t| = |v − o|`) is not moved.
#[inline(always)]
pub(crate) fn corner_inside(interior: &Interior, corners: &[Vec2], m: &Motion, o: Vec2, tol: f64) -> bool {
    let r2 = interior.reach * interior.reach;
    for &v in corners {
        if (v - o).norm_squared() < r2 && interior.contains_deep(m.apply(v), tol) {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::{curved_triangle, fat_cross, moon, regular_polygon};

    #[test]
    fn closed_forms_agree_with_the_boundary_walk() {
        for shape in [
            fat_cross(0.3).unwrap(),
            regular_polygon(8).unwrap(),
            curved_triangle(-0.3).unwrap(),
            curved_triangle(-1.0 / 3f64.sqrt()).unwrap(),
            curved_triangle(-1.0).unwrap(),
            moon(-0.5).unwrap(),
            moon(-0.9).unwrap(),
        ] {
            let interior = Interior::new(shape.boundary(), shape.body.rect_star.as_ref())
                .unwrap_or_else(|| panic!("{}", shape.label()));
            let r = shape.circumradius();
            let n = 200;
            for i in 0..=n {
                for j in 0..=n {
                    let p = Vec2::new(
                        r * (2.0 * i as f64 / n as f64 - 1.0),
                        r * (2.0 * j as f64 / n as f64 - 1.0),
                    );
                    // Sound, and complete up to twice the margin (the
                    // cross's inner corners).
                    let margin = 1e-6;
                    let deeper_than = |m: f64| shape.contains(p) && shape.boundary_distance(p) > m;
                    let found = interior.contains_deep(p, margin);
                    assert!(!found || deeper_than(margin), "{} at {p:?}", shape.label());
                    assert!(found || !deeper_than(2.0 * margin), "{} at {p:?}", shape.label());
                }
            }
        }
        // Spiked shapes do not use theirs (see `Shape`); round convex shapes
        // and gibbous moons have none.
        assert!(curved_triangle(-1.0).unwrap().body.interior.is_none());
        for shape in [curved_triangle(0.3).unwrap(), moon(0.5).unwrap(), moon(0.0).unwrap()] {
            assert!(shape.body.interior.is_none(), "{}", shape.label());
        }
    }
}
