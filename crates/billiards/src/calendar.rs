//! The event calendar: a bucketed queue holding one event per body.
//!
//! Time is cut into buckets of a fixed width (a few events' worth); a ring
//! of buckets covers a horizon ahead of the current bucket, and events
//! beyond it wait in an overflow list, filed into the ring when the ring
//! has been served through once (Paul 2007, J. Comput. Phys. 221, 615).
//! Each bucket is a doubly linked list threaded through the bodies, so
//! changing a body's event unlinks it and links it elsewhere in constant
//! time; only the bucket being served is searched for its earliest event,
//! and it holds a handful. The width is chosen from the events themselves
//! whenever the calendar is refilled (`arrange`).

/// Mean number of events per bucket the width is chosen for.
const EVENTS_PER_BUCKET: f64 = 2.0;

/// Buckets in the ring per body.
const RING_PER_BODY: f64 = 4.0;

/// Fewest events between two measurements of the event rate.
const MIN_CHECK: u64 = 256;

/// End of a list; also the `slot` of a body without a (finite) event.
const NONE: u32 = u32::MAX;

/// The `slot` of a body in the bucket being served.
const CURRENT: u32 = u32::MAX - 1;

/// Largest bucket number used (far beyond any horizon, and small enough
/// that adding a ring length cannot overflow).
const LAST_BUCKET: u64 = 1 << 62;

/// The next event of one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Event {
    /// Time of the event (infinite: none).
    pub t: f64,
    /// Pair: partner index and image code (as in a neighbour entry);
    /// wall: its index.
    pub other: u32,
    /// Pair: the partner's trajectory counter at the prediction.
    pub ver: u32,
    /// What happens (one of the `K_…` codes of `sim`).
    pub kind: u8,
}

/// No event.
pub(crate) const NO_EVENT: Event = Event { t: f64::INFINITY, other: 0, ver: 0, kind: 0 };

/// A body's event and its place in the calendar.
#[derive(Clone, Copy, Debug)]
struct Entry {
    ev: Event,
    /// Ring slot of the bucket holding the event, `ring.len() − 1` for the
    /// overflow list, [`CURRENT`] or [`NONE`].
    slot: u32,
    /// Next body in the same list.
    next: u32,
    /// Previous body in the same list ([`NONE`] for the first); for a body
    /// in the current bucket, its position in `current`.
    prev: u32,
}

/// One event per body, in buckets of time (see the module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct Calendar {
    entries: Vec<Entry>,
    /// First body of each ring bucket, then of the overflow list (last).
    heads: Vec<u32>,
    /// The bodies whose events are in the bucket being served.
    current: Vec<u32>,
    /// Buckets per unit time.
    inv_width: f64,
    /// Number of the bucket being served.
    cur: u64,
    /// First bucket number the ring does not cover.
    end: u64,
    /// Events filed in ring buckets (not counting the current one).
    in_ring: usize,
    /// Events to come up between two measurements of their rate.
    check: u64,
    /// Events come up since the last measurement.
    since_pops: u64,
    /// Time of the last measurement.
    since_t: f64,
    /// Time of the last event come up.
    last_t: f64,
}

impl Calendar {
    /// Ring slots (a power of two).
    #[inline]
    fn ring_len(&self) -> usize {
        self.heads.len() - 1
    }

    #[inline]
    fn bucket(&self, t: f64) -> u64 {
        // Times are never negative; the signed conversion is the cheap one.
        ((t * self.inv_width) as i64).min(LAST_BUCKET as i64) as u64
    }

    /// The event of body `i`.
    #[inline]
    pub fn event(&self, i: usize) -> Event {
        self.entries[i].ev
    }

