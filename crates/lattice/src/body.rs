//! Centrally symmetric convex bodies in the plane, through their gauge
//! functions.
//!
//! The gauge (Minkowski functional) of a body `K` containing the origin is
//! `‖v‖_K = min { λ ≥ 0 : v ∈ λK }`. For centrally symmetric convex `K` it is
//! a norm, and `K` placed at every site of a lattice Λ packs (interiors
//! disjoint) exactly when `‖R‖_K ≥ 2` for every nonzero `R ∈ Λ`.

use crate::error::LatticeError;
use densest_shapes::{Edge, Shape, Vec2, edge::cross};

/// A centrally symmetric convex body in the plane, centred on the origin.
pub trait Body2: Sync {
    /// The gauge `‖v‖_K` (a norm).
    fn gauge(&self, v: Vec2) -> f64;
    /// The gradient of the gauge at `v ≠ 0` (any subgradient at a corner).
    fn gauge_grad(&self, v: Vec2) -> Vec2;
    /// Area of the body.
    fn area(&self) -> f64;
    /// Radius of the largest disk about the origin inside the body.
    fn inradius(&self) -> f64;
    /// Radius of the smallest disk about the origin containing the body.
    fn circumradius(&self) -> f64;
}

/// The ellipse with semi-axis `a` along x and `b` along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    /// Semi-axis along the body's x axis.
    pub a: f64,
    /// Semi-axis along the body's y axis.
    pub b: f64,
}

impl Ellipse {
    /// The ellipse of aspect ratio `x`: semi-axes `x` (along the body x axis) and 1.
    pub fn with_aspect(x: f64) -> Result<Ellipse, LatticeError> {
        check_aspect(x)?;
        Ok(Ellipse { a: x, b: 1.0 })
    }
}

impl Body2 for Ellipse {
    fn gauge(&self, v: Vec2) -> f64 {
        ((v.x / self.a).powi(2) + (v.y / self.b).powi(2)).sqrt()
    }
    fn gauge_grad(&self, v: Vec2) -> Vec2 {
        let g = self.gauge(v);
        Vec2::new(v.x / (self.a * self.a * g), v.y / (self.b * self.b * g))
    }
    fn area(&self) -> f64 {
        std::f64::consts::PI * self.a * self.b
    }
    fn inradius(&self) -> f64 {
        self.a.min(self.b)
    }
    fn circumradius(&self) -> f64 {
        self.a.max(self.b)
    }
}

/// The rectangle `[-hx, hx] × [-hy, hy]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    /// Half the length along the body's x axis.
    pub hx: f64,
    /// Half the width along the body's y axis.
    pub hy: f64,
}

impl Rectangle {
    /// The rectangle of aspect ratio `x` (length `l = x` along the body x
    /// axis, width `w = 1`).
    pub fn with_aspect(x: f64) -> Result<Rectangle, LatticeError> {
        check_aspect(x)?;
        Ok(Rectangle { hx: 0.5 * x, hy: 0.5 })
    }
}

impl Body2 for Rectangle {
    fn gauge(&self, v: Vec2) -> f64 {
        (v.x.abs() / self.hx).max(v.y.abs() / self.hy)
    }
    fn gauge_grad(&self, v: Vec2) -> Vec2 {
        if v.x.abs() / self.hx >= v.y.abs() / self.hy {
            Vec2::new(v.x.signum() / self.hx, 0.0)
        } else {
            Vec2::new(0.0, v.y.signum() / self.hy)
        }
    }
    fn area(&self) -> f64 {
        4.0 * self.hx * self.hy
    }
    fn inradius(&self) -> f64 {
        self.hx.min(self.hy)
    }
    fn circumradius(&self) -> f64 {
        self.hx.hypot(self.hy)
    }
}

/// Checks that an aspect ratio is positive and finite.
pub(crate) fn check_aspect(x: f64) -> Result<(), LatticeError> {
    if x.is_finite() && x > 0.0 { Ok(()) } else { Err(LatticeError::BadAspect(x)) }
}

