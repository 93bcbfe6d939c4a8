//! The overlap test against independent oracles: parry3d-f64 and a brute
//! force for polyhedra, parry for spheres and spherocylinders, inscribed and
//! circumscribed polytopes for ellipsoids and superballs; near-tangent poses
//! whose signed separation is known exactly; both argument orders; a common
//! rigid motion and q ↔ −q. The full runs (≥ 1e6 poses per pair) are the
//! `oracle` example.

mod common;

use common::{
    bracket, bracket_verdict, brute_force_overlap, parry_overlaps, parry_shape, random_gap, random_pose,
    tangent_pose,
};
use densest_solids::{
    Archimedean, CONTACT_TOLERANCE, Ellipsoid, Platonic, Pose, SeparatingAxisHint, Solid, Sphere,
    Spherocylinder, Superball, Vec3, overlaps, overlaps_with_hint, separation,
};
use nalgebra::UnitQuaternion;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn polyhedra() -> Vec<Solid> {
    vec![
        Solid::Polyhedron(Platonic::Tetrahedron.polyhedron()),
        Solid::Polyhedron(Platonic::Cube.polyhedron()),
        Solid::Polyhedron(Platonic::Icosahedron.polyhedron()),
        Solid::Polyhedron(Archimedean::TruncatedIcosahedron.polyhedron()),
    ]
}

fn round() -> Vec<Solid> {
    vec![Solid::Sphere(Sphere::new(1.0).unwrap()), Solid::Spherocylinder(Spherocylinder::new(1.5).unwrap())]
}

fn curved() -> Vec<Solid> {
    vec![
        Solid::Ellipsoid(Ellipsoid::new(1.0, 1.0, 3f64.sqrt()).unwrap()),
        Solid::Ellipsoid(Ellipsoid::new(0.5, 1.0, 2.0).unwrap()),
        Solid::Superball(Superball::new(1.5).unwrap()),
        Solid::Superball(Superball::new(0.8).unwrap()),
    ]
}

/// The pose of A in B's frame.
fn swapped(pose: &Pose) -> Pose {
    pose.inverse()
}

/// Both orders agree, and the answer survives a common rigid motion (A and
/// B moved together, seen from A: the pose is unchanged, so apply the motion
/// to both by conjugating) and q ↔ −q.
fn check_invariances(a: &Solid, b: &Solid, pose: &Pose, rng: &mut impl Rng, tol_margin: bool) {
    let verdict = overlaps(a, b, pose);
    if tol_margin {
        assert_eq!(verdict, overlaps(b, a, &swapped(pose)), "argument order at {pose:?}");
        let flipped =
            Pose::from_parts(pose.translation, UnitQuaternion::new_unchecked(-pose.rotation.into_inner()));
        assert_eq!(verdict, overlaps(a, b, &flipped), "q ↔ −q at {pose:?}");
        // A common motion M: B in A's frame is (M·A)⁻¹(M·B) = A⁻¹B, so the
        // check runs in a frame where A itself is turned: A at M, B at M·pose,
        // compared through a re-expressed pose of rounding-level difference.
        let m = Pose::from_parts(
            nalgebra::Translation3::new(rng.random_range(-5.0..5.0), 0.3, -2.0),
            common::random_rotation(rng),
        );
        let moved = m.inverse() * (m * pose);
        assert_eq!(verdict, overlaps(a, b, &moved), "common motion at {pose:?}");
    }
}

