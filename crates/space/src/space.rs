//! The dimension markers [`D2`] and [`D3`] and what each names.

use crate::hermite::{hermite_normal_forms_2d, hermite_normal_forms_3d};
use crate::images::{ImageRange, wrap_unit};
use crate::motion::RigidMotion;
use crate::motion2::{Motion2, Rot2};
use crate::motion3::Motion3;
use crate::reduce2::lagrange_gauss;
use crate::reduce3::greedy_reduce;
use nalgebra::{Matrix2, Matrix3, UnitQuaternion, Vector2, Vector3};
use std::fmt::Debug;
use std::ops::{Add, Index, Mul, Neg, Sub};

/// A dimension: the types of its vectors, cells and rotations and the
/// lattice operations a periodic packing needs.
///
/// Lattice bases are matrices whose columns are the basis vectors; an
/// integer change of basis `U` maps a basis `Λ` to `Λ U`.
pub trait Space: Copy + Debug + Send + Sync + 'static {
    /// Number of coordinates: 2 or 3.
    const DIM: usize;
    /// Degrees of freedom of a rotation: 1 (an angle) or 3.
    const ROTATION_DOF: usize;
    /// A point or displacement (`f64` components).
    type Vector: Copy
        + Debug
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::Vector>
        + Sub<Output = Self::Vector>
        + Neg<Output = Self::Vector>
        + Mul<f64, Output = Self::Vector>
        + Index<usize, Output = f64>;
    /// A linear map, or a lattice basis by its columns.
    type Matrix: Copy
        + Debug
        + PartialEq
        + Send
        + Sync
        + Mul<Self::Vector, Output = Self::Vector>
        + Mul<Output = Self::Matrix>;
    /// An integer change of basis (unimodular) or sublattice (Hermite normal
    /// form), by its columns.
    type IntMatrix: Copy + Debug + Eq + Send + Sync;
    /// Integer coordinates of a lattice translation `Λ n`.
    type Cell: Copy + Debug + Eq + Send + Sync;
    /// A rotation about the origin.
    type Rotation: Copy + Debug + PartialEq + Send + Sync;
    /// A rigid motion (rotation, then offset).
    type Motion: RigidMotion<Self>;
    /// The lattice translations within a reach ([`ImageRange`] of the
    /// dimension).
    type Images: Copy + Debug + Send + Sync;

    /// The reduced basis of the lattice of `basis` (Lagrange–Gauss in 2D,
    /// greedy in 3D; right-handed) and the exact integer change of basis, or
    /// `None` if the basis is reduced already (or cannot be reduced exactly,
    /// see [`crate::MAX_REDUCTION_STEP`]).
    fn reduce(basis: &Self::Matrix) -> Option<Reduction<Self>>;

    /// The ranges of lattice translations that can bring a point within
    /// `reach` of another.
    fn images(lattice: &Self::Matrix, reach: f64) -> Self::Images;

    /// Every sublattice of index `m ≥ 1`, as the integer matrices `H` in
    /// Hermite normal form (upper triangular, positive diagonal, each entry
    /// above the diagonal in `[0, its row's diagonal)`), ordered by their
    /// diagonal and then their off-diagonal entries.
    fn hermite_normal_forms(m: usize) -> Vec<Self::IntMatrix>;

    /// Fractional coordinates modulo 1, each in `[0, 1)`.
    fn wrap_unit(f: Self::Vector) -> Self::Vector;
}

/// A reduced lattice basis and the integer matrix `U` taking the old basis
/// to it: `basis = old · U`, `|det U| = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reduction<S: Space> {
    /// The reduced basis, by columns.
    pub basis: S::Matrix,
    /// The exact change of basis.
    pub change: S::IntMatrix,
}

/// The plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum D2 {}

/// Space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum D3 {}

impl Space for D2 {
    const DIM: usize = 2;
    const ROTATION_DOF: usize = 1;
    type Vector = Vector2<f64>;
    type Matrix = Matrix2<f64>;
    type IntMatrix = Matrix2<i64>;
    type Cell = [i64; 2];
    type Rotation = Rot2;
    type Motion = Motion2;
    type Images = ImageRange<2>;

    fn reduce(basis: &Matrix2<f64>) -> Option<Reduction<D2>> {
        lagrange_gauss(basis)
    }

    fn images(lattice: &Matrix2<f64>, reach: f64) -> ImageRange<2> {
        ImageRange::new(lattice, reach)
    }

    fn hermite_normal_forms(m: usize) -> Vec<Matrix2<i64>> {
        hermite_normal_forms_2d(m)
    }

    fn wrap_unit(f: Vector2<f64>) -> Vector2<f64> {
        wrap_unit(f)
    }
}

impl Space for D3 {
    const DIM: usize = 3;
    const ROTATION_DOF: usize = 3;
    type Vector = Vector3<f64>;
    type Matrix = Matrix3<f64>;
    type IntMatrix = Matrix3<i64>;
    type Cell = [i64; 3];
    type Rotation = UnitQuaternion<f64>;
    type Motion = Motion3;
    type Images = ImageRange<3>;

    fn reduce(basis: &Matrix3<f64>) -> Option<Reduction<D3>> {
        greedy_reduce(basis)
    }

    fn images(lattice: &Matrix3<f64>, reach: f64) -> ImageRange<3> {
        ImageRange::new(lattice, reach)
    }

    fn hermite_normal_forms(m: usize) -> Vec<Matrix3<i64>> {
        hermite_normal_forms_3d(m)
    }

    fn wrap_unit(f: Vector3<f64>) -> Vector3<f64> {
        wrap_unit(f)
    }
}
