//! Whether two solids overlap, and their signed separation.
//!
//! One definition: the signed separation δ = max over unit n of
//! n·d − h_A(n) − h_B(−n) (the distance, or minus the penetration depth),
//! and two solids **overlap** when δ < −τR, τ = [`CONTACT_TOLERANCE`], R the
//! larger circumradius. Every path decides by a certificate:
//!
//! 1. circumspheres apart → apart; inspheres overlapping by more than τR →
//!    overlap;
//! 2. spheres and spherocylinders: the distance between centres or axis
//!    segments, in closed form;
//! 3. polyhedra: small pairs first look for a ball of radius τR/2 in both
//!    about a point of the centre line (overlap); pairs as small as two
//!    tetrahedra then go straight to the
//!    separating-axis test over face normals and the edge × edge axes of
//!    the Minkowski difference's facets (it gives δ exactly when it is ≤ 0,
//!    and stops at the first axis that proves *apart*); larger pairs run GJK
//!    on vertex supports, ended by a certificate (an axis with s(n) ≥ −τR,
//!    or a tetrahedron of the Minkowski difference holding a ball of radius
//!    τR), grown by EPA when the tetrahedron holds the origin too near a
//!    face or the simplex ends as a triangle through the origin (vertex on
//!    vertex near contact: grown from the bipyramid over it); undecided, the
//!    separating-axis test;
//! 4. ellipsoids: the Perram–Wertheim contact function;
//! 5. every other pair (superballs, mixed): GJK as in 3, undecided, an
//!    ascent of s(n) for an apart certificate, else overlap.
//!
//! **Tangency band.** Every separation value is a lower bound of δ up to
//! rounding (a few hundred ulps of the size), and *apart* is said only on
//! one that is ≥ −τR: so a pair with δ < −τR − 1e-13·R is never called
//! apart. The other way the test is conservative: it may call overlapping a
//! pair with −τR ≤ δ < β. For spheres, spherocylinders and ellipsoids
//! β ≤ 0; for polyhedra β is rounding (≈ 1e-13 R) except for edge pairs
//! within about 1e-8 rad of parallel (see `sat`); for the other curved pairs β is what
//! the ascent leaves, below 1·τR on the oracle's near-tangent poses. The
//! band stated and tested is −τR ≤ δ < τR: outside it the answer is exact.
//!
//! [`overlaps_with_hint`] first tries the axis that proved the pair apart
//! last time (one support query, a lower bound of δ like any other), so a
//! caller that moves particles a little keeps most tests to that query.

mod ascent;
mod ellipsoids;
mod epa;
mod gjk;
mod round;
mod sat;
mod simplex;
mod support;

pub use densest_space::CONTACT_TOLERANCE;

use gjk::Verdict;
use support::Placed;

use crate::{Polyhedron, Pose, Solid, Vec3};

/// The signed separation of two solids, its direction and witness points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    /// The distance between the solids, or minus their penetration depth.
    pub distance: f64,
    /// The unit direction, in A's frame from A towards B, along which the
    /// distance is attained: moving B by −distance along it makes them touch.
    pub normal: Vec3,
    /// A's point farthest along `normal` (A's frame).
    pub on_a: Vec3,
    /// B's point farthest along −`normal` (A's frame).
    pub on_b: Vec3,
}

impl Separation {
    /// The gradient of the distance in B's pose, by the envelope theorem:
    /// (∂/∂ translation, ∂/∂ rotation vector about B's centre `b_centre`),
    /// in A's frame. With support faces (polyhedra) it is one subgradient.
    /// A's gradient is the negative of B's taken about A's centre (the
    /// origin): (−normal, −on_a × normal).
    pub fn gradient_in_b(&self, b_centre: &Vec3) -> (Vec3, Vec3) {
        (self.normal, (self.on_b - b_centre).cross(&self.normal))
    }
}

/// Whether `a` and `b` (placed in `a`'s frame by `b_in_a`) overlap by more
/// than [`CONTACT_TOLERANCE`] times the larger circumradius.
///
/// # Example
/// ```
/// use densest_solids::{Platonic, Pose, Solid, Vec3, overlaps};
/// let cube = Solid::Polyhedron(Platonic::Cube.polyhedron());
/// let edge = 2.0 / 3f64.sqrt();
/// let touching = Pose::translation(edge, 0.0, 0.0);
/// assert!(!overlaps(&cube, &cube, &touching));
/// assert!(overlaps(&cube, &cube, &Pose::translation(0.99 * edge, 0.0, 0.0)));
/// ```
pub fn overlaps(a: &Solid, b: &Solid, b_in_a: &Pose) -> bool {
    if let (Solid::Sphere(ball_a), Solid::Sphere(ball_b)) = (a, b) {
        return balls_overlap(ball_a.radius, ball_b.radius, b_in_a);
    }
    let tol = CONTACT_TOLERANCE * a.circumradius().max(b.circumradius());
    overlaps_within(a, b, b_in_a, tol)
}

