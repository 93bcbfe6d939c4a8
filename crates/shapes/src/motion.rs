//! [`Motion`]: a rigid motion of the plane — densest-space's
//! [`densest_space::Motion2`], the plane's motion of the dimension-generic
//! core — and [`Pose`], the same type read as where one body sits in the
//! frame of another.

pub use densest_space::Motion2 as Motion;

/// Where shape `b` sits in the body frame of shape `a`: its centroid offset
/// and its rotation relative to `a`, as the motion that maps `b`'s body frame
/// into `a`'s. The overlap predicate takes this relative view of a pair.
pub type Pose = Motion;

/// A random motion for tests: offset uniform over the disk of radius
/// `reach`, angle uniform.
#[cfg(test)]
pub(crate) fn random_within(rng: &mut impl rand::Rng, reach: f64) -> Motion {
    use crate::edge::Vec2;
    use std::f64::consts::TAU;
    let (r, phi, theta) =
        (reach * rng.random::<f64>().sqrt(), TAU * rng.random::<f64>(), TAU * rng.random::<f64>());
    Motion { cos: theta.cos(), sin: theta.sin(), offset: Vec2::new(r * phi.cos(), r * phi.sin()) }
}
