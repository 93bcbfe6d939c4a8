//! GJK on the Minkowski difference of two placed solids (Gilbert, Johnson &
//! Keerthi, IEEE J. Robot. Autom., 1988), ended by a certificate.
//!
//! Each step asks D = B − A for its point w farthest along −v, v the point
//! of the current simplex nearest the origin; s(v̂) = v̂·w is a lower bound
//! of the signed separation δ, |v| an upper bound of it while the origin is
//! outside the simplex. *Apart* is proven when some s(n) ≥ −tol (rounding
//! included); *overlap* when a tetrahedron of points of D holds the origin
//! with every face farther than tol (a ball of radius tol in D, so the
//! penetration depth exceeds tol). Anything else is left undecided for the
//! exact fallback of the pair.

use super::simplex::Simplex;
use super::support::Placed;
use crate::Vec3;

/// The most GJK steps before the test is left undecided.
const MAX_STEPS: usize = 64;

/// What GJK proved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// s(n) ≥ −tol along the unit `n` (from A towards B).
    Apart(Vec3),
    /// A ball of radius tol about the origin lies in D.
    Overlap,
    /// No certificate; the best direction found.
    Undecided(Vec3),
}

/// GJK until a certificate at the touching tolerance `tol`.
pub(crate) fn decide(pair: &Placed, tol: f64) -> Verdict {
    let margin = pair.rounding();
    let mut v = pair.offset;
    if v.norm_squared() == 0.0 {
        v = Vec3::z();
    }
    // The first support, along the centre line, is also the first axis.
    let mut best = v.normalize();
    let (s, w) = pair.separation_along(&best);
    if s >= -tol + margin {
        return Verdict::Apart(best);
    }
    let mut simplex = Simplex::new(w);
    v = w;
    for _ in 0..MAX_STEPS {
        let length = v.norm();
        if length <= margin {
            return if simplex.len == 3 {
                let [a, b, c, _] = simplex.points;
                super::epa::expand_flat(pair, &[a, b, c], tol, margin)
            } else {
                Verdict::Undecided(best)
            };
        }
        let n = v / length;
        let (s, w) = pair.separation_along(&n);
        if s >= -tol + margin {
            return Verdict::Apart(n);
        }
        best = n;
        // No progress: w is no farther along −n than the simplex already is.
        if length - s <= margin {
            return Verdict::Undecided(best);
        }
        simplex.push(w);
        match simplex.reduce() {
            Some(nearest) => v = nearest,
            None => {
                return if simplex.inner_margin() > tol + margin {
                    Verdict::Overlap
                } else {
                    super::epa::expand(pair, &simplex.points, tol, margin)
                };
            }
        }
    }
    Verdict::Undecided(best)
}

/// The distance between two solids that do not meet, and the unit
/// direction from A to B along which it is attained, by GJK run to
/// convergence (relative gap between the bounds below `accuracy`);
/// `None` when the origin is (numerically) in D.
pub(crate) fn distance(pair: &Placed, accuracy: f64) -> Option<(f64, Vec3)> {
    let margin = pair.rounding();
    let mut v = pair.offset;
    if v.norm_squared() == 0.0 {
        return None;
    }
    let mut simplex = Simplex::new(pair.support(&(-v)));
    v = simplex.points[0];
    let mut lower: f64 = f64::NEG_INFINITY;
    let mut best = v.normalize();
    for _ in 0..4 * MAX_STEPS {
        let length = v.norm();
        if length <= margin {
            return None;
        }
        let n = v / length;
        let (s, w) = pair.separation_along(&n);
        if s > lower {
            lower = s;
            best = n;
        }
        if length - lower <= accuracy * length + margin {
            return (lower > 0.0).then_some((lower, best));
        }
        simplex.push(w);
        v = simplex.reduce()?;
    }
    (lower > 0.0).then_some((lower, best))
}

#[cfg(test)]
mod tests {
    use nalgebra::{Quaternion, Translation3, UnitQuaternion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::{Verdict, decide};
    use crate::overlap::support::Placed;
    use crate::{Archimedean, CONTACT_TOLERANCE, Pose, Solid, Vec3};

    /// Near-tangent truncated icosahedra (vertex on vertex, moved by
    /// ±10^-11.5…10^-3 R along a random normal) are almost all certified by
    /// GJK and EPA: GJK's simplex ending flat through the origin is grown as
    /// a bipyramid instead of going to the exact (slow) fallback.
    #[test]
    fn near_tangent_polyhedra_rarely_need_the_fallback() {
        let s = Solid::Polyhedron(Archimedean::TruncatedIcosahedron.polyhedron());
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let unit = |rng: &mut ChaCha8Rng| {
            Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize()
        };
        let mut undecided = 0;
        for _ in 0..1000 {
            let q = unit(&mut rng);
            let rotation =
                UnitQuaternion::from_quaternion(Quaternion::new(rng.random_range(-1.0..1.0), q.x, q.y, q.z));
            let n = unit(&mut rng);
            let gap =
                10f64.powf(rng.random_range(-11.5..-3.0)) * if rng.random::<bool>() { 1.0 } else { -1.0 };
            let on_b = rotation * s.support_point(&(rotation.inverse() * -n));
            let pose = Pose::from_parts(Translation3::from(s.support_point(&n) - on_b + gap * n), rotation);
            if let Verdict::Undecided(_) = decide(&Placed::new(&s, &s, &pose), CONTACT_TOLERANCE) {
                undecided += 1;
            }
        }
        assert!(undecided <= 20, "{undecided} of 1000 undecided");
    }
}
