//! Spheres and spherocylinders in closed form: the distance between the
//! centres, or between a centre and an axis segment, or between two axis
//! segments, minus the radii.

use crate::Vec3;

/// The points of the segments p + s·u and q + t·v (|s| ≤ hp, |t| ≤ hq,
/// u and v unit) nearest each other (Vega & Lago, Comput. Chem., 1994;
/// Ericson §5.1.9): the unconstrained minimum, clamped; if that clamps t,
/// s again for the clamped t.
pub(crate) fn nearest_on_segments(p: Vec3, u: Vec3, hp: f64, q: Vec3, v: Vec3, hq: f64) -> (Vec3, Vec3) {
    let r = p - q;
    let b = u.dot(&v);
    let (c, f) = (u.dot(&r), v.dot(&r));
    let denominator = 1.0 - b * b;
    let mut s = if denominator > 1e-14 { ((b * f - c) / denominator).clamp(-hp, hp) } else { 0.0 };
    let free = b * s + f;
    let t = free.clamp(-hq, hq);
    if t != free {
        s = (b * t - c).clamp(-hp, hp);
    }
    (p + u * s, q + v * t)
}

/// The signed separation of two balls of radii `ra`, `rb` about points
/// `pa`, `pb`, with the unit direction from the first to the second.
pub(crate) fn balls(pa: Vec3, ra: f64, pb: Vec3, rb: f64) -> (f64, Vec3) {
    let d = pb - pa;
    let length = d.norm();
    let n = if length > 0.0 { d / length } else { Vec3::z() };
    (length - ra - rb, n)
}
