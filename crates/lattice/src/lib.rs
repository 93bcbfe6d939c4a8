//! Fixed-lattice packing fractions (Ras, Schilling & Weigel, PRL 107, 215503, 2011).
//!
//! One copy of a centrally symmetric convex body `K`, in one common
//! orientation, sits at every site of a fixed Bravais lattice Λ. Copies at
//! `0` and `R` have disjoint interiors exactly when `R ∉ int(K − K) = int(2K)`,
//! that is when the gauge `‖R‖_K ≥ 2`; so the largest scale is
//! `s = min_{R ≠ 0} ‖R‖_K / 2` and the packing fraction is
//! `φ = s^d vol(K) / covol(Λ)`. The densest packing `φ(X)` at aspect ratio
//! `X` maximises this over the orientation.
//!
//! - [`plane_packing`]: any planar body given by its gauge ([`Body2`]:
//!   [`Ellipse`], [`Rectangle`], or a convex centrally symmetric shape of the
//!   shapes crate through [`ShapeBody`]) on a planar lattice ([`Lattice2`]);
//!   the orientation is one angle.
//! - [`spheroid_packing`]: spheroids on a lattice in space ([`Lattice3`]);
//!   the orientation is the direction of the symmetry axis.
//!
//! Both searches are exact branch and bound: every orientation is covered by
//! a cell with a rigorous upper bound, and the maxima are solved for where
//! they sit — at kinks where two lattice vectors tie (or three, in space) —
//! rather than read off a grid. The answers are the true maxima to a stated
//! relative tolerance ([`PLANE_TOLERANCE`], [`SPACE_TOLERANCE`]), and the
//! values at the maxima are exact to rounding.
//!
//! This crate computes only: no printing and no files.

mod body;
mod curve;
mod error;
mod lattice;
mod plane;
mod search;
mod spheroid;

pub use body::{Body2, Ellipse, Rectangle, ShapeBody};
pub use curve::{
    AnyLattice, CurveBody, CurvePoint, Orientation, curve_point, extremum_brackets, refine_extremum,
};
pub use error::LatticeError;
pub use lattice::{Lattice2, Lattice3, LatticeKind};
pub use plane::{PLANE_TOLERANCE, PlanePacking, SHORTEST_VECTOR_TOLERANCE, plane_packing, plane_packing_at};
pub use spheroid::{SPACE_TOLERANCE, SpacePacking, spheroid_packing, spheroid_packing_at};

#[cfg(test)]
mod tests;
