//! [`RigidMotion`]: what a rigid motion of either dimension does, and
//! [`Motion`], the motion type of a dimension.

use crate::space::Space;
use std::fmt::Debug;

/// The rigid motion of dimension `S`: [`crate::Motion2`] in the plane,
/// [`crate::Motion3`] in space.
pub type Motion<S> = <S as Space>::Motion;

/// Where body `b` sits in the body frame of body `a`, as the motion that
/// maps `b`'s body frame into `a`'s (the overlap predicates take this
/// relative view of a pair).
pub type Pose<S> = Motion<S>;

/// A rigid motion `p ↦ R p + offset` of the dimension `S`.
///
/// Placing a body at `offset` turned by `R` maps its body-frame points to
/// the outer frame: [`RigidMotion::apply`] takes a point out of the body
/// frame, [`RigidMotion::apply_inverse`] brings one in.
pub trait RigidMotion<S: Space>: Copy + Debug + PartialEq + Send + Sync {
    /// The motion that moves nothing.
    const IDENTITY: Self;

    /// The rotation `rotation` followed by the translation `offset`.
    fn from_parts(offset: S::Vector, rotation: S::Rotation) -> Self;

    /// The translation: where the body frame's origin goes.
    fn offset(&self) -> S::Vector;

    /// The rotation.
    fn rotation(&self) -> S::Rotation;

    /// The image of the point `p`: `R p + offset`.
    fn apply(&self, p: S::Vector) -> S::Vector;

    /// The point whose image is `p`: `Rᵀ (p − offset)`.
    fn apply_inverse(&self, p: S::Vector) -> S::Vector;

    /// Rotates `v` by the rotation (no translation).
    fn rotate(&self, v: S::Vector) -> S::Vector;

    /// Rotates `v` by the inverse rotation.
    fn rotate_back(&self, v: S::Vector) -> S::Vector;

    /// The inverse motion.
    fn inverse(&self) -> Self;

    /// `self` after `first`: the motion `p ↦ self.apply(first.apply(p))`.
    fn after(&self, first: &Self) -> Self;

    /// The pose of body `b` seen from body `a`, both placed in a common
    /// frame: `a⁻¹ ∘ b`.
    fn relative_to(a: &Self, b: &Self) -> Self {
        a.inverse().after(b)
    }
}
