//! What a packing is: its primitive cell, its plane group, its contacts and
//! whether it is jammed to first order ([`structure`]).
//!
//! The packing is taken as the set of placed shapes (every particle at all
//! lattice translates). A symmetry is a map `x ↦ L x + t` of the plane, `L`
//! orthogonal, that takes the set onto itself: particle `i` onto some
//! particle `j`, its position modulo the lattice and its orientation modulo
//! the shape's own point group ([`crate::symmetry`]). Candidates for `L`
//! are the rotations by `2π/k`, `k ∈ {2, 3, 4, 6}`, and the reflections in
//! lines along short lattice vectors or perpendicular to them, each kept
//! only when it maps the lattice to itself; for each, the translations
//! taking particle 0 onto a particle are tried and the whole set checked.

use crate::packing::{Neighbourhood, Packing};
use crate::polish::first_order_residual;
use crate::symmetry::{Orthogonal, PointGroup, line_angle};
use densest_shapes::{Shape, Vec2, gap};
use nalgebra::Matrix2;
use std::f64::consts::{PI, TAU};

/// The 17 plane groups (crystallographic wallpaper groups), in short
/// Hermann–Mauguin notation.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneGroup {
    P1,
    P2,
    Pm,
    Pg,
    Cm,
    Pmm,
    Pmg,
    Pgg,
    Cmm,
    P4,
    P4m,
    P4g,
    P3,
    P3m1,
    P31m,
    P6,
    P6m,
}

impl PlaneGroup {
    /// The short symbol: `p1`, `p2`, `pm`, `pg`, `cm`, `pmm`, `pmg`, `pgg`,
    /// `cmm`, `p4`, `p4m`, `p4g`, `p3`, `p3m1`, `p31m`, `p6`, `p6m`.
    pub fn name(self) -> &'static str {
        use PlaneGroup::*;
        match self {
            P1 => "p1",
            P2 => "p2",
            Pm => "pm",
            Pg => "pg",
            Cm => "cm",
            Pmm => "pmm",
            Pmg => "pmg",
            Pgg => "pgg",
            Cmm => "cmm",
            P4 => "p4",
            P4m => "p4m",
            P4g => "p4g",
            P3 => "p3",
            P3m1 => "p3m1",
            P31m => "p31m",
            P6 => "p6",
            P6m => "p6m",
        }
    }

    /// Order of the largest rotation in the group (1, 2, 3, 4 or 6).
    pub fn rotation_order(self) -> usize {
        use PlaneGroup::*;
        match self {
            P1 | Pm | Pg | Cm => 1,
            P2 | Pmm | Pmg | Pgg | Cmm => 2,
            P3 | P3m1 | P31m => 3,
            P4 | P4m | P4g => 4,
            P6 | P6m => 6,
        }
    }
}

impl std::fmt::Display for PlaneGroup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Default of [`StructureTolerances::contact`]: outlines within this
/// fraction of the circumradius are in contact for the structure (its
/// contacts per particle, rattlers and jamming certificate). Looser than the
/// contact count of `densest verify` (1e-9, which reports the pairs the
/// polish closed to ~1e-12): the contacts here feed the certificate, which
/// must see every contact that may hold the packing, also in a packing the
/// polish left short of exact contact (a missed contact makes a jammed
/// packing look free). Both are far below any gap a packing leaves open on
/// purpose. The structures stored in the committed packing files were found
/// at this value.
pub const STRUCTURE_CONTACT_GAP: f64 = 1e-7;

/// Tolerances of [`structure`].
#[derive(Clone, Debug, PartialEq)]
pub struct StructureTolerances {
    /// Two positions are the same site when they differ, modulo the
    /// lattice, by at most this (relative to the circumradius).
    pub position: f64,
    /// Two orientations are the same when they differ, modulo the shape's
    /// point group, by at most this (radians); also the tolerance of the
    /// shape's own symmetries (relative to the circumradius).
    pub angle: f64,
    /// Two particles are in contact when the gap between their outlines is
    /// at most this (relative to the circumradius).
    pub contact: f64,
    /// The packing is certified when the first-order residual is at least
    /// `-certificate` (jammed packings polished by [`crate::polish()`] reach
    /// a few times −1e-8 where contacts are nearly degenerate; a packing
    /// with a free direction has a residual of order −1e-3 to −1).
    pub certificate: f64,
}

impl Default for StructureTolerances {
    fn default() -> StructureTolerances {
        StructureTolerances { position: 1e-6, angle: 1e-6, contact: STRUCTURE_CONTACT_GAP, certificate: 1e-6 }
    }
}

