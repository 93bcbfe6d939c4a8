//! Exact geometry of hard particles bounded by line segments and circular
//! arcs, and the test of whether two of them overlap.
//!
//! A [`Shape`] is a closed counter-clockwise boundary of [`Edge`]s (segments
//! and arcs), optionally with spikes (zero-width hard segments), centred on
//! its area centroid. Its area, centroid, perimeter, circumradius, inradius,
//! convexity and central symmetry are computed in closed form (Green's
//! theorem over segments and arcs), never by polygonising arcs.
//!
//! The shape families of the design notes are functions in [`families`];
//! [`overlaps`] is the overlap predicate, exact up to the stated
//! [`CONTACT_TOLERANCE`].
//!
//! This crate does geometry only: no randomness, threads or files.

mod convex;
mod convex_arcs;
pub mod edge;
mod error;
pub mod families;
mod hull;
mod interior;
mod intersect;
mod overlap;
mod placed;
mod shape;
mod spiked;
mod star;

pub use convex::ConvexPolygon;
pub use edge::{Arc, Edge, Segment, Vec2};
pub use error::ShapeError;
pub use intersect::edge_distance;
pub use overlap::{CONTACT_TOLERANCE, Pose, gap, overlaps, overlaps_within};
pub use shape::{CLOSURE_TOLERANCE, Collider, Shape};
