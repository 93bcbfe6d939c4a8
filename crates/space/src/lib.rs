//! The periodic machinery of densest, over the dimension: what a packing in
//! the plane ([`D2`]) and one in space ([`D3`]) share, so that the search is
//! written once.
//!
//! - [`Space`]: the dimension marker, naming its vector, matrix and
//!   rotation types (nalgebra's) and its lattice operations.
//! - [`Motion`]: a rigid motion, offset and rotation — an angle kept as
//!   `(cos, sin)` in the plane ([`Motion2`]), a unit quaternion in space
//!   ([`Motion3`]) — composed, inverted and applied through [`RigidMotion`].
//! - Lattice reduction ([`Space::reduce`]): Lagrange–Gauss in the plane,
//!   the greedy algorithm in space (Minkowski-reduced in dimension ≤ 4,
//!   Nguyen & Stehlé, ACM Trans. Algorithms 5, 46 (2009)), each with the
//!   exact integer change of basis.
//! - Periodic images ([`ImageRange`]): which lattice translations can bring
//!   a point within a reach of another, by Cramer's rule.
//! - Supercells ([`Space::hermite_normal_forms`]): every sublattice of
//!   index `m`, as an integer matrix in Hermite normal form.
//! - [`wrap_unit`], [`nearest_integer`]: fractional coordinates modulo 1.
//! - [`CONTACT_TOLERANCE`]: when two bodies touch, relative to their size.
//!
//! The crate has no randomness, threads or files: moves that draw random
//! numbers live with the search.
//!
//! # Example
//! ```
//! use densest_space::{D3, Space};
//! use nalgebra::Matrix3;
//! // A skewed basis of the simple cubic lattice.
//! let basis = Matrix3::new(1.0, 5.0, 2.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0);
//! let reduced = D3::reduce(&basis).expect("not reduced yet");
//! assert!((reduced.basis.determinant() - 1.0).abs() < 1e-12);
//! for j in 0..3 {
//!     assert!((reduced.basis.column(j).norm() - 1.0).abs() < 1e-12);
//! }
//! assert_eq!(basis * reduced.change.cast::<f64>(), reduced.basis);
//! ```

mod hermite;
mod images;
mod motion;
mod motion2;
mod motion3;
mod reduce2;
mod reduce3;
mod space;
mod tolerance;

pub use hermite::{coset_representatives, hermite_normal_forms_2d, hermite_normal_forms_3d};
pub use images::{CofactorNorms, ImageRange, ceil_int, floor_int, nearest_integer, wrap_unit};
pub use motion::{Motion, Pose, RigidMotion};
pub use motion2::{Motion2, Rot2};
pub use motion3::Motion3;
pub use reduce2::{MAX_REDUCTION_STEP, lagrange_gauss};
pub use reduce3::greedy_reduce;
pub use space::{D2, D3, Reduction, Space};
pub use tolerance::CONTACT_TOLERANCE;
