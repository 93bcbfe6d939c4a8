//! The periodic packing state: a lattice cell, fractional positions and
//! angles, with the basis kept Lagrange–Gauss reduced.

use densest_shapes::{CONTACT_TOLERANCE, Pose, Shape, Vec2, overlaps_within};
use densest_space::{D2, ImageRange, Space, nearest_integer, wrap_unit};
use nalgebra::Matrix2;

/// Touching tolerance of the search's own checks, relative to the
/// circumradius: half of [`CONTACT_TOLERANCE`]. The search drives contacts to
/// the very edge of the tolerance it checks with; a later re-check of the
/// same packing from freshly computed positions (another basis, a wrapped
/// angle: about 1e-16 of rounding) must not tip any of them over the edge
/// that [`Neighbourhood::any_overlap`] and `densest verify` test.
pub(crate) const SEARCH_TOLERANCE: f64 = 0.5 * CONTACT_TOLERANCE;

/// A periodic packing of `N` copies of one shape: particle `i` sits at
/// Cartesian position `lattice · frac[i]` with angle `angle[i]`, and every
/// particle is repeated at all lattice translates (its own included).
#[derive(Debug, PartialEq)]
pub struct Packing {
    /// Lattice basis: columns are `λ1` and `λ2`.
    pub lattice: Matrix2<f64>,
    /// Fractional coordinates of the centroids, in `[0, 1)²`.
    pub frac: Vec<Vec2>,
    /// Angles in radians.
    pub angle: Vec<f64>,
}

impl Clone for Packing {
    fn clone(&self) -> Packing {
        Packing { lattice: self.lattice, frac: self.frac.clone(), angle: self.angle.clone() }
    }

    /// Reuses this packing's allocations (the strain trials copy a packing
    /// at every attempt).
    fn clone_from(&mut self, source: &Packing) {
        self.lattice = source.lattice;
        self.frac.clone_from(&source.frac);
        self.angle.clone_from(&source.angle);
    }
}

impl Packing {
    /// Number of particles per cell.
    pub fn len(&self) -> usize {
        self.frac.len()
    }

    /// Whether the cell holds no particle.
    pub fn is_empty(&self) -> bool {
        self.frac.is_empty()
    }

    /// Cell area `|det Λ|`.
    pub fn cell_area(&self) -> f64 {
        self.lattice.determinant().abs()
    }

    /// Packing fraction `N · area / |det Λ|`.
    pub fn density(&self, shape_area: f64) -> f64 {
        self.len() as f64 * shape_area / self.cell_area()
    }

    /// Cartesian centroid of particle `i`.
    pub fn position(&self, i: usize) -> Vec2 {
        self.lattice * self.frac[i]
    }

    /// Wraps every fractional coordinate into `[0, 1)`.
    pub fn wrap(&mut self) {
        for f in &mut self.frac {
            *f = wrap_unit(*f);
        }
    }

    /// Replaces the basis by its Lagrange–Gauss reduction (same lattice,
    /// shortest nearly orthogonal vectors, right-handed: [`D2::reduce`]),
    /// keeping every particle where it is in space. Returns whether the
    /// basis changed.
    pub fn reduce(&mut self) -> bool {
        let Some(reduced) = D2::reduce(&self.lattice) else { return false };
        let u_inv = reduced.change.cast::<f64>().try_inverse().expect("unimodular");
        for f in &mut self.frac {
            *f = wrap_unit(u_inv * *f);
        }
        self.lattice = reduced.basis;
        true
    }
}

/// Everything the overlap checks of one packing need, cached: Cartesian
/// positions, `(cos, sin)` of the angles and the range of lattice
/// translations that can bring an image within reach.
#[derive(Debug)]
pub struct Neighbourhood {
    lattice: Matrix2<f64>,
    lattice_inv: Matrix2<f64>,
    range: ImageRange<2>,
    reach2: f64,
    positions: Vec<Vec2>,
    rotations: Vec<(f64, f64)>,
}

impl Clone for Neighbourhood {
    fn clone(&self) -> Neighbourhood {
        Neighbourhood { positions: self.positions.clone(), rotations: self.rotations.clone(), ..*self }
    }

