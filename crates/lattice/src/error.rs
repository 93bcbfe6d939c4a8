//! The typed error of this crate.

use thiserror::Error;

/// Why a fixed-lattice packing could not be computed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LatticeError {
    /// The aspect ratio is not a positive finite number.
    #[error("aspect ratio must be a positive finite number, got {0}")]
    BadAspect(f64),
    /// The body is not convex, so its gauge function is not a norm and the
    /// lattice criterion (no lattice vector inside 2K) does not apply.
    #[error(
        "shape '{0}' is not convex: the fixed-lattice criterion needs a convex body (its gauge must be a norm)"
    )]
    NotConvex(String),
    /// The body is not centrally symmetric, so `K - K` differs from `2K` and
    /// the gauge of `K` does not give the largest scale.
    #[error(
        "shape '{0}' is not centrally symmetric: the fixed-lattice criterion ‖R‖_K ≥ 2 needs K = -K (K - K = 2K)"
    )]
    NotCentrallySymmetric(String),
    /// The body carries spikes (zero-width hard segments).
    #[error("shape '{0}' has spikes, which make it a non-convex hard body")]
    HasSpikes(String),
    /// The shape has no interior disk about its centroid or is otherwise degenerate.
    #[error("shape '{0}' is degenerate: {1}")]
    Degenerate(String, String),
    /// A two-dimensional body was paired with a three-dimensional lattice or
    /// the other way round.
    #[error("a {body}-dimensional body cannot sit on the {lattice} lattice ({lattice_dim}-dimensional)")]
    DimensionMismatch {
        /// Dimension of the body.
        body: usize,
        /// Name of the lattice.
        lattice: &'static str,
        /// Dimension of the lattice.
        lattice_dim: usize,
    },
    /// An unknown lattice name.
    #[error("unknown lattice '{0}' (expected square, hexagonal, sc, bcc or fcc)")]
    UnknownLattice(String),
}
