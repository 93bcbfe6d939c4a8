//! The timing pieces shared by the throughput bench and the `rate` example.

use densest_billiards::{Container, Params, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// A random start of `n` disks on the square torus at E = 1, compressed to
/// φ = 0.8 (a dense fluid about to jam).
pub fn prepared(n: usize) -> Simulation {
    let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, n) };
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut sim = Simulation::new(&params, &mut rng).expect("valid parameters");
    while sim.phi() < 0.8 {
        sim.step(n as u64).expect("finite dynamics");
    }
    sim
}

/// Nanoseconds this thread has run on a CPU (Linux `schedstat`), if known.
fn cpu_ns() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Processes `count` collisions; returns the wall-clock seconds and the CPU
/// seconds of the thread (if known) taken. Not inlined, so that a profiler
/// can count it alone (`--toggle-collect='*common::timed'`).
#[inline(never)]
pub fn timed(sim: &mut Simulation, count: u64) -> (f64, Option<f64>) {
    let cpu = cpu_ns();
    let t = Instant::now();
    sim.step(count).expect("finite dynamics");
    let wall = t.elapsed().as_secs_f64();
    (wall, cpu.zip(cpu_ns()).map(|(a, b)| (b - a) * 1e-9))
}