/// One boundary edge of a [`ShapeBody`], with the polar angle where the
/// cone it subtends from the origin begins.
#[derive(Clone, Copy, Debug)]
enum Piece {
    /// A segment from `a` with direction `d`: the gauge is
    /// `cross(v, d) / cross(a, d)` (`inv` holds `1 / cross(a, d)`).
    Segment { d: Vec2, inv: f64 },
    /// An outward arc of the circle `|p − c| = r`.
    Arc { c: Vec2, k: f64 },
}

/// A convex, centrally symmetric shape of the shapes crate, as a gauge.
///
/// The ray from the origin in direction `v` leaves a convex body through
/// exactly one boundary edge; that edge is found by binary search over the
/// polar angles of the edges' start points (monotone along a convex
/// counter-clockwise boundary around an interior point), and the exit point
/// is found in closed form (linear for a segment, a quadratic for an arc).
#[derive(Clone, Debug)]
pub struct ShapeBody {
    starts: Vec<f64>,
    pieces: Vec<Piece>,
    area: f64,
    inradius: f64,
    circumradius: f64,
}

impl ShapeBody {
    /// Wraps a shape, refusing (with the reason) shapes that are not convex,
    /// not centrally symmetric, spiked or degenerate.
    pub fn new(shape: &Shape) -> Result<ShapeBody, LatticeError> {
        let name = shape.label().to_string();
        if !shape.spikes().is_empty() {
            return Err(LatticeError::HasSpikes(name));
        }
        if !shape.is_convex() {
            return Err(LatticeError::NotConvex(name));
        }
        if !shape.is_centrally_symmetric() {
            return Err(LatticeError::NotCentrallySymmetric(name));
        }
        let inradius = shape.inradius();
        if inradius.is_nan() || inradius <= 0.0 || shape.area().is_nan() || shape.area() <= 0.0 {
            return Err(LatticeError::Degenerate(name, "no disk about the centroid fits inside".into()));
        }
        let mut items: Vec<(f64, Piece)> = Vec::new();
        for e in shape.boundary() {
            let from = e.from();
            let angle = from.y.atan2(from.x);
            let piece = match e {
                Edge::Segment(s) => {
                    let d = s.to - s.from;
                    let den = cross(s.from, d);
                    if den.is_nan() || den <= 0.0 {
                        return Err(LatticeError::Degenerate(
                            name,
                            "an edge does not face away from the centroid".into(),
                        ));
                    }
                    Piece::Segment { d, inv: 1.0 / den }
                }
                Edge::Arc(a) => {
                    if !a.ccw {
                        return Err(LatticeError::NotConvex(name));
                    }
                    Piece::Arc { c: a.center, k: a.center.norm_squared() - a.radius * a.radius }
                }
                Edge::Spike(_) => return Err(LatticeError::HasSpikes(name)),
            };
            items.push((angle, piece));
        }
        items.sort_by(|p, q| p.0.total_cmp(&q.0));
        Ok(ShapeBody {
            starts: items.iter().map(|p| p.0).collect(),
            pieces: items.into_iter().map(|p| p.1).collect(),
            area: shape.area(),
            inradius,
            circumradius: shape.circumradius(),
        })
    }

    /// The edge whose cone contains the direction `v`.
    fn piece(&self, v: Vec2) -> &Piece {
        let ang = v.y.atan2(v.x);
        // Last start ≤ ang; wrapping to the last edge when ang precedes all starts.
        let i = self.starts.partition_point(|&s| s <= ang);
        if i == 0 { &self.pieces[self.pieces.len() - 1] } else { &self.pieces[i - 1] }
    }

    /// For an arc: the exit parameter `t` with `|t v − c| = r`, the larger root.
    fn arc_exit(v: Vec2, c: Vec2, k: f64) -> f64 {
        let vv = v.norm_squared();
        let vc = v.dot(&c);
        let disc = (vc * vc - vv * k).max(0.0);
        let q = vc + vc.signum() * disc.sqrt();
        let (r1, r2) = if q == 0.0 { ((-k / vv).max(0.0).sqrt(), 0.0) } else { (q / vv, k / q) };
        r1.max(r2)
    }
}

