//! Sublattices of index `m` as integer matrices in Hermite normal form.
//!
//! The sublattices of index `m` of the lattice of a basis `Λ` are `Λ H`
//! for the upper triangular integer `H` with positive diagonal, product of
//! the diagonal `m`, and each entry above the diagonal in `[0, d)`, `d` the
//! diagonal entry of its row: `σ(m)` of them in 2D (the sum of the divisors
//! of `m`) and `Σ_{d | m} d σ(d)` in 3D. Column `j` of `H` holds the
//! coordinates of new basis vector `j` in the old basis.

use nalgebra::{Matrix2, Matrix3};

/// The divisors of `m`, increasing.
fn divisors(m: usize) -> impl Iterator<Item = usize> {
    (1..=m).filter(move |d| m.is_multiple_of(*d))
}

/// Every `H = [[a, b], [0, c]]` with `a c = m`, `0 ≤ b < a`, by increasing
/// `a`, then `b`.
pub fn hermite_normal_forms_2d(m: usize) -> Vec<Matrix2<i64>> {
    let mut out = Vec::new();
    for a in divisors(m) {
        for b in 0..a {
            out.push(Matrix2::new(a as i64, b as i64, 0, (m / a) as i64));
        }
    }
    out
}

/// Every `H = [[a, b, d], [0, c, e], [0, 0, f]]` with `a c f = m`,
/// `0 ≤ b, d < a`, `0 ≤ e < c`, by increasing `a`, `c`, then `b`, `d`, `e`.
pub fn hermite_normal_forms_3d(m: usize) -> Vec<Matrix3<i64>> {
    let mut out = Vec::new();
    for a in divisors(m) {
        for c in divisors(m / a) {
            let f = (m / a / c) as i64;
            let (a, c) = (a as i64, c as i64);
            for b in 0..a {
                for d in 0..a {
                    for e in 0..c {
                        out.push(Matrix3::new(a, b, d, 0, c, e, 0, 0, f));
                    }
                }
            }
        }
    }
    out
}

/// The coset representatives of `Zⁿ / H Zⁿ` for an upper triangular `H`
/// with positive diagonal: every integer point of the box
/// `[0, h_00) × [0, h_11) × …`, the last coordinate varying fastest (one
/// per copy of a particle in the supercell).
pub fn coset_representatives<const D: usize>(diagonal: [i64; D]) -> Vec<[i64; D]> {
    assert!(diagonal.iter().all(|&d| d >= 1), "a Hermite normal form has a positive diagonal");
    let mut out = vec![[0; D]];
    for (axis, &d) in diagonal.iter().enumerate() {
        out = out
            .into_iter()
            .flat_map(|n| {
                (0..d).map(move |k| {
                    let mut n = n;
                    n[axis] = k;
                    n
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counts_are_the_known_sequences() {
        let two: Vec<usize> = (1..=6).map(|m| hermite_normal_forms_2d(m).len()).collect();
        assert_eq!(two, [1, 3, 4, 7, 6, 12]);
        let three: Vec<usize> = (1..=6).map(|m| hermite_normal_forms_3d(m).len()).collect();
        assert_eq!(three, [1, 7, 13, 35, 31, 91]);
    }

    /// Two sublattices of the same index are the same exactly when one
    /// contains the other.
    fn same_sublattice(h: &Matrix3<i64>, k: &Matrix3<i64>) -> bool {
        contains(h, k)
    }

    #[test]
    fn every_form_has_index_m_and_no_two_are_the_same_sublattice() {
        for m in 1..=6 {
            let forms = hermite_normal_forms_3d(m);
            for h in &forms {
                assert_eq!(h[(0, 0)] * h[(1, 1)] * h[(2, 2)], m as i64);
                assert_eq!(h.cast::<f64>().determinant().round() as i64, m as i64);
            }
            for (i, h) in forms.iter().enumerate() {
                for k in &forms[..i] {
                    assert!(!same_sublattice(h, k), "m = {m}: {h} and {k}");
                }
            }
            // Every sublattice of index m contains m Z³.
            let mz = Matrix3::<i64>::identity() * m as i64;
            assert!(forms.iter().all(|h| contains(h, &mz)));
        }
        let two = hermite_normal_forms_2d(4);
        assert_eq!(two[0], Matrix2::new(1, 0, 0, 4));
        assert_eq!(two[6], Matrix2::new(4, 3, 0, 1));
    }

    /// Whether the lattice of `h` contains every column of `k`: `H x = k_j`
    /// solved over the rationals has integer `x`.
    fn contains(h: &Matrix3<i64>, k: &Matrix3<i64>) -> bool {
        let x = h.cast::<f64>().try_inverse().expect("invertible") * k.cast::<f64>();
        x.iter().all(|v| (v - v.round()).abs() < 1e-9)
    }

    #[test]
    fn the_cosets_are_distinct_modulo_the_sublattice() {
        for h in hermite_normal_forms_3d(4) {
            let reps = coset_representatives([h[(0, 0)], h[(1, 1)], h[(2, 2)]]);
            assert_eq!(reps.len(), 4);
            let inv = h.cast::<f64>().try_inverse().unwrap();
            for (i, p) in reps.iter().enumerate() {
                for q in &reps[..i] {
                    let d = nalgebra::Vector3::new(p[0] - q[0], p[1] - q[1], p[2] - q[2]).cast::<f64>();
                    let x = inv * d;
                    assert!(x.iter().any(|v| (v - v.round()).abs() > 1e-9), "{p:?} ≡ {q:?} mod {h}");
                }
            }
        }
        assert_eq!(coset_representatives([2, 3]), [[0, 0], [0, 1], [0, 2], [1, 0], [1, 1], [1, 2]]);
    }
}
