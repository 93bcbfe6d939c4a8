//! Fractional coordinates modulo 1 and the periodic images within a reach.

use nalgebra::{Matrix2, Matrix3, SMatrix, SVector};

/// `x mod 1` in `[0, 1)` per component.
#[inline]
pub fn wrap_unit<const D: usize>(mut f: SVector<f64, D>) -> SVector<f64, D> {
    for x in f.iter_mut() {
        let y = *x - x.floor();
        *x = if y >= 1.0 { 0.0 } else { y };
    }
    f
}

/// `x.round()`, inlined. `f64::round` is a library call on the baseline
/// x86-64 target, and the image search runs it per pair and axis: adding
/// and subtracting 1.5 · 2⁵² rounds to the nearest integer in the FPU
/// (exact for |x| < 2⁵¹), and only exact halves, where that rounds to even,
/// go to the library call.
#[inline]
pub fn nearest_integer(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let r = (x + SHIFT) - SHIFT;
    if x.abs() < 2_251_799_813_685_248.0 && (x - r).abs() != 0.5 { r } else { x.round() }
}

/// `⌊x⌋` as an integer, for the moderate `x` of [`ImageRange::around`]
/// (`f64::floor` is a library call on the baseline x86-64 target).
#[inline]
pub fn floor_int(x: f64) -> i64 {
    let t = x as i64;
    t - i64::from(x < t as f64)
}

/// `⌈x⌉` as an integer (see [`floor_int`]).
#[inline]
pub fn ceil_int(x: f64) -> i64 {
    let t = x as i64;
    t + i64::from(x > t as f64)
}

/// What [`ImageRange`] measures of a basis (columns `λ_i`): its cell's
/// area or volume and the lengths of its cofactor vectors.
pub trait CofactorNorms<const D: usize> {
    /// `|det Λ|`.
    fn cell_measure(&self) -> f64;
    /// `|λ_j × λ_k|` for each `i` in 3D (`j, k` the other two,
    /// cyclically), `|λ_j|` (`j ≠ i`) in 2D: what basis vector `i`
    /// multiplies into the determinant. Component `i` belongs to vector `i`.
    fn cofactor_norms(&self) -> [f64; D];
}

impl CofactorNorms<2> for Matrix2<f64> {
    fn cell_measure(&self) -> f64 {
        self.determinant().abs()
    }

    fn cofactor_norms(&self) -> [f64; 2] {
        [self.column(1).norm(), self.column(0).norm()]
    }
}

impl CofactorNorms<3> for Matrix3<f64> {
    fn cell_measure(&self) -> f64 {
        self.determinant().abs()
    }

    fn cofactor_norms(&self) -> [f64; 3] {
        let c = |i: usize| self.column(i).into_owned();
        [c(1).cross(&c(2)).norm(), c(2).cross(&c(0)).norm(), c(0).cross(&c(1)).norm()]
    }
}

/// Which lattice translations `Λ n` can bring a point at fractional offset
/// `f` from another within `reach` of it. By Cramer's rule the fractional
/// coordinate `i` of a vector `Λ (f + n)` of length below `reach` is below
/// `r_i = reach · c_i / |det Λ|` in magnitude, `c_i` the
/// [cofactor norm](CofactorNorms) (`|λ_j × λ_k|` in 3D, `|λ_j|` in 2D), so
/// `n_i` runs over `[-r_i - f_i, r_i - f_i]`: one or two values per axis
/// in a dense cell.
#[derive(Clone, Copy, Debug)]
pub struct ImageRange<const D: usize> {
    basis: [SVector<f64, D>; D],
    r: [f64; D],
}

impl<const D: usize> ImageRange<D> {
    /// The ranges for `lattice` (columns: the basis) and `reach`.
    pub fn new(lattice: &SMatrix<f64, D, D>, reach: f64) -> ImageRange<D>
    where
        SMatrix<f64, D, D>: CofactorNorms<D>,
    {
        let det = lattice.cell_measure();
        // A little more than the exact bounds, for the rounding of `d`.
        let widen = |r: f64| r * (1.0 + 1e-9) + 1e-9;
        let c = lattice.cofactor_norms();
        ImageRange {
            basis: std::array::from_fn(|i| lattice.column(i).into_owned()),
            r: std::array::from_fn(|i| widen(reach * c[i] / det)),
        }
    }

    /// The range `[lo, hi]` of each `n_i` for a fractional offset `f`.
    #[inline(always)]
    pub fn around(&self, f: &SVector<f64, D>) -> [[i64; 2]; D] {
        let mut out = [[0; 2]; D];
        for ((range, r), x) in out.iter_mut().zip(&self.r).zip(f.iter()) {
            *range = [ceil_int(-r - x), floor_int(r - x)];
        }
        out
    }

