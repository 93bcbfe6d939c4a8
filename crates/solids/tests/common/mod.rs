//! The oracle shared by the tests, the oracle example and the bench:
//! poses, the same solids under parry3d-f64, inscribed and circumscribed
//! polytopes of curved bodies, a brute-force polytope test, and
//! near-tangent poses whose signed separation is known exactly.
#![allow(dead_code)]

use densest_solids::{Polyhedron, Pose, Solid, Vec3};
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use parry3d_f64::na as pna;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Shape};
use rand::Rng;

/// A uniformly random rotation (Shoemake, Graphics Gems III, 1992).
pub fn random_rotation(rng: &mut impl Rng) -> UnitQuaternion<f64> {
    use std::f64::consts::TAU;
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = Quaternion::new(
        b * (TAU * u3).cos(),
        a * (TAU * u2).sin(),
        a * (TAU * u2).cos(),
        b * (TAU * u3).sin(),
    );
    UnitQuaternion::from_quaternion(q)
}

/// A uniformly random unit vector.
pub fn random_direction(rng: &mut impl Rng) -> Vec3 {
    loop {
        let v =
            Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// A pose with a random rotation and the offset uniform in the ball where
/// the circumspheres meet.
pub fn random_pose(rng: &mut impl Rng, a: &Solid, b: &Solid) -> Pose {
    let reach = a.circumradius() + b.circumradius();
    let r = reach * rng.random::<f64>().cbrt();
    Pose::from_parts(Translation3::from(r * random_direction(rng)), random_rotation(rng))
}

/// A pose with B's support point along −n on A's along n (a common tangent
/// plane of normal n, so δ = 0), then moved by `gap` along n: δ = gap
/// exactly for gap ≥ 0, and for gap < 0 too when both bodies are smooth with
/// radii of curvature above |gap|.
pub fn tangent_pose(a: &Solid, b: &Solid, rotation: UnitQuaternion<f64>, n: Vec3, gap: f64) -> Pose {
    let on_a = a.support_point(&n);
    let on_b = rotation * b.support_point(&(rotation.inverse() * -n));
    Pose::from_parts(Translation3::from(on_a - on_b + gap * n), rotation)
}

/// A gap for a near-tangent pose: ± 10^u times the size, u uniform in
/// [−11.5, −3], so from 3τR to 1e-3 R on either side.
pub fn random_gap(rng: &mut impl Rng, size: f64) -> f64 {
    let magnitude = 10f64.powf(rng.random_range(-11.5..-3.0)) * size;
    if rng.random::<bool>() { magnitude } else { -magnitude }
}

/// The solid under parry3d-f64, where it has one (polyhedra as
/// `ConvexPolyhedron`, spheres as `Ball`, spherocylinders as `Capsule`).
pub fn parry_shape(s: &Solid) -> Option<Box<dyn Shape>> {
    match s {
        Solid::Polyhedron(p) => Some(Box::new(hull(p.vertices())?)),
        Solid::Sphere(ball) => Some(Box::new(Ball::new(ball.radius))),
        Solid::Spherocylinder(c) => Some(Box::new(Capsule::new_z(c.half_length, c.radius))),
        Solid::Ellipsoid(_) | Solid::Superball(_) => None,
    }
}

fn hull(points: &[Vec3]) -> Option<ConvexPolyhedron> {
    let points: Vec<pna::Point3<f64>> = points.iter().map(|v| pna::Point3::new(v.x, v.y, v.z)).collect();
    ConvexPolyhedron::from_convex_hull(&points)
}

/// A pose in parry's nalgebra.
pub fn parry_pose(pose: &Pose) -> pna::Isometry3<f64> {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    pna::Isometry3::from_parts(
        pna::Translation3::new(t.x, t.y, t.z),
        pna::UnitQuaternion::new_unchecked(pna::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

/// parry's intersection test of B (placed in A's frame) and A.
pub fn parry_overlaps(a: &dyn Shape, b: &dyn Shape, pose: &Pose) -> bool {
    parry3d_f64::query::intersection_test(&pna::Isometry3::identity(), a, &parry_pose(pose), b)
        .expect("parry supports these shape pairs")
}

/// A curved body between two polytopes under parry: the hull of its support
/// points along `directions` (inscribed, as support points are on the
/// surface) and that hull scaled about the centre until every face plane
/// supports the body (circumscribed).
pub struct Bracket {
    /// The inscribed polytope.
    pub inner: ConvexPolyhedron,
    /// The circumscribed polytope.
    pub outer: ConvexPolyhedron,
}

/// The bracket of a curved solid from `count` Fibonacci-sphere directions.
pub fn bracket(s: &Solid, count: usize) -> Bracket {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let points: Vec<Vec3> = (0..count)
        .map(|i| {
            let z = 1.0 - (2 * i + 1) as f64 / count as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            s.support_point(&Vec3::new(r * phi.cos(), r * phi.sin(), z))
        })
        .collect();
    let coordinates: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
    let inner = Polyhedron::from_vertices(&coordinates)
        .expect("support points of a curved body are in convex position");
    let scale = inner
        .face_normals()
        .iter()
        .zip(inner.face_offsets())
        .map(|(n, o)| s.support_point(n).dot(n) / o)
        .fold(1.0, f64::max)
        * (1.0 + 1e-12);
    // The inner hull is recentred on its centroid; scale about the body's centre.
    let shift = points[0] - inner.vertices()[0];
    let inner_points: Vec<Vec3> = inner.vertices().iter().map(|v| v + shift).collect();
    let outer_points: Vec<Vec3> = inner_points.iter().map(|v| v * scale).collect();
    Bracket {
        inner: hull(&inner_points).expect("inner hull"),
        outer: hull(&outer_points).expect("outer hull"),
    }
}

/// What the bracket says about a pair: `Some(true)` if the inscribed
/// polytopes meet, `Some(false)` if the circumscribed ones are apart.
pub fn bracket_verdict(a: &Bracket, b: &Bracket, pose: &Pose) -> Option<bool> {
    if parry_overlaps(&a.inner, &b.inner, pose) {
        Some(true)
    } else if !parry_overlaps(&a.outer, &b.outer, pose) {
        Some(false)
    } else {
        None
    }
}

/// Brute force for two polyhedra: `true` if a vertex of one lies inside the
/// other by more than `margin`, or an edge of one crosses a face of the
/// other deeper than `margin` inside that face with both ends more than
/// `margin` off its plane. Each is a proof of overlap; `false` proves
/// nothing beyond the margin.
pub fn brute_force_overlap(a: &Polyhedron, b: &Polyhedron, pose: &Pose, margin: f64) -> bool {
    let b_vertices: Vec<Vec3> =
        b.vertices().iter().map(|v| pose * nalgebra::Point3::from(*v)).map(|p| p.coords).collect();
    let inverse = pose.inverse();
    let a_in_b: Vec<Vec3> =
        a.vertices().iter().map(|v| (inverse * nalgebra::Point3::from(*v)).coords).collect();
    one_way(a, &b_vertices, b, margin) || one_way(b, &a_in_b, a, margin)
}

/// Whether a vertex of `other` (given in `body`'s frame) is inside `body`,
/// or an edge of `other` crosses a face of `body`.
fn one_way(body: &Polyhedron, other_vertices: &[Vec3], other: &Polyhedron, margin: f64) -> bool {
    let depth = |p: &Vec3| {
        body.face_normals()
            .iter()
            .zip(body.face_offsets())
            .map(|(n, o)| o - n.dot(p))
            .fold(f64::INFINITY, f64::min)
    };
    if other_vertices.iter().any(|p| depth(p) > margin) {
        return true;
    }
    for [u, v] in other.edges() {
        let (p, q) = (other_vertices[*u], other_vertices[*v]);
        for (f, (n, o)) in body.faces().iter().zip(body.face_normals().iter().zip(body.face_offsets())) {
            let (hp, hq) = (n.dot(&p) - o, n.dot(&q) - o);
            if !((hp > margin && hq < -margin) || (hp < -margin && hq > margin)) {
                continue;
            }
            let x = p + (q - p) * (hp / (hp - hq));
            // Inside the face polygon by more than margin: every edge of the face.
            let inside = (0..f.len()).all(|k| {
                let (s, t) = (body.vertices()[f[k]], body.vertices()[f[(k + 1) % f.len()]]);
                let inward = n.cross(&(t - s)).normalize();
                inward.dot(&(x - s)) > margin
            });
            if inside {
                return true;
            }
        }
    }
    false
}
