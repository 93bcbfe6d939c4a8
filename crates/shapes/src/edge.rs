//! Boundary pieces: line segments, circular arcs and spikes.
//!
//! Every edge is stored with its end points so that consecutive edges of a
//! boundary can be checked for closure exactly as they were written. Arcs also
//! carry their centre, radius and signed sweep; all derived quantities
//! (length, area contribution, first moments) are closed forms.

use nalgebra::Vector2;

/// A point or vector in the plane.
pub type Vec2 = Vector2<f64>;

/// 2D cross product `a × b` (the z component).
#[inline(always)]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `θ − sin θ`, accurate also for small `θ` where the difference cancels
/// (it is the circular-segment area `r²(θ − sin θ)/2` up to the factor).
pub fn theta_minus_sin(theta: f64) -> f64 {
    if theta.abs() < 0.1 {
        // θ³/3! − θ⁵/5! + θ⁷/7! − θ⁹/9! + θ¹¹/11!: error below 1e-17 relative here.
        let t2 = theta * theta;
        theta * t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0 * (1.0 - t2 / 110.0))))
    } else {
        theta - theta.sin()
    }
}

/// A straight line segment from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point.
    pub from: Vec2,
    /// End point.
    pub to: Vec2,
}

/// A circular arc from `from` to `to` about `center`, turning
/// counter-clockwise when `ccw` is true and clockwise otherwise.
///
/// `sweep` is the signed turning angle (positive counter-clockwise), in
/// `(-2π, 2π)`; it is derived from the end points and the direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// Centre of the circle.
    pub center: Vec2,
    /// Radius of the circle.
    pub radius: f64,
    /// Start point (on the circle).
    pub from: Vec2,
    /// End point (on the circle).
    pub to: Vec2,
    /// Direction of travel from `from` to `to`.
    pub ccw: bool,
    /// Signed sweep angle, positive counter-clockwise.
    pub sweep: f64,
}

impl Arc {
    /// Builds an arc, computing its sweep from the end points. The end points
    /// are taken as given (they should lie on the circle; the shape builder
    /// checks that).
    pub fn new(center: Vec2, radius: f64, from: Vec2, to: Vec2, ccw: bool) -> Arc {
        let u0 = from - center;
        let u1 = to - center;
        let mut ang = cross(u0, u1).atan2(u0.dot(&u1)); // in (-π, π]
        if ccw {
            if ang <= 0.0 {
                ang += std::f64::consts::TAU;
            }
        } else if ang >= 0.0 {
            ang -= std::f64::consts::TAU;
        }
        Arc { center, radius, from, to, ccw, sweep: ang }
    }

    /// Builds an arc about `center` from polar angle `start` turning by `sweep`.
    pub fn from_angles(center: Vec2, radius: f64, start: f64, sweep: f64) -> Arc {
        let end = start + sweep;
        Arc {
            center,
            radius,
            from: center + radius * Vec2::new(start.cos(), start.sin()),
            to: center + radius * Vec2::new(end.cos(), end.sin()),
            ccw: sweep > 0.0,
            sweep,
        }
    }

    /// True when the direction `v` (from the centre) lies within the arc's
    /// angular range, end directions included.
    #[inline]
    pub fn contains_direction(&self, v: Vec2) -> bool {
        let u0 = self.from - self.center;
        let u1 = self.to - self.center;
        // Work with the counter-clockwise range from `lo` to `hi`.
        let (lo, hi) = if self.ccw { (u0, u1) } else { (u1, u0) };
        let a = cross(lo, v);
        let b = cross(v, hi);
        if self.sweep.abs() <= std::f64::consts::PI {
            a >= 0.0 && b >= 0.0 && (a > 0.0 || b > 0.0 || lo.dot(&v) > 0.0 || hi.dot(&v) > 0.0)
        } else {
            !(a < 0.0 && b < 0.0)
        }
    }

    /// Arc length.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// Unit tangent at the point `p` of the arc, in the direction of travel.
    fn tangent_at(&self, p: Vec2) -> Vec2 {
        let r = (p - self.center) / self.radius;
        let t = Vec2::new(-r.y, r.x);
        if self.ccw { t } else { -t }
    }