/// What [`structure`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// Particles in the cell given.
    pub basis: usize,
    /// Particles in the smallest cell that generates the same packing: the
    /// basis divided by the number of translations, modulo the lattice,
    /// that map the set of placed shapes onto itself.
    pub primitive_basis: usize,
    /// The plane group of the set of placed shapes.
    pub group: PlaneGroup,
    /// Whether the packing is invariant under a point inversion (the group
    /// holds a 2-fold rotation): Table I's "centrally symmetric basis" of
    /// Atkinson, Jiao & Torquato (2012).
    pub centrally_symmetric_basis: bool,
    /// Whether the shape is convex.
    pub convex: bool,
    /// Whether the shape equals its point reflection.
    pub centrally_symmetric_particle: bool,
    /// Mean number of contacts per particle: pairs of placed shapes (a
    /// particle and its own images included) whose outlines are within
    /// [`StructureTolerances::contact`] of each other, counted at both ends.
    pub contacts_per_particle: f64,
    /// Particles touching fewer than three others: three contacts are the
    /// fewest whose normals can block every translation of a particle in
    /// the plane, so such a particle is not held by contacts with
    /// distinct normals (it may still be caught by a concave neighbour).
    pub rattlers: usize,
    /// Whether the residual is at least `-`[`StructureTolerances::certificate`]:
    /// no first-order motion of the particles and the cell keeps the
    /// contacts closed and shrinks the cell (a jammed local optimum).
    pub certified: bool,
    /// Optimum of the linear program "minimise `tr ε` inside the unit box,
    /// every near contact's linearised gap `≥ 0`" that [`crate::polish()`]
    /// solves, at the packing (0 when jammed, down to −1; NaN if the
    /// program could not be solved).
    pub residual: f64,
}

/// The structure of an overlap-free `packing` of `shape`.
///
/// # Example
/// ```
/// use densest_asc::{Packing, PlaneGroup, StructureTolerances, structure, supercells};
/// use densest_shapes::{families, Vec2};
/// use nalgebra::Matrix2;
/// // The square lattice of squares (side 2), seen in a cell of four.
/// let square = families::fat_cross(1.0).unwrap();
/// let lattice = Matrix2::new(2.0, 0.0, 0.0, 2.0);
/// let one = Packing { lattice, frac: vec![Vec2::new(0.5, 0.5)], angle: vec![0.0] };
/// let four = &supercells(&one, 4)[0];
/// let s = structure(&square, four, &StructureTolerances::default());
/// assert_eq!((s.basis, s.primitive_basis, s.group), (4, 1, PlaneGroup::P4m));
/// assert!(s.certified);
/// ```
pub fn structure(shape: &Shape, packing: &Packing, tol: &StructureTolerances) -> Structure {
    let mut packing = packing.clone();
    packing.wrap();
    packing.reduce();
    let radius = shape.circumradius();
    let own = PointGroup::of(shape, tol.angle);
    let sites = Sites::new(&packing, own, tol.position * radius, tol.angle);
    let translations = sites.translations();
    let primitive = primitive_lattice(&packing.lattice, &translations);
    let group = plane_group(&sites, &primitive, tol.position * radius);
    let degrees = contact_degrees(shape, &packing, tol.contact);
    let n = packing.len().max(1);
    let residual = first_order_residual(shape, &packing, tol.contact).unwrap_or(f64::NAN);
    Structure {
        basis: packing.len(),
        primitive_basis: packing.len() / translations.len().max(1),
        group,
        centrally_symmetric_basis: group.rotation_order().is_multiple_of(2),
        convex: shape.is_convex(),
        centrally_symmetric_particle: shape.is_centrally_symmetric(),
        contacts_per_particle: degrees.iter().sum::<usize>() as f64 / n as f64,
        rattlers: degrees.iter().filter(|&&d| d < 3).count(),
        certified: residual >= -tol.certificate,
        residual,
    }
}

/// The placed particles, for symmetry tests.
struct Sites {
    lattice: Matrix2<f64>,
    lattice_inv: Matrix2<f64>,
    positions: Vec<Vec2>,
    angles: Vec<f64>,
    own: PointGroup,
    position_tol: f64,
    angle_tol: f64,
}

