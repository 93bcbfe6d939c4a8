//! Seeds take turns on the cores.
//!
//! Every seed of a run gets its own thread, but only as many run at once as
//! there are cores. A running seed offers its core at the end of each time
//! slice, and the core goes to the waiting seed that has done the least work
//! (trial movements). Seeds with the same schedule but unequal cost per
//! movement then finish together, instead of one core idling while the other
//! finishes the costlier seeds it happened to be given. The seeds' results do
//! not depend on this: each seed runs on its own random stream, in order.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::Thread;
use std::time::{Duration, Instant};

/// The cores shared by the seeds of one run.
pub struct Turns {
    slice: Duration,
    state: Mutex<Waiting>,
}

/// Free cores and the seeds waiting for one. A core is handed straight to
/// the first waiter, so there are free cores only while nobody waits.
struct Waiting {
    free: usize,
    /// By `(work done, seed)`, the least work first: the waiting thread and
    /// the flag that tells it it holds a core.
    queue: BTreeMap<(u64, u64), (Thread, Arc<AtomicBool>)>,
}

impl Waiting {
    /// Gives a core to the first waiter, if any; returns whether it did.
    fn hand_on(&mut self) -> bool {
        match self.queue.pop_first() {
            Some((_, (thread, granted))) => {
                granted.store(true, Ordering::Release);
                thread.unpark();
                true
            }
            None => false,
        }
    }

    /// Queues the calling thread; the returned flag is set when it holds a core.
    fn enqueue(&mut self, seed: u64, work: u64) -> Arc<AtomicBool> {
        let granted = Arc::new(AtomicBool::new(false));
        self.queue.insert((work, seed), (std::thread::current(), granted.clone()));
        granted
    }
}

/// Sleeps until `granted` is set.
fn wait_for(granted: &AtomicBool) {
    while !granted.load(Ordering::Acquire) {
        std::thread::park();
    }
}

impl Turns {
    /// `cores` cores (at least one), offered after every `slice` of running.
    pub fn new(cores: usize, slice: Duration) -> Turns {
        Turns { slice, state: Mutex::new(Waiting { free: cores.max(1), queue: BTreeMap::new() }) }
    }

    fn lock(&self) -> MutexGuard<'_, Waiting> {
        // Every update of the state is complete before code that could
        // panic runs, so a poisoned lock still holds a consistent state.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Waits for a core for `seed`, which has done `work` so far.
    pub fn take(&self, seed: u64, work: u64) -> Turn<'_> {
        let mut s = self.lock();
        if s.free > 0 {
            s.free -= 1;
        } else {
            let granted = s.enqueue(seed, work);
            drop(s);
            wait_for(&granted);
        }
        Turn { turns: self, seed, started: Instant::now(), before: Duration::ZERO }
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
        self.before += now - self.started;
        self.started = now;
        let mut s = self.turns.lock();
        if s.queue.first_key_value().is_none_or(|(&(w, _), _)| w >= work) {
            // Nobody is behind: keep the core for another slice.
            return;
        }
        let granted = s.enqueue(self.seed, work);
        s.hand_on();
        drop(s);
        wait_for(&granted);
        self.started = Instant::now();
    }

    /// Time this seed has held a core, over all its turns.
    pub fn on_core(&self) -> Duration {
        self.before + self.started.elapsed()
    }
}

impl Drop for Turn<'_> {
    fn drop(&mut self) {
        let mut s = self.turns.lock();
        if !s.hand_on() {
            s.free += 1;
        }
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
