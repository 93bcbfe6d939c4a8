//! The event calendar: a bucketed queue holding one event per body.
//!
//! Time is cut into buckets of a fixed width (a few events' worth); a ring
//! of buckets covers a horizon ahead of the current bucket, and events
//! beyond it wait in an overflow list, filed into the ring when the ring
//! has been served through once (Paul 2007, J. Comput. Phys. 221, 615).
//! Each bucket is a circular doubly linked list threaded through the
//! bodies, with a sentinel node of its own (a body without an event is
//! linked to itself), so changing a body's event unlinks it and links it
//! elsewhere in constant time and without a branch; only the bucket being
//! served is searched for its earliest event, and it holds a handful. The
//! width is chosen from the events themselves whenever the calendar is
//! refilled (`arrange`).

/// Mean number of events per bucket the width is chosen for.
const EVENTS_PER_BUCKET: f64 = 4.0;

/// Buckets in the ring per body.
const RING_PER_BODY: f64 = 4.0;

/// Fewest events between two measurements of the event rate.
const MIN_CHECK: u64 = 256;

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
    /// Pair: the place of the partner's entry in the body's neighbour list
    /// at the prediction.
    pub at: u32,
    /// What happens.
    pub kind: EventKind,
}

/// What a body's next event is. One byte, like the codes it names (the
/// calendar keeps it beside the other fields of the event).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum EventKind {
    /// A collision with the neighbour in the event's `other` field.
    Pair,
    /// A collision with the flat wall numbered `other`.
    Wall,
    /// A collision with the circular wall.
    Circle,
    /// The body leaves its reach disk: its neighbour list is rebuilt.
    Escape,
}

/// The time of an event from the one the calendar keeps (times are never
/// negative; a zero filed near keeps its sign).
#[inline]
fn time(t: f64) -> f64 {
    if t < 0.0 { -t } else { t }
}

/// The rest of a body's event.
#[derive(Clone, Copy, Debug)]
struct Tag {
    other: u32,
    ver: u32,
    at: u32,
    kind: EventKind,
}

