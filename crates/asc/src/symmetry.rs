//! The point group of one shape about its centroid, and the orthogonal maps
//! of the plane that structure detection composes with it.
//!
//! The point group of a bounded figure is cyclic (`k` rotations by
//! `2π/k`) or dihedral (those and `k` mirror lines at angles
//! `α₀ + π m / k`). Candidates are the rotations and reflections that take
//! one outermost outline vertex to another; each is kept when every sample
//! of the outline (edge ends, and points at a third and two thirds along
//! each edge, spikes included) lands on the outline again.

use densest_shapes::{Edge, Shape, Vec2};
use std::f64::consts::{PI, TAU};

/// An orthogonal map of the plane: a rotation by `angle`, or the
/// reflection `R(angle) F` (with `F` the mirror in the x-axis), whose
/// mirror line makes the angle `angle / 2` with the x-axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Orthogonal {
    /// Rotation by the angle (radians).
    Rotation(f64),
    /// Reflection `R(angle) F`.
    Reflection(f64),
}

impl Orthogonal {
    /// The image of `v`.
    pub(crate) fn apply(self, v: Vec2) -> Vec2 {
        let (angle, w) = match self {
            Orthogonal::Rotation(a) => (a, v),
            Orthogonal::Reflection(a) => (a, Vec2::new(v.x, -v.y)),
        };
        let (s, c) = angle.sin_cos();
        Vec2::new(c * w.x - s * w.y, s * w.x + c * w.y)
    }
}

/// The point group of a shape about its centroid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PointGroup {
    /// Order `k` of the rotation subgroup (rotations by `2π/k`).
    pub(crate) rotations: usize,
    /// The angle of one mirror line, if the shape has mirrors.
    pub(crate) mirror: Option<f64>,
}

impl PointGroup {
    /// The point group of `shape`, each candidate checked to `tolerance`
    /// (relative to the circumradius).
    pub(crate) fn of(shape: &Shape, tolerance: f64) -> PointGroup {
        let radius = shape.circumradius();
        let tol = tolerance * radius;
        let samples = outline_samples(shape);
        let on_outline = |p: Vec2| shape.edges().any(|e| e.distance_to(p) <= tol);
        let keeps = |map: Orthogonal| samples.iter().all(|&p| on_outline(map.apply(p)));
        let corners: Vec<Vec2> = shape.edges().map(|e| e.from()).collect();
        let outermost = corners.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let rim: Vec<Vec2> = corners.into_iter().filter(|p| p.norm() >= outermost - tol).collect();
        let v0 = rim[0];
        let a0 = v0.y.atan2(v0.x);
        let mut turns: Vec<f64> = Vec::new();
        let mut mirror = None;
        for v in &rim {
            let a = v.y.atan2(v.x);
            // v0 turned onto v (a rotation), or mirrored onto v in the
            // bisecting line (the reflection R(a + a0) F).
            let turn = (a - a0).rem_euclid(TAU);
            let new = turns.iter().all(|t| (t - turn).abs() > tolerance);
            if new && turn > tolerance && turn < TAU - tolerance && keeps(Orthogonal::Rotation(turn)) {
                turns.push(turn);
            }
            if mirror.is_none() && keeps(Orthogonal::Reflection(a + a0)) {
                mirror = Some(0.5 * (a + a0));
            }
        }
        PointGroup { rotations: turns.len() + 1, mirror }
    }

    /// Whether `g` maps a particle at angle `from` onto the orientation of
    /// a particle at angle `to`: `R(to)⁻¹ g R(from)` is in the group, to
    /// `tolerance` radians.
    pub(crate) fn relates(&self, g: Orthogonal, from: f64, to: f64, tolerance: f64) -> bool {
        let period = TAU / self.rotations as f64;
        let residue = match g {
            Orthogonal::Rotation(a) => a + from - to,
            // R(-to) R(a) F R(from) = R(a - to - from) F, a mirror of the
            // shape when a - to - from = 2 α₀ (mod 2π / k).
            Orthogonal::Reflection(a) => match self.mirror {
                Some(alpha) => a - to - from - 2.0 * alpha,
                None => return false,
            },
        };
        let r = residue.rem_euclid(period);
        r <= tolerance || r >= period - tolerance
    }
}

/// Edge ends and points at a third and two thirds along every edge.
fn outline_samples(shape: &Shape) -> Vec<Vec2> {
    let mut out = Vec::new();
    for e in shape.edges() {
        for t in [0.0, 1.0 / 3.0, 2.0 / 3.0] {
            out.push(point_along(&e, t));
        }
    }
    out
}

/// The point a fraction `t` along an edge.
fn point_along(e: &Edge, t: f64) -> Vec2 {
    match e {
        Edge::Segment(s) | Edge::Spike(s) => s.from + t * (s.to - s.from),
        Edge::Arc(a) => a.center + Orthogonal::Rotation(t * a.sweep).apply(a.from - a.center),
    }
}

/// `x` reduced to `[0, π)` (the angle of an undirected line).
pub(crate) fn line_angle(x: f64) -> f64 {
    let r = x.rem_euclid(PI);
    if r >= PI - 1e-12 { 0.0 } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_shapes::families;

    #[test]
    fn point_groups_of_the_families() {
        let tol = 1e-9;
        let cases = [
            (families::regular_polygon(5).unwrap(), 5, true),
            (families::regular_polygon(8).unwrap(), 8, true),
            (families::fat_cross(0.3).unwrap(), 4, true),
            (families::curved_triangle(0.3).unwrap(), 3, true),
            (families::curved_triangle(-0.5).unwrap(), 3, true),
            (families::moon(0.5).unwrap(), 1, true),
        ];
        for (shape, k, mirrored) in cases {
            let g = PointGroup::of(&shape, tol);
            assert_eq!((g.rotations, g.mirror.is_some()), (k, mirrored), "{}", shape.label());
            assert_eq!(g.rotations.is_multiple_of(2), shape.is_centrally_symmetric(), "{}", shape.label());
        }
    }

    #[test]
    fn relates_compares_orientations_modulo_the_shape() {
        let g = PointGroup { rotations: 3, mirror: Some(0.0) };
        assert!(g.relates(Orthogonal::Rotation(0.0), 0.1, 0.1 + TAU / 3.0, 1e-9));
        assert!(!g.relates(Orthogonal::Rotation(0.0), 0.1, 0.2, 1e-9));
        assert!(g.relates(Orthogonal::Rotation(0.5), 0.1, 0.6, 1e-9));
        // The reflection in the x-axis maps angle θ to −θ.
        assert!(g.relates(Orthogonal::Reflection(0.0), 0.4, -0.4, 1e-9));
        assert!(!PointGroup { mirror: None, ..g }.relates(Orthogonal::Reflection(0.0), 0.4, -0.4, 1e-9));
        let v = Orthogonal::Reflection(PI / 2.0).apply(Vec2::new(1.0, 0.0));
        assert!((v - Vec2::new(0.0, 1.0)).norm() < 1e-15, "mirror line at π/4");
    }
}
