//! Collisions per second at one size: `cargo run --release -p densest-billiards --example rate -- N COLLISIONS`.
use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use std::time::Instant;

fn main() {
    let mut a = std::env::args().skip(1);
    let n: usize = a.next().map_or(10_000, |s| s.parse().expect("N"));
    let count: u64 = a.next().map_or(2_000_000, |s| s.parse().expect("COLLISIONS"));
    let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, n) };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut sim = Simulation::new(&params, &mut rng).expect("valid");
    while sim.phi() < 0.8 {
        sim.step(n as u64).expect("finite");
    }
    let t = Instant::now();
    sim.step(count).expect("finite");
    let s = t.elapsed().as_secs_f64();
    println!(
        "n {n}: {count} collisions in {s:.3} s = {:.3} M/s, phi {:.6}",
        count as f64 / s / 1e6,
        sim.phi()
    );
}