/// One event per body, in buckets of time (see the module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct Calendar {
    /// Time of each body's event, negated unless it is filed near: in the
    /// ring or the bucket being served (see [`time`]).
    times: Vec<f64>,
    tags: Vec<Tag>,
    /// (next, previous) of every node: the bodies, then the sentinels of
    /// the ring buckets, of the overflow list and of the bucket being
    /// served.
    links: Vec<[u32; 2]>,
    /// Ring slots (a power of two).
    ring: usize,
    /// Buckets per unit time.
    inv_width: f64,
    /// Number of the bucket being served.
    cur: u64,
    /// First bucket number the ring does not cover.
    end: u64,
    /// Events filed near.
    near: usize,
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
    /// Sentinel node of list `slot`.
    #[inline]
    fn sentinel(&self, slot: usize) -> usize {
        self.tags.len() + slot
    }

    /// Empties list `slot`.
    #[inline]
    fn clear(&mut self, slot: usize) {
        let s = self.sentinel(slot);
        self.links[s] = [s as u32; 2];
    }

    /// First node of list `slot` (its sentinel if empty).
    #[inline]
    fn front(&self, slot: usize) -> usize {
        self.links[self.sentinel(slot)][0] as usize
    }

    #[inline]
    fn bucket(&self, t: f64) -> u64 {
        // Times are never negative; clamped first, the signed conversion is
        // the cheap one.
        (t * self.inv_width).min(LAST_BUCKET as f64) as i64 as u64
    }

    /// The event of body `i`.
    #[cfg(test)]
    pub fn event(&self, i: usize) -> Event {
        let Tag { other, ver, at, kind } = self.tags[i];
        Event { t: time(self.times[i]), other, ver, at, kind }
    }

    /// Refills the calendar with the events `events` (one per body, at or
    /// after `now`). The bucket width is the one last measured, or at the
    /// first filling an estimate from the earliest tenth of the events.
    pub fn arrange(&mut self, now: f64, events: impl Iterator<Item = Event>) {
        self.times.clear();
        self.tags.clear();
        for e in events {
            self.times.push(e.t);
            self.tags.push(Tag { other: e.other, ver: e.ver, at: e.at, kind: e.kind });
        }
        let n = self.tags.len();
        self.check = (n as u64).max(MIN_CHECK);
        self.ring = ((RING_PER_BODY * n as f64) as usize).next_power_of_two();
        self.links.clear();
        self.links.extend((0..(n + self.ring + 2) as u32).map(|k| [k; 2]));
        if self.inv_width == 0.0 {
            let mut ahead: Vec<f64> = self.times.iter().map(|t| t - now).filter(|t| t.is_finite()).collect();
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
        // Taken out of their lists, the bodies leave every list empty.
        for i in 0..self.tags.len() {
            self.unlink(i);
        }
        self.near = 0;
        self.cur = self.bucket(now);
        self.end = self.cur + self.ring as u64;
        for i in 0..self.tags.len() {
            self.file(i, time(self.times[i]));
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
    #[inline(always)]
    pub fn set(&mut self, i: usize, e: Event) {
        self.near -= (self.times[i] >= 0.0) as usize;
        self.unlink(i);
        self.tags[i] = Tag { other: e.other, ver: e.ver, at: e.at, kind: e.kind };
        self.file(i, e.t);
    }

    /// Takes body `i` out of the list holding it (a body without an event
    /// is linked to itself), leaving its own links as they were.
    #[inline]
    fn unlink(&mut self, i: usize) {
        let [next, prev] = self.links[i];
        self.links[prev as usize][0] = next;
        self.links[next as usize][1] = prev;
    }

    /// Files body `i`, in no list and not counted as near, with the time
    /// `t` of its event.
    #[inline]
    fn file(&mut self, i: usize, t: f64) {
        debug_assert!(t >= 0.0 || t.is_nan(), "a negative time");
        // Not `is_finite`, which is dearer (times are never negative).
        if t.is_nan() || t == f64::INFINITY {
            self.times[i] = -t;
            self.links[i] = [i as u32; 2];
            return;
        }
        let b = self.bucket(t);
        let (slot, t) = if b <= self.cur {
            self.near += 1;
            (self.ring + 1, t)
        } else if b < self.end {
            self.near += 1;
            ((b as usize) & (self.ring - 1), t)
        } else {
            (self.ring, -t)
        };
        self.times[i] = t;
        let s = self.sentinel(slot);
        let first = self.links[s][0];
        self.links[i] = [first, s as u32];
        self.links[first as usize][1] = i as u32;
        self.links[s][0] = i as u32;
    }

    /// The body with the earliest event (of equal times, the one filed
    /// last) and that event, or `None` when no body has an event.
    #[inline]
    pub fn first(&mut self) -> Option<(usize, Event)> {
        if self.since_pops < self.check
            && let Some(first) = self.earliest()
        {
            return Some(first);
        }
        self.first_after_bucket()
    }

    /// The body with the earliest event in the bucket being served, and
    /// the event, if any. (Always inlined: it is the head of the event loop.)
    #[inline(always)]
    fn earliest(&mut self) -> Option<(usize, Event)> {
        let cs = self.sentinel(self.ring + 1);
        let mut j = self.links[cs][0] as usize;
        if j == cs {
            return None;
        }
        // The earliest by a select, not a branch (as good as random).
        let (mut best_t, mut best) = (self.times[j], j);
        j = self.links[j][0] as usize;
        while j != cs {
            let t = self.times[j];
            best = if t < best_t { j } else { best };
            best_t = if t < best_t { t } else { best_t };
            j = self.links[j][0] as usize;
        }
        self.last_t = best_t;
        self.since_pops += 1;
        let Tag { other, ver, at, kind } = self.tags[best];
        Some((best, Event { t: best_t, other, ver, at, kind }))
    }

    /// [`Calendar::first`] when the rate is due to be measured or the
    /// bucket being served is empty.
    #[inline(never)]
    fn first_after_bucket(&mut self) -> Option<(usize, Event)> {
        if self.since_pops >= self.check {
            self.retune();
        }
        let (overflow, current) = (self.ring, self.ring + 1);
        let cs = self.sentinel(current);
        loop {
            if let Some(first) = self.earliest() {
                return Some(first);
            }
            let os = self.sentinel(overflow);
            // The bucket being served is empty: the near events are the
            // ring's.
            if self.near > 0 {
                self.cur += 1;
            } else {
                // Nothing in the ring: jump to the earliest overflow bucket.
                let mut j = self.front(overflow);
                if j == os {
                    return None;
                }
                let mut b = LAST_BUCKET;
                while j != os {
                    b = b.min(self.bucket(time(self.times[j])));
                    j = self.links[j][0] as usize;
                }
                self.cur = b;
                self.end = b;
            }
            if self.cur >= self.end {
                // The ring has been served through: it now covers the next
                // stretch, and the overflow events within it are filed.
                self.end = self.cur + self.ring as u64;
                let mut j = self.front(overflow);
                self.clear(overflow);
                while j != os {
                    let next = self.links[j][0] as usize;
                    self.file(j, time(self.times[j]));
                    j = next;
                }
            }
            // Serve the bucket: its list becomes the current one.
            let slot = (self.cur as usize) & (self.ring - 1);
            let ss = self.sentinel(slot);
            let [first, last] = self.links[ss];
            if first as usize != ss {
                self.links[cs] = [first, last];
                self.links[first as usize][1] = cs as u32;
                self.links[last as usize][0] = cs as u32;
                self.clear(slot);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// No event.
    const NO_EVENT: Event = Event { t: f64::INFINITY, other: 0, ver: 0, at: 0, kind: EventKind::Pair };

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
        while let Some((i, e)) = cal.first() {
            let t = e.t;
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

    /// Of equal times, the event set last comes first (within the ring,
    /// before any measurement of the rate).
    #[test]
    fn of_equal_times_the_event_set_last_comes_first() {
        let n = 300;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut cal = Calendar::default();
        // Distinct times at first, then few, so that most are shared;
        // `stamp` orders the sets.
        let mut times: Vec<(f64, usize)> = (0..n).map(|i| (i as f64 / n as f64, 0)).collect();
        cal.arrange(0.0, times.iter().map(|&(t, _)| Event { t, ..NO_EVENT }));
        for stamp in 1..=2 * n {
            let i = rng.random_range(0..n);
            times[i] = (f64::from(rng.random_range(1..20u32)) / 64.0, stamp);
            cal.set(i, Event { t: times[i].0, ..NO_EVENT });
        }
        let mut popped = 0;
        while let Some((i, _)) = cal.first() {
            let (t, stamp) = times[i];
            assert!(times.iter().all(|&(u, s)| u > t || (u == t && s <= stamp)), "{i} at {t}");
            times[i] = (f64::INFINITY, 0);
            cal.set(i, NO_EVENT);
            popped += 1;
        }
        assert_eq!(popped, n);
    }

    #[test]
    fn an_empty_calendar_has_no_first_event() {
        let mut cal = Calendar::default();
        cal.arrange(0.0, [NO_EVENT; 3].into_iter());
        assert_eq!(cal.first(), None);
        cal.set(1, Event { t: 5.0, ..NO_EVENT });
        assert_eq!(cal.first().map(|(i, _)| i), Some(1));
    }
}
