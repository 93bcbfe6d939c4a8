//! Two ellipsoids by the Perram–Wertheim contact function (Perram &
//! Wertheim, J. Comput. Phys., 1985).
//!
//! F(λ) = λ(1−λ) dᵀ[(1−λ)A + λB]⁻¹d, with A = diag(a²) and B = R diag(b²)Rᵀ,
//! is concave on [0, 1] and its maximum is μ², μ the common scale about the
//! centres at which the ellipsoids touch. Scaling changes every support value
//! by the factor, so −(1−μ)(R_A + R_B) ≤ δ ≤ −(1−μ)(r_A + r_B) for μ ≤ 1
//! (circumradii R, inradii r). The test calls the pair apart when some
//! F(λ) ≥ (1 − tol/(R_A + R_B))², which proves δ ≥ −tol, and otherwise
//! overlapping, which then holds δ < −tol·(r_A + r_B)/(R_A + R_B): the
//! conservative band lies within the touching band itself.

use nalgebra::Matrix3;

use crate::{Ellipsoid, Vec3};

/// Newton steps on F′ (each safeguarded by bisection).
const STEPS: usize = 40;

/// The largest F(λ) found on [0, 1] (a lower bound of μ² that converges to
/// it), stopping early once it reaches `enough`.
pub(crate) fn contact_function(
    a: &Ellipsoid,
    b: &Ellipsoid,
    rotation: &Matrix3<f64>,
    offset: &Vec3,
    enough: f64,
) -> f64 {
    let matrix_a = Matrix3::from_diagonal(&a.semi_axes.component_mul(&a.semi_axes));
    let matrix_b =
        rotation * Matrix3::from_diagonal(&b.semi_axes.component_mul(&b.semi_axes)) * rotation.transpose();
    let difference = matrix_b - matrix_a;
    let d = offset;
    // F, F′ and F″ at λ.
    let evaluate = |l: f64| -> Option<(f64, f64, f64)> {
        let inverse = ((1.0 - l) * matrix_a + l * matrix_b).try_inverse()?;
        let x = inverse * d;
        let dx = d.dot(&x);
        let bx = difference * x;
        let xbx = x.dot(&bx);
        let y = inverse * bx;
        let f = l * (1.0 - l) * dx;
        let f1 = (1.0 - 2.0 * l) * dx - l * (1.0 - l) * xbx;
        let f2 = -2.0 * dx - 2.0 * (1.0 - 2.0 * l) * xbx + 2.0 * l * (1.0 - l) * bx.dot(&y);
        Some((f, f1, f2))
    };
    let (mut low, mut high) = (0.0, 1.0);
    let mut l = 0.5;
    let mut best = 0.0f64;
    for _ in 0..STEPS {
        let Some((f, f1, f2)) = evaluate(l) else { break };
        best = best.max(f);
        if best >= enough || f1 == 0.0 {
            break;
        }
        if f1 > 0.0 {
            low = l;
        } else {
            high = l;
        }
        let newton = l - f1 / f2;
        let next = if f2 < 0.0 && newton > low && newton < high { newton } else { 0.5 * (low + high) };
        if next == l || high - low < 1e-17 {
            break;
        }
        l = next;
    }
    best
}
