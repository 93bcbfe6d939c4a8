//! The typed error returned when parameters do not describe a valid solid.

use thiserror::Error;

/// Why a solid could not be built.
///
/// Vertex numbers are 1-based positions in the list the caller gave, so a
/// message can point at the entry a user wrote; each message starts with the
/// field it is about.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolidError {
    /// A polyhedron needs at least four vertices.
    #[error("vertices: a polyhedron needs at least 4 vertices, got {0}")]
    TooFewVertices(usize),
    /// A coordinate is NaN or infinite.
    #[error("vertices: vertex {vertex} has a coordinate that is not a finite number")]
    NonFinite {
        /// 1-based vertex number.
        vertex: usize,
    },
    /// All vertices lie in one plane (or on one line): no volume.
    #[error("vertices: all {0} vertices lie in one plane, the polyhedron has no volume")]
    Coplanar(usize),
    /// Two vertices coincide (closer than the hull tolerance times the size).
    #[error("vertices: vertex {second} duplicates vertex {first}")]
    Duplicate {
        /// 1-based number of the first copy.
        first: usize,
        /// 1-based number of the second copy.
        second: usize,
    },
    /// A vertex is not a corner of the convex hull of all vertices.
    #[error(
        "vertices: vertex {0} is not a corner of the convex hull (it lies inside it, or on one of its faces or edges)"
    )]
    NotACorner(usize),
    /// The points are so nearly degenerate that no consistent hull exists at
    /// the hull tolerance.
    #[error("vertices: the hull is numerically degenerate near vertex {0}")]
    Degenerate(usize),
    /// A length parameter (a semi-axis or radius) is not positive and finite.
    #[error("{field}: must be a positive finite number, got {value}")]
    NotPositive {
        /// The parameter's name (`a`, `b`, `c`, `radius`).
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A spherocylinder's aspect ratio is negative or not finite.
    #[error("aspect: must be a finite number ≥ 0, got {0}")]
    Aspect(f64),
    /// A superball exponent outside [1/2, ∞).
    #[error("p: a superball needs a finite exponent p ≥ 1/2 (convex), got {0}")]
    SuperballExponent(f64),
    /// A truncation outside [0, 1/2].
    #[error("t: the truncation must lie in [0, 1/2], got {0}")]
    Truncation(f64),
    /// A name that is not one of the family's solids.
    #[error("solid: {name:?} is not a {family} solid")]
    UnknownSolid {
        /// `platonic` or `archimedean`.
        family: &'static str,
        /// The name given.
        name: String,
    },
}