impl Sites {
    fn new(packing: &Packing, own: PointGroup, position_tol: f64, angle_tol: f64) -> Sites {
        Sites {
            lattice: packing.lattice,
            lattice_inv: packing.lattice.try_inverse().unwrap_or_else(Matrix2::identity),
            positions: (0..packing.len()).map(|i| packing.position(i)).collect(),
            angles: packing.angle.clone(),
            own,
            position_tol,
            angle_tol,
        }
    }

    /// `d` reduced modulo the lattice to the nearest point to the origin.
    fn reduced(&self, d: Vec2) -> Vec2 {
        let f = self.lattice_inv * d;
        self.lattice * Vec2::new(f.x - f.x.round(), f.y - f.y.round())
    }

    /// Whether `x ↦ g x + t` maps every particle onto a particle.
    fn maps_all(&self, g: Orthogonal, t: Vec2) -> bool {
        (0..self.positions.len()).all(|i| {
            let image = g.apply(self.positions[i]) + t;
            (0..self.positions.len()).any(|j| {
                self.reduced(self.positions[j] - image).norm() <= self.position_tol
                    && self.own.relates(g, self.angles[i], self.angles[j], self.angle_tol)
            })
        })
    }

    /// The translation parts `t` (modulo the lattice) of the symmetries
    /// with linear part `g`: one per particle that particle 0 can go to.
    fn symmetries(&self, g: Orthogonal) -> Vec<Vec2> {
        let (x0, a0) = (self.positions[0], self.angles[0]);
        (0..self.positions.len())
            .filter(|&j| self.own.relates(g, a0, self.angles[j], self.angle_tol))
            .map(|j| self.reduced(self.positions[j] - g.apply(x0)))
            .filter(|&t| self.maps_all(g, t))
            .collect()
    }

    /// The pure translations, modulo the lattice (zero included).
    fn translations(&self) -> Vec<Vec2> {
        if self.positions.is_empty() {
            return vec![Vec2::zeros()];
        }
        self.symmetries(Orthogonal::Rotation(0.0))
    }
}

/// A basis of the lattice generated by `lattice` and `translations`: in
/// the plane the two successive minima of a lattice form a basis, found
/// among the translations plus small combinations of the (reduced) basis.
fn primitive_lattice(lattice: &Matrix2<f64>, translations: &[Vec2]) -> Matrix2<f64> {
    let (a, b): (Vec2, Vec2) = (lattice.column(0).into(), lattice.column(1).into());
    let scale = a.norm().max(b.norm());
    let mut vectors = Vec::new();
    for t in translations {
        for n1 in -2..=2 {
            for n2 in -2..=2 {
                let v = t + a * n1 as f64 + b * n2 as f64;
                if v.norm() > 1e-9 * scale {
                    vectors.push(v);
                }
            }
        }
    }
    vectors.sort_by(|u, v| u.norm_squared().total_cmp(&v.norm_squared()));
    let first = vectors[0];
    let cross = |u: &Vec2, v: &Vec2| u.x * v.y - u.y * v.x;
    let second = vectors
        .iter()
        .find(|v| cross(&first, v).abs() > 1e-6 * first.norm() * v.norm())
        .copied()
        .unwrap_or(b);
    let second = if cross(&first, &second) < 0.0 { -second } else { second };
    Matrix2::from_columns(&[first, second])
}

/// What one reflection direction of the group holds.
struct Reflection {
    /// Angle of the mirror (or glide) line.
    line: f64,
    /// Whether some symmetry with this linear part is a true mirror.
    mirror: bool,
    /// Whether the lattice is centred with respect to this line (its
    /// vectors along and across the line span a sublattice of index 2).
    centred: bool,
}

/// The plane group of the sites, whose translations form `primitive`.
fn plane_group(sites: &Sites, primitive: &Matrix2<f64>, tol: f64) -> PlaneGroup {
    if sites.positions.is_empty() {
        return PlaneGroup::P1;
    }
    let keeps_lattice = |g: Orthogonal| {
        let inv = primitive.try_inverse().unwrap_or_else(Matrix2::identity);
        let m = Matrix2::from_columns(&[
            g.apply(primitive.column(0).into()),
            g.apply(primitive.column(1).into()),
        ]);
        (inv * m).iter().all(|u| (u - u.round()).abs() < 1e-6)
    };
    let has = |g: Orthogonal| keeps_lattice(g) && !sites.symmetries(g).is_empty();
    let rotation = [6, 4, 3, 2].into_iter().find(|&k| has(Orthogonal::Rotation(TAU / k as f64))).unwrap_or(1);
    let (p1, p2): (Vec2, Vec2) = (primitive.column(0).into(), primitive.column(1).into());
    let mut lines: Vec<f64> = Vec::new();
    for (n1, n2) in [(1, 0), (0, 1), (1, 1), (1, -1), (1, 2), (2, 1), (1, -2), (2, -1)] {
        let v = p1 * n1 as f64 + p2 * n2 as f64;
        for angle in [v.y.atan2(v.x), v.y.atan2(v.x) + PI / 2.0] {
            let line = line_angle(angle);
            if !lines.iter().any(|&l| same_line(l, line)) {
                lines.push(line);
            }
        }
    }
    let reflections: Vec<Reflection> = lines
        .into_iter()
        .filter_map(|line| {
            let g = Orthogonal::Reflection(2.0 * line);
            if !keeps_lattice(g) {
                return None;
            }
            let t = *sites.symmetries(g).first()?;
            Some(Reflection {
                line,
                mirror: has_mirror(t, line, primitive, tol),
                centred: centred(line, primitive),
            })
        })
        .collect();
    classify(rotation, &reflections, primitive)
}