impl Body2 for ShapeBody {
    fn gauge(&self, v: Vec2) -> f64 {
        match *self.piece(v) {
            Piece::Segment { d, inv, .. } => cross(v, d) * inv,
            Piece::Arc { c, k } => 1.0 / ShapeBody::arc_exit(v, c, k),
        }
    }
    fn gauge_grad(&self, v: Vec2) -> Vec2 {
        match *self.piece(v) {
            Piece::Segment { d, inv } => Vec2::new(d.y, -d.x) * inv,
            Piece::Arc { c, k } => {
                let t = ShapeBody::arc_exit(v, c, k);
                let p = t * v - c;
                p / (t * (t * v.norm_squared() - v.dot(&c)))
            }
        }
    }
    fn area(&self) -> f64 {
        self.area
    }
    fn inradius(&self) -> f64 {
        self.inradius
    }
    fn circumradius(&self) -> f64 {
        self.circumradius
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_shapes::{Arc, Segment};

    fn rect_shape(hx: f64, hy: f64) -> Shape {
        let p = [Vec2::new(-hx, -hy), Vec2::new(hx, -hy), Vec2::new(hx, hy), Vec2::new(-hx, hy)];
        let edges = (0..4).map(|i| Edge::Segment(Segment { from: p[i], to: p[(i + 1) % 4] })).collect();
        Shape::new("rect", edges, vec![]).unwrap()
    }

    fn stadium(half: f64, r: f64) -> Shape {
        let pi = std::f64::consts::PI;
        let edges = vec![
            Edge::Segment(Segment { from: Vec2::new(-half, -r), to: Vec2::new(half, -r) }),
            Edge::Arc(Arc::from_angles(Vec2::new(half, 0.0), r, -0.5 * pi, pi)),
            Edge::Segment(Segment { from: Vec2::new(half, r), to: Vec2::new(-half, r) }),
            Edge::Arc(Arc::from_angles(Vec2::new(-half, 0.0), r, 0.5 * pi, pi)),
        ];
        Shape::new("stadium", edges, vec![]).unwrap()
    }

    #[test]
    fn shape_gauge_of_a_rectangle_matches_the_closed_form() {
        let body = ShapeBody::new(&rect_shape(1.5, 0.5)).unwrap();
        let exact = Rectangle { hx: 1.5, hy: 0.5 };
        for i in 0..997 {
            let a = i as f64 * 0.0063 - 3.1;
            let v = Vec2::new(a.cos(), a.sin()) * (0.3 + i as f64 * 0.01);
            assert!((body.gauge(v) - exact.gauge(v)).abs() <= 1e-13 * exact.gauge(v), "{a}");
        }
    }

    #[test]
    fn shape_gauge_puts_boundary_points_at_one() {
        let shape = stadium(0.7, 0.4);
        let body = ShapeBody::new(&shape).unwrap();
        for e in shape.boundary() {
            for p in [e.from(), 0.5 * (e.from() + e.to())] {
                let p = match e {
                    Edge::Arc(a) if p != e.from() => a.midpoint(),
                    _ => p,
                };
                assert!((body.gauge(p) - 1.0).abs() < 1e-12, "{p:?}: {}", body.gauge(p));
                assert!((body.gauge(-2.5 * p) - 2.5).abs() < 1e-12);
            }
        }
        // Gradient against a central difference.
        for i in 0..50 {
            let a = 0.13 * i as f64;
            let v = Vec2::new(a.cos(), a.sin());
            let h = 1e-6;
            let num = Vec2::new(
                (body.gauge(v + Vec2::new(h, 0.0)) - body.gauge(v - Vec2::new(h, 0.0))) / (2.0 * h),
                (body.gauge(v + Vec2::new(0.0, h)) - body.gauge(v - Vec2::new(0.0, h))) / (2.0 * h),
            );
            assert!((num - body.gauge_grad(v)).norm() < 1e-6, "{a}");
        }
    }

    #[test]
    fn refuses_non_convex_and_asymmetric_shapes() {
        let tri = densest_shapes::families::regular_polygon(3).unwrap();
        assert!(matches!(ShapeBody::new(&tri), Err(LatticeError::NotCentrallySymmetric(_))));
        let cross = densest_shapes::families::fat_cross(0.4).unwrap();
        assert!(matches!(ShapeBody::new(&cross), Err(LatticeError::NotConvex(_))));
        let hexagon = densest_shapes::families::regular_polygon(6).unwrap();
        assert!(ShapeBody::new(&hexagon).is_ok());
    }
}
