//! The named polyhedra at unit circumradius: the 5 Platonic and 13
//! Archimedean solids from the exact coordinates of their symmetry, and the
//! truncated-tetrahedron family.
//!
//! Coordinates follow ../shared/DESIGN3D.md §2: `perms` are all permutations
//! of the coordinates with all sign changes, `cyc` the cyclic (even)
//! permutations. The snub cube uses the tribonacci constant; the snub
//! dodecahedron is the orbit under the icosahedral rotation group of the one
//! point that is equidistant from its images under the generating rotations.

use nalgebra::{Rotation3, Unit};

use super::Polyhedron;
use crate::Vec3;
use crate::error::SolidError;

/// The golden ratio φ = (1 + √5)/2.
const PHI: f64 = 1.618_033_988_749_895;

/// A Platonic solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platonic {
    /// 4 triangles.
    Tetrahedron,
    /// 6 squares.
    Cube,
    /// 8 triangles.
    Octahedron,
    /// 12 pentagons.
    Dodecahedron,
    /// 20 triangles.
    Icosahedron,
}

/// An Archimedean solid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Archimedean {
    TruncatedTetrahedron,
    Cuboctahedron,
    TruncatedCube,
    TruncatedOctahedron,
    Rhombicuboctahedron,
    TruncatedCuboctahedron,
    SnubCube,
    Icosidodecahedron,
    TruncatedDodecahedron,
    TruncatedIcosahedron,
    Rhombicosidodecahedron,
    TruncatedIcosidodecahedron,
    SnubDodecahedron,
}

impl Platonic {
    /// All five, by number of faces.
    pub const ALL: [Platonic; 5] = [
        Platonic::Tetrahedron,
        Platonic::Cube,
        Platonic::Octahedron,
        Platonic::Dodecahedron,
        Platonic::Icosahedron,
    ];

    /// The snake_case name of shape files (`tetrahedron`, …).
    pub fn name(self) -> &'static str {
        match self {
            Platonic::Tetrahedron => "tetrahedron",
            Platonic::Cube => "cube",
            Platonic::Octahedron => "octahedron",
            Platonic::Dodecahedron => "dodecahedron",
            Platonic::Icosahedron => "icosahedron",
        }
    }

    /// The solid of a snake_case name.
    pub fn from_name(name: &str) -> Result<Self, SolidError> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| SolidError::UnknownSolid { family: "platonic", name: name.to_string() })
    }

    /// The solid at unit circumradius.
    pub fn polyhedron(self) -> Polyhedron {
        let points = match self {
            Platonic::Tetrahedron => {
                vec![v(1.0, 1.0, 1.0), v(1.0, -1.0, -1.0), v(-1.0, 1.0, -1.0), v(-1.0, -1.0, 1.0)]
            }
            Platonic::Cube => perms([1.0, 1.0, 1.0], |_, _| true),
            Platonic::Octahedron => perms([1.0, 0.0, 0.0], |_, _| true),
            Platonic::Dodecahedron => {
                let mut p = perms([1.0, 1.0, 1.0], |_, _| true);
                p.extend(cyc([0.0, 1.0 / PHI, PHI]));
                p
            }
            Platonic::Icosahedron => cyc([0.0, 1.0, PHI]),
        };
        named(points)
    }
}

impl Archimedean {
    /// All thirteen, in the order of ../shared/DESIGN3D.md §2.
    pub const ALL: [Archimedean; 13] = [
        Archimedean::TruncatedTetrahedron,
        Archimedean::Cuboctahedron,
        Archimedean::TruncatedCube,
        Archimedean::TruncatedOctahedron,
        Archimedean::Rhombicuboctahedron,
        Archimedean::TruncatedCuboctahedron,
        Archimedean::SnubCube,
        Archimedean::Icosidodecahedron,
        Archimedean::TruncatedDodecahedron,
        Archimedean::TruncatedIcosahedron,
        Archimedean::Rhombicosidodecahedron,
        Archimedean::TruncatedIcosidodecahedron,
        Archimedean::SnubDodecahedron,
    ];