    /// Refills the calendar with the events `events` (one per body, at or
    /// after `now`). The bucket width is the one last measured, or at the
    /// first filling an estimate from the earliest tenth of the events.
    pub fn arrange(&mut self, now: f64, events: impl Iterator<Item = Event>) {
        let none = Entry { ev: NO_EVENT, slot: NONE, next: NONE, prev: NONE };
        self.entries.clear();
        self.entries.extend(events.map(|ev| Entry { ev, ..none }));
        let n = self.entries.len();
        self.check = (n as u64).max(MIN_CHECK);
        let ring = ((RING_PER_BODY * n as f64) as usize).next_power_of_two();
        self.heads.clear();
        self.heads.resize(ring + 1, NONE);
        if self.inv_width == 0.0 {
            let mut ahead: Vec<f64> =
                self.entries.iter().map(|e| e.ev.t - now).filter(|t| t.is_finite()).collect();
            let rate = if ahead.is_empty() {
                0.0
            } else {
                let k = ahead.len() / 10;
                let (_, tk, _) = ahead.select_nth_unstable_by(k, f64::total_cmp);
                (k + 1) as f64 / *tk
            };
            self.inv_width = if rate > 0.0 && rate.is_finite() { rate / EVENTS_PER_BUCKET } else { 1.0 };
        }
        self.since_pops = 0;
        self.since_t = now;
        self.last_t = now;
        self.refile(now);
    }

    /// Files every event afresh into empty buckets, serving from `now`.
    fn refile(&mut self, now: f64) {
        self.heads.fill(NONE);
        self.current.clear();
        self.in_ring = 0;
        self.cur = self.bucket(now);
        self.end = self.cur + self.ring_len() as u64;
        for i in 0..self.entries.len() {
            if self.entries[i].ev.t.is_finite() {
                self.file(i);
            } else {
                self.entries[i].slot = NONE;
            }
        }
    }

    /// Measures the rate at which events come up and, if the width is off
    /// by more than a factor of two from [`EVENTS_PER_BUCKET`] events,
    /// changes it and refiles.
    fn retune(&mut self) {
        let dt = self.last_t - self.since_t;
        if dt > 0.0 {
            let inv = self.since_pops as f64 / dt / EVENTS_PER_BUCKET;
            if inv.is_finite() && !(0.5 * self.inv_width..=2.0 * self.inv_width).contains(&inv) {
                self.inv_width = inv;
                self.refile(self.last_t);
            }
        }
        self.since_pops = 0;
        self.since_t = self.last_t;
    }

    /// Gives body `i` the event `e`.
    #[inline]
    pub fn set(&mut self, i: usize, e: Event) {
        self.unlink(i);
        self.entries[i].ev = e;
        self.file(i);
    }

    /// Takes body `i` out of the list holding it.
    #[inline]
    fn unlink(&mut self, i: usize) {
        let Entry { slot, next, prev, .. } = self.entries[i];
        if slot == NONE {
            return;
        }
        if slot == CURRENT {
            self.current.swap_remove(prev as usize);
            if let Some(&moved) = self.current.get(prev as usize) {
                self.entries[moved as usize].prev = prev;
            }
            return;
        }
        if prev == NONE {
            self.heads[slot as usize] = next;
        } else {
            self.entries[prev as usize].next = next;
        }
        if next != NONE {
            self.entries[next as usize].prev = prev;
        }
        if (slot as usize) < self.ring_len() {
            self.in_ring -= 1;
        }
    }

    /// Files body `i` (not in any list) by the time of its event.
    #[inline]
    fn file(&mut self, i: usize) {
        let t = self.entries[i].ev.t;
        if !t.is_finite() {
            self.entries[i].slot = NONE;
            return;
        }
        let b = self.bucket(t);
        if b <= self.cur {
            self.entries[i].slot = CURRENT;
            self.entries[i].prev = self.current.len() as u32;
            self.current.push(i as u32);
            return;
        }
        let slot = if b < self.end {
            self.in_ring += 1;
            (b as usize) & (self.ring_len() - 1)
        } else {
            self.ring_len()
        };
        let head = self.heads[slot];
        if head != NONE {
            self.entries[head as usize].prev = i as u32;
        }
        self.entries[i] = Entry { slot: slot as u32, next: head, prev: NONE, ..self.entries[i] };
        self.heads[slot] = i as u32;
    }