/// The largest separation over every face normal and every edge × edge
/// cross product (no deduplication, no Gauss map), from vertex projections.
fn brute_force_sat(a: &densest_solids::Polyhedron, b: &densest_solids::Polyhedron, pose: &Pose) -> f64 {
    let world: Vec<nalgebra::Vector3<f64>> =
        b.vertices().iter().map(|v| (pose * nalgebra::Point3::from(*v)).coords).collect();
    let interval = |points: &[nalgebra::Vector3<f64>], n: &nalgebra::Vector3<f64>| {
        points
            .iter()
            .map(|p| p.dot(n))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)))
    };
    let edge = |points: &[nalgebra::Vector3<f64>], [u, v]: [usize; 2]| points[v] - points[u];
    let mut axes: Vec<nalgebra::Vector3<f64>> = a.face_normals().to_vec();
    axes.extend(b.face_normals().iter().map(|m| pose.rotation * m));
    for ea in a.edges() {
        for eb in b.edges() {
            let c = edge(a.vertices(), *ea).cross(&edge(&world, *eb));
            if c.norm() > 1e-9 {
                axes.push(c.normalize());
            }
        }
    }
    axes.iter()
        .map(|n| {
            let (la, ha_) = interval(a.vertices(), n);
            let (lb, hb_) = interval(&world, n);
            (lb - ha_).max(la - hb_)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn polyhedra_agree_with_parry_and_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let solids = polyhedra();
    for a in &solids {
        for b in &solids {
            let (pa, pb) = (parry_shape(a).unwrap(), parry_shape(b).unwrap());
            let (Solid::Polyhedron(ha), Solid::Polyhedron(hb)) = (a, b) else { unreachable!() };
            let size = a.circumradius().max(b.circumradius());
            for k in 0..3000 {
                let pose = random_pose(&mut rng, a, b);
                let ours = overlaps(a, b, &pose);
                let sep = separation(a, b, &pose).distance;
                if sep.abs() > 1e-9 * size {
                    assert_eq!(
                        ours,
                        parry_overlaps(pa.as_ref(), pb.as_ref(), &pose),
                        "parry at {pose:?}, δ = {sep}"
                    );
                    check_invariances(a, b, &pose, &mut rng, true);
                }
                if brute_force_overlap(ha, hb, &pose, 1e-9 * size) {
                    assert!(ours, "brute force proves overlap at {pose:?}");
                }
                // The depth of the separating-axis test is that of a brute-force
                // SAT over every axis.
                if sep < 0.0 && k % 4 == 0 {
                    let brute = brute_force_sat(ha, hb, &pose);
                    assert!(
                        (brute - sep).abs() < 1e-12 * size,
                        "δ {sep} against brute force {brute} at {pose:?}"
                    );
                }
                // The separation agrees with the predicate away from the band.
                if sep < -2.0 * CONTACT_TOLERANCE * size {
                    assert!(ours, "δ = {sep} but apart at {pose:?}");
                }
                if sep > 0.0 {
                    assert!(!ours, "δ = {sep} but overlapping at {pose:?}");
                }
            }
        }
    }
}

#[test]
fn round_bodies_agree_with_parry() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut solids = round();
    solids.push(Solid::Polyhedron(Platonic::Cube.polyhedron()));
    for a in &solids {
        for b in &solids {
            let (pa, pb) = (parry_shape(a).unwrap(), parry_shape(b).unwrap());
            let size = a.circumradius().max(b.circumradius());
            for _ in 0..3000 {
                let pose = random_pose(&mut rng, a, b);
                let sep = separation(a, b, &pose).distance;
                if sep.abs() > 1e-9 * size {
                    assert_eq!(
                        overlaps(a, b, &pose),
                        parry_overlaps(pa.as_ref(), pb.as_ref(), &pose),
                        "at {pose:?}"
                    );
                    check_invariances(a, b, &pose, &mut rng, true);
                }
            }
        }
    }
}

#[test]
fn curved_bodies_agree_with_their_brackets() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut solids = curved();
    solids.push(Solid::Polyhedron(Platonic::Cube.polyhedron()));
    solids.push(Solid::Sphere(Sphere::new(1.0).unwrap()));
    let brackets: Vec<_> = solids
        .iter()
        .map(|s| match s {
            Solid::Polyhedron(_) => {
                let shape = parry_shape(s).unwrap();
                let hull = shape.as_convex_polyhedron().unwrap().clone();
                common::Bracket { inner: hull.clone(), outer: hull }
            }
            _ => bracket(s, 600),
        })
        .collect();
    let mut decided = 0;
    for (a, ba) in solids.iter().zip(&brackets) {
        for (b, bb) in solids.iter().zip(&brackets) {
            for _ in 0..1500 {
                let pose = random_pose(&mut rng, a, b);
                if let Some(truth) = bracket_verdict(ba, bb, &pose) {
                    decided += 1;
                    assert_eq!(overlaps(a, b, &pose), truth, "bracket at {pose:?}");
                    check_invariances(a, b, &pose, &mut rng, true);
                }
            }
        }
    }
    assert!(decided > 30 * 1500, "the brackets decide most poses: {decided}");
}

