//! [`Motion`]: a rigid motion of the plane, and [`Pose`], the same type read
//! as where one body sits in the frame of another.

use crate::edge::Vec2;

/// A rigid motion `p ↦ R p + offset`, `R` the rotation by an angle kept as
/// its cosine and sine (so that motions compose without trigonometry).
///
/// Placing a body at `offset` turned by the angle maps its body-frame
/// points to the outer frame: [`Motion::apply`] takes a point out of the
/// body frame, [`Motion::apply_inverse`] brings one in.
///
/// # Example
/// ```
/// use densest_shapes::{Motion, Vec2};
/// let m = Motion::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
/// let p = m.apply(Vec2::new(1.0, 0.0));
/// assert!((p - Vec2::new(1.0, 3.0)).norm() < 1e-15);
/// assert!((m.apply_inverse(p) - Vec2::new(1.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// The translation: where the body frame's origin goes.
    pub offset: Vec2,
    /// `cos` of the angle.
    pub cos: f64,
    /// `sin` of the angle.
    pub sin: f64,
}

/// Where shape `b` sits in the body frame of shape `a`: its centroid offset
/// and its rotation relative to `a`, as the motion that maps `b`'s body frame
/// into `a`'s. The overlap predicate takes this relative view of a pair.
pub type Pose = Motion;

impl Motion {
    /// The motion that moves nothing.
    pub const IDENTITY: Motion = Motion { offset: Vec2::new(0.0, 0.0), cos: 1.0, sin: 0.0 };

    /// The turn by `angle` (radians) followed by the translation `(dx, dy)`.
    pub fn new(dx: f64, dy: f64, angle: f64) -> Motion {
        Motion::from_angle(angle, Vec2::new(dx, dy))
    }

    /// The turn by `angle` (radians) followed by the translation `offset`.
    pub fn from_angle(angle: f64, offset: Vec2) -> Motion {
        let (sin, cos) = angle.sin_cos();
        Motion { offset, cos, sin }
    }

    /// The angle of the rotation, in `(−π, π]`.
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// Relative pose of body `b` seen from body `a`, both given in a common
    /// frame by centroid and `(cos, sin)` of their angles: `a⁻¹ ∘ b`.
    #[inline]
    pub fn relative(pa: Vec2, ca: f64, sa: f64, pb: Vec2, cb: f64, sb: f64) -> Pose {
        let d = pb - pa;
        Pose {
            offset: Vec2::new(ca * d.x + sa * d.y, -sa * d.x + ca * d.y),
            cos: ca * cb + sa * sb,
            sin: ca * sb - sa * cb,
        }
    }

    /// The image of the point `p`: `R p + offset`.
    #[inline(always)]
    pub fn apply(&self, p: Vec2) -> Vec2 {
        Vec2::new(
            self.cos * p.x - self.sin * p.y + self.offset.x,
            self.sin * p.x + self.cos * p.y + self.offset.y,
        )
    }

    /// The point whose image is `p`: `Rᵀ (p − offset)`.
    #[inline(always)]
    pub fn apply_inverse(&self, p: Vec2) -> Vec2 {
        self.rotate_back(p - self.offset)
    }

    /// Rotates `v` by the rotation (no translation).
    #[inline(always)]
    pub fn rotate(&self, v: Vec2) -> Vec2 {
        Vec2::new(self.cos * v.x - self.sin * v.y, self.sin * v.x + self.cos * v.y)
    }

    /// Rotates `v` by the inverse rotation.
    #[inline(always)]
    pub fn rotate_back(&self, v: Vec2) -> Vec2 {
        Vec2::new(self.cos * v.x + self.sin * v.y, -self.sin * v.x + self.cos * v.y)
    }

    /// The inverse motion.
    #[inline(always)]
    pub fn inverse(&self) -> Motion {
        let offset = self.rotate_back(-self.offset);
        Motion { offset, cos: self.cos, sin: -self.sin }
    }

    /// `self` after `first`: the motion `p ↦ self.apply(first.apply(p))`.
    #[inline]
    pub fn after(&self, first: &Motion) -> Motion {
        Motion {
            offset: self.apply(first.offset),
            cos: self.cos * first.cos - self.sin * first.sin,
            sin: self.sin * first.cos + self.cos * first.sin,
        }
    }

    /// A random motion for tests: offset uniform over the disk of radius
    /// `reach`, angle uniform.
    #[cfg(test)]
    pub(crate) fn random_within(rng: &mut impl rand::Rng, reach: f64) -> Motion {
        use std::f64::consts::TAU;
        let (r, phi, theta) =
            (reach * rng.random::<f64>().sqrt(), TAU * rng.random::<f64>(), TAU * rng.random::<f64>());
        Motion { cos: theta.cos(), sin: theta.sin(), offset: Vec2::new(r * phi.cos(), r * phi.sin()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_composition_undo_each_other() {
        let a = Motion::new(0.3, -1.2, 0.7);
        let b = Motion::new(-2.0, 0.5, -2.1);
        let p = Vec2::new(0.4, 1.9);
        assert!((a.inverse().apply(a.apply(p)) - p).norm() < 1e-14);
        assert!((a.after(&b).apply(p) - a.apply(b.apply(p))).norm() < 1e-14);
        assert!((a.after(&b).angle() - (0.7 - 2.1)).abs() < 1e-14);
        let r = Motion::relative(a.offset, a.cos, a.sin, b.offset, b.cos, b.sin);
        assert!((a.after(&r).apply(p) - b.apply(p)).norm() < 1e-14);
        assert!((a.rotate_back(a.rotate(p)) - p).norm() < 1e-15);
        assert_eq!(Motion::IDENTITY.apply(p), p);
    }
}
