#![allow(missing_docs)] // criterion's macros generate undocumented items
//! The paper's Fig. 4: spheroids on the simple cubic lattice, 2000 aspect
//! ratios spaced geometrically over 1/100 ≤ X ≤ 100, in parallel over points.

use criterion::{Criterion, criterion_group, criterion_main};
use densest_lattice::{Lattice3, spheroid_packing};
use rayon::prelude::*;

fn fig4(c: &mut Criterion) {
    let lat = Lattice3::simple_cubic();
    let n = 2000;
    let xs: Vec<f64> = (0..n).map(|i| 10f64.powf(-2.0 + 4.0 * i as f64 / (n - 1) as f64)).collect();
    let mut group = c.benchmark_group("fig4");
    group.sample_size(10);
    group.bench_function("sc_2000_points", |b| {
        b.iter(|| xs.par_iter().map(|&x| spheroid_packing(x, &lat).phi).sum::<f64>())
    });
    group.finish();
}

criterion_group!(benches, fig4);
criterion_main!(benches);