    /// The snake_case name of shape files (`truncated_tetrahedron`, …).
    pub fn name(self) -> &'static str {
        match self {
            Archimedean::TruncatedTetrahedron => "truncated_tetrahedron",
            Archimedean::Cuboctahedron => "cuboctahedron",
            Archimedean::TruncatedCube => "truncated_cube",
            Archimedean::TruncatedOctahedron => "truncated_octahedron",
            Archimedean::Rhombicuboctahedron => "rhombicuboctahedron",
            Archimedean::TruncatedCuboctahedron => "truncated_cuboctahedron",
            Archimedean::SnubCube => "snub_cube",
            Archimedean::Icosidodecahedron => "icosidodecahedron",
            Archimedean::TruncatedDodecahedron => "truncated_dodecahedron",
            Archimedean::TruncatedIcosahedron => "truncated_icosahedron",
            Archimedean::Rhombicosidodecahedron => "rhombicosidodecahedron",
            Archimedean::TruncatedIcosidodecahedron => "truncated_icosidodecahedron",
            Archimedean::SnubDodecahedron => "snub_dodecahedron",
        }
    }

    /// The solid of a snake_case name.
    pub fn from_name(name: &str) -> Result<Self, SolidError> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| SolidError::UnknownSolid { family: "archimedean", name: name.to_string() })
    }

    /// The solid at unit circumradius.
    pub fn polyhedron(self) -> Polyhedron {
        let s2 = 2f64.sqrt();
        let p2 = PHI * PHI;
        let p3 = p2 * PHI;
        let all = |_: usize, _: usize| true;
        let points = match self {
            Archimedean::TruncatedTetrahedron => perms([3.0, 1.0, 1.0], |_, minus| minus % 2 == 0),
            Archimedean::Cuboctahedron => perms([1.0, 1.0, 0.0], all),
            Archimedean::TruncatedCube => perms([s2 - 1.0, 1.0, 1.0], all),
            Archimedean::TruncatedOctahedron => perms([0.0, 1.0, 2.0], all),
            Archimedean::Rhombicuboctahedron => perms([1.0, 1.0, 1.0 + s2], all),
            Archimedean::TruncatedCuboctahedron => perms([1.0, 1.0 + s2, 1.0 + 2.0 * s2], all),
            Archimedean::SnubCube => {
                let t = tribonacci();
                // Even permutations with an even number of plus signs, odd
                // ones with an odd number (minus count = 3 − plus count).
                perms([1.0, 1.0 / t, t], |odd, minus| (3 - minus) % 2 == odd)
            }
            Archimedean::Icosidodecahedron => {
                let mut p = cyc([0.0, 0.0, PHI]);
                p.extend(cyc([0.5, PHI / 2.0, p2 / 2.0]));
                p
            }
            Archimedean::TruncatedDodecahedron => {
                let mut p = cyc([0.0, 1.0 / PHI, 2.0 + PHI]);
                p.extend(cyc([1.0 / PHI, PHI, 2.0 * PHI]));
                p.extend(cyc([PHI, 2.0, PHI + 1.0]));
                p
            }
            Archimedean::TruncatedIcosahedron => {
                let mut p = cyc([0.0, 1.0, 3.0 * PHI]);
                p.extend(cyc([1.0, 2.0 + PHI, 2.0 * PHI]));
                p.extend(cyc([PHI, 2.0, p3]));
                p
            }
            Archimedean::Rhombicosidodecahedron => {
                let mut p = cyc([1.0, 1.0, p3]);
                p.extend(cyc([p2, PHI, 2.0 * PHI]));
                p.extend(cyc([2.0 + PHI, 0.0, p2]));
                p
            }
            Archimedean::TruncatedIcosidodecahedron => {
                let mut p = cyc([1.0 / PHI, 1.0 / PHI, 3.0 + PHI]);
                p.extend(cyc([2.0 / PHI, PHI, 1.0 + 2.0 * PHI]));
                p.extend(cyc([1.0 / PHI, p2, 3.0 * PHI - 1.0]));
                p.extend(cyc([2.0 * PHI - 1.0, 2.0, 2.0 + PHI]));
                p.extend(cyc([PHI, 3.0, 2.0 * PHI]));
                p
            }
            Archimedean::SnubDodecahedron => snub_dodecahedron(),
        };
        named(points)
    }
}

/// The truncated tetrahedron with truncation `t` ∈ [0, 1/2] at unit
/// circumradius: each vertex of the regular tetrahedron cut off through the
/// points at fraction `t` along its edges (0 the tetrahedron, 1/3 the
/// Archimedean solid, 1/2 the octahedron).
pub fn truncated_tetrahedron(t: f64) -> Result<Polyhedron, SolidError> {
    if !(0.0..=0.5).contains(&t) {
        return Err(SolidError::Truncation(t));
    }
    let corners = [v(1.0, 1.0, 1.0), v(1.0, -1.0, -1.0), v(-1.0, 1.0, -1.0), v(-1.0, -1.0, 1.0)];
    let mut points: Vec<Vec3> = Vec::new();
    for (i, a) in corners.iter().enumerate() {
        for (j, b) in corners.iter().enumerate() {
            let p = if t == 0.0 { *a } else { a + t * (b - a) };
            if i != j && !points.iter().any(|q| (q - p).norm() < 1e-9) {
                points.push(p);
            }
        }
    }
    Polyhedron::unit_circumradius(points)
}