/// Whether the signed separation is below −`tol` (an absolute length).
pub fn overlaps_within(a: &Solid, b: &Solid, b_in_a: &Pose, tol: f64) -> bool {
    decide(a, b, b_in_a, tol, &mut None)
}

/// The axis that last proved a pair apart, kept by the caller (one per
/// pair) for [`overlaps_with_hint`]: poses that change little between calls
/// are usually still apart along it, which one support query proves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeparatingAxisHint {
    /// A unit direction in A's frame, from A towards B.
    axis: Option<Vec3>,
}

/// [`overlaps`] trying `hint`'s axis first and storing in it the axis of
/// an *apart* answer. The answer is the same as [`overlaps`]' whatever the
/// hint holds: the axis only adds a certificate that is checked.
pub fn overlaps_with_hint(a: &Solid, b: &Solid, b_in_a: &Pose, hint: &mut SeparatingAxisHint) -> bool {
    let tol = CONTACT_TOLERANCE * a.circumradius().max(b.circumradius());
    decide(a, b, b_in_a, tol, &mut hint.axis)
}

/// Polyhedron pairs whose whole separating-axis test costs at most this
/// many vertex dot products (face normals times vertices both ways, plus
/// edge pairs) go to it directly instead of GJK: two tetrahedra (68) do,
/// which halves their time near contact; two cubes (240) are faster by GJK.
const SAT_FIRST_WORK: usize = 100;

/// Whether the separation is below −`tol`, trying the axis in `hint` first
/// and storing there the axis of an *apart* answer where one is known.
fn decide(a: &Solid, b: &Solid, b_in_a: &Pose, tol: f64, hint: &mut Option<Vec3>) -> bool {
    if let (Solid::Sphere(ball_a), Solid::Sphere(ball_b)) = (a, b) {
        return b_in_a.translation.vector.norm() < ball_a.radius + ball_b.radius - tol;
    }
    let d = b_in_a.translation.vector;
    let reach = a.circumradius() + b.circumradius();
    let distance_squared = d.norm_squared();
    if distance_squared >= reach * reach {
        return false;
    }
    let core = a.inradius() + b.inradius() - tol;
    if core > 0.0 && distance_squared < core * core * (1.0 - 1e-12) {
        return true;
    }
    if let (Some(ra), Some(rb)) = (as_round(a), as_round(b)) {
        return round_overlap(ra, rb, b_in_a, tol);
    }
    general(a, b, b_in_a, tol, hint)
}

/// [`decide`] past the closed forms: the certificates of GJK, EPA, the
/// separating-axis test and the ascent. Kept out of line, so that the large
/// stack frame of EPA's polytope is not set up for the pairs decided above.
#[inline(never)]
fn general(a: &Solid, b: &Solid, b_in_a: &Pose, tol: f64, hint: &mut Option<Vec3>) -> bool {
    let d = b_in_a.translation.vector;
    let reach = a.circumradius() + b.circumradius();
    let pair = Placed::new(a, b, b_in_a);
    if let Some(n) = *hint
        && pair.separation_along(&n).0 >= -tol + pair.rounding()
    {
        return false;
    }
    let verdict = match (a, b) {
        (Solid::Ellipsoid(ea), Solid::Ellipsoid(eb)) => {
            let needed = (1.0 - tol / reach).powi(2);
            return ellipsoids::contact_function(ea, eb, &pair.rotation, &d, needed) < needed;
        }
        (Solid::Polyhedron(pa), Solid::Polyhedron(pb)) => {
            let sat = |pair: &Placed| sat::max_separation(pa, pb, &pair.rotation, &d, -tol);
            let faces = pa.face_normals().len() + pb.face_normals().len();
            if faces <= SHARED_BALL_FACES && share_a_ball(pa, pb, &pair, tol) {
                return true;
            }
            let (s, n) = if sat_work(pa, pb) <= SAT_FIRST_WORK {
                sat(&pair)
            } else {
                match gjk::decide(&pair, tol) {
                    Verdict::Apart(n) => (f64::INFINITY, n),
                    Verdict::Overlap => return true,
                    Verdict::Undecided(_) => sat(&pair),
                }
            };
            (s >= -tol).then_some(n)
        }
        _ => match gjk::decide(&pair, tol) {
            Verdict::Apart(n) => Some(n),
            Verdict::Overlap => return true,
            Verdict::Undecided(n) => {
                let enough = -tol + pair.rounding();
                let (s, n) = ascent::ascend(&pair, n, enough);
                (s >= enough).then_some(n)
            }
        },
    };
    match verdict {
        Some(n) => {
            *hint = Some(n);
            false
        }
        None => true,
    }
}

/// Pairs with at most this many faces in all try [`share_a_ball`] before
/// GJK: it catches about a third of the deep overlaps that pass the
/// inspheres for two cubes or two icosahedra (40 faces), for one dot
/// product per face; larger solids' inspheres already catch nearly all.
const SHARED_BALL_FACES: usize = 40;