    /// The body with the earliest event (of equal times, any), or `None`
    /// when no body has an event.
    pub fn first(&mut self) -> Option<usize> {
        if self.since_pops >= self.check {
            self.retune();
        }
        loop {
            if let Some(&k) = self.current.first() {
                let mut best = (self.entries[k as usize].ev.t, k);
                for &j in &self.current[1..] {
                    let t = self.entries[j as usize].ev.t;
                    if t < best.0 {
                        best = (t, j);
                    }
                }
                self.last_t = best.0;
                self.since_pops += 1;
                return Some(best.1 as usize);
            }
            let overflow = self.ring_len();
            if self.in_ring > 0 {
                self.cur += 1;
            } else {
                // Nothing in the ring: jump to the earliest overflow bucket.
                let mut j = self.heads[overflow];
                if j == NONE {
                    return None;
                }
                let mut b = LAST_BUCKET;
                while j != NONE {
                    b = b.min(self.bucket(self.entries[j as usize].ev.t));
                    j = self.entries[j as usize].next;
                }
                self.cur = b;
                self.end = b;
            }
            if self.cur >= self.end {
                // The ring has been served through: it now covers the next
                // stretch, and the overflow events within it are filed.
                self.end = self.cur + overflow as u64;
                let mut j = std::mem::replace(&mut self.heads[overflow], NONE);
                while j != NONE {
                    let next = self.entries[j as usize].next;
                    self.file(j as usize);
                    j = next;
                }
            }
            let slot = (self.cur as usize) & (overflow - 1);
            let mut j = std::mem::replace(&mut self.heads[slot], NONE);
            while j != NONE {
                let e = &mut self.entries[j as usize];
                let next = e.next;
                e.slot = CURRENT;
                e.prev = self.current.len() as u32;
                self.current.push(j);
                self.in_ring -= 1;
                j = next;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Pops every event in turn (re-filing it as none), checking the order
    /// against a sort, with events re-set at random in between.
    #[test]
    fn the_calendar_pops_events_in_time_order() {
        let n = 300;
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut cal = Calendar::default();
        let times: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
        cal.arrange(0.0, times.iter().map(|&t| Event { t, ..NO_EVENT }));
        // Re-set some events: later, far beyond the horizon, or none.
        let mut times = times;
        for (i, t) in times.iter_mut().enumerate() {
            *t = match i % 4 {
                0 => *t + rng.random::<f64>(),
                1 => 100.0 * rng.random::<f64>(),
                2 => f64::INFINITY,
                _ => *t,
            };
            cal.set(i, Event { t: *t, ..NO_EVENT });
        }
        let mut now = 0.0;
        let mut popped = 0;
        while let Some(i) = cal.first() {
            let t = cal.event(i).t;
            assert!(t >= now, "{t} after {now}");
            assert_eq!(t, times[i]);
            now = t;
            popped += 1;
            // Now and then, a body gets a new event a little later.
            if popped % 7 == 0 {
                let t = now + 0.01 * rng.random::<f64>();
                times[i] = t;
                cal.set(i, Event { t, ..NO_EVENT });
            } else {
                times[i] = f64::INFINITY;
                cal.set(i, NO_EVENT);
            }
        }
        assert!(times.iter().all(|t| t.is_infinite()));
        assert!(popped > n / 2);
    }

    #[test]
    fn an_empty_calendar_has_no_first_event() {
        let mut cal = Calendar::default();
        cal.arrange(0.0, [NO_EVENT; 3].into_iter());
        assert_eq!(cal.first(), None);
        cal.set(1, Event { t: 5.0, ..NO_EVENT });
        assert_eq!(cal.first(), Some(1));
    }
}
