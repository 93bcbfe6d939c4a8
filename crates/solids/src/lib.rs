//! Exact three-dimensional hard particles and the test of whether two of
//! them overlap.
//!
//! A [`Solid`] is a convex body with its centroid at the origin: a
//! [`Polyhedron`] (from vertices, or one of the named families in
//! [`families`]), a [`Sphere`], a [`Spherocylinder`], an [`Ellipsoid`] or a
//! [`Superball`]. Its volume, circumradius and inradius are exact closed
//! forms, and so is its surface area except for superballs (ellipsoids
//! through Carlson's elliptic integral R_G). A body is placed by a [`Pose`], x_world = R(q)·x_body + r, with
//! q = (w, x, y, z) a unit quaternion.
//!
//! [`overlaps`] decides whether two solids overlap, one placed in the
//! other's frame: they do when their signed separation δ (the distance, or
//! minus the penetration depth) is below −[`CONTACT_TOLERANCE`] times the
//! larger circumradius. Every fast path decides by a certificate with
//! rounding bounds (a separating plane with margin, or a ball in both
//! bodies); see [`overlap`] for the tangency band within which the test is
//! conservative. [`separation`] returns δ and the separating direction;
//! [`overlaps_with_hint`] gives the same answers, trying first the axis a
//! caller kept from the pair's last *apart* answer.
//!
//! This crate does geometry only: no randomness, threads or files.

mod carlson;
mod error;
pub mod overlap;
pub mod polyhedron;
mod solid;

pub use densest_space::CONTACT_TOLERANCE;
pub use error::SolidError;
pub use overlap::{
    SeparatingAxisHint, Separation, overlaps, overlaps_with_hint, overlaps_within, separation,
};
pub use polyhedron::families::{self, Archimedean, Platonic};
pub use polyhedron::{HULL_TOLERANCE, Polyhedron};
pub use solid::{Ellipsoid, Solid, Sphere, Spherocylinder, Superball};

/// A vector in three dimensions.
pub type Vec3 = nalgebra::Vector3<f64>;

/// Where a body sits in another's frame: rotation then translation.
pub type Pose = nalgebra::Isometry3<f64>;
