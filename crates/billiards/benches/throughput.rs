//! Collisions per second of the event-driven packer on the square torus, at
//! several sizes, measured in one run so that the ratios between sizes are
//! comparable on a noisy machine.
//!
//! `cargo bench -p densest-billiards --bench throughput [-- N ...]`
//! (default sizes 1000, 10000, 100000). For each size: a random start at
//! E = 1 is compressed to φ = 0.8 (a dense fluid about to jam), then
//! `REPEATS` copies of that state each process the same `BATCH` collisions
//! (the window's velocity rescaling and growth schedule included). Reported:
//! the median and the best of the repeats, and the median cost per collision
//! relative to the first size.

use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

const BATCH: u64 = 1_000_000;
const REPEATS: usize = 7;

fn prepared(n: usize) -> Simulation {
    let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, n) };
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut sim = Simulation::new(&params, &mut rng).expect("valid parameters");
    while sim.phi() < 0.8 {
        sim.step(n as u64).expect("finite dynamics");
    }
    sim
}

fn main() {
    let sizes: Vec<usize> =
        std::env::args().skip(1).filter(|a| !a.starts_with('-')).filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() { vec![1_000, 10_000, 100_000] } else { sizes };
    println!("torus, E = 1 compressed to phi 0.8, {BATCH} collisions x {REPEATS} repeats, one thread");
    println!("{:>8} {:>12} {:>12} {:>14} {:>10}", "n", "median M/s", "best M/s", "ns/collision", "vs first");
    let mut first = None;
    for n in sizes {
        let base = prepared(n);
        let mut secs: Vec<f64> = (0..REPEATS)
            .map(|_| {
                let mut sim = base.clone();
                let t = Instant::now();
                sim.step(BATCH).expect("finite dynamics");
                t.elapsed().as_secs_f64()
            })
            .collect();
        secs.sort_by(f64::total_cmp);
        let median = secs[REPEATS / 2];
        let ns = median / BATCH as f64 * 1e9;
        let rel = ns / *first.get_or_insert(ns);
        println!(
            "{n:>8} {:>12.3} {:>12.3} {ns:>14.0} {rel:>10.2}",
            BATCH as f64 / median / 1e6,
            BATCH as f64 / secs[0] / 1e6
        );
    }
}