    /// The translation `Λ n`.
    #[inline(always)]
    pub fn translation(&self, n: [i64; D]) -> SVector<f64, D> {
        let mut t = self.basis[0] * n[0] as f64;
        for (b, &k) in self.basis[1..].iter().zip(&n[1..]) {
            t += b * k as f64;
        }
        t
    }

    /// Calls `f(n)` for every `n` in the ranges around `f` ([`Self::around`]),
    /// the last coordinate varying fastest.
    pub fn for_each_cell(&self, frac: &SVector<f64, D>, mut f: impl FnMut([i64; D])) {
        let ranges = self.around(frac);
        if ranges.iter().any(|[lo, hi]| lo > hi) {
            return;
        }
        let mut n: [i64; D] = std::array::from_fn(|i| ranges[i][0]);
        loop {
            f(n);
            let mut axis = D;
            loop {
                if axis == 0 {
                    return;
                }
                axis -= 1;
                if n[axis] < ranges[axis][1] {
                    n[axis] += 1;
                    break;
                }
                n[axis] = ranges[axis][0];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_plane_image_ranges_hold_every_image_within_reach() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let a = Vector2::new(rng.random_range(0.5..3.0), rng.random_range(-0.5..0.5));
            let b = Vector2::new(rng.random_range(-1.5..1.5), rng.random_range(0.3..4.0));
            let lattice = Matrix2::from_columns(&[a, b]);
            let reach = rng.random_range(0.5..4.0);
            let range = ImageRange::new(&lattice, reach);
            let f = Vector2::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
            let [[lo1, hi1], [lo2, hi2]] = range.around(&f);
            for n1 in -12i64..=12 {
                for n2 in -12i64..=12 {
                    let d = lattice * f + range.translation([n1, n2]);
                    if d.norm() < reach {
                        assert!((lo1..=hi1).contains(&n1) && (lo2..=hi2).contains(&n2), "{n1} {n2}");
                    }
                }
            }
        }
        for x in [-2.5, -2.0, -0.3, 0.0, 0.3, 2.0, 2.5] {
            assert_eq!(floor_int(x) as f64, x.floor());
            assert_eq!(ceil_int(x) as f64, x.ceil());
        }
    }

    #[test]
    fn the_space_image_ranges_hold_every_image_within_reach() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut images_seen = 0;
        for _ in 0..150 {
            let lattice = loop {
                let m = Matrix3::<f64>::from_fn(|_, _| rng.random_range(-1.5..1.5));
                if m.determinant().abs() > 0.3 {
                    break m;
                }
            };
            let reach = rng.random_range(0.5..3.0);
            let range = ImageRange::new(&lattice, reach);
            let f = Vector3::from_fn(|_, _| rng.random_range(-0.5..0.5));
            let r = range.around(&f);
            // The cells listed are the box's, each once, in order.
            let mut listed = Vec::new();
            range.for_each_cell(&f, |n| listed.push(n));
            assert_eq!(listed.len() as i64, r.iter().map(|[lo, hi]| (hi - lo + 1).max(0)).product::<i64>());
            assert!(listed.windows(2).all(|w| w[0] < w[1]));
            assert!(listed.iter().all(|n| (0..3).all(|i| (r[i][0]..=r[i][1]).contains(&n[i]))));
            for n1 in -10i64..=10 {
                for n2 in -10i64..=10 {
                    for n3 in -10i64..=10 {
                        let n = [n1, n2, n3];
                        let inside = (0..3).all(|i| (r[i][0]..=r[i][1]).contains(&n[i]));
                        if (lattice * f + range.translation(n)).norm() < reach {
                            assert!(inside, "{n:?} outside {r:?}");
                            images_seen += 1;
                        }
                    }
                }
            }
            // Cramer's bound is exact in the worst direction: it is not
            // wider than the cell needs by more than the widening.
            for (i, [lo, hi]) in r.iter().enumerate() {
                assert!(((hi - lo) as f64) <= 2.0 * range.r[i] + 1.0, "axis {i}");
            }
        }
        assert!(images_seen > 1000, "{images_seen}");
    }

    #[test]
    fn the_translation_adds_the_basis_vectors_in_order() {
        let a = Vector2::new(1.25, 0.1);
        let b = Vector2::new(-0.3, 1.7);
        let range = ImageRange::new(&Matrix2::from_columns(&[a, b]), 1.0);
        // Bit for bit the 2D sum `a n1 + b n2`.
        assert_eq!(range.translation([3, -2]), a * 3.0 + b * -2.0);
        assert_eq!(range.translation([0, 0]), Vector2::zeros());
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
    fn wrap_unit_lands_in_the_unit_interval() {
        let w = wrap_unit(Vector3::new(-0.25, 1.5, -1e-18));
        assert_eq!(w, Vector3::new(0.75, 0.5, 0.0));
        assert_eq!(wrap_unit(Vector2::new(3.0, -2.0)), Vector2::new(0.0, 0.0));
    }
}
