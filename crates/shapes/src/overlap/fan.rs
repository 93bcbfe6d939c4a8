//! Fans of equally spaced directions: a direction's place among them in a
//! few instructions, through a monotone stand-in for its polar angle.

use crate::edge::Vec2;

/// 2^52: added to a non-negative number below 2^51, it leaves the nearest
/// integer in the low bits of the sum.
const ROUNDER: f64 = 4_503_599_627_370_496.0;

/// The entry of a fan of `steps` (a power of two) equally spaced
/// pseudo-angles nearest to the direction `d`: by adding 2^52, which rounds
/// to an integer in the low bits; a pseudo-angle close to 4 wraps to 0.
#[inline(always)]
pub(crate) fn fan_index(d: Vec2, steps: usize) -> usize {
    ((pseudo_angle(d) * (steps as f64 * 0.25) + ROUNDER).to_bits() as usize) & (steps - 1)
}

/// A monotone stand-in for the polar angle of `d`, in `[0, 4)`: quarter
/// turns counted by the integer part, `y/(|x| + |y|)` within them.
#[inline(always)]
pub(crate) fn pseudo_angle(d: Vec2) -> f64 {
    let r = d.y / (d.x.abs() + d.y.abs());
    if d.x < 0.0 {
        2.0 - r
    } else if d.y < 0.0 {
        4.0 + r
    } else {
        r
    }
}

/// A direction with the given pseudo-angle (the inverse of [`pseudo_angle`]).
pub(crate) fn pseudo_angle_direction(p: f64) -> Vec2 {
    match p {
        p if p < 1.0 => Vec2::new(1.0 - p, p),
        p if p < 2.0 => Vec2::new(1.0 - p, 2.0 - p),
        p if p < 3.0 => Vec2::new(p - 3.0, 2.0 - p),
        p => Vec2::new(p - 3.0, p - 4.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pseudo_angle_is_monotone_and_inverted() {
        let mut last = -1.0;
        for k in 0..1000 {
            let a = std::f64::consts::TAU * k as f64 / 1000.0;
            let p = pseudo_angle(Vec2::new(a.cos(), a.sin()));
            assert!((0.0..4.0).contains(&p) && p > last, "{k}: {p}");
            last = p;
            let d = pseudo_angle_direction(p);
            assert!((pseudo_angle(d) - p).abs() < 1e-12, "{k}");
        }
    }
}