/// Near-tangent poses of known separation: δ = gap ≥ 0 for any pair, and
/// δ = gap < 0 for smooth pairs. Outside the band ±τR the answer is exact;
/// an overlap deeper than the band is never called apart.
#[test]
fn near_tangent_poses_are_decided_outside_the_band() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut solids = polyhedra();
    solids.extend(round());
    solids.extend(curved());
    for a in &solids {
        for b in &solids {
            let size = a.circumradius().max(b.circumradius());
            let band = CONTACT_TOLERANCE * size;
            let smooth = !matches!(a, Solid::Polyhedron(_)) && !matches!(b, Solid::Polyhedron(_));
            for k in 0..1000 {
                let q = common::random_rotation(&mut rng);
                let n = common::random_direction(&mut rng);
                // Every tenth pose sits just outside the band, at ±1.5 τR.
                let gap = if k % 10 == 0 {
                    if k % 20 == 0 { 1.5 * band } else { -2.0 * band }
                } else {
                    random_gap(&mut rng, size)
                };
                let pose = tangent_pose(a, b, q, n, gap);
                let ours = overlaps(a, b, &pose);
                if gap >= 0.0 {
                    assert!(!ours, "apart by {gap} called overlapping: {a:?} {b:?} at {pose:?}");
                } else if smooth {
                    assert!(ours, "overlapping by {} called apart: {a:?} {b:?} at {pose:?}", -gap);
                }
                assert_eq!(ours, overlaps(b, a, &swapped(&pose)), "order at gap {gap}, {pose:?}");
            }
        }
    }
}

#[test]
fn separation_is_the_gap_of_near_tangent_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut solids = round();
    solids.extend(curved());
    solids.extend(polyhedra());
    for a in &solids {
        for b in &solids {
            let smooth = !matches!(a, Solid::Polyhedron(_)) && !matches!(b, Solid::Polyhedron(_));
            for _ in 0..200 {
                let q = common::random_rotation(&mut rng);
                let n = common::random_direction(&mut rng);
                let gap = rng.random_range(-1e-3..1e-3);
                if gap < 0.0 && !smooth {
                    continue;
                }
                let pose = tangent_pose(a, b, q, n, gap);
                let s = separation(a, b, &pose);
                assert!((s.distance - gap).abs() < 1e-9, "{a:?} {b:?}: δ = {} for gap {gap}", s.distance);
                assert!((s.normal - n).norm() < 1e-3 || gap.abs() < 1e-6, "normal {} for {n}", s.normal);
            }
        }
    }
}

/// Named regressions: exact face-to-face and edge-to-edge contacts of cubes
/// (touching is apart), and a hair deeper (overlap).
#[test]
fn cube_contacts() {
    let cube = Solid::Polyhedron(Platonic::Cube.polyhedron());
    let edge = 2.0 / 3f64.sqrt();
    let face = Pose::translation(edge, 0.3 * edge, -0.2 * edge);
    assert!(!overlaps(&cube, &cube, &face));
    assert!(overlaps(&cube, &cube, &Pose::translation(edge * (1.0 - 1e-9), 0.3 * edge, 0.0)));
    // Edge on edge: B turned 45° about z, touching along x.
    let turned = UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    let reach = edge / 2.0 + edge / 2f64.sqrt();
    let edge_pose = Pose::from_parts(nalgebra::Translation3::new(reach, 0.0, 0.0), turned);
    assert!(!overlaps(&cube, &cube, &edge_pose));
    let deeper = Pose::from_parts(nalgebra::Translation3::new(reach * (1.0 - 1e-9), 0.0, 0.0), turned);
    assert!(overlaps(&cube, &cube, &deeper));
}