/// Whether a ball of radius above tol/2 about the point dividing the centre
/// line in the ratio of the inradii lies in both polyhedra: then
/// D = B − A holds a ball of radius above tol about the origin, an overlap
/// certificate that costs one dot product per face.
#[inline]
fn share_a_ball(a: &Polyhedron, b: &Polyhedron, pair: &Placed, tol: f64) -> bool {
    let weight = a.inradius() / (a.inradius() + b.inradius());
    let point = pair.offset * weight;
    let needed = (tol + pair.rounding()) / 2.0;
    a.depth(&point) > needed && b.depth(&pair.rotation.tr_mul(&(point - pair.offset))) > needed
}

/// The dot products of the complete separating-axis test of `a` and `b`.
fn sat_work(a: &Polyhedron, b: &Polyhedron) -> usize {
    let (faces_a, faces_b) = (a.face_normals().len(), b.face_normals().len());
    faces_a * b.vertices().len() + faces_b * a.vertices().len() + a.edges().len() * b.edges().len()
}

/// The signed separation δ of `a` and `b` (placed in `a`'s frame by
/// `b_in_a`) and its direction, for the polish.
///
/// Exact (to rounding) for spheres and spherocylinders, for polyhedra
/// (the separating-axis test when they meet, GJK's distance when not), and
/// for every pair that does not meet; for curved bodies that meet, the
/// ascent's local maximum of s(n) from the centre line, which is −(the
/// penetration depth) near contact.
pub fn separation(a: &Solid, b: &Solid, b_in_a: &Pose) -> Separation {
    if let (Some(ra), Some(rb)) = (as_round(a), as_round(b)) {
        return round_separation(ra, rb, b_in_a);
    }
    let pair = Placed::new(a, b, b_in_a);
    if let Some((distance, normal)) = gjk::distance(&pair, 1e-14) {
        return witnessed(&pair, distance, normal);
    }
    let (distance, normal) = match (a, b) {
        (Solid::Polyhedron(pa), Solid::Polyhedron(pb)) => {
            sat::max_separation(pa, pb, &pair.rotation, &pair.offset, f64::INFINITY)
        }
        _ => {
            let d = pair.offset;
            let start = if d.norm_squared() > 0.0 { d.normalize() } else { Vec3::z() };
            ascent::ascend(&pair, start, f64::INFINITY)
        }
    };
    witnessed(&pair, distance, normal)
}

/// The separation with the support points along its normal.
fn witnessed(pair: &Placed, distance: f64, normal: Vec3) -> Separation {
    let on_a = pair.a.support_point(&normal);
    let on_b = pair.offset + pair.rotation * pair.b.support_point(&pair.rotation.tr_mul(&-normal));
    Separation { distance, normal, on_a, on_b }
}

/// Two balls at the touching tolerance of [`overlaps`]: the distance of the
/// centres against the radii, before anything else.
#[inline]
fn balls_overlap(ra: f64, rb: f64, b_in_a: &Pose) -> bool {
    let tol = CONTACT_TOLERANCE * ra.max(rb);
    b_in_a.translation.vector.norm() < ra + rb - tol
}

/// A sphere or spherocylinder as (radius, half length of its axis along z).
fn as_round(s: &Solid) -> Option<(f64, f64)> {
    match s {
        Solid::Sphere(ball) => Some((ball.radius, 0.0)),
        Solid::Spherocylinder(capsule) => Some((capsule.radius, capsule.half_length)),
        Solid::Polyhedron(_) | Solid::Ellipsoid(_) | Solid::Superball(_) => None,
    }
}

/// Whether spheres or spherocylinders, each as (radius, half length),
/// overlap by more than `tol`: the squared distance of their axis segments
/// against (r_a + r_b − tol)², with no square root or normal.
#[inline]
fn round_overlap((ra, ha): (f64, f64), (rb, hb): (f64, f64), b_in_a: &Pose, tol: f64) -> bool {
    let d = b_in_a.translation.vector;
    let (qa, qb) = round::nearest_on_segments(Vec3::zeros(), Vec3::z(), ha, d, z_axis(b_in_a), hb);
    let reach = ra + rb - tol;
    reach > 0.0 && (qb - qa).norm_squared() < reach * reach
}

/// R(q)·z, the third column of the rotation matrix of B's pose.
#[inline]
fn z_axis(b_in_a: &Pose) -> Vec3 {
    let q = b_in_a.rotation.quaternion();
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    Vec3::new(2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y))
}

/// Spheres and spherocylinders, each as (radius, half length): the distance
/// between their axis segments minus the radii.
fn round_separation((ra, ha): (f64, f64), (rb, hb): (f64, f64), b_in_a: &Pose) -> Separation {
    let d = b_in_a.translation.vector;
    let axis_b = b_in_a.rotation * Vec3::z();
    let (qa, qb) = round::nearest_on_segments(Vec3::zeros(), Vec3::z(), ha, d, axis_b, hb);
    let (distance, normal) = round::balls(qa, ra, qb, rb);
    Separation { distance, normal, on_a: qa + ra * normal, on_b: qb - rb * normal }
}
