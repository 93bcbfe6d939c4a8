//! [`Motion3`]: a rigid motion of space, its rotation a unit quaternion.

use crate::motion::RigidMotion;
use crate::space::D3;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

type Vec3 = Vector3<f64>;

/// A rigid motion `p ↦ R(q) p + offset` of space, `q` a unit quaternion:
/// space's [`crate::Motion`]. `q` and `−q` are the same rotation, so the
/// same motion: `==` says so (nalgebra's unit quaternions compare that
/// way), [`Motion3::canonical`] picks the one stored, and
/// [`Motion3::same_as`] compares motions by their action, within a
/// tolerance.
///
/// # Example
/// ```
/// use densest_space::{Motion3, RigidMotion};
/// use nalgebra::{UnitQuaternion, Vector3};
/// let quarter = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
/// let m = Motion3 { offset: Vector3::new(1.0, 2.0, 3.0), rotation: quarter };
/// let p = m.apply(Vector3::new(1.0, 0.0, 0.0));
/// assert!((p - Vector3::new(1.0, 3.0, 3.0)).norm() < 1e-15);
/// assert!((m.apply_inverse(p) - Vector3::x()).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion3 {
    /// The translation: where the body frame's origin goes.
    pub offset: Vec3,
    /// The rotation.
    pub rotation: UnitQuaternion<f64>,
}

impl Motion3 {
    /// The same motion with the quaternion's scalar part `w ≥ 0` (of `q`
    /// and `−q`, the one the packing files store).
    pub fn canonical(&self) -> Motion3 {
        if self.rotation.w >= 0.0 {
            *self
        } else {
            let q = self.rotation.quaternion();
            Motion3 {
                offset: self.offset,
                rotation: UnitQuaternion::new_unchecked(Quaternion::from(-q.coords)),
            }
        }
    }

    /// Whether `self` and `other` move every point of the ball of radius
    /// `reach` about the origin to within `tolerance` of each other.
    pub fn same_as(&self, other: &Motion3, reach: f64, tolerance: f64) -> bool {
        let turn = (self.rotation.to_rotation_matrix().matrix()
            - other.rotation.to_rotation_matrix().matrix())
        .norm();
        (self.offset - other.offset).norm() + reach * turn <= tolerance
    }
}

impl RigidMotion<D3> for Motion3 {
    const IDENTITY: Motion3 = Motion3 {
        offset: Vec3::new(0.0, 0.0, 0.0),
        rotation: UnitQuaternion::new_unchecked(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    };

    fn from_parts(offset: Vec3, rotation: UnitQuaternion<f64>) -> Motion3 {
        Motion3 { offset, rotation }
    }

    fn offset(&self) -> Vec3 {
        self.offset
    }

    fn rotation(&self) -> UnitQuaternion<f64> {
        self.rotation
    }

    #[inline]
    fn apply(&self, p: Vec3) -> Vec3 {
        self.rotation * p + self.offset
    }

    #[inline]
    fn apply_inverse(&self, p: Vec3) -> Vec3 {
        self.rotation.inverse_transform_vector(&(p - self.offset))
    }

    #[inline]
    fn rotate(&self, v: Vec3) -> Vec3 {
        self.rotation * v
    }

    #[inline]
    fn rotate_back(&self, v: Vec3) -> Vec3 {
        self.rotation.inverse_transform_vector(&v)
    }

    #[inline]
    fn inverse(&self) -> Motion3 {
        let rotation = self.rotation.inverse();
        Motion3 { offset: -(rotation * self.offset), rotation }
    }

    #[inline]
    fn after(&self, first: &Motion3) -> Motion3 {
        Motion3 { offset: self.apply(first.offset), rotation: self.rotation * first.rotation }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn random_motion(rng: &mut impl Rng) -> Motion3 {
        let q = Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let offset =
            Vec3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        Motion3 { offset, rotation: UnitQuaternion::from_quaternion(q) }
    }

    #[test]
    fn composition_with_the_inverse_is_the_identity() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let (a, b) = (random_motion(&mut rng), random_motion(&mut rng));
            let p = Vec3::new(rng.random_range(-2.0..2.0), 0.7, rng.random_range(-2.0..2.0));
            assert!(a.after(&a.inverse()).same_as(&Motion3::IDENTITY, 3.0, 1e-13));
            assert!(a.inverse().after(&a).same_as(&Motion3::IDENTITY, 3.0, 1e-13));
            assert!((a.apply_inverse(a.apply(p)) - p).norm() < 1e-13);
            assert!((a.inverse().apply(p) - a.apply_inverse(p)).norm() < 1e-13);
            assert!((a.after(&b).apply(p) - a.apply(b.apply(p))).norm() < 1e-13);
            assert!((a.rotate_back(a.rotate(p)) - p).norm() < 1e-14);
            let r = Motion3::relative_to(&a, &b);
            assert!(a.after(&r).same_as(&b, 3.0, 1e-12));
            // Composition is associative.
            let c = random_motion(&mut rng);
            assert!(a.after(&b).after(&c).same_as(&a.after(&b.after(&c)), 3.0, 1e-12));
        }
        assert_eq!(Motion3::IDENTITY.apply(Vec3::new(1.0, 2.0, 3.0)), Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn a_quaternion_and_its_negative_are_the_same_motion() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..100 {
            let a = random_motion(&mut rng);
            let minus = Motion3 {
                offset: a.offset,
                rotation: UnitQuaternion::new_unchecked(Quaternion::from(-a.rotation.quaternion().coords)),
            };
            assert_ne!(a.rotation.quaternion().coords, minus.rotation.quaternion().coords);
            assert_eq!(a, minus);
            let p = Vec3::new(0.3, -1.1, 2.0);
            assert!((a.apply(p) - minus.apply(p)).norm() < 1e-14);
            assert!(a.same_as(&minus, 3.0, 1e-14));
            assert!(a.canonical().rotation.w >= 0.0);
            let (p, q) = (a.canonical().rotation, minus.canonical().rotation);
            assert_eq!(p.quaternion().coords, q.quaternion().coords);
        }
        // Different rotations are told apart.
        let turn =
            Motion3 { offset: Vec3::zeros(), rotation: UnitQuaternion::from_euler_angles(0.0, 0.0, 1e-6) };
        assert!(!turn.same_as(&Motion3::IDENTITY, 1.0, 1e-9));
    }
}
