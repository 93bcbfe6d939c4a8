//! Overlap test time, ours against parry3d-f64 on the same poses: for each
//! pair, 1024 uniform poses where the circumspheres meet and 1024
//! near-contact poses (a common tangent plane, moved by ±1e-11…1e-3 R).
//! Each measurement runs the whole pose list: divide by 1024 for ns per test.
//!
//! `cargo bench -p densest-solids --bench overlap -- --measurement-time 2`

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use criterion::Criterion;
use densest_solids::{
    Archimedean, Ellipsoid, Platonic, Pose, Solid, Sphere, Spherocylinder, Superball, overlaps,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Poses per measurement.
const POSES: usize = 1024;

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

fn poses(s: &Solid, seed: u64) -> (Vec<Pose>, Vec<Pose>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let uniform = (0..POSES).map(|_| common::random_pose(&mut rng, s, s)).collect();
    let near = (0..POSES)
        .map(|_| {
            let q = common::random_rotation(&mut rng);
            let n = common::random_direction(&mut rng);
            let gap = common::random_gap(&mut rng, s.circumradius());
            common::tangent_pose(s, s, q, n, gap)
        })
        .collect();
    (uniform, near)
}

fn bench(c: &mut Criterion) {
    for (i, (name, s)) in solids().into_iter().enumerate() {
        let (uniform, near) = poses(&s, 7 + i as u64);
        let parry = common::parry_shape(&s);
        let parry_poses = |list: &[Pose]| list.iter().map(common::parry_pose).collect::<Vec<_>>();
        for (kind, list) in [("uniform", &uniform), ("near", &near)] {
            c.bench_function(&format!("{name}/{kind}/ours"), |bench| {
                bench.iter(|| list.iter().filter(|p| overlaps(black_box(&s), &s, p)).count())
            });
            if let Some(shape) = &parry {
                let converted = parry_poses(list);
                let identity = parry3d_f64::na::Isometry3::identity();
                c.bench_function(&format!("{name}/{kind}/parry"), |bench| {
                    bench.iter(|| {
                        converted
                            .iter()
                            .filter(|p| {
                                parry3d_f64::query::intersection_test(
                                    &identity,
                                    black_box(shape.as_ref()),
                                    p,
                                    shape.as_ref(),
                                )
                                .unwrap()
                            })
                            .count()
                    })
                });
            }
        }
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
