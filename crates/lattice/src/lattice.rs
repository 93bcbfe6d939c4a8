//! The fixed Bravais lattices and exact enumeration of their short vectors.
//!
//! Lattice vectors are enumerated inside an ellipse or ellipsoid
//! `z^T G z ≤ T` (integer coefficients `z`, Gram matrix `G`) by the
//! Fincke–Pohst method: completing squares gives nested one-dimensional
//! ranges, so every vector inside is visited once (one of each `±R` pair)
//! and nothing outside needs to be looked at.

use crate::error::LatticeError;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Relative widening of the enumeration ranges, so that vectors exactly on
/// the boundary `z^T G z = T` are not lost to rounding (callers re-test the
/// exact condition on every vector they are given).
const RANGE_SLACK: f64 = 1e-9;

/// The lattices `densest lattice` knows, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LatticeKind {
    /// The square lattice `Z²` (lattice constant 1).
    Square,
    /// The hexagonal (triangular) lattice with nearest-neighbour distance 1.
    Hexagonal,
    /// The simple cubic lattice `Z³`.
    SimpleCubic,
    /// The body-centred cubic lattice (conventional cube of side 1).
    BodyCentredCubic,
    /// The face-centred cubic lattice (conventional cube of side 1).
    FaceCentredCubic,
}

impl LatticeKind {
    /// Parses `square`, `hexagonal`, `sc`, `bcc` or `fcc` (a few synonyms are accepted).
    pub fn parse(name: &str) -> Result<LatticeKind, LatticeError> {
        match name.to_ascii_lowercase().as_str() {
            "square" | "sq" => Ok(LatticeKind::Square),
            "hexagonal" | "hex" | "triangular" => Ok(LatticeKind::Hexagonal),
            "sc" | "cubic" | "simple-cubic" => Ok(LatticeKind::SimpleCubic),
            "bcc" => Ok(LatticeKind::BodyCentredCubic),
            "fcc" => Ok(LatticeKind::FaceCentredCubic),
            _ => Err(LatticeError::UnknownLattice(name.to_string())),
        }
    }

    /// The canonical short name.
    pub fn name(self) -> &'static str {
        match self {
            LatticeKind::Square => "square",
            LatticeKind::Hexagonal => "hexagonal",
            LatticeKind::SimpleCubic => "sc",
            LatticeKind::BodyCentredCubic => "bcc",
            LatticeKind::FaceCentredCubic => "fcc",
        }
    }

    /// 2 or 3.
    pub fn dim(self) -> usize {
        match self {
            LatticeKind::Square | LatticeKind::Hexagonal => 2,
            _ => 3,
        }
    }
}

/// A planar lattice given by its basis (the columns of `basis`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice2 {
    /// Basis vectors as columns.
    pub basis: Matrix2<f64>,
}

impl Lattice2 {
    /// The square lattice `Z²`.
    pub fn square() -> Lattice2 {
        Lattice2 { basis: Matrix2::identity() }
    }

    /// The hexagonal lattice spanned by `(1, 0)` and `(1/2, √3/2)`.
    pub fn hexagonal() -> Lattice2 {
        Lattice2 { basis: Matrix2::new(1.0, 0.5, 0.0, 0.75f64.sqrt()) }
    }

    /// Area of the unit cell.
    pub fn covolume(&self) -> f64 {
        self.basis.determinant().abs()
    }

    /// Calls `f(R)` for one of each pair `±R` of nonzero lattice vectors with
    /// `|R| ≤ radius` (possibly a few just outside, by rounding).
    pub fn for_each_in_disk(&self, radius: f64, mut f: impl FnMut(Vector2<f64>)) {
        let g = self.basis.transpose() * self.basis;
        let t = radius * radius * (1.0 + RANGE_SLACK);
        let d1 = g[(0, 0)];
        let mu = g[(0, 1)] / d1;
        let d2 = g[(1, 1)] - g[(0, 1)] * mu;
        let z2max = (t / d2).sqrt().floor() as i64;
        for z2 in 0..=z2max {
            let rest = t - d2 * (z2 * z2) as f64;
            if rest < 0.0 {
                continue;
            }
            let c = -mu * z2 as f64;
            let w = (rest / d1).sqrt();
            let lo = if z2 == 0 { 1 } else { (c - w).ceil() as i64 };
            let hi = (c + w).floor() as i64;
            for z1 in lo..=hi {
                f(self.basis * Vector2::new(z1 as f64, z2 as f64));
            }
        }
    }
}

/// A lattice in space given by its basis (the columns of `basis`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice3 {
    /// Basis vectors as columns.
    pub basis: Matrix3<f64>,
}

impl Lattice3 {
    /// The simple cubic lattice `Z³`.
    pub fn simple_cubic() -> Lattice3 {
        Lattice3 { basis: Matrix3::identity() }
    }

    /// The bcc lattice of the unit cube: primitive vectors `(±1, ±1, ±1)/2`
    /// (three of them), in the cube's frame.
    pub fn body_centred_cubic() -> Lattice3 {
        Lattice3 { basis: Matrix3::new(-0.5, 0.5, 0.5, 0.5, -0.5, 0.5, 0.5, 0.5, -0.5) }
    }

