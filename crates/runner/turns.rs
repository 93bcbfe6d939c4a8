//! Seeds take turns on the cores.
//!
//! Every seed of a run gets its own thread, but only as many run at once as
//! there are cores. A running seed offers its core at the end of each time
//! slice, and the core goes to the waiting seed that has done the least work
//! (trial movements). Seeds with the same schedule but unequal cost per
//! movement then finish together, instead of one core idling while the other
//! finishes the costlier seeds it happened to be given. The seeds' results do
//! not depend on this: each seed runs on its own random stream, in order.

use std::collections::BTreeSet;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// The cores shared by the seeds of one run.
pub struct Turns {
    slice: Duration,
    state: Mutex<Waiting>,
    changed: Condvar,
}

/// Free cores and the seeds waiting for one.
struct Waiting {
    free: usize,
    /// `(work done, seed)`, the least work first.
    queue: BTreeSet<(u64, u64)>,
}

impl Turns {
    /// `cores` cores (at least one), offered after every `slice` of running.
    pub fn new(cores: usize, slice: Duration) -> Turns {
        Turns {
            slice,
            state: Mutex::new(Waiting { free: cores.max(1), queue: BTreeSet::new() }),
            changed: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Waiting> {
        // The state is two counters that no panicking code can leave half
        // updated, so a poisoned lock is still consistent.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Waits for a core for `seed`, which has done `work` so far.
    pub fn take(&self, seed: u64, work: u64) -> Turn<'_> {
        let me = (work, seed);
        let mut s = self.lock();
        s.queue.insert(me);
        while !(s.free > 0 && s.queue.first() == Some(&me)) {
            s = self.changed.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        s.queue.remove(&me);
        s.free -= 1;
        if s.free > 0 && !s.queue.is_empty() {
            self.changed.notify_all();
        }
        Turn { turns: self, seed, started: Instant::now(), before: Duration::ZERO }
    }

    fn give_back(&self) {
        self.lock().free += 1;
        self.changed.notify_all();
    }
}

/// A seed's hold on a core; dropping it frees the core.
pub struct Turn<'a> {
    turns: &'a Turns,
    seed: u64,
    started: Instant,
    /// Time spent on a core in earlier turns.
    before: Duration,
}

impl Turn<'_> {
    /// Offers the core to a waiting seed that has done less than `work`, if
    /// this turn has lasted its slice; returns once this seed holds a core
    /// again.
    pub fn offer(&mut self, work: u64) {
        let now = Instant::now();
        if now - self.started < self.turns.slice {
            return;
        }
        let behind = self.turns.lock().queue.first().is_some_and(|&(w, _)| w < work);
        if !behind {
            // Keep the core for another slice.
            self.before += now - self.started;
            self.started = now;
            return;
        }
        let ran = self.before + (now - self.started);
        self.turns.give_back();
        let next = self.turns.take(self.seed, work);
        self.started = next.started;
        self.before = ran;
        // `next` is this same hold: only one core must be given back.
        std::mem::forget(next);
    }

    /// Time this seed has held a core, over all its turns.
    pub fn on_core(&self) -> Duration {
        self.before + self.started.elapsed()
    }
}

impl Drop for Turn<'_> {
    fn drop(&mut self) {
        self.turns.give_back();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waiting(turns: &Turns) -> usize {
        turns.lock().queue.len()
    }

    /// Spawns a seed that waits for a core with `work` done, logs its number
    /// when it gets one, and ends its turn.
    fn waiter<'s>(
        scope: &'s std::thread::Scope<'s, '_>,
        turns: &'s Turns,
        log: &'s Mutex<Vec<u64>>,
        seed: u64,
        work: u64,
    ) {
        scope.spawn(move || {
            let _turn = turns.take(seed, work);
            log.lock().unwrap().push(seed);
        });
    }

    /// With one core, a freed core goes to the waiting seed with the least
    /// work, and an offer passes the core only to a seed behind the offerer.
    #[test]
    fn the_least_advanced_seed_goes_next() {
        let turns = Turns::new(1, Duration::ZERO);
        let log = Mutex::new(Vec::new());
        std::thread::scope(|scope| {
            let mut turn = turns.take(0, 50);
            waiter(scope, &turns, &log, 1, 30);
            waiter(scope, &turns, &log, 2, 10);
            waiter(scope, &turns, &log, 3, 70);
            while waiting(&turns) < 3 {
                std::thread::yield_now();
            }
            // Seeds 1 and 2 are behind: the offer lets them run first.
            turn.offer(50);
            assert_eq!(*log.lock().unwrap(), [2, 1]);
            // Seed 3 is ahead: the core stays.
            turn.offer(60);
            assert_eq!(waiting(&turns), 1);
            drop(turn);
        });
        assert_eq!(log.into_inner().unwrap(), [2, 1, 3]);
    }

    /// Never more seeds on a core than there are cores.
    #[test]
    fn at_most_cores_hold_a_turn() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let turns = Turns::new(2, Duration::ZERO);
        let (running, most) = (AtomicUsize::new(0), AtomicUsize::new(0));
        std::thread::scope(|scope| {
            for seed in 0..6 {
                let (turns, running, most) = (&turns, &running, &most);
                scope.spawn(move || {
                    let mut turn = turns.take(seed, 0);
                    for work in 1..=300 {
                        most.fetch_max(running.fetch_add(1, Ordering::SeqCst) + 1, Ordering::SeqCst);
                        std::thread::yield_now();
                        running.fetch_sub(1, Ordering::SeqCst);
                        turn.offer(work);
                    }
                });
            }
        });
        assert!(most.load(Ordering::SeqCst) <= 2);
    }
}
