//! Collisions per second at one size: `cargo run --release -p densest-billiards --example rate -- N COLLISIONS`.
//!
//! A random start on the square torus at E = 1 is compressed to φ = 0.8,
//! then `COLLISIONS` more are timed. The timed part is the function `timed`,
//! so that a profiler can count it alone, e.g.
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='rate::timed' target/release/examples/rate 10000 500000`.
use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use std::time::Instant;

/// Processes `count` collisions and returns the seconds taken.
#[inline(never)]
fn timed(sim: &mut Simulation, count: u64) -> f64 {
    let t = Instant::now();
    sim.step(count).expect("finite");
    t.elapsed().as_secs_f64()
}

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
    let s = timed(&mut sim, count);
    println!(
        "n {n}: {count} collisions in {s:.3} s = {:.3} M/s, phi {:.6}",
        count as f64 / s / 1e6,
        sim.phi()
    );
}
