//! Carlson's symmetric elliptic integrals R_F, R_D and R_G (Carlson,
//! Numer. Algorithms 10, 1995; DLMF §19.16, §19.36), by the duplication
//! theorem to full f64 precision, for the surface area of an ellipsoid.
//!
//! Each duplication step maps (x, y, z) to ((x + λ)/4, …) with
//! λ = √x√y + √y√z + √z√x, which leaves the integral unchanged (R_F) or adds
//! a known term (R_D) and shrinks the relative spread of the arguments about
//! their mean four times. Once the spread δ is below [`SPREAD`], the Taylor
//! series in the elementary symmetric functions of the deviations, kept to
//! fifth order, is exact up to a term of order δ⁶ < 2⁻⁵³.

/// The relative spread of the arguments below which the series is summed:
/// δ⁶ ≈ 2.4e-16, times coefficients below 1/4 of the first omitted term.
const SPREAD: f64 = 0.0025;

/// The duplication steps that reduce any spread of positive arguments below
/// [`SPREAD`]: each divides it by 4, from at most 1 (R_F) or 5/3 (R_D)
/// times a ratio of arguments, so 40 steps cover ratios up to 1e20.
const MAX_STEPS: usize = 40;

/// R_F(x, y, z) = ½ ∫₀^∞ dt / √((t + x)(t + y)(t + z)), for x, y, z ≥ 0
/// with at most one zero.
pub(crate) fn rf(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    for _ in 0..MAX_STEPS {
        let mean = (x + y + z) / 3.0;
        let (dx, dy, dz) = (1.0 - x / mean, 1.0 - y / mean, 1.0 - z / mean);
        if dx.abs().max(dy.abs()).max(dz.abs()) < SPREAD {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / mean.sqrt();
        }
        let lambda = lambda(x, y, z);
        (x, y, z) = ((x + lambda) / 4.0, (y + lambda) / 4.0, (z + lambda) / 4.0);
    }
    f64::NAN
}

/// R_D(x, y, z) = (3/2) ∫₀^∞ dt / (√((t + x)(t + y)) (t + z)^(3/2)), for
/// x, y ≥ 0 (at most one zero) and z > 0.
pub(crate) fn rd(x: f64, y: f64, z: f64) -> f64 {
    let (mut x, mut y, mut z) = (x, y, z);
    let mut sum = 0.0;
    let mut weight = 1.0;
    for _ in 0..MAX_STEPS {
        let mean = (x + y + 3.0 * z) / 5.0;
        let (dx, dy) = (1.0 - x / mean, 1.0 - y / mean);
        let dz = -(dx + dy) / 3.0;
        if dx.abs().max(dy.abs()).max(dz.abs()) < SPREAD {
            let xy = dx * dy;
            let z2 = dz * dz;
            let e2 = xy - 6.0 * z2;
            let e3 = (3.0 * xy - 8.0 * z2) * dz;
            let e4 = 3.0 * (xy - z2) * z2;
            let e5 = xy * z2 * dz;
            let series = 1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0
                - 3.0 * e4 / 22.0
                - 9.0 * e2 * e3 / 52.0
                + 3.0 * e5 / 26.0;
            return 3.0 * sum + weight * series / (mean * mean.sqrt());
        }
        let lambda = lambda(x, y, z);
        sum += weight / (z.sqrt() * (z + lambda));
        weight /= 4.0;
        (x, y, z) = ((x + lambda) / 4.0, (y + lambda) / 4.0, (z + lambda) / 4.0);
    }
    f64::NAN
}

/// R_G(x, y, z) = (1/4π) ∫∫ √(x sin²θ cos²φ + y sin²θ sin²φ + z cos²θ) dΩ,
/// for x, y, z ≥ 0 with at most one zero, through DLMF 19.21.10 with the
/// middle argument last, so that every term is non-negative.
pub(crate) fn rg(x: f64, y: f64, z: f64) -> f64 {
    let mut v = [x, y, z];
    v.sort_by(f64::total_cmp);
    let [x, z, y] = v;
    (z * rf(x, y, z) - (x - z) * (y - z) * rd(x, y, z) / 3.0 + (x * y / z).sqrt()) / 2.0
}

fn lambda(x: f64, y: f64, z: f64) -> f64 {
    let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
    sx * sy + sy * sz + sz * sx
}

#[cfg(test)]
mod tests {
    use super::{rd, rf, rg};

    /// Closed-form values (DLMF §19.20) to a few ulps, and Carlson's test
    /// values (Numer. Algorithms 10, 1995, §3, given to 14 digits).
    #[test]
    fn integrals_match_their_special_values() {
        use std::f64::consts::PI;
        let near = |got: f64, want: f64, relative: f64| {
            assert!((got - want).abs() <= relative * want.abs(), "{got} vs {want}");
        };
        let ulps = 4.0 * f64::EPSILON;
        // R_F(x, x, x) = 1/√x, R_D(x, x, x) = x^(-3/2), R_G(x, x, x) = √x.
        near(rf(2.5, 2.5, 2.5), 2.5f64.powf(-0.5), ulps);
        near(rd(2.5, 2.5, 2.5), 2.5f64.powf(-1.5), ulps);
        near(rg(2.5, 2.5, 2.5), 2.5f64.sqrt(), ulps);
        // R_F(0, 1, 2) = Γ(1/4)² / (4√(2π)); R_F(0, y, y) = π / (2√y).
        near(rf(0.0, 1.0, 2.0), libm::tgamma(0.25).powi(2) / (4.0 * (2.0 * PI).sqrt()), ulps);
        near(rf(0.0, 4.0, 4.0), PI / 4.0, ulps);
        // R_G(0, y, y) = π√y / 4.
        near(rg(0.0, 16.0, 16.0), PI, ulps);
        let published = 1e-13;
        near(rf(1.0, 2.0, 0.0), 1.311_028_777_146_1, published);
        near(rf(2.0, 3.0, 4.0), 0.584_082_841_677_15, published);
        near(rd(0.0, 2.0, 1.0), 1.797_210_352_103_4, published);
        near(rd(2.0, 3.0, 4.0), 0.165_105_272_942_61, published);
        near(rg(2.0, 3.0, 4.0), 1.725_503_028_069_2, published);
        near(rg(0.0, 0.0796, 4.0), 1.028_475_809_028_8, published);
    }
}
