//! Small pieces shared by the planar and spatial searches.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A max-heap of items keyed by an `f64` (largest key first).
pub(crate) struct Heap<T> {
    inner: BinaryHeap<Keyed<T>>,
}

struct Keyed<T> {
    key: f64,
    item: T,
}

impl<T> PartialEq for Keyed<T> {
    fn eq(&self, other: &Self) -> bool {
        self.key.total_cmp(&other.key) == Ordering::Equal
    }
}
impl<T> Eq for Keyed<T> {}
impl<T> PartialOrd for Keyed<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<T> Ord for Keyed<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        self.key.total_cmp(&other.key)
    }
}

impl<T> Heap<T> {
    pub(crate) fn new() -> Heap<T> {
        Heap { inner: BinaryHeap::new() }
    }
    pub(crate) fn push(&mut self, key: f64, item: T) {
        self.inner.push(Keyed { key, item });
    }
    pub(crate) fn pop(&mut self) -> Option<(f64, T)> {
        self.inner.pop().map(|k| (k.key, k.item))
    }
}

/// Bisection on a predicate that holds at `lo` and fails at `hi`, down to
/// adjacent floating-point numbers; returns the last point where it holds.
pub(crate) fn bisect(mut lo: f64, mut hi: f64, holds: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