/// A named solid's hull at unit circumradius; the coordinates are exact, so
/// a failure is a bug in this file.
fn named(points: Vec<Vec3>) -> Polyhedron {
    Polyhedron::unit_circumradius(points).expect("the named solids' coordinates form valid hulls")
}

fn v(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

/// All permutations of `base` with all sign changes for which
/// `keep(odd permutation, number of minus signs)` holds, without repeats
/// (zeros give repeats).
fn perms(base: [f64; 3], keep: impl Fn(usize, usize) -> bool) -> Vec<Vec3> {
    const ORDERS: [([usize; 3], usize); 6] =
        [([0, 1, 2], 0), ([1, 2, 0], 0), ([2, 0, 1], 0), ([1, 0, 2], 1), ([0, 2, 1], 1), ([2, 1, 0], 1)];
    let mut out: Vec<Vec3> = Vec::new();
    for (order, odd) in ORDERS {
        for signs in 0..8usize {
            let minus = signs.count_ones() as usize;
            if !keep(odd, minus) {
                continue;
            }
            let c = |k: usize| if signs >> k & 1 == 1 { -base[order[k]] } else { base[order[k]] };
            let p = v(c(0), c(1), c(2));
            if !out.contains(&p) {
                out.push(p);
            }
        }
    }
    out
}

/// The cyclic permutations of `base` with all sign changes, without repeats.
fn cyc(base: [f64; 3]) -> Vec<Vec3> {
    perms(base, |odd, _| odd == 0)
}

/// The tribonacci constant, the real root of t³ = t² + t + 1.
fn tribonacci() -> f64 {
    let r = 33f64.sqrt();
    (1.0 + (19.0 + 3.0 * r).cbrt() + (19.0 - 3.0 * r).cbrt()) / 3.0
}

/// The snub dodecahedron's 60 vertices on the unit sphere.
///
/// The rotation group I is generated by the turns about a vertex a (5-fold),
/// a face centre b (3-fold) and an edge midpoint c (2-fold) of one icosahedron
/// face. The snub vertex x in the spherical triangle abc is equidistant from
/// its images under the three turns: |x − R x|² = 2(1 − cos θ)(1 − (axis·x)²)
/// for a unit x, so two equations in x solved by Newton, then the orbit.
fn snub_dodecahedron() -> Vec<Vec3> {
    let a = v(0.0, 1.0, PHI).normalize();
    let b = v(PHI, 0.0, 2.0 * PHI + 1.0).normalize();
    let c = v(PHI, 1.0, PHI + 1.0).normalize();
    let axes = [(a, 1.0 - (0.4 * std::f64::consts::PI).cos()), (b, 1.5), (c, 2.0)];
    // Residuals: k_a(1 − (a·x)²) − k_b(1 − (b·x)²), the same for c, and |x|² − 1.
    let mut x = (a + b + c).normalize();
    for _ in 0..50 {
        let part = |(n, k): (Vec3, f64)| (k * (1.0 - n.dot(&x).powi(2)), -2.0 * k * n.dot(&x) * n);
        let (fa, ga) = part(axes[0]);
        let (fb, gb) = part(axes[1]);
        let (fc, gc) = part(axes[2]);
        let f = Vec3::new(fa - fb, fa - fc, x.norm_squared() - 1.0);
        let jacobian = nalgebra::Matrix3::from_rows(&[
            (ga - gb).transpose(),
            (ga - gc).transpose(),
            (2.0 * x).transpose(),
        ]);
        let step = jacobian.lu().solve(&f).expect("the snub equations are regular at the root");
        x -= step;
    }
    let turns = [
        Rotation3::from_axis_angle(&Unit::new_unchecked(a), 0.4 * std::f64::consts::PI),
        Rotation3::from_axis_angle(&Unit::new_unchecked(b), 2.0 * std::f64::consts::PI / 3.0),
    ];
    let mut orbit = vec![x];
    let mut next = 0;
    while next < orbit.len() {
        let p = orbit[next];
        next += 1;
        for turn in &turns {
            let q = turn * p;
            if !orbit.iter().any(|o| (o - q).norm() < 1e-9) {
                orbit.push(q);
            }
        }
    }
    orbit
}
