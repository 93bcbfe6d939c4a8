//! Lagrange–Gauss reduction of a plane lattice basis.

use crate::space::{D2, Reduction};
use nalgebra::{Matrix2, Vector2};

/// Largest multiple of one basis vector a reduction step subtracts from
/// another: beyond it the integer matrix of the change of basis would no
/// longer be exact in f64.
pub const MAX_REDUCTION_STEP: f64 = 1e15;

/// The Lagrange–Gauss reduction of `basis` (columns `a`, `b`): the
/// shortest vector of the lattice and a shortest one independent of it,
/// right-handed, with the integer change of basis; `None` if the basis is
/// reduced already. Each step subtracts the nearest multiple of the shorter
/// vector from the longer one, as long as that multiple is exact (see
/// [`MAX_REDUCTION_STEP`]; a basis beyond it is left as far as it was
/// reduced exactly). The returned basis is the one the steps computed.
pub fn lagrange_gauss(basis: &Matrix2<f64>) -> Option<Reduction<D2>> {
    let mut a: Vector2<f64> = basis.column(0).into();
    let mut b: Vector2<f64> = basis.column(1).into();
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
        // A step beyond exact integers (or a zero vector) would make U
        // inexact: the basis is left as far as it was reduced exactly.
        if m == 0.0 || !m.is_finite() || m.abs() > MAX_REDUCTION_STEP {
            break;
        }
        let mi = m as i64;
        let step = |u: i64, v: i64| mi.checked_mul(v).and_then(|p| u.checked_sub(p));
        let (Some(u0), Some(u1)) = (step(ub[0], ua[0]), step(ub[1], ua[1])) else { break };
        b -= m * a;
        ub = [u0, u1];
        changed = true;
    }
    if !changed {
        return None;
    }
    // Keep a right-handed basis.
    if a.x * b.y - a.y * b.x < 0.0 {
        b = -b;
        ub = [-ub[0], -ub[1]];
    }
    Some(Reduction {
        basis: Matrix2::from_columns(&[a, b]),
        change: Matrix2::new(ua[0], ub[0], ua[1], ub[1]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reduction_step_too_large_to_be_exact_is_not_taken() {
        // Nearly parallel vectors 1e30 apart and ones of ±1e308: no step,
        // no overflow.
        for b in [Vector2::new(1e30, 1.0), Vector2::new(-1e308, 1e308), Vector2::new(1e16, 3.0)] {
            let lattice = Matrix2::from_columns(&[Vector2::new(1.0, 0.0), b]);
            assert_eq!(lagrange_gauss(&lattice), None, "{b:?}");
        }
        // A large but exact step is still taken.
        let lattice = Matrix2::from_columns(&[Vector2::new(1.0, 0.0), Vector2::new(1e6, 1.0)]);
        let r = lagrange_gauss(&lattice).expect("reducible");
        assert!(r.basis.column(1).norm() < 2.0, "{}", r.basis);
        assert_eq!(r.change, Matrix2::new(1, -1_000_000, 0, 1));
    }

    #[test]
    fn the_reduced_basis_is_short_nearly_orthogonal_and_the_same_lattice() {
        let lattice = Matrix2::from_columns(&[Vector2::new(1.0, 0.1), Vector2::new(7.3, 1.2)]);
        let r = lagrange_gauss(&lattice).expect("reducible");
        let (a, b) = (r.basis.column(0), r.basis.column(1));
        assert!(a.norm() <= b.norm() + 1e-12);
        assert!(2.0 * a.dot(&b).abs() <= a.norm_squared() + 1e-12);
        assert!(r.basis.determinant() > 0.0);
        let u = r.change;
        assert_eq!((u[(0, 0)] * u[(1, 1)] - u[(0, 1)] * u[(1, 0)]).abs(), 1);
        assert!((lattice * u.cast::<f64>() - r.basis).norm() < 1e-12);
        assert_eq!(lagrange_gauss(&r.basis), None);
    }
}