/// The superball of p = 1/2 is |x| + |y| + |z| ≤ 1, the unit-circumradius
/// octahedron, and a spherocylinder of aspect 0 is the unit ball: the
/// general solver must agree with the polyhedron and ball paths.
#[test]
fn limits_agree_with_the_exact_paths() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let octahedron = Solid::Polyhedron(Platonic::Octahedron.polyhedron());
    let superball = Solid::Superball(Superball::new(0.5).unwrap());
    let ball = Solid::Sphere(Sphere::new(1.0).unwrap());
    let capsule = Solid::Spherocylinder(Spherocylinder::new(0.0).unwrap());
    let cube = Solid::Polyhedron(Platonic::Cube.polyhedron());
    for _ in 0..5000 {
        let pose = random_pose(&mut rng, &octahedron, &octahedron);
        if separation(&octahedron, &octahedron, &pose).distance.abs() > 1e-9 {
            assert_eq!(
                overlaps(&superball, &superball, &pose),
                overlaps(&octahedron, &octahedron, &pose),
                "{pose:?}"
            );
            assert_eq!(overlaps(&superball, &cube, &pose), overlaps(&octahedron, &cube, &pose), "{pose:?}");
        }
        let pose = random_pose(&mut rng, &ball, &cube);
        if separation(&ball, &cube, &pose).distance.abs() > 1e-9 {
            assert_eq!(overlaps(&capsule, &cube, &pose), overlaps(&ball, &cube, &pose), "{pose:?}");
        }
    }
}

/// The gradient of the separation in B's pose matches finite differences
/// (translation along each axis, a small turn about each axis).
#[test]
fn separation_gradient_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut solids = round();
    solids.extend(curved());
    for a in &solids {
        for b in &solids {
            for _ in 0..20 {
                let q = common::random_rotation(&mut rng);
                let n = common::random_direction(&mut rng);
                let pose = tangent_pose(a, b, q, n, 0.05);
                let s = separation(a, b, &pose);
                let centre = pose.translation.vector;
                let (dt, dr) = s.gradient_in_b(&centre);
                let h = 1e-6;
                for axis in 0..3 {
                    let mut e = nalgebra::Vector3::zeros();
                    e[axis] = h;
                    let shifted = Pose::from_parts(nalgebra::Translation3::from(centre + e), pose.rotation);
                    let numeric = (separation(a, b, &shifted).distance - s.distance) / h;
                    assert!(
                        (numeric - dt[axis]).abs() < 1e-4,
                        "{a:?} {b:?}: ∂/∂r {numeric} against {}",
                        dt[axis]
                    );
                    let turned = Pose::from_parts(
                        pose.translation,
                        UnitQuaternion::from_scaled_axis(e) * pose.rotation,
                    );
                    let numeric = (separation(a, b, &turned).distance - s.distance) / h;
                    assert!(
                        (numeric - dr[axis]).abs() < 1e-4,
                        "{a:?} {b:?}: ∂/∂ω {numeric} against {}",
                        dr[axis]
                    );
                }
            }
        }
    }
}

/// A caller's hint changes no answer: along walks of small moves (the
/// hint's use) for every kind of pair; and an apart answer past the
/// bounding spheres leaves its axis in the hint.
#[test]
fn a_separating_axis_hint_never_changes_the_answer() {
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    let solids: Vec<Solid> = polyhedra().into_iter().chain(round()).chain(curved()).collect();
    for (i, a) in solids.iter().enumerate() {
        for (j, b) in solids.iter().enumerate() {
            let mut hint = SeparatingAxisHint::default();
            let mut pose = random_pose(&mut rng, a, b);
            for step in 0..400 {
                if step % 100 == 0 {
                    pose = random_pose(&mut rng, a, b);
                }
                let nudge = Vec3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let turn = UnitQuaternion::from_scaled_axis(0.02 * nudge);
                pose =
                    Pose::from_parts((pose.translation.vector + 0.02 * nudge).into(), turn * pose.rotation);
                let verdict = overlaps(a, b, &pose);
                assert_eq!(
                    overlaps_with_hint(a, b, &pose, &mut hint),
                    verdict,
                    "solids {i}, {j} at {pose:?}"
                );
            }
        }
    }
    let cube = Solid::Polyhedron(Platonic::Cube.polyhedron());
    let edge = 2.0 / 3f64.sqrt();
    let mut hint = SeparatingAxisHint::default();
    assert!(!overlaps_with_hint(&cube, &cube, &Pose::translation(1.01 * edge, 0.1, 0.0), &mut hint));
    assert_ne!(hint, SeparatingAxisHint::default());
    assert!(overlaps_with_hint(&cube, &cube, &Pose::translation(0.99 * edge, 0.1, 0.0), &mut hint));
}
