//! The Minkowski difference of two placed solids, through support points.
//!
//! With B placed in A's frame by x ↦ R x + d, the difference D = B − A holds
//! the origin exactly when the solids meet, and the signed separation along
//! a unit n (from A towards B) is s(n) = n·d − h_A(n) − h_B(−Rᵀn) = n·w,
//! w the point of D farthest along −n.

use std::cell::Cell;

use nalgebra::Matrix3;

use crate::{Pose, Solid, Vec3};

/// Polyhedra with at least this many vertices find support points by
/// climbing their vertex graph from the last one found; smaller ones scan.
const CLIMB_FROM: usize = 20;

/// Two solids, the second placed in the first's frame.
pub(crate) struct Placed<'a> {
    pub a: &'a Solid,
    pub b: &'a Solid,
    pub rotation: Matrix3<f64>,
    pub offset: Vec3,
    /// The last support vertex of each polyhedron, where the next climb starts.
    hints: [Cell<usize>; 2],
}

impl<'a> Placed<'a> {
    /// `b` placed in `a`'s frame by `b_in_a`.
    pub fn new(a: &'a Solid, b: &'a Solid, b_in_a: &Pose) -> Self {
        Placed {
            a,
            b,
            rotation: b_in_a.rotation.to_rotation_matrix().into_inner(),
            offset: b_in_a.translation.vector,
            hints: [Cell::new(0), Cell::new(0)],
        }
    }

    /// The point of D = B − A farthest along `u`.
    #[inline]
    pub fn support(&self, u: &Vec3) -> Vec3 {
        let in_b = self.rotation.tr_mul(u);
        self.offset + self.rotation * support(self.b, &in_b, &self.hints[1])
            - support(self.a, &(-u), &self.hints[0])
    }

    /// The separation s(n) along a unit `n` and the point of D that gives it.
    #[inline]
    pub fn separation_along(&self, n: &Vec3) -> (f64, Vec3) {
        let w = self.support(&(-n));
        (n.dot(&w), w)
    }

    /// A bound on the rounding error of any s(n): a few hundred ulps of the
    /// largest coordinate involved.
    pub fn rounding(&self) -> f64 {
        ROUNDING * (self.offset.norm() + self.a.circumradius() + self.b.circumradius())
    }
}

/// Relative rounding bound of one separation value (each is a handful of
/// dot products and one rotation, each within a few ulps).
pub(crate) const ROUNDING: f64 = 256.0 * f64::EPSILON;

/// A support point of `s` along `n`, climbing from `hint` on large polyhedra.
#[inline]
fn support(s: &Solid, n: &Vec3, hint: &Cell<usize>) -> Vec3 {
    match s {
        Solid::Polyhedron(p) if p.vertices().len() >= CLIMB_FROM => {
            let i = p.climb(n, hint.get());
            hint.set(i);
            p.vertices()[i]
        }
        _ => s.support_point(n),
    }
}
