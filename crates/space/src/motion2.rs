//! [`Motion2`]: a rigid motion of the plane, its rotation kept as the
//! cosine and sine of the angle ([`Rot2`]).

use crate::motion::RigidMotion;
use crate::space::D2;
use nalgebra::Vector2;

type Vec2 = Vector2<f64>;

/// A rotation of the plane by its angle's cosine and sine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot2 {
    /// `cos` of the angle.
    pub cos: f64,
    /// `sin` of the angle.
    pub sin: f64,
}

impl Rot2 {
    /// The rotation by `angle` (radians).
    pub fn from_angle(angle: f64) -> Rot2 {
        let (sin, cos) = angle.sin_cos();
        Rot2 { cos, sin }
    }

    /// The angle of the rotation, in `(−π, π]`.
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }
}

/// A rigid motion `p ↦ R p + offset`, `R` the rotation by an angle kept as
/// its cosine and sine (so that motions compose without trigonometry). The
/// plane's [`crate::Motion`]; the fields are public, as the 2D overlap code
/// reads them directly.
///
/// # Example
/// ```
/// use densest_space::Motion2;
/// use nalgebra::Vector2;
/// let m = Motion2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
/// let p = m.apply(Vector2::new(1.0, 0.0));
/// assert!((p - Vector2::new(1.0, 3.0)).norm() < 1e-15);
/// assert!((m.apply_inverse(p) - Vector2::new(1.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion2 {
    /// The translation: where the body frame's origin goes.
    pub offset: Vec2,
    /// `cos` of the angle.
    pub cos: f64,
    /// `sin` of the angle.
    pub sin: f64,
}

impl Motion2 {
    /// The motion that moves nothing.
    pub const IDENTITY: Motion2 = Motion2 { offset: Vec2::new(0.0, 0.0), cos: 1.0, sin: 0.0 };

    /// The turn by `angle` (radians) followed by the translation `(dx, dy)`.
    pub fn new(dx: f64, dy: f64, angle: f64) -> Motion2 {
        Motion2::from_angle(angle, Vec2::new(dx, dy))
    }

    /// The turn by `angle` (radians) followed by the translation `offset`.
    pub fn from_angle(angle: f64, offset: Vec2) -> Motion2 {
        let (sin, cos) = angle.sin_cos();
        Motion2 { offset, cos, sin }
    }

    /// The angle of the rotation, in `(−π, π]`.
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// Relative pose of body `b` seen from body `a`, both given in a common
    /// frame by centroid and `(cos, sin)` of their angles: `a⁻¹ ∘ b`.
    #[inline]
    pub fn relative(pa: Vec2, ca: f64, sa: f64, pb: Vec2, cb: f64, sb: f64) -> Motion2 {
        let d = pb - pa;
        Motion2 {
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
    pub fn inverse(&self) -> Motion2 {
        let offset = self.rotate_back(-self.offset);
        Motion2 { offset, cos: self.cos, sin: -self.sin }
    }

    /// `self` after `first`: the motion `p ↦ self.apply(first.apply(p))`.
    #[inline]
    pub fn after(&self, first: &Motion2) -> Motion2 {
        Motion2 {
            offset: self.apply(first.offset),
            cos: self.cos * first.cos - self.sin * first.sin,
            sin: self.sin * first.cos + self.cos * first.sin,
        }
    }
}

impl RigidMotion<D2> for Motion2 {
    const IDENTITY: Motion2 = Motion2::IDENTITY;

    fn from_parts(offset: Vec2, rotation: Rot2) -> Motion2 {
        Motion2 { offset, cos: rotation.cos, sin: rotation.sin }
    }

    fn offset(&self) -> Vec2 {
        self.offset
    }

    fn rotation(&self) -> Rot2 {
        Rot2 { cos: self.cos, sin: self.sin }
    }

    #[inline(always)]
    fn apply(&self, p: Vec2) -> Vec2 {
        Motion2::apply(self, p)
    }

    #[inline(always)]
    fn apply_inverse(&self, p: Vec2) -> Vec2 {
        Motion2::apply_inverse(self, p)
    }

    #[inline(always)]
    fn rotate(&self, v: Vec2) -> Vec2 {
        Motion2::rotate(self, v)
    }

    #[inline(always)]
    fn rotate_back(&self, v: Vec2) -> Vec2 {
        Motion2::rotate_back(self, v)
    }

    #[inline(always)]
    fn inverse(&self) -> Motion2 {
        Motion2::inverse(self)
    }

    #[inline]
    fn after(&self, first: &Motion2) -> Motion2 {
        Motion2::after(self, first)
    }

    #[inline]
    fn relative_to(a: &Motion2, b: &Motion2) -> Motion2 {
        Motion2::relative(a.offset, a.cos, a.sin, b.offset, b.cos, b.sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_composition_undo_each_other() {
        let a = Motion2::new(0.3, -1.2, 0.7);
        let b = Motion2::new(-2.0, 0.5, -2.1);
        let p = Vec2::new(0.4, 1.9);
        assert!((a.inverse().apply(a.apply(p)) - p).norm() < 1e-14);
        assert!((a.after(&b).apply(p) - a.apply(b.apply(p))).norm() < 1e-14);
        assert!((a.after(&b).angle() - (0.7 - 2.1)).abs() < 1e-14);
        let r = Motion2::relative(a.offset, a.cos, a.sin, b.offset, b.cos, b.sin);
        assert!((a.after(&r).apply(p) - b.apply(p)).norm() < 1e-14);
        assert!((a.rotate_back(a.rotate(p)) - p).norm() < 1e-15);
        assert_eq!(Motion2::IDENTITY.apply(p), p);
    }

    #[test]
    fn the_generic_relative_pose_is_the_closed_form() {
        let a = Motion2::new(0.3, -1.2, 0.7);
        let b = Motion2::new(-2.0, 0.5, -2.1);
        let r = <Motion2 as RigidMotion<D2>>::relative_to(&a, &b);
        let generic = a.inverse().after(&b);
        assert!((r.offset - generic.offset).norm() < 1e-14);
        assert!((r.cos - generic.cos).abs() < 1e-15 && (r.sin - generic.sin).abs() < 1e-15);
        let composed = a.after(&a.inverse());
        assert!(composed.offset.norm() < 1e-15 && (composed.cos - 1.0).abs() < 1e-15);
        assert!(composed.sin.abs() < 1e-15);
        let turn = Rot2::from_angle(0.7);
        assert_eq!(Motion2::from_parts(a.offset, turn), a);
        assert!((a.rotation().angle() - 0.7).abs() < 1e-15);
    }
}
