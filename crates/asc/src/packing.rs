//! The periodic packing state: a lattice cell, fractional positions and
//! angles, with the basis kept Lagrange–Gauss reduced.

use densest_shapes::{CONTACT_TOLERANCE, Pose, Shape, Vec2, overlaps_within};
use nalgebra::Matrix2;

/// Touching tolerance of the search's own checks, relative to the
/// circumradius: half of [`CONTACT_TOLERANCE`]. The search drives contacts to
/// the very edge of the tolerance it checks with; a later re-check of the
/// same packing from freshly computed positions (another basis, a wrapped
/// angle: about 1e-16 of rounding) must not tip any of them over the edge
/// that [`Neighbourhood::any_overlap`] and `densest verify` test.
pub const SEARCH_TOLERANCE: f64 = 0.5 * CONTACT_TOLERANCE;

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
    /// shortest nearly orthogonal vectors), keeping every particle where it
    /// is in space. Returns whether the basis changed.
    pub fn reduce(&mut self) -> bool {
        let mut a: Vec2 = self.lattice.column(0).into();
        let mut b: Vec2 = self.lattice.column(1).into();
        // Integer matrix U with [a b]_new = [a b]_old U, tracked as columns.
        let mut ua = [1i64, 0];
        let mut ub = [0i64, 1];
        let mut changed = false;
        for _ in 0..1000 {
            if a.norm_squared() > b.norm_squared() {
                std::mem::swap(&mut a, &mut b);
                std::mem::swap(&mut ua, &mut ub);
                changed = true;
            }
            let m = (a.dot(&b) / a.norm_squared()).round();
            if m == 0.0 {
                break;
            }
            b -= m * a;
            let mi = m as i64;
            ub = [ub[0] - mi * ua[0], ub[1] - mi * ua[1]];
            changed = true;
        }
        if !changed {
            return false;
        }
        // Keep a right-handed basis.
        if a.x * b.y - a.y * b.x < 0.0 {
            b = -b;
            ub = [-ub[0], -ub[1]];
        }
        let u = Matrix2::new(ua[0] as f64, ub[0] as f64, ua[1] as f64, ub[1] as f64);
        let u_inv = u.try_inverse().expect("unimodular");
        for f in &mut self.frac {
            *f = wrap_unit(u_inv * *f);
        }
        self.lattice = Matrix2::from_columns(&[a, b]);
        true
    }
}

/// `x mod 1` in `[0, 1)` per component.
pub fn wrap_unit(f: Vec2) -> Vec2 {
    let w = |x: f64| {
        let y = x - x.floor();
        if y >= 1.0 { 0.0 } else { y }
    };
    Vec2::new(w(f.x), w(f.y))
}

/// Everything the overlap checks of one packing need, cached: Cartesian
/// positions, `(cos, sin)` of the angles and the lattice translations that can
/// bring an image within reach.
#[derive(Debug)]
pub struct Neighbourhood {
    lattice: Matrix2<f64>,
    lattice_inv: Matrix2<f64>,
    /// Which lattice translations can bring an image within reach.
    range: ImageRange,
    /// Those translations in [`ImageRange::get`]'s order, the zero one first.
    images: Vec<Vec2>,
    /// False after a strain trial settled by its first test
    /// ([`Neighbourhood::strained_overlaps`]), which leaves `images` stale.
    images_ready: bool,
    reach2: f64,
    positions: Vec<Vec2>,
    rotations: Vec<(f64, f64)>,
}

impl Clone for Neighbourhood {
    fn clone(&self) -> Neighbourhood {
        let mut copy = Neighbourhood {
            lattice: self.lattice,
            lattice_inv: self.lattice_inv,
            range: self.range,
            images: Vec::new(),
            images_ready: self.images_ready,
            reach2: self.reach2,
            positions: Vec::new(),
            rotations: Vec::new(),
        };
        copy.clone_from(self);
        copy
    }