/// Whether `x ↦ g x + t + v` is a pure reflection (no glide) for some
/// lattice vector `v`: the component along the line vanishes.
fn has_mirror(t: Vec2, line: f64, primitive: &Matrix2<f64>, tol: f64) -> bool {
    let u = Vec2::new(line.cos(), line.sin());
    let (p1, p2): (Vec2, Vec2) = (primitive.column(0).into(), primitive.column(1).into());
    (-4..=4).any(|n1| (-4..=4).any(|n2| (t + p1 * n1 as f64 + p2 * n2 as f64).dot(&u).abs() <= tol))
}

/// Whether the shortest lattice vectors along and across `line` span an
/// index-2 sublattice.
fn centred(line: f64, primitive: &Matrix2<f64>) -> bool {
    let u = Vec2::new(line.cos(), line.sin());
    let (p1, p2): (Vec2, Vec2) = (primitive.column(0).into(), primitive.column(1).into());
    let scale = p1.norm().max(p2.norm());
    let shortest = |dir: Vec2, across: Vec2| {
        let mut best = f64::INFINITY;
        for n1 in -6i32..=6 {
            for n2 in -6i32..=6 {
                let v = p1 * n1 as f64 + p2 * n2 as f64;
                if v.norm() > 1e-9 * scale && v.dot(&across).abs() <= 1e-6 * v.norm() {
                    best = best.min(v.dot(&dir).abs());
                }
            }
        }
        best
    };
    let n = Vec2::new(-u.y, u.x);
    let rectangle = shortest(u, n) * shortest(n, u);
    rectangle > 1.5 * primitive.determinant().abs()
}

/// The plane group from the rotation order and the reflections.
fn classify(rotation: usize, reflections: &[Reflection], primitive: &Matrix2<f64>) -> PlaneGroup {
    use PlaneGroup::*;
    if reflections.is_empty() {
        return match rotation {
            2 => P2,
            3 => P3,
            4 => P4,
            6 => P6,
            _ => P1,
        };
    }
    let all_mirrors = reflections.iter().all(|r| r.mirror);
    let any_centred = reflections.iter().any(|r| r.centred);
    match rotation {
        1 if any_centred => Cm,
        1 if reflections[0].mirror => Pm,
        1 => Pg,
        2 if any_centred => Cmm,
        2 if all_mirrors => Pmm,
        2 if reflections.iter().any(|r| r.mirror) => Pmg,
        2 => Pgg,
        3 => {
            // p31m has its mirrors along the shortest lattice vectors,
            // p3m1 across them.
            let p: Vec2 = primitive.column(0).into();
            if same_line(p.y.atan2(p.x), reflections[0].line) { P31m } else { P3m1 }
        }
        4 if all_mirrors => P4m,
        4 => P4g,
        _ => P6m,
    }
}

/// Whether two angles give the same undirected line (to 1e-6 radians).
fn same_line(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(PI);
    !(1e-6..=PI - 1e-6).contains(&d)
}

/// Per particle, the number of placed shapes it touches (its own images
/// included).
fn contact_degrees(shape: &Shape, packing: &Packing, tolerance: f64) -> Vec<usize> {
    let radius = shape.circumradius();
    let near = Neighbourhood::new(packing, radius);
    let mut degrees = vec![0; packing.len()];
    near.for_each_pair(|i, j, pose| {
        if gap(shape, shape, &pose) <= tolerance * radius {
            degrees[i] += 1;
            degrees[j] += 1;
        }
    });
    degrees
}
