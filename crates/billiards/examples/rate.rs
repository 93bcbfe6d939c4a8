//! Collisions per second at one size: `cargo run --release -p densest-billiards --example rate -- N COLLISIONS`.
//!
//! A random start on the square torus at E = 1 is compressed to φ = 0.8,
//! then `COLLISIONS` more are timed, in wall-clock time and (on Linux) in
//! the CPU time of the thread, which a loaded machine inflates much less.
//! The timed part is the function `timed`, so that a profiler can count it
//! alone, e.g. `valgrind --tool=callgrind --collect-atstart=no
//! --toggle-collect='rate::timed' target/release/examples/rate 10000 500000`.
use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use std::time::Instant;

/// Nanoseconds this thread has run on a CPU (Linux `schedstat`), if known.
fn cpu_ns() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Processes `count` collisions; returns the wall-clock and CPU seconds taken.
#[inline(never)]
fn timed(sim: &mut Simulation, count: u64) -> (f64, Option<f64>) {
    let cpu = cpu_ns();
    let t = Instant::now();
    sim.step(count).expect("finite");
    let wall = t.elapsed().as_secs_f64();
    (wall, cpu.zip(cpu_ns()).map(|(a, b)| (b - a) * 1e-9))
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
    let (wall, cpu) = timed(&mut sim, count);
    let per_s = |s: f64| count as f64 / s / 1e6;
    let cpu = cpu.map_or(String::new(), |c| format!(", CPU {c:.3} s = {:.3} M/s", per_s(c)));
    println!("n {n}: {count} collisions in {wall:.3} s = {:.3} M/s{cpu}, phi {:.6}", per_s(wall), sim.phi());
}
