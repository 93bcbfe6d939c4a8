//! Shapes, family pairs and pose sets shared by the `overlap` (criterion)
//! and `counts` (instruction counts under callgrind) benches.

use densest_shapes::families::{self, INV_SQRT3};
use densest_shapes::{Pose, Shape, overlaps};
use parry2d_f64::na::{Isometry2, Point2};
use parry2d_f64::shape::{Compound, ConvexPolygon, SharedShape};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// Poses per timed batch.
pub const BATCH: usize = 4096;

/// Relative offset of the near-contact poses from the touching distance.
pub const NEAR: f64 = 1e-6;

/// A pose as `(dx, dy, dtheta)`: `b`'s centroid in `a`'s frame and its angle.
pub type Raw = (f64, f64, f64);

pub fn uniform_poses(a: &Shape, b: &Shape, seed: u64) -> Vec<Raw> {
    let reach = a.circumradius() + b.circumradius();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..BATCH)
        .map(|_| {
            let r = reach * rng.random::<f64>().sqrt();
            let phi = TAU * rng.random::<f64>();
            (r * phi.cos(), r * phi.sin(), TAU * rng.random::<f64>())
        })
        .collect()
}

/// Along a random direction at a random relative angle, the outermost
/// touching distance (scan inward from the sum of circumradii, then bisect
/// on `overlaps`), and a pose `NEAR` inside or outside it, alternately.
pub fn near_poses(a: &Shape, b: &Shape, seed: u64) -> Vec<Raw> {
    near_poses_at(a, b, seed, NEAR)
}

/// [`near_poses`] at another relative offset from the touching distance.
pub fn near_poses_at(a: &Shape, b: &Shape, seed: u64, near: f64) -> Vec<Raw> {
    let reach = a.circumradius() + b.circumradius();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(BATCH);
    while out.len() < BATCH {
        let phi = TAU * rng.random::<f64>();
        let theta = TAU * rng.random::<f64>();
        let (ux, uy) = (phi.cos(), phi.sin());
        let hits = |t: f64| overlaps(a, b, &Pose::new(t * ux, t * uy, theta));
        let mut hi = reach;
        let mut lo = None;
        for k in 1..=64 {
            let t = reach * (1.0 - k as f64 / 64.0);
            if hits(t) {
                lo = Some(t);
                break;
            }
            hi = t;
        }
        let Some(mut lo) = lo else { continue };
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if hits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let side = if out.len() % 2 == 0 { 1.0 - near } else { 1.0 + near };
        let t = 0.5 * (lo + hi) * side;
        out.push((t * ux, t * uy, theta));
    }
    out
}

/// A parry shape standing for one of ours.
pub fn parry_shape(name: &str, shape: &Shape) -> Option<SharedShape> {
    if name == "cross w=0.3" {
        let w = 0.3;
        let id = Isometry2::identity();
        let arms = vec![(id, SharedShape::cuboid(1.0, w)), (id, SharedShape::cuboid(w, 1.0))];
        return Some(SharedShape::new(Compound::new(arms)));
    }
    if name == "pentagon" || name == "octagon" {
        let pts: Vec<Point2<f64>> =
            shape.boundary().iter().map(|e| Point2::new(e.from().x, e.from().y)).collect();
        return ConvexPolygon::from_convex_polyline(pts).map(SharedShape::new);
    }
    None
}

pub fn shapes() -> Vec<(&'static str, Shape)> {
    vec![
        ("pentagon", families::regular_polygon(5).unwrap()),
        ("octagon", families::regular_polygon(8).unwrap()),
        ("cross w=0.3", families::fat_cross(0.3).unwrap()),
        ("ctri k=0.3", families::curved_triangle(0.3).unwrap()),
        ("ctri k=1/sqrt3", families::curved_triangle(INV_SQRT3).unwrap()),
        ("ctri k=0", families::curved_triangle(0.0).unwrap()),
        ("ctri k=-0.3", families::curved_triangle(-0.3).unwrap()),
        ("ctri k=-1", families::curved_triangle(-1.0).unwrap()),
        ("moon k=0.5", families::moon(0.5).unwrap()),
        ("moon k=-0.5", families::moon(-0.5).unwrap()),
    ]
}

/// Every shape with itself, and one representative per family with each
/// other family's.
pub fn pairs() -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = (0..shapes().len()).map(|i| (i, i)).collect();
    let reps = [1, 2, 6, 9]; // octagon, cross w=0.3, ctri k=-0.3, moon k=-0.5
    for i in 0..reps.len() {
        for j in i + 1..reps.len() {
            out.push((reps[i], reps[j]));
        }
    }
    out
}
