//! ns per `overlaps` call for every family pair, on uniform poses (|d| below
//! the sum of circumradii) and on near-contact poses (1e-6 of the touching
//! distance on either side), with parry2d-f64 0.25 on the same poses for the
//! convex polygons (`ConvexPolygon`) and the fat cross (a compound of two
//! cuboids).
//!
//! Each benchmark times one batch of `BATCH` precomputed poses (seeded
//! ChaCha8); divide the reported time by `BATCH`, or read the throughput.
//! Run with `cargo bench -p densest-shapes --bench overlap`. The shapes,
//! pairs and pose sets live in `common/mod.rs`, shared with the `counts`
//! bench.

mod common;

use common::{BATCH, near_poses, pairs, parry_shape, shapes, uniform_poses};
use criterion::{BenchmarkId, Criterion, Throughput};
use densest_shapes::{Pose, overlaps};
use parry2d_f64::na::{Isometry2, Vector2};
use parry2d_f64::query::intersection_test;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let shapes = shapes();
    let mut group = c.benchmark_group("overlap");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (n, (i, j)) in pairs().into_iter().enumerate() {
        let (na, a) = &shapes[i];
        let (nb, b) = &shapes[j];
        let pair = if i == j { na.to_string() } else { format!("{na} | {nb}") };
        let sets =
            [("uniform", uniform_poses(a, b, 1000 + n as u64)), ("near", near_poses(a, b, 2000 + n as u64))];
        for (kind, raw) in &sets {
            let poses: Vec<Pose> = raw.iter().map(|&(x, y, t)| Pose::new(x, y, t)).collect();
            let hits = poses.iter().filter(|p| overlaps(a, b, p)).count();
            eprintln!("{pair} {kind}: {hits} of {BATCH} overlap");
            group.bench_function(BenchmarkId::new(format!("densest {kind}"), &pair), |bench| {
                bench.iter(|| {
                    let mut count = 0usize;
                    for p in &poses {
                        count += overlaps(a, b, black_box(p)) as usize;
                    }
                    black_box(count)
                })
            });
            if i != j {
                continue;
            }
            let Some(shape) = parry_shape(na, a) else { continue };
            let id = Isometry2::identity();
            let isos: Vec<Isometry2<f64>> =
                raw.iter().map(|&(x, y, t)| Isometry2::new(Vector2::new(x, y), t)).collect();
            let agree = isos
                .iter()
                .zip(&poses)
                .filter(|(iso, p)| {
                    intersection_test(&id, shape.as_ref(), iso, shape.as_ref()).unwrap() == overlaps(a, b, p)
                })
                .count();
            eprintln!("{pair} {kind}: parry agrees with densest on {agree} of {BATCH}");
            group.bench_function(BenchmarkId::new(format!("parry {kind}"), &pair), |bench| {
                bench.iter(|| {
                    let mut count = 0usize;
                    for iso in &isos {
                        count += intersection_test(&id, shape.as_ref(), black_box(iso), shape.as_ref())
                            .unwrap() as usize;
                    }
                    black_box(count)
                })
            });
        }
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30)
}

fn main() {
    let mut c = config().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