    /// Reuses this cache's allocations (see [`Packing::clone_from`]).
    fn clone_from(&mut self, source: &Neighbourhood) {
        self.lattice = source.lattice;
        self.lattice_inv = source.lattice_inv;
        self.range = source.range;
        self.reach2 = source.reach2;
        self.positions.clone_from(&source.positions);
        self.rotations.clone_from(&source.rotations);
    }
}

impl Neighbourhood {
    /// Caches the packing for a shape whose circumradius is `circumradius`.
    pub fn new(packing: &Packing, circumradius: f64) -> Neighbourhood {
        let mut n = Neighbourhood {
            lattice: packing.lattice,
            lattice_inv: Matrix2::identity(),
            range: ImageRange::new(&packing.lattice, 2.0 * circumradius),
            reach2: 4.0 * circumradius * circumradius,
            positions: (0..packing.len()).map(|i| packing.position(i)).collect(),
            rotations: packing.angle.iter().map(|a| (a.cos(), a.sin())).collect(),
        };
        n.set_lattice(packing.lattice, circumradius);
        n
    }

    /// Switches to another lattice (particles follow in fractional terms:
    /// call [`Neighbourhood::set_positions`] afterwards).
    pub(crate) fn set_lattice(&mut self, lattice: Matrix2<f64>, circumradius: f64) {
        self.lattice = lattice;
        self.lattice_inv = lattice.try_inverse().unwrap_or_else(Matrix2::identity);
        self.range = ImageRange::new(&lattice, 2.0 * circumradius);
    }

    /// Recomputes the cached positions from the packing.
    pub(crate) fn set_positions(&mut self, packing: &Packing) {
        for i in 0..packing.len() {
            self.positions[i] = self.lattice * packing.frac[i];
        }
    }

    /// Updates the cache for particle `i`.
    pub(crate) fn set_particle(&mut self, i: usize, position: Vec2, cos: f64, sin: f64) {
        self.positions[i] = position;
        self.rotations[i] = (cos, sin);
    }

    /// Cartesian position of particle `i`.
    pub(crate) fn position(&self, i: usize) -> Vec2 {
        self.positions[i]
    }

    /// `(cos, sin)` of particle `i`'s angle.
    pub(crate) fn rotation(&self, i: usize) -> (f64, f64) {
        self.rotations[i]
    }

    /// The shortest periodic displacement from `from` to `to` up to a
    /// lattice translation, and its fractional coordinates (in
    /// `[-1/2, 1/2]²`).
    #[inline]
    fn base_displacement(&self, from: Vec2, to: Vec2) -> (Vec2, Vec2) {
        let mut f = self.lattice_inv * (to - from);
        f.x -= nearest_integer(f.x);
        f.y -= nearest_integer(f.y);
        (self.lattice * f, f)
    }

    /// Calls `f(pose)` with the pose, in the frame of a body at `(p, c, s)`,
    /// of every image of the body at `(pj, cj, sj)` within reach, until `f`
    /// returns true; returns that image's translation `n`. Images come in
    /// a fixed order: the zero translation first, then by `n_1`, then `n_2`.
    /// For a body's own images (`own`) the zero translation is skipped, and
    /// with `half` only one of each `±n`. Translation `skip` (already tested
    /// by the caller) is skipped too.
    #[inline]
    fn first_image(
        &self,
        (p, c, s): (Vec2, f64, f64),
        (pj, cj, sj): (Vec2, f64, f64),
        own: bool,
        half: bool,
        skip: Option<Cell>,
        mut f: impl FnMut(Pose) -> bool,
    ) -> Option<Cell> {
        let (base, frac) = self.base_displacement(p, pj);
        let mut test = |n: Cell, d: Vec2| {
            skip != Some(n)
                && d.norm_squared() < self.reach2
                && f(Pose::relative(Vec2::zeros(), c, s, d, cj, sj))
        };
        if !own && test([0, 0], base) {
            return Some([0, 0]);
        }
        let [[lo1, hi1], [lo2, hi2]] = self.range.around(&frac);
        for n1 in lo1..=hi1 {
            for n2 in lo2..=hi2 {
                if n1 == 0 && n2 == 0 {
                    continue;
                }
                let img = self.range.translation([n1, n2]);
                if own && half && !first_of_pair(&img) {
                    continue;
                }
                if test([n1, n2], base + img) {
                    return Some([n1, n2]);
                }
            }
        }
        None
    }

