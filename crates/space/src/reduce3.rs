//! Greedy reduction of a lattice basis in space (Nguyen & Stehlé, "Low-
//! dimensional lattice basis reduction revisited", ACM Trans. Algorithms 5,
//! 46 (2009), Algorithm 2): in dimension ≤ 4 it returns a Minkowski-reduced
//! basis, whose lengths are the lattice's successive minima.

use crate::reduce2::MAX_REDUCTION_STEP;
use crate::space::{D3, Reduction};
use nalgebra::{Matrix3, Vector3};

type Vec3 = Vector3<f64>;

/// Rounds of the greedy loop before it gives up (each round shortens a
/// vector or moves on; a basis needs a few dozen at most).
const MAX_ROUNDS: usize = 1000;

/// The greedy reduction of `basis` (columns `λ1, λ2, λ3`): the vectors
/// sorted by length, each replaced by its distance vector to the closest
/// point of the lattice of the shorter ones and moved to its place in the
/// order until none gets shorter. Returns a right-handed, Minkowski-reduced
/// basis, `basis · U` for the returned integer `U` (`det U = ±1`), or
/// `None` if `U` is the identity. As in 2D, a step whose integer multiples
/// exceed [`MAX_REDUCTION_STEP`] is not taken.
pub fn greedy_reduce(basis: &Matrix3<f64>) -> Option<Reduction<D3>> {
    let mut b: [Vec3; 3] = std::array::from_fn(|i| basis.column(i).into_owned());
    let mut u: [[i64; 3]; 3] = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    // Sort by length (insertion: stable, so equal lengths keep their order).
    for k in 1..3 {
        let mut i = k;
        while i > 0 && b[i].norm_squared() < b[i - 1].norm_squared() {
            b.swap(i, i - 1);
            u.swap(i, i - 1);
            i -= 1;
        }
    }
    let mut k = 1;
    for _ in 0..MAX_ROUNDS {
        if k >= 3 {
            break;
        }
        let x = closest_coefficients(&b, k);
        let Some(uk) = subtract(&u, k, x) else { break };
        if x.iter().any(|&c| c != 0) {
            let mut v = b[k];
            for (i, &c) in x.iter().enumerate().take(k) {
                v -= b[i] * c as f64;
            }
            b[k] = v;
            u[k] = uk;
        }
        let len = b[k].norm_squared();
        if len >= b[k - 1].norm_squared() {
            k += 1;
            continue;
        }
        let i = (0..k).find(|&i| len < b[i].norm_squared()).unwrap_or(k);
        b[i..=k].rotate_right(1);
        u[i..=k].rotate_right(1);
        k = i + 1;
    }
    let columns = |u: &[[i64; 3]; 3]| Matrix3::from_fn(|r, c| u[c][r]);
    let mut change = columns(&u);
    if (basis * change.cast::<f64>()).determinant() < 0.0 {
        u[2] = u[2].map(|c| -c);
        change = columns(&u);
    }
    if change == Matrix3::identity() {
        return None;
    }
    Some(Reduction { basis: basis * change.cast::<f64>(), change })
}

/// The integer coefficients `x` (first `k` entries) of the point
/// `Σ x_i b_i` of the lattice of `b[..k]` closest to `b[k]` (`k` = 1 or 2;
/// `b[..k]` sorted and, for `k = 2`, Lagrange-reduced, as the greedy loop
/// keeps them). For `k = 2`, the coefficient of `b_1` lies within 1 of the
/// rounded real one for a reduced pair (the covering radius bounds it by
/// `2√2/3`); each candidate gets its exact best coefficient of `b_0`.
fn closest_coefficients(b: &[Vec3; 3], k: usize) -> [i64; 2] {
    let t = b[k];
    let along = |v: Vec3, a: Vec3| (v.dot(&a) / a.norm_squared()).round();
    if k == 1 {
        return [to_int(along(t, b[0])), 0];
    }
    let (g00, g01, g11) = (b[0].norm_squared(), b[0].dot(&b[1]), b[1].norm_squared());
    let (t0, t1) = (t.dot(&b[0]), t.dot(&b[1]));
    let y1 = (g00 * t1 - g01 * t0) / (g00 * g11 - g01 * g01);
    let mut best = ([0, 0], t.norm_squared());
    for dz in -2..=2 {
        let z1 = y1.round() + dz as f64;
        let rest = t - b[1] * z1;
        let z0 = along(rest, b[0]);
        let d = (rest - b[0] * z0).norm_squared();
        if d < best.1 {
            best = ([to_int(z0), to_int(z1)], d);
        }
    }
    best.0
}

/// An exact integer coefficient, or 0 where the step would not be exact.
fn to_int(x: f64) -> i64 {
    if x.is_finite() && x.abs() <= MAX_REDUCTION_STEP { x as i64 } else { 0 }
}