    /// Point at the middle of the arc.
    pub fn midpoint(&self) -> Vec2 {
        let u0 = self.from - self.center;
        let start = u0.y.atan2(u0.x);
        let mid = start + 0.5 * self.sweep;
        self.center + self.radius * Vec2::new(mid.cos(), mid.sin())
    }
}

/// One piece of a particle's outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Edge {
    /// A straight boundary edge.
    Segment(Segment),
    /// A circular boundary edge.
    Arc(Arc),
    /// A zero-width hard segment attached to the boundary: it encloses no
    /// area, but anything crossing it overlaps.
    Spike(Segment),
}

impl Edge {
    /// Start point.
    pub fn from(&self) -> Vec2 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => s.from,
            Edge::Arc(a) => a.from,
        }
    }

    /// End point.
    pub fn to(&self) -> Vec2 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => s.to,
            Edge::Arc(a) => a.to,
        }
    }

    /// Length of the edge.
    pub fn length(&self) -> f64 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from).norm(),
            Edge::Arc(a) => a.length(),
        }
    }

    /// Twice the signed area swept from the origin (Green's theorem term
    /// `∮ x dy − y dx` over this edge).
    pub fn twice_area_term(&self) -> f64 {
        match self {
            Edge::Segment(s) => cross(s.from, s.to),
            Edge::Spike(_) => 0.0,
            // Triangle (origin, from, to) plus the circular segment between
            // chord and arc; equal to `c × (to − from) + r² θ` but without
            // its cancellation for nearly straight arcs.
            Edge::Arc(a) => cross(a.from, a.to) + a.radius * a.radius * theta_minus_sin(a.sweep),
        }
    }

    /// First moments `(∫∫ x dA, ∫∫ y dA)` of the signed region between the
    /// origin and this edge (triangle fan plus circular segment).
    pub fn first_moment_term(&self) -> Vec2 {
        match self {
            Edge::Spike(_) => Vec2::zeros(),
            Edge::Segment(s) => 0.5 * cross(s.from, s.to) * (s.from + s.to) / 3.0,
            Edge::Arc(a) => {
                let tri_area = 0.5 * cross(a.from, a.to);
                let tri = tri_area * (a.from + a.to) / 3.0;
                let s = a.sweep;
                let r = a.radius;
                let seg_area = 0.5 * r * r * theta_minus_sin(s);
                // Centroid of the circular segment lies on the bisector at
                // distance 4 r sin³(s/2) / (3 (s − sin s)) from the centre.
                let half = 0.5 * s;
                let dir = {
                    let u0 = a.from - a.center;
                    let (sn, cs) = half.sin_cos();
                    Vec2::new(u0.x * cs - u0.y * sn, u0.x * sn + u0.y * cs) / r
                };
                // seg_area * d = (r²/2)(s − sin s) · 4 r sin³(s/2) / (3 (s − sin s))
                let moment_dist = 2.0 * r * r * r * half.sin().powi(3) / 3.0;
                tri + seg_area * a.center + moment_dist * dir
            }
        }
    }

    /// Largest distance from the origin to a point of the edge.
    pub fn max_distance_from_origin(&self) -> f64 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => s.from.norm().max(s.to.norm()),
            Edge::Arc(a) => {
                let ends = a.from.norm().max(a.to.norm());
                let c = a.center.norm();
                if c == 0.0 {
                    return a.radius;
                }
                // Farthest point of the circle is along +centre direction.
                if a.contains_direction(a.center / c) { ends.max(c + a.radius) } else { ends }
            }
        }
    }

    /// Distance from point `p` to the edge.
    pub fn distance_to(&self, p: Vec2) -> f64 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => point_segment_distance(p, s.from, s.to),
            Edge::Arc(a) => point_arc_distance(p, a),
        }
    }

    /// Unit tangent at the start, in the direction of travel.
    pub fn tangent_at_start(&self) -> Vec2 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from).normalize(),
            Edge::Arc(a) => a.tangent_at(a.from),
        }
    }

    /// Unit tangent at the end, in the direction of travel.
    pub fn tangent_at_end(&self) -> Vec2 {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from).normalize(),
            Edge::Arc(a) => a.tangent_at(a.to),
        }
    }

    /// The edge moved by the rigid motion `x ↦ R x + t` with `R = [c −s; s c]`.
    #[inline]
    pub fn transformed(&self, c: f64, s: f64, t: Vec2) -> Edge {
        let f = |p: Vec2| Vec2::new(c * p.x - s * p.y + t.x, s * p.x + c * p.y + t.y);
        match self {
            Edge::Segment(g) => Edge::Segment(Segment { from: f(g.from), to: f(g.to) }),
            Edge::Spike(g) => Edge::Spike(Segment { from: f(g.from), to: f(g.to) }),
            Edge::Arc(a) => Edge::Arc(Arc {
                center: f(a.center),
                radius: a.radius,
                from: f(a.from),
                to: f(a.to),
                ccw: a.ccw,
                sweep: a.sweep,
            }),
        }
    }

    /// Centre and radius of a circle that contains the edge.
    pub fn bounding_circle(&self) -> (Vec2, f64) {
        match self {
            Edge::Segment(s) | Edge::Spike(s) => (0.5 * (s.from + s.to), 0.5 * (s.to - s.from).norm()),
            Edge::Arc(a) => {
                if a.sweep.abs() <= std::f64::consts::PI {
                    // A minor arc lies within the disk on its chord.
                    (0.5 * (a.from + a.to), 0.5 * (a.to - a.from).norm())
                } else {
                    (a.center, a.radius)
                }
            }
        }
    }
}

