//! Overlap benchmark: see crates/shapes/BENCHMARKS.md.
fn main() {}
