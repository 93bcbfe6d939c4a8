//! Edges in the compact form the general overlap path tests for crossings.
//!
//! A [`Placed`] edge keeps what the crossing tests read, precomputed: end
//! points, and for arcs the centre, radius, the counter-clockwise start and
//! end directions of the angular range and the midpoint; plus a bounding
//! circle. A shape stores its edges in this form in its own frame; the other
//! shape's edges are moved into that frame one at a time, each at most once
//! per test, and only when their bounding circle reaches the first shape.

use crate::edge::{Edge, Vec2, cross};
use crate::motion::Motion;

/// One edge ready for crossing tests.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Placed {
    /// Start point.
    pub from: Vec2,
    /// End point.
    pub to: Vec2,
    /// Centre of a circle containing the edge.
    pub bound_center: Vec2,
    /// Radius of that circle.
    pub bound_radius: f64,
    /// Centre of a rectangle containing the edge: the chord and the bulge of
    /// a minor arc, the segment itself (zero height), or the square around a
    /// major arc's circle.
    pub box_center: Vec2,
    /// Unit axis of that rectangle (along the chord): a segment's direction.
    pub box_u: Vec2,
    /// Length of the chord (a segment's length).
    pub len: f64,
    /// Half extents of the rectangle along `box_u` and across it.
    pub box_half: Vec2,
    /// Whether the edge is an arc (the fields below are then meaningful).
    pub arc: bool,
    /// Arc centre.
    pub center: Vec2,
    /// Arc radius.
    pub radius: f64,
    /// Direction from the centre to the counter-clockwise start of the arc.
    pub lo: Vec2,
    /// Direction from the centre to the counter-clockwise end of the arc.
    pub hi: Vec2,
    /// Whether the arc turns by more than a half turn.
    pub major: bool,
    /// Midpoint of the arc.
    pub mid: Vec2,
}

impl Placed {
    /// The edge in this form, in its own frame.
    pub fn new(e: &Edge) -> Placed {
        let (bound_center, bound_radius) = e.bounding_circle();
        let chord = e.to() - e.from();
        let box_u = chord.normalize();
        let mut p = Placed {
            from: e.from(),
            to: e.to(),
            bound_center,
            bound_radius,
            box_center: 0.5 * (e.from() + e.to()),
            box_u,
            len: chord.norm(),
            box_half: Vec2::new(0.5 * chord.norm(), 0.0),
            arc: false,
            center: Vec2::zeros(),
            radius: 0.0,
            lo: Vec2::zeros(),
            hi: Vec2::zeros(),
            major: false,
            mid: Vec2::zeros(),
        };
        if let Edge::Arc(a) = e {
            let (u0, u1) = (a.from - a.center, a.to - a.center);
            let (lo, hi) = if a.ccw { (u0, u1) } else { (u1, u0) };
            p.arc = true;
            p.center = a.center;
            p.radius = a.radius;
            p.lo = lo;
            p.hi = hi;
            p.major = a.sweep.abs() > std::f64::consts::PI;
            p.mid = a.midpoint();
            if p.major {
                p.box_center = a.center;
                p.box_half = Vec2::new(a.radius, a.radius);
            } else {
                let across = Vec2::new(-box_u.y, box_u.x);
                let bulge = (p.mid - a.from).dot(&across);
                p.box_center += 0.5 * bulge * across;
                p.box_half.y = 0.5 * bulge.abs();
            }
        }
        // Rounding of the construction, far below any tolerance in use.
        p.box_half.add_scalar_mut(1e-14 * (p.box_half.x + p.box_half.y));
        p
    }

    /// Largest distance from the frame's origin that the bounding circle
    /// reaches.
    pub fn reach(&self) -> f64 {
        self.bound_center.norm() + self.bound_radius
    }

    /// Whether this edge's rectangle and another one (centre `center`, axis
    /// `u`, half extents `half`) are apart by at least `tol` across the axis
    /// of either (then the edges cannot meet).
    #[inline(always)]
    pub fn boxes_apart(&self, center: Vec2, u: Vec2, half: Vec2, tol: f64) -> bool {
        let d = center - self.box_center;
        let (u1, u2) = (self.box_u, u);
        let (h1, h2) = (self.box_half, half);
        let c = u1.dot(&u2).abs();
        let s = cross(u1, u2).abs();
        // Only the two cross axes: for thin rectangles they are the ones
        // that separate (and fewer axes still only reject what is apart).
        let dv1 = cross(u1, d).abs();
        let dv2 = cross(u2, d).abs();
        (dv1 >= h1.y + h2.x * s + h2.y * c + tol) | (dv2 >= h2.y + h1.x * s + h1.y * c + tol)
    }

    /// The bounding circle's centre moved by `m`.
    #[inline(always)]
    pub fn moved_bound_center(&self, m: &Motion) -> Vec2 {
        m.apply(self.bound_center)
    }

    /// The rectangle's centre and axis moved by `m`.
    #[inline(always)]
    pub fn moved_box(&self, m: &Motion) -> (Vec2, Vec2) {
        (m.apply(self.box_center), m.rotate(self.box_u))
    }

    /// The edge moved by `m`, its bounding circle centre and rectangle
    /// already moved.
    #[inline(always)]
    pub fn moved(&self, m: &Motion, bound_center: Vec2, box_center: Vec2, box_u: Vec2) -> Placed {
        let rot = |v: Vec2| Vec2::new(m.cos * v.x - m.sin * v.y, m.sin * v.x + m.cos * v.y);
        let arc = self.arc;
        Placed {
            from: m.apply(self.from),
            to: m.apply(self.to),
            bound_center,
            bound_radius: self.bound_radius,
            box_center,
            box_u,
            len: self.len,
            box_half: self.box_half,
            arc,
            center: if arc { m.apply(self.center) } else { self.center },
            radius: self.radius,
            lo: if arc { rot(self.lo) } else { self.lo },
            hi: if arc { rot(self.hi) } else { self.hi },
            major: self.major,
            mid: if arc { m.apply(self.mid) } else { self.mid },
        }
    }

    /// True when the direction `v` (from the centre) lies within the arc's
    /// angular range, end directions included (as
    /// [`crate::edge::Arc::contains_direction`]).
    #[inline(always)]
    pub fn contains_direction(&self, v: Vec2) -> bool {
        let (lo, hi) = (self.lo, self.hi);
        let a = cross(lo, v);
        let b = cross(v, hi);
        if !self.major {
            a >= 0.0 && b >= 0.0 && (a > 0.0 || b > 0.0 || lo.dot(&v) > 0.0 || hi.dot(&v) > 0.0)
        } else {
            !(a < 0.0 && b < 0.0)
        }
    }
}