    /// Whether the image by translation `n` of the body at `(pj, cj, sj)` is
    /// within reach of the body at `(p, c, s)` and overlaps it.
    fn image_overlaps(
        &self,
        shape: &Shape,
        tolerance: f64,
        (p, c, s): (Vec2, f64, f64),
        (pj, cj, sj): (Vec2, f64, f64),
        n: Cell,
    ) -> bool {
        let d = self.base_displacement(p, pj).0 + self.range.translation(n);
        d.norm_squared() < self.reach2
            && overlaps_within(shape, shape, &Pose::relative(Vec2::zeros(), c, s, d, cj, sj), tolerance)
    }

    fn body(&self, i: usize) -> (Vec2, f64, f64) {
        (self.positions[i], self.rotations[i].0, self.rotations[i].1)
    }

    /// Whether particle `i`, placed at `(p, c, s)` instead of its cached
    /// pose, overlaps any particle or periodic image (its own included), at
    /// the search's [`SEARCH_TOLERANCE`].
    pub(crate) fn particle_overlaps(&self, shape: &Shape, i: usize, p: Vec2, c: f64, s: f64) -> bool {
        self.particle_overlaps_from(shape, i, p, c, s, &mut Blocker::default())
    }

    /// [`Neighbourhood::particle_overlaps`], trying the pair in `blocker`
    /// first and recording there the pair found overlapping. The answer is
    /// the same; only the order of the tests changes.
    #[inline]
    pub(crate) fn particle_overlaps_from(
        &self,
        shape: &Shape,
        i: usize,
        p: Vec2,
        c: f64,
        s: f64,
        blocker: &mut Blocker,
    ) -> bool {
        let moved = (p, c, s);
        let other = |j: usize| if j == i { moved } else { self.body(j) };
        let hint = self.hint(blocker).filter(|h| h.0 == i);
        if let Some((_, j, n)) = hint
            && self.image_overlaps(shape, SEARCH_TOLERANCE, moved, other(j), n)
        {
            return true;
        }
        for j in 0..self.positions.len() {
            let skip = hint.filter(|h| h.1 == j).map(|h| h.2);
            let found = self.first_image(moved, other(j), j == i, false, skip, |pose| {
                overlaps_within(shape, shape, &pose, SEARCH_TOLERANCE)
            });
            if let Some(n) = found {
                blocker.pair = Some((i, j, n));
                return true;
            }
        }
        false
    }

    /// Whether any pair of particles (or any particle and an image of
    /// itself) overlaps, with the touching tolerance [`CONTACT_TOLERANCE`].
    pub fn any_overlap(&self, shape: &Shape) -> bool {
        self.any_overlap_within(shape, CONTACT_TOLERANCE)
    }

    /// [`Neighbourhood::any_overlap`] with another touching tolerance
    /// (relative to the circumradius); the search checks with
    /// [`SEARCH_TOLERANCE`].
    pub(crate) fn any_overlap_within(&self, shape: &Shape, tolerance: f64) -> bool {
        self.any_overlap_from(shape, tolerance, &mut Blocker::default())
    }

    /// [`Neighbourhood::any_overlap_within`], trying the pair in `blocker`
    /// first and recording there the pair found overlapping.
    pub(crate) fn any_overlap_from(&self, shape: &Shape, tolerance: f64, blocker: &mut Blocker) -> bool {
        let hint = self.hint(blocker);
        if let Some((i, j, n)) = hint
            && self.image_overlaps(shape, tolerance, self.body(i), self.body(j), n)
        {
            return true;
        }
        let count = self.positions.len();
        for i in 0..count {
            for j in i..count {
                let skip = hint.filter(|h| (h.0, h.1) == (i, j)).map(|h| h.2);
                let found = self.first_image(self.body(i), self.body(j), i == j, false, skip, |pose| {
                    overlaps_within(shape, shape, &pose, tolerance)
                });
                if let Some(n) = found {
                    blocker.pair = Some((i, j, n));
                    return true;
                }
            }
        }
        false
    }

