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
//! [`CONTACT_TOLERANCE`], for one shape placed in the other's frame by a
//! [`Pose`] (a [`Motion`], the crate's one rigid-motion type).
//!
//! Modules, bottom up: `edge`, `motion`, `intersect` and `region` (point in
//! shape) are the geometry; `outline` checks a boundary and `properties`
//! computes what it is; `overlap` is the overlap test as a tree of
//! primitives and proofs; `shape` builds a [`Shape`] from those in one
//! pass; `predicate` and `families` are on top.
//!
//! This crate does geometry only: no randomness, threads or files.

pub mod edge;
mod error;
pub mod families;
mod intersect;
mod motion;
mod outline;
mod overlap;
mod predicate;
mod properties;
mod region;
mod shape;

pub use edge::{Arc, Edge, Segment, Vec2};
pub use error::ShapeError;
pub use intersect::edge_distance;
pub use motion::{Motion, Pose};
pub use outline::{CLOSURE_TOLERANCE, MAX_AREA_CONDITION, MAX_EDGES, MAX_SCALE_SPREAD, MAX_SPIKES};
pub use overlap::{CONTACT_TOLERANCE, Collider, ConvexPolygon};
pub use predicate::{gap, overlaps, overlaps_within};
pub use shape::Shape;
