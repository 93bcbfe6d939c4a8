//! The overlap test against the independent oracles on many poses per pair,
//! printing the disagreements: `cargo run --release -p densest-solids
//! --example oracle -- [RANDOM [NEAR [PAIR…]]]` (defaults 1000000 random
//! and 100000 near-tangent poses, every pair: each solid with itself, then
//! the mixed pairs named `a-b`).
//!
//! Random poses: rotation uniform, offset uniform where the circumspheres
//! meet; the oracle is parry3d-f64's `intersection_test` (polyhedra,
//! spheres, spherocylinders) or inscribed/circumscribed 600-point polytopes
//! under parry (ellipsoids, superballs: inner meet → overlap, outer apart →
//! apart, else undecided). A disagreement is printed with our signed
//! separation and parry's. Near-tangent poses: a common tangent plane moved
//! by a gap of ±(3e-12…1e-3)·R, so the truth is known: apart for a gap ≥ 0,
//! overlap for a gap < 0 between smooth bodies (for polyhedra parry judges).
//!
//! parry calls any penetration an overlap, this crate only one deeper than
//! τR: disagreements where parry's own signed distance (its EPA depth) lies in
//! the band [−τR, τR) are counted but not printed; those outside it are.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Bracket, bracket, bracket_verdict, parry_overlaps, parry_pose, parry_shape};
use densest_solids::{
    Archimedean, CONTACT_TOLERANCE, Ellipsoid, Platonic, Pose, Solid, Sphere, Spherocylinder, Superball,
    overlaps, separation,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// How a pair is judged on random poses.
enum Oracle {
    Parry(Box<dyn parry3d_f64::shape::Shape>, Box<dyn parry3d_f64::shape::Shape>),
    Brackets(Box<Bracket>, Box<Bracket>),
}

fn solids() -> Vec<(&'static str, Solid)> {
    vec![
        ("tetrahedron", Solid::Polyhedron(Platonic::Tetrahedron.polyhedron())),
        ("cube", Solid::Polyhedron(Platonic::Cube.polyhedron())),
        ("icosahedron", Solid::Polyhedron(Platonic::Icosahedron.polyhedron())),
        ("truncated_icosahedron", Solid::Polyhedron(Archimedean::TruncatedIcosahedron.polyhedron())),
        ("sphere", Solid::Sphere(Sphere::new(1.0).unwrap())),
        ("spherocylinder", Solid::Spherocylinder(Spherocylinder::new(1.0).unwrap())),
        ("ellipsoid", Solid::Ellipsoid(Ellipsoid::new(1.0, 1.0, 3f64.sqrt()).unwrap())),
        ("superball", Solid::Superball(Superball::new(1.5).unwrap())),
    ]
}

/// The mixed pairs run after the pairs of equal solids.
const MIXED: [(&str, &str); 6] = [
    ("sphere", "cube"),
    ("spherocylinder", "icosahedron"),
    ("tetrahedron", "truncated_icosahedron"),
    ("ellipsoid", "superball"),
    ("superball", "cube"),
    ("ellipsoid", "tetrahedron"),
];

/// The bracket of a solid: its own hull twice for a polyhedron.
fn brackets_of(s: &Solid) -> Bracket {
    match parry_shape(s) {
        Some(shape) if matches!(s, Solid::Polyhedron(_)) => {
            let hull = shape.as_convex_polyhedron().expect("a polyhedron's parry shape is a hull").clone();
            Bracket { inner: hull.clone(), outer: hull }
        }
        _ => bracket(s, 600),
    }
}

/// Whether parry's signed distance lies in the tangency band [−τR, τR),
/// where parry's "any penetration" and our "deeper than τR" may differ.
fn in_band(signed: f64, band: f64) -> bool {
    (-band * (1.0 + 1e-3)..band).contains(&signed)
}

/// parry's signed distance (negative: penetration depth).
fn parry_signed(oracle: &Oracle, pose: &Pose) -> f64 {
    let identity = parry3d_f64::na::Isometry3::identity();
    let (a, b): (&dyn parry3d_f64::shape::Shape, &dyn parry3d_f64::shape::Shape) = match oracle {
        Oracle::Parry(a, b) => (a.as_ref(), b.as_ref()),
        Oracle::Brackets(a, b) => (&a.inner, &b.inner),
    };
    match parry3d_f64::query::contact(&identity, a, &parry_pose(pose), b, 0.0) {
        Ok(Some(c)) => c.dist,
        _ => parry3d_f64::query::distance(&identity, a, &parry_pose(pose), b).unwrap_or(f64::NAN),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let count = |i: usize, default: usize| args.get(i).map_or(Ok(default), |s| s.parse::<usize>());
    let (Ok(random), Ok(near)) = (count(0, 1_000_000), count(1, 100_000)) else {
        eprintln!("usage: oracle [RANDOM [NEAR [PAIR…]]] (counts are whole numbers)");
        std::process::exit(2);
    };
    let only: Vec<&String> = args.iter().skip(2).collect();
    let all = solids();
    let by_name = |n: &str| all.iter().find(|(m, _)| *m == n).map(|(_, s)| s.clone()).unwrap();
    let mut pairs: Vec<(String, Solid, Solid)> =
        all.iter().map(|(n, s)| (n.to_string(), s.clone(), s.clone())).collect();
    for (a, b) in MIXED {
        pairs.push((format!("{a}-{b}"), by_name(a), by_name(b)));
    }
    for (seed, (name, s, t)) in pairs.into_iter().enumerate() {
        if !only.is_empty() && !only.contains(&&name) {
            continue;
        }
        let oracle = match (parry_shape(&s), parry_shape(&t)) {
            (Some(a), Some(b)) => Oracle::Parry(a, b),
            _ => Oracle::Brackets(Box::new(brackets_of(&s)), Box::new(brackets_of(&t))),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(seed as u64);
        let size = s.circumradius().max(t.circumradius());
        let band = CONTACT_TOLERANCE * size;
        let (mut disagree, mut outside, mut undecided) = (0usize, 0usize, 0usize);
        for _ in 0..random {
            let pose = common::random_pose(&mut rng, &s, &t);
            let truth = match &oracle {
                Oracle::Parry(a, b) => Some(parry_overlaps(a.as_ref(), b.as_ref(), &pose)),
                Oracle::Brackets(a, b) => bracket_verdict(a, b, &pose),
            };
            let Some(truth) = truth else {
                undecided += 1;
                continue;
            };
            if overlaps(&s, &t, &pose) != truth {
                disagree += 1;
                if in_band(parry_signed(&oracle, &pose), band) {
                    continue;
                }
                outside += 1;
                if outside <= 5 {
                    println!(
                        "  {name} random: ours {}, oracle {truth}; δ ours {:e}, parry {:e}; {pose:?}",
                        !truth,
                        separation(&s, &t, &pose).distance,
                        parry_signed(&oracle, &pose)
                    );
                }
            }
        }
        let smooth = !matches!(s, Solid::Polyhedron(_)) && !matches!(t, Solid::Polyhedron(_));
        let (mut near_disagree, mut near_outside, mut parry_wrong) = (0usize, 0usize, 0usize);
        for _ in 0..near {
            let q = common::random_rotation(&mut rng);
            let n = common::random_direction(&mut rng);
            let gap = common::random_gap(&mut rng, size);
            let pose = common::tangent_pose(&s, &t, q, n, gap);
            let parry = match &oracle {
                Oracle::Parry(a, b) => Some(parry_overlaps(a.as_ref(), b.as_ref(), &pose)),
                Oracle::Brackets(..) => None,
            };
            let truth = if gap >= 0.0 {
                Some(false)
            } else if smooth {
                Some(true)
            } else {
                parry
            };
            if let (Some(t), Some(p)) = (truth, parry)
                && t != p
            {
                parry_wrong += 1;
            }
            if let Some(truth) = truth
                && overlaps(&s, &t, &pose) != truth
            {
                near_disagree += 1;
                if !smooth && gap < 0.0 && in_band(parry_signed(&oracle, &pose), band) {
                    continue;
                }
                near_outside += 1;
                if near_outside <= 5 {
                    println!(
                        "  {name} near: ours {}, truth {truth}; gap {gap:e}; δ ours {:e}, parry {:e}; {pose:?}",
                        !truth,
                        separation(&s, &t, &pose).distance,
                        parry_signed(&oracle, &pose)
                    );
                }
            }
        }
        println!(
            "{name}: {random} random poses: {disagree} disagreements, {outside} outside the band \
             ({undecided} undecided by the oracle); {near} near-tangent poses: {near_disagree} disagreements, \
             {near_outside} outside the band (parry against the known gap: {parry_wrong} wrong)"
        );
    }
}
