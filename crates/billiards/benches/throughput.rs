//! Collisions per second of the event-driven packer on the square torus, at
//! several sizes, measured in one run so that the ratios between sizes are
//! comparable on a noisy machine.
//!
//! `cargo bench -p densest-billiards --bench throughput [-- N ...]`
//! (default sizes 1000, 10000, 100000). For each size: a random start at
//! E = 1 is compressed to φ = 0.8 (a dense fluid about to jam), then
//! `REPEATS` copies of that state each process the same `BATCH` collisions
//! (the window's velocity rescaling and growth schedule included). Reported:
//! the median and the best of the repeats in wall-clock time, the median in
//! the CPU time of the thread (Linux `schedstat`; a loaded machine inflates
//! it much less than wall-clock time), and the median wall-clock cost per
//! collision relative to the first size.

mod common;

const BATCH: u64 = 1_000_000;
const REPEATS: usize = 7;

/// Median of a non-empty list.
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let sizes: Vec<usize> =
        std::env::args().skip(1).filter(|a| !a.starts_with('-')).filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() { vec![1_000, 10_000, 100_000] } else { sizes };
    println!("torus, E = 1 compressed to phi 0.8, {BATCH} collisions x {REPEATS} repeats, one thread");
    println!(
        "{:>8} {:>12} {:>12} {:>14} {:>14} {:>10}",
        "n", "median M/s", "best M/s", "CPU med. M/s", "ns/collision", "vs first"
    );
    let mut first = None;
    for n in sizes {
        let base = common::prepared(n);
        let (wall, cpu): (Vec<f64>, Vec<Option<f64>>) =
            (0..REPEATS).map(|_| common::timed(&mut base.clone(), BATCH)).unzip();
        let rate = |s: f64| BATCH as f64 / s / 1e6;
        let best = wall.iter().cloned().fold(f64::INFINITY, f64::min);
        let cpu = cpu
            .into_iter()
            .collect::<Option<Vec<f64>>>()
            .map_or("-".into(), |c| format!("{:.3}", rate(median(c))));
        let median = median(wall);
        let ns = median / BATCH as f64 * 1e9;
        let rel = ns / *first.get_or_insert(ns);
        println!("{n:>8} {:>12.3} {:>12.3} {cpu:>14} {ns:>14.0} {rel:>10.2}", rate(median), rate(best));
    }
}
