//! Start-up of the event-driven packer: the time from the parameters to the
//! first collision (placement, cell grid, neighbour lists, predictions,
//! calendar), for a random start and for a hexagonal start of given centres
//! (whose starting radius is the largest the centres allow), on the square
//! torus.
//!
//! `cargo bench -p densest-billiards --bench startup [-- N ...]` (default
//! 1,000,000). Each size and start is timed `REPEATS` times; reported are
//! the median wall-clock seconds of the set-up (`Simulation::new`) and of
//! the set-up plus the first collision.

use densest_billiards::start::hex_rows;
use densest_billiards::{Container, Params, Simulation, Start};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

const REPEATS: usize = 3;

/// Median of a non-empty list.
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Seconds to set up `params` and to reach its first collision.
fn timed(params: &Params) -> (f64, f64) {
    let t = Instant::now();
    let mut sim = Simulation::new(params, &mut ChaCha8Rng::seed_from_u64(0)).expect("valid parameters");
    let setup = t.elapsed().as_secs_f64();
    sim.step(1).expect("finite dynamics");
    assert_eq!(sim.collisions(), 1);
    (setup, t.elapsed().as_secs_f64())
}

fn main() {
    let sizes: Vec<usize> =
        std::env::args().skip(1).filter(|a| !a.starts_with('-')).filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() { vec![1_000_000] } else { sizes };
    let torus = Container::Torus { aspect: 1.0 };
    println!("square torus, E = 0.001, seed 0, median of {REPEATS}, one thread");
    println!("{:>10} {:>8} {:>12} {:>22}", "n", "start", "set-up s", "first collision s");
    for n in sizes {
        // Rows of a hexagonal arrangement: as many rows as fit n nearly square.
        let rows = ((n as f64 * 3f64.sqrt() / 2.0).sqrt().round() as usize).max(2) & !1;
        let per_row = n / rows;
        let hex = Params {
            start: Start::Positions { positions: hex_rows(&torus, rows, per_row), shrink: 0.9 },
            ..Params::new(torus, rows * per_row)
        };
        for (name, params) in [("random", Params::new(torus, n)), ("hex", hex)] {
            let (setup, first): (Vec<f64>, Vec<f64>) = (0..REPEATS).map(|_| timed(&params)).unzip();
            println!("{:>10} {name:>8} {:>12.2} {:>22.2}", params.n, median(setup), median(first));
        }
    }
}