/// Distance from `p` to the segment `a`–`b`.
pub fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (a + t * ab - p).norm()
}

/// Distance from `p` to the arc `a`.
pub fn point_arc_distance(p: Vec2, a: &Arc) -> f64 {
    let v = p - a.center;
    let d = v.norm();
    if d > 0.0 && a.contains_direction(v) {
        (d - a.radius).abs()
    } else if d == 0.0 {
        a.radius
    } else {
        (p - a.from).norm().min((p - a.to).norm())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn arc_sweep_follows_direction() {
        let c = Vec2::zeros();
        let a = Arc::new(c, 1.0, Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0), true);
        assert!((a.sweep - PI).abs() < 1e-15);
        let b = Arc::new(c, 1.0, Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0), false);
        assert!((b.sweep + PI).abs() < 1e-15);
        let q = Arc::new(c, 1.0, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), false);
        assert!((q.sweep + 1.5 * PI).abs() < 1e-15);
    }

    #[test]
    fn arc_direction_membership() {
        let a = Arc::new(Vec2::zeros(), 1.0, Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0), true);
        assert!(a.contains_direction(Vec2::new(0.0, 1.0)));
        assert!(!a.contains_direction(Vec2::new(0.0, -1.0)));
        let b = Arc::new(Vec2::zeros(), 1.0, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0), false);
        assert!(b.contains_direction(Vec2::new(0.0, -1.0)));
        assert!(b.contains_direction(Vec2::new(-1.0, 0.0)));
        assert!(!b.contains_direction(Vec2::new(1.0, 1.0)));
    }

    #[test]
    fn half_disk_area_and_moment() {
        let arc = Edge::Arc(Arc::new(Vec2::zeros(), 1.0, Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0), true));
        let chord = Edge::Segment(Segment { from: Vec2::new(-1.0, 0.0), to: Vec2::new(1.0, 0.0) });
        let area = 0.5 * (arc.twice_area_term() + chord.twice_area_term());
        assert!((area - PI / 2.0).abs() < 1e-15);
        let m = arc.first_moment_term() + chord.first_moment_term();
        // centroid of a half-disk: 4/(3π)
        assert!((m.y / area - 4.0 / (3.0 * PI)).abs() < 1e-15);
        assert!(m.x.abs() < 1e-15);
    }
}