    /// The fcc lattice of the unit cube: primitive vectors `(0,1,1)/2`,
    /// `(1,0,1)/2`, `(1,1,0)/2`, in the cube's frame.
    pub fn face_centred_cubic() -> Lattice3 {
        Lattice3 { basis: Matrix3::new(0.0, 0.5, 0.5, 0.5, 0.0, 0.5, 0.5, 0.5, 0.0) }
    }

    /// Volume of the unit cell.
    pub fn covolume(&self) -> f64 {
        self.basis.determinant().abs()
    }

    /// Calls `f(R)` for one of each pair `±R` of nonzero lattice vectors with
    /// `R^T Q R ≤ t` for a positive definite `Q` (possibly a few just outside,
    /// by rounding: the caller re-tests).
    pub fn for_each_in_ellipsoid(&self, q: &Matrix3<f64>, t: f64, mut f: impl FnMut(Vector3<f64>)) {
        let g = self.basis.transpose() * q * self.basis;
        let t = t * (1.0 + RANGE_SLACK);
        // q(z) = d1 (z1 + m12 z2 + m13 z3)² + d2 (z2 + m23 z3)² + d3 z3².
        let d1 = g[(0, 0)];
        let m12 = g[(0, 1)] / d1;
        let m13 = g[(0, 2)] / d1;
        let g22 = g[(1, 1)] - g[(0, 1)] * m12;
        let g23 = g[(1, 2)] - g[(0, 1)] * m13;
        let g33 = g[(2, 2)] - g[(0, 2)] * m13;
        let d2 = g22;
        let m23 = g23 / d2;
        let d3 = g33 - g23 * m23;
        if d1.is_nan() || d2.is_nan() || d3.is_nan() || d1 <= 0.0 || d2 <= 0.0 || d3 <= 0.0 {
            return;
        }
        let z3max = (t / d3).sqrt().floor() as i64;
        for z3 in 0..=z3max {
            let z3f = z3 as f64;
            let rest3 = t - d3 * z3f * z3f;
            if rest3 < 0.0 {
                continue;
            }
            let c2 = -m23 * z3f;
            let w2 = (rest3 / d2).sqrt();
            let lo2 = if z3 == 0 { 0 } else { (c2 - w2).ceil() as i64 };
            let hi2 = (c2 + w2).floor() as i64;
            for z2 in lo2..=hi2 {
                let z2f = z2 as f64;
                let y = z2f + m23 * z3f;
                let rest2 = rest3 - d2 * y * y;
                if rest2 < 0.0 {
                    continue;
                }
                let c1 = -(m12 * z2f + m13 * z3f);
                let w1 = (rest2 / d1).sqrt();
                let lo1 = if z3 == 0 && z2 == 0 { 1 } else { (c1 - w1).ceil() as i64 };
                let hi1 = (c1 + w1).floor() as i64;
                for z1 in lo1..=hi1 {
                    f(self.basis * Vector3::new(z1 as f64, z2f, z3f));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_enumeration_matches_brute_force() {
        for lat in [Lattice2::square(), Lattice2::hexagonal()] {
            for &r in &[0.5, 1.0, 1.7320508, 2.6, 7.3] {
                let mut got = 0usize;
                lat.for_each_in_disk(r, |v| {
                    if v.norm() <= r * (1.0 + 1e-12) {
                        got += 1;
                    }
                });
                let mut want = 0usize;
                for a in -20i64..=20 {
                    for b in -20i64..=20 {
                        let v = lat.basis * Vector2::new(a as f64, b as f64);
                        if (a, b) != (0, 0) && v.norm() <= r * (1.0 + 1e-12) {
                            want += 1;
                        }
                    }
                }
                assert_eq!(2 * got, want, "radius {r}");
            }
        }
    }

    #[test]
    fn ellipsoid_enumeration_matches_brute_force() {
        let n = Vector3::new(0.3, -0.5, 0.8).normalize();
        for kappa in [-0.9, 0.0, 3.0, 40.0] {
            let q = Matrix3::identity() + kappa * n * n.transpose();
            for lat in
                [Lattice3::simple_cubic(), Lattice3::body_centred_cubic(), Lattice3::face_centred_cubic()]
            {
                for &t in &[0.3, 1.0, 2.0, 5.5] {
                    let mut got = 0usize;
                    lat.for_each_in_ellipsoid(&q, t, |v| {
                        if (v.transpose() * q * v)[0] <= t {
                            got += 1;
                        }
                    });
                    let mut want = 0usize;
                    for a in -25i64..=25 {
                        for b in -25i64..=25 {
                            for c in -25i64..=25 {
                                let v = lat.basis * Vector3::new(a as f64, b as f64, c as f64);
                                if (a, b, c) != (0, 0, 0) && (v.transpose() * q * v)[0] <= t {
                                    want += 1;
                                }
                            }
                        }
                    }
                    assert_eq!(2 * got, want, "kappa {kappa} t {t}");
                }
            }
        }
    }
}
