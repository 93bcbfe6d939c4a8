//! Collisions per second of the event-driven packer on the square torus.
//!
//! Each benchmark starts from a random configuration at E = 1, runs it to
//! φ ≈ 0.8 (collision-dominated regime), then times batches of collisions.
//! Throughput is reported in elements = collisions.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn prepared(n: usize) -> Simulation {
    let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, n) };
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut sim = Simulation::new(&params, &mut rng).expect("valid parameters");
    while sim.phi() < 0.8 {
        sim.step(n as u64).expect("finite dynamics");
    }
    sim
}

fn collisions(c: &mut Criterion) {
    let mut group = c.benchmark_group("torus_collisions");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 100_000] {
        let batch = 200_000u64;
        group.throughput(Throughput::Elements(batch));
        let mut sim = prepared(n);
        group.bench_function(format!("n={n}"), |b| b.iter(|| sim.step(batch).expect("finite dynamics")));
    }
    group.finish();
}

criterion_group!(benches, collisions);
criterion_main!(benches);
