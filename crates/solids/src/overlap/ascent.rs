//! Gradient ascent of the separation s(n) over unit directions, for pairs
//! with a curved body where GJK gave no certificate (the tangency band).
//!
//! The gradient of s at n is w, the point of D = B − A farthest along −n, so
//! a step moves n along the part of w tangent to the sphere; a step that
//! does not raise s is halved, one that does lets the next one grow. Each
//! value found is a lower bound of δ, so the ascent can only prove *apart*.

use super::support::Placed;
use crate::Vec3;

/// The most ascent steps.
const STEPS: usize = 200;

/// The largest s(n) found from the unit direction `start`, stopping once it
/// reaches `enough`; with its direction.
pub(crate) fn ascend(pair: &Placed, start: Vec3, enough: f64) -> (f64, Vec3) {
    let mut n = start;
    let (mut s, mut w) = pair.separation_along(&n);
    let mut step = 1.0 / (pair.a.circumradius() + pair.b.circumradius());
    for _ in 0..STEPS {
        if s >= enough {
            break;
        }
        let tangent = w - n * s;
        if tangent.norm() * step < 1e-17 {
            break;
        }
        let trial = (n + tangent * step).normalize();
        let (s_trial, w_trial) = pair.separation_along(&trial);
        if s_trial > s {
            (n, s, w) = (trial, s_trial, w_trial);
            step *= 1.5;
        } else {
            step *= 0.5;
        }
    }
    (s, n)
}
