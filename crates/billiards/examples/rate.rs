//! Collisions per second at one size: `cargo run --release -p densest-billiards --example rate -- N COLLISIONS`.
//!
//! A random start on the square torus at E = 1 is compressed to φ = 0.8,
//! then `COLLISIONS` more are timed, in wall-clock time and (on Linux) in
//! the CPU time of the thread, which a loaded machine inflates much less.
//! The timed part is the function `common::timed`, so that a profiler can
//! count it alone, e.g. `valgrind --tool=callgrind --collect-atstart=no
//! --toggle-collect='*common::timed' target/release/examples/rate 10000 500000`.

#[path = "../benches/common/mod.rs"]
mod common;

fn main() {
    let mut a = std::env::args().skip(1);
    let n: usize = a.next().map_or(10_000, |s| s.parse().expect("N"));
    let count: u64 = a.next().map_or(2_000_000, |s| s.parse().expect("COLLISIONS"));
    let mut sim = common::prepared(n);
    let (wall, cpu) = common::timed(&mut sim, count);
    let per_s = |s: f64| count as f64 / s / 1e6;
    let cpu = cpu.map_or(String::new(), |c| format!(", CPU {c:.3} s = {:.3} M/s", per_s(c)));
    println!("n {n}: {count} collisions in {wall:.3} s = {:.3} M/s{cpu}, phi {:.6}", per_s(wall), sim.phi());
}