    /// The blocker's pair, if it is a pair of this packing. (A blocker never
    /// holds a particle against its own untranslated self: those are not
    /// pairs.)
    #[inline]
    fn hint(&self, blocker: &Blocker) -> Option<(usize, usize, Cell)> {
        let n = self.positions.len();
        blocker.pair.filter(|p| p.0 < n && p.1 < n)
    }

    /// Calls `f(i, j, pose)` for every pair within reach (each unordered pair
    /// once, self-images once per ±n pair), with `pose` placing `j`'s image in
    /// `i`'s frame.
    pub fn for_each_pair(&self, mut f: impl FnMut(usize, usize, Pose)) {
        let n = self.positions.len();
        for i in 0..n {
            for j in i..n {
                self.first_image(self.body(i), self.body(j), i == j, true, None, |pose| {
                    f(i, j, pose);
                    false
                });
            }
        }
    }
}

/// A lattice translation `Λ n`, by its integer coordinates `n`.
type Cell = [i64; 2];

/// The pair that made the last overlap test fail: particle `i` against the
/// image of particle `j` translated by `Λ n`. A trial that fails usually
/// fails on the same pair again, so the next test tries it first and then
/// skips it; a stale entry only costs one test.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Blocker {
    pair: Option<(usize, usize, Cell)>,
}

/// Of the two self-images `±v`, whether `v` is the one to keep.
fn first_of_pair(v: &Vec2) -> bool {
    v.x > 0.0 || (v.x == 0.0 && v.y > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reduction_step_too_large_to_be_exact_is_not_taken() {
        // Nearly parallel vectors 1e30 apart and ones of ±1e308: no step,
        // no overflow, the particles where they were.
        for b in [Vec2::new(1e30, 1.0), Vec2::new(-1e308, 1e308), Vec2::new(1e16, 3.0)] {
            let lattice = Matrix2::from_columns(&[Vec2::new(1.0, 0.0), b]);
            let mut p = Packing { lattice, frac: vec![Vec2::new(0.25, 0.5)], angle: vec![0.0] };
            assert!(!p.reduce(), "{b:?}");
            assert_eq!(p.lattice, lattice);
            assert_eq!(p.frac[0], Vec2::new(0.25, 0.5));
        }
        // A large but exact step is still taken.
        let lattice = Matrix2::from_columns(&[Vec2::new(1.0, 0.0), Vec2::new(1e6, 1.0)]);
        let mut p = Packing { lattice, frac: vec![Vec2::new(0.25, 0.5)], angle: vec![0.0] };
        assert!(p.reduce());
        assert!(p.lattice.column(1).norm() < 2.0, "{}", p.lattice);
    }

    #[test]
    fn reduction_keeps_the_lattice_and_the_particles() {
        let lattice = Matrix2::from_columns(&[Vec2::new(1.0, 0.1), Vec2::new(7.3, 1.2)]);
        let mut p =
            Packing { lattice, frac: vec![Vec2::new(0.3, 0.6), Vec2::new(0.9, 0.05)], angle: vec![0.0, 1.0] };
        let before: Vec<Vec2> = (0..2).map(|i| p.position(i)).collect();
        let area = p.cell_area();
        assert!(p.reduce());
        assert!((p.cell_area() - area).abs() < 1e-12);
        let a: Vec2 = p.lattice.column(0).into();
        let b: Vec2 = p.lattice.column(1).into();
        assert!(a.norm() <= b.norm() + 1e-12);
        assert!(2.0 * a.dot(&b).abs() <= a.norm_squared() + 1e-12);
        for (i, q) in before.iter().enumerate() {
            // Same point modulo the lattice.
            let f = p.lattice.try_inverse().unwrap() * (p.position(i) - q);
            assert!((f.x - f.x.round()).abs() < 1e-9 && (f.y - f.y.round()).abs() < 1e-9);
        }
        assert!(!p.reduce());
    }
}