    /// Reuses this cache's allocations (see [`Packing::clone_from`]).
    fn clone_from(&mut self, source: &Neighbourhood) {
        self.lattice = source.lattice;
        self.lattice_inv = source.lattice_inv;
        self.range = source.range;
        self.images.clone_from(&source.images);
        self.images_ready = source.images_ready;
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
            images: Vec::new(),
            images_ready: false,
            reach2: 4.0 * circumradius * circumradius,
            positions: (0..packing.len()).map(|i| packing.position(i)).collect(),
            rotations: packing.angle.iter().map(|a| (a.cos(), a.sin())).collect(),
        };
        n.set_lattice(packing.lattice, circumradius);
        n
    }

    /// Switches to another lattice (particles follow in fractional terms:
    /// call [`Neighbourhood::set_positions`] afterwards).
    pub fn set_lattice(&mut self, lattice: Matrix2<f64>, circumradius: f64) {
        self.set_lattice_only(lattice, circumradius);
        self.range.fill(&mut self.images);
        self.images_ready = true;
    }

    /// [`Neighbourhood::set_lattice`] without the image list.
    fn set_lattice_only(&mut self, lattice: Matrix2<f64>, circumradius: f64) {
        self.lattice = lattice;
        self.lattice_inv = lattice.try_inverse().unwrap_or_else(Matrix2::identity);
        self.range = ImageRange::new(&lattice, 2.0 * circumradius);
    }

    /// Recomputes the cached positions from the packing.
    pub fn set_positions(&mut self, packing: &Packing) {
        for i in 0..packing.len() {
            self.positions[i] = self.lattice * packing.frac[i];
        }
    }

    /// Updates the cache for particle `i`.
    pub fn set_particle(&mut self, i: usize, position: Vec2, cos: f64, sin: f64) {
        self.positions[i] = position;
        self.rotations[i] = (cos, sin);
    }

    /// Cartesian position of particle `i`.
    pub fn position(&self, i: usize) -> Vec2 {
        self.positions[i]
    }

    /// `(cos, sin)` of particle `i`'s angle.
    pub fn rotation(&self, i: usize) -> (f64, f64) {
        self.rotations[i]
    }

    /// The shortest periodic displacement from `from` to `to`, up to the
    /// image offsets this neighbourhood enumerates.
    #[inline]
    fn base_displacement(&self, from: Vec2, to: Vec2) -> Vec2 {
        let mut f = self.lattice_inv * (to - from);
        f.x -= nearest_integer(f.x);
        f.y -= nearest_integer(f.y);
        self.lattice * f
    }

    /// Calls `f(pose)` with the pose, in the frame of a body at `(p, c, s)`,
    /// of every image of the body at `(pj, cj, sj)` within reach, until `f`
    /// returns true; returns the index of that image. For a body's own images
    /// (`own`) the zero translation is skipped, and with `half` only one of
    /// each `±n`. Image `skip` (already tested by the caller) is skipped too.
    #[inline]
    fn first_image(
        &self,
        (p, c, s): (Vec2, f64, f64),
        (pj, cj, sj): (Vec2, f64, f64),
        own: bool,
        half: bool,
        skip: Option<usize>,
        mut f: impl FnMut(Pose) -> bool,
    ) -> Option<usize> {
        debug_assert!(self.images_ready, "image list used after a strain trial left it stale");
        let base = self.base_displacement(p, pj);
        for (k, img) in self.images.iter().enumerate() {
            if own && (k == 0 || (half && !first_of_pair(img))) || skip == Some(k) {
                continue;
            }
            let d = base + img;
            if d.norm_squared() < self.reach2 && f(Pose::relative(Vec2::zeros(), c, s, d, cj, sj)) {
                return Some(k);
            }
        }
        None
    }

    /// Whether image `k` of the body at `(pj, cj, sj)` is within reach of the
    /// body at `(p, c, s)` and overlaps it.
    fn image_overlaps(
        &self,
        shape: &Shape,
        tolerance: f64,
        (p, c, s): (Vec2, f64, f64),
        (pj, cj, sj): (Vec2, f64, f64),
        k: usize,
    ) -> bool {
        let d = self.base_displacement(p, pj) + self.range.get(k);
        d.norm_squared() < self.reach2
            && overlaps_within(shape, shape, &Pose::relative(Vec2::zeros(), c, s, d, cj, sj), tolerance)
    }

    fn body(&self, i: usize) -> (Vec2, f64, f64) {
        (self.positions[i], self.rotations[i].0, self.rotations[i].1)
    }

    /// Whether particle `i`, placed at `(p, c, s)` instead of its cached
    /// pose, overlaps any particle or periodic image (its own included), at
    /// the search's [`SEARCH_TOLERANCE`].
    pub fn particle_overlaps(&self, shape: &Shape, i: usize, p: Vec2, c: f64, s: f64) -> bool {
        self.particle_overlaps_from(shape, i, p, c, s, &mut Blocker::default())
    }

    /// [`Neighbourhood::particle_overlaps`], trying the pair in `blocker`
    /// first and recording there the pair found overlapping. The answer is
    /// the same; only the order of the tests changes.
    #[inline]
    pub fn particle_overlaps_from(
        &self,
        shape: &Shape,
        i: usize,
        p: Vec2,
        c: f64,
        s: f64,
        blocker: &mut Blocker,
    ) -> bool {
        let moved = (p, c, s);
        let n = self.positions.len();
        let other = |j: usize| if j == i { moved } else { self.body(j) };
        let hint =
            blocker.pair.filter(|&(bi, j, k)| bi == i && j < n && k < self.range.len() && (j != i || k != 0));
        if let Some((_, j, k)) = hint
            && self.image_overlaps(shape, SEARCH_TOLERANCE, moved, other(j), k)
        {
            return true;
        }
        for j in 0..n {
            let skip = hint.filter(|h| h.1 == j).map(|h| h.2);
            let found = self.first_image(moved, other(j), j == i, false, skip, |pose| {
                overlaps_within(shape, shape, &pose, SEARCH_TOLERANCE)
            });
            if let Some(k) = found {
                blocker.pair = Some((i, j, k));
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
    pub fn any_overlap_within(&self, shape: &Shape, tolerance: f64) -> bool {
        self.any_overlap_from(shape, tolerance, &mut Blocker::default())
    }

    /// [`Neighbourhood::any_overlap_within`], trying the pair in `blocker`
    /// first and recording there the pair found overlapping.
    pub fn any_overlap_from(&self, shape: &Shape, tolerance: f64, blocker: &mut Blocker) -> bool {
        let hint = self.hint(blocker);
        if let Some((i, j, k)) = hint
            && self.image_overlaps(shape, tolerance, self.body(i), self.body(j), k)
        {
            return true;
        }
        self.scan_for_overlap(shape, tolerance, blocker, hint)
    }

    /// Makes this cache that of `source` strained to `packing.lattice`, with
    /// the fractional positions of `packing`, and tells whether any pair
    /// overlaps, as [`Neighbourhood::any_overlap_from`]. Most strain trials
    /// near jamming fail on the blocker's pair; those skip building the image
    /// list, and the cache must then not be used until the next call or
    /// [`Neighbourhood::set_lattice`].
    pub fn strained_overlaps(
        &mut self,
        source: &Neighbourhood,
        packing: &Packing,
        circumradius: f64,
        (shape, tolerance): (&Shape, f64),
        blocker: &mut Blocker,
    ) -> bool {
        self.reach2 = source.reach2;
        self.positions.resize(packing.len(), Vec2::zeros());
        self.rotations.clone_from(&source.rotations);
        self.set_lattice_only(packing.lattice, circumradius);
        self.set_positions(packing);
        let hint = self.hint(blocker);
        if let Some((i, j, k)) = hint
            && self.image_overlaps(shape, tolerance, self.body(i), self.body(j), k)
        {
            self.images_ready = false;
            return true;
        }
        self.range.fill(&mut self.images);
        self.images_ready = true;
        self.scan_for_overlap(shape, tolerance, blocker, hint)
    }

    /// The blocker's pair, if it is one of this cache's pairs.
    fn hint(&self, blocker: &Blocker) -> Option<(usize, usize, usize)> {
        let n = self.positions.len();
        blocker.pair.filter(|&(i, j, k)| i <= j && j < n && k < self.range.len() && (i != j || k != 0))
    }

    /// Tests every pair but the `hint`ed one, and records an overlapping
    /// pair in `blocker`.
    fn scan_for_overlap(
        &self,
        shape: &Shape,
        tolerance: f64,
        blocker: &mut Blocker,
        hint: Option<(usize, usize, usize)>,
    ) -> bool {
        let n = self.positions.len();
        for i in 0..n {
            for j in i..n {
                let skip = hint.filter(|h| (h.0, h.1) == (i, j)).map(|h| h.2);
                let found = self.first_image(self.body(i), self.body(j), i == j, false, skip, |pose| {
                    overlaps_within(shape, shape, &pose, tolerance)
                });
                if let Some(k) = found {
                    blocker.pair = Some((i, j, k));
                    return true;
                }
            }
        }
        false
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

/// The pair that made the last overlap test fail: particle `i` against
/// image `k` (an index into the neighbourhood's image list) of particle `j`.
/// A trial that fails usually fails on the same pair again, so the next test
/// tries it first and then skips it; a stale entry only costs one test.
#[derive(Clone, Copy, Debug, Default)]
pub struct Blocker {
    pair: Option<(usize, usize, usize)>,
}

/// `x.round()`, inlined. `f64::round` is a library call on the baseline
/// x86-64 target, and this runs twice per pair tested: adding and
/// subtracting 1.5 · 2⁵² rounds to the nearest integer in the FPU (exact for
/// |x| < 2⁵¹), and only exact halves, where that rounds to even, go to the
/// library call.
#[inline]
fn nearest_integer(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let r = (x + SHIFT) - SHIFT;
    if x.abs() < 2_251_799_813_685_248.0 && (x - r).abs() != 0.5 { r } else { x.round() }
}

/// Of the two self-images `±v`, whether `v` is the one to keep.
fn first_of_pair(v: &Vec2) -> bool {
    v.x > 0.0 || (v.x == 0.0 && v.y > 0.0)
}

/// The lattice translations that can bring two points of the cell (whose
/// fractional difference is already reduced to `[-1/2, 1/2]²`) within
/// `reach` of each other: `Λ n` for `|n_1| ≤ K_1 = ⌈reach·|λ2|/det + 1/2⌉`
/// and likewise for `n_2` (Cramer's rule).
#[derive(Clone, Copy, Debug)]
struct ImageRange {
    a: Vec2,
    b: Vec2,
    k1: usize,
    k2: usize,
}

impl ImageRange {
    fn new(lattice: &Matrix2<f64>, reach: f64) -> ImageRange {
        let a: Vec2 = lattice.column(0).into();
        let b: Vec2 = lattice.column(1).into();
        let det = lattice.determinant().abs();
        let k1 = (reach * b.norm() / det + 0.5).ceil() as usize;
        let k2 = (reach * a.norm() / det + 0.5).ceil() as usize;
        ImageRange { a, b, k1, k2 }
    }

    /// How many translations.
    fn len(&self) -> usize {
        (2 * self.k1 + 1) * (2 * self.k2 + 1)
    }

    /// Translation `k`: the zero one first, then `n_1` from `−K_1` and, for
    /// each, `n_2` from `−K_2`, the zero one left out.
    #[inline]
    fn get(&self, k: usize) -> Vec2 {
        if k == 0 {
            return Vec2::zeros();
        }
        let width = 2 * self.k2 + 1;
        let centre = self.k1 * width + self.k2;
        let slot = if k > centre { k } else { k - 1 };
        let n1 = (slot / width) as i64 - self.k1 as i64;
        let n2 = (slot % width) as i64 - self.k2 as i64;
        self.translation(n1, n2)
    }

    #[inline]
    fn translation(&self, n1: i64, n2: i64) -> Vec2 {
        self.a * n1 as f64 + self.b * n2 as f64
    }

    /// All translations in [`ImageRange::get`]'s order. `out` keeps its
    /// allocation: this runs at strain attempts.
    fn fill(&self, out: &mut Vec<Vec2>) {
        let (k1, k2) = (self.k1 as i64, self.k2 as i64);
        out.clear();
        out.push(Vec2::zeros());
        for n1 in -k1..=k1 {
            for n2 in -k2..=k2 {
                if n1 != 0 || n2 != 0 {
                    out.push(self.translation(n1, n2));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strain_trials_answer_as_a_fresh_check() {
        use rand::{Rng, SeedableRng};
        let shape = densest_shapes::families::moon(-0.5).unwrap();
        let radius = shape.circumradius();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let start = crate::start::random_start(&shape, 3, 0.6, &mut rng);
        let near = Neighbourhood::new(&start, radius);
        let (mut trial, mut blocker) = (near.clone(), Blocker::default());
        let mut overlapping = 0;
        for _ in 0..400 {
            let mut strained = start.clone();
            let eps = Matrix2::new(rng.random_range(-0.2..0.05), 0.0, 0.0, rng.random_range(-0.2..0.05));
            strained.lattice = (Matrix2::identity() + eps) * start.lattice;
            let fresh = Neighbourhood::new(&strained, radius).any_overlap_within(&shape, SEARCH_TOLERANCE);
            let found =
                trial.strained_overlaps(&near, &strained, radius, (&shape, SEARCH_TOLERANCE), &mut blocker);
            assert_eq!(found, fresh);
            overlapping += usize::from(found);
        }
        assert!(overlapping > 50 && overlapping < 350, "{overlapping} of 400 overlap");
    }

    #[test]
    fn image_k_is_the_kth_of_the_list() {
        for lattice in [
            Matrix2::from_columns(&[Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)]),
            Matrix2::from_columns(&[Vec2::new(3.2, 0.05), Vec2::new(-0.2, 0.9)]),
            Matrix2::from_columns(&[Vec2::new(0.7, 0.3), Vec2::new(4.1, -2.2)]),
        ] {
            let range = ImageRange::new(&lattice, 2.3);
            let mut list = Vec::new();
            range.fill(&mut list);
            assert_eq!(list.len(), range.len());
            for (k, v) in list.iter().enumerate() {
                assert_eq!(range.get(k), *v, "image {k}");
            }
        }
    }

    #[test]
    fn nearest_integer_is_round() {
        for x in [
            0.0,
            0.3,
            -0.3,
            0.7,
            -0.7,
            0.49999999999999994,
            1.5000000000000002,
            -2.6,
            1e6 + 0.25,
            3e15 + 1.0,
            1e300,
        ] {
            assert_eq!(nearest_integer(x), x.round(), "{x}");
        }
        for x in [0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 1e15 + 0.5] {
            assert_eq!(nearest_integer(x), x.round(), "{x}");
        }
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