/// Column `k` of `U` minus `Σ x_i` column `i`, or `None` on overflow.
fn subtract(u: &[[i64; 3]; 3], k: usize, x: [i64; 2]) -> Option<[i64; 3]> {
    let mut out = u[k];
    for (i, &c) in x.iter().enumerate().take(k) {
        for (r, o) in out.iter_mut().enumerate() {
            *o = o.checked_sub(c.checked_mul(u[i][r])?)?;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::images::ImageRange;
    use rand::{Rng, SeedableRng};

    fn det(u: &Matrix3<i64>) -> i128 {
        let e = |r: usize, c: usize| i128::from(u[(r, c)]);
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)) - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    }

    /// The successive minima of the lattice of `basis` by enumerating every
    /// lattice vector no longer than `reach`.
    fn successive_minima(basis: &Matrix3<f64>, reach: f64) -> [f64; 3] {
        let range = ImageRange::new(basis, reach);
        let mut vectors = Vec::new();
        range.for_each_cell(&Vector3::zeros(), |n| {
            let len = range.translation(n).norm();
            if n != [0, 0, 0] && len <= reach {
                vectors.push((len, Vector3::new(n[0], n[1], n[2]).cast::<i128>()));
            }
        });
        vectors.sort_by(|a, b| a.0.total_cmp(&b.0));
        let first = vectors[0];
        let second = *vectors.iter().find(|v| v.1.cross(&first.1) != Vector3::zeros()).expect("two");
        let normal = first.1.cross(&second.1);
        let third = *vectors.iter().find(|v| v.1.dot(&normal) != 0).expect("three");
        [first.0, second.0, third.0]
    }

    fn random_unimodular(rng: &mut impl Rng) -> Matrix3<i64> {
        let mut u = Matrix3::<i64>::identity();
        for _ in 0..6 {
            let (i, j) = (rng.random_range(0..3), rng.random_range(0..3));
            if i != j {
                let c = rng.random_range(-3..=3);
                let col = u.column(j) * c;
                let mut target = u.column_mut(i);
                target += col;
            }
        }
        u
    }

    #[test]
    fn the_reduced_basis_holds_the_successive_minima() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for case in 0..300 {
            let lattice = loop {
                let m = Matrix3::<f64>::from_fn(|_, _| rng.random_range(-2.0..2.0));
                if m.determinant().abs() > 0.5 {
                    break m;
                }
            };
            // Skew it by a random unimodular matrix, as strains do.
            let basis = lattice * random_unimodular(&mut rng).cast::<f64>();
            let r = greedy_reduce(&basis).unwrap_or(Reduction { basis, change: Matrix3::identity() });
            assert_eq!(det(&r.change).abs(), 1, "case {case}");
            assert_eq!(basis * r.change.cast::<f64>(), r.basis);
            assert!(r.basis.determinant() > 0.0, "right-handed");
            let lengths: Vec<f64> = (0..3).map(|j| r.basis.column(j).norm()).collect();
            assert!(lengths[0] <= lengths[1] + 1e-12 && lengths[1] <= lengths[2] + 1e-12, "{lengths:?}");
            let minima = successive_minima(&basis, lengths[2] * (1.0 + 1e-9));
            for j in 0..3 {
                assert!(
                    (lengths[j] - minima[j]).abs() <= 1e-9 * minima[j],
                    "case {case}: {lengths:?} {minima:?}"
                );
            }
            // Reducing again changes nothing.
            assert_eq!(greedy_reduce(&r.basis), None, "case {case}");
        }
    }

    #[test]
    fn a_long_thin_basis_reduces_to_the_cubic_one() {
        let basis = Matrix3::new(1.0, 1000.0, 7.0, 0.0, 1.0, 2000.0, 0.0, 0.0, 1.0);
        let r = greedy_reduce(&basis).expect("reducible");
        assert!((r.basis.abs() - Matrix3::identity()).norm() < 1e-9, "{}", r.basis);
        assert_eq!(det(&r.change), 1);
        assert_eq!(greedy_reduce(&Matrix3::identity()), None);
        // A left-handed reduced basis is made right-handed.
        let left = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
        let r = greedy_reduce(&left).expect("turned");
        assert!(r.basis.determinant() > 0.0);
    }

    #[test]
    fn a_step_too_large_to_be_exact_is_not_taken() {
        let basis = Matrix3::new(1.0, 1e30, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let r = greedy_reduce(&basis);
        let change = r.map_or(Matrix3::identity(), |r| r.change);
        assert!(change.iter().all(|c| (*c as f64).abs() <= MAX_REDUCTION_STEP));
        assert_eq!(det(&change).abs(), 1);
    }
}
