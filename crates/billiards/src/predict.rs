//! Prediction: each body's next event (pair collision, wall collision or
//! escape from its reach disk) from its trajectory and its neighbour list.

use std::array::from_fn;

use crate::calendar::{Event, EventKind};
use crate::container::Wall;
use crate::neighbours::{INDEX_BITS, INDEX_MASK, Neighbours};
use crate::trajectories::Trajectories;

/// The hard boundary of the container: flat walls and a circular one.
#[derive(Clone, Debug)]
pub(crate) struct Boundary {
    /// The flat walls.
    pub walls: Vec<Wall>,
    /// Radius of the circular wall about the origin, if any.
    pub circle: Option<f64>,
}

/// Body `i`'s next event over its neighbours from entry `from` on (the
/// entries before are left out: see `Simulation::predict_apart`).
#[inline]
pub(crate) fn next_event(
    traj: &Trajectories,
    nb: &Neighbours,
    bounds: &Boundary,
    i: usize,
    from: usize,
) -> Event {
    if traj.equal_sizes {
        next_event_sized::<true>(traj, nb, bounds, i, from)
    } else {
        next_event_sized::<false>(traj, nb, bounds, i, from)
    }
}

/// Time `u ≥ 0` until `|d + w u| = σ0 + σ' u` for approaching bodies, given
/// `a = |w|² − σ'²`, `b = d·w − σ0 σ'`, `c = |d|² − σ0²`.
#[inline]
fn pair_time(a: f64, b: f64, c: f64) -> Option<f64> {
    if b < 0.0 {
        if c <= 0.0 {
            return Some(0.0);
        }
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        Some(c / (disc.sqrt() - b))
    } else if a < 0.0 {
        let disc = (b * b - a * c).max(0.0);
        Some((b + disc.sqrt()) / -a)
    } else {
        None
    }
}

/// Time `u > 0` until two bodies touch, or a NaN or a number `≤ 0` if
/// they never do, given `a`, `b`, `c` as in [`pair_time`], the contact
/// distance `sig` and its growth rate `sigp`.
///
/// Apart from bodies that overlap by round-off (`c ≤ 0`), the cases of
/// `pair_time` are merged into one quotient ([`approach_time`]). The
/// quotient is the one `pair_time` computes, bit for bit.
#[inline]
fn contact_time(a: f64, b: f64, c: f64, sig: f64, sigp: f64) -> f64 {
    if c <= 0.0 {
        // Overlapping by round-off but already separating faster than the
        // growth (normal speed ≥ σ'): no collision now or later
        // (`collide_pair` would leave them alone, and a collision at once
        // would repeat for ever).
        if (b >= 0.0 && a >= 0.0) || b + sig * sigp >= (c + sig * sig).max(0.0).sqrt() * sigp {
            return f64::NAN;
        }
        // A collision at once is at u = 0, reported as the smallest u > 0.
        return pair_time(a, b, c).map_or(f64::NAN, |u| u.max(f64::MIN_POSITIVE));
    }
    approach_time(a, b, c)
}

/// [`contact_time`] for bodies that do not overlap (`c > 0`).
///
/// Whether a pair approaches is as good as random, so the neighbour loop
/// computes both cases for two pairs at a time, and picks each pair's by a
/// select of the vector unit, which never becomes a branch.
#[inline]
fn approach_time(a: f64, b: f64, c: f64) -> f64 {
    // With p = √disc + |b|: approaching (b < 0), the first root c / p;
    // receding, the growth catches up at p / (−a) if a < 0, and the
    // quotient is ≤ 0 or NaN if a ≥ 0 (never); a negative discriminant
    // (never) makes p a NaN.
    let p = (b * b - a * c).sqrt() + b.abs();
    let (num, den) = if b < 0.0 { (c, p) } else { (p, -a) };
    num / den
}

/// First time `u ≥ 0` at which a point at `p` moving with velocity `v`
/// reaches distance `room − g u` from the origin (from inside).
#[inline]
fn exit_time(p: [f64; 2], v: [f64; 2], room: f64, g: f64) -> Option<f64> {
    let c = p[0] * p[0] + p[1] * p[1] - room * room;
    let b = p[0] * v[0] + p[1] * v[1] + room * g;
    let a = v[0] * v[0] + v[1] * v[1] - g * g;
    if b > 0.0 {
        if c >= 0.0 {
            Some(0.0)
        } else {
            let disc = (b * b - a * c).max(0.0);
            Some(-c / (b + disc.sqrt()))
        }
    } else if a > 0.0 {
        let disc = (b * b - a * c).max(0.0);
        Some(((-b + disc.sqrt()) / a).max(0.0))
    } else {
        None
    }
}

/// [`next_event`], with `EQUAL` if every size factor is 1
/// (the contact distance is then the same for every pair, and its
/// terms are computed once).
fn next_event_sized<const EQUAL: bool>(
    traj: &Trajectories,
    nb: &Neighbours,
    bounds: &Boundary,
    i: usize,
    from: usize,
) -> Event {
    let now = traj.now;
    let bi = traj.bodies[i];
    let r_now = traj.r0 + traj.g * now;
    let g = traj.g;
    let mut best_kind = EventKind::Pair;

    // The earliest contact time over the neighbours (a NaN for never,
    // which is never earlier) and its place in the list, kept by selects
    // rather than branches: which neighbour comes first is not
    // predictable. Two neighbours are tested at a time, one in each
    // lane of the vector unit (an odd list repeats its last entry in
    // the second lane), each lane keeping its own earliest; the place
    // is kept as the bits of a float so that its select stays in the
    // vector unit.
    let mut lane_t = [f64::INFINITY; 2];
    let mut lane_at = [0.0f64; 2];
    let list = nb.list(i).get(from..).unwrap_or_default();
    let len = list.len();
    let mut k = 0;
    while k < len {
        let at = [k, (k + 1).min(len - 1)];
        let at_f = at.map(|k| f64::from_bits(k as u64));
        let entry = at.map(|k| list[k]);
        let bj = entry.map(|e| &traj.bodies[(e & INDEX_MASK) as usize]);
        let sh = entry.map(|e| nb.shift(e >> INDEX_BITS));
        let w0: [f64; 2] = from_fn(|l| bj[l].v[0] - bi.v[0]);
        let w1: [f64; 2] = from_fn(|l| bj[l].v[1] - bi.v[1]);
        let d0: [f64; 2] = from_fn(|l| bj[l].x[0] + (sh[l][0] - bi.x[0]) + w0[l] * now);
        let d1: [f64; 2] = from_fn(|l| bj[l].x[1] + (sh[l][1] - bi.x[1]) + w1[l] * now);
        let ss: [f64; 2] = from_fn(|l| if EQUAL { 2.0 } else { bi.s + bj[l].s });
        let sig: [f64; 2] = from_fn(|l| ss[l] * r_now);
        let sigp: [f64; 2] = from_fn(|l| ss[l] * g);
        let b: [f64; 2] = from_fn(|l| d0[l] * w0[l] + d1[l] * w1[l] - sig[l] * sigp[l]);
        let a: [f64; 2] = from_fn(|l| w0[l] * w0[l] + w1[l] * w1[l] - sigp[l] * sigp[l]);
        let c: [f64; 2] = from_fn(|l| d0[l] * d0[l] + d1[l] * d1[l] - sig[l] * sig[l]);
        let mut u: [f64; 2] = from_fn(|l| approach_time(a[l], b[l], c[l]));
        // A lane overlapping by round-off takes the careful path (rare:
        // the pair that has just collided is left out).
        if (c[0] <= 0.0) | (c[1] <= 0.0) {
            u = from_fn(|l| contact_time(a[l], b[l], c[l], sig[l], sigp[l]));
        }
        let t: [f64; 2] = from_fn(|l| {
            let never = ((u[l] > 0.0) as u64).wrapping_sub(1);
            f64::from_bits((now + u[l]).to_bits() | never)
        });
        lane_at = from_fn(|l| if t[l] < lane_t[l] { at_f[l] } else { lane_at[l] });
        lane_t = from_fn(|l| if t[l] < lane_t[l] { t[l] } else { lane_t[l] });
        k += 2;
    }
    let l = (lane_t[1] < lane_t[0]) as usize;
    let (mut best_t, best_at) = (lane_t[l], lane_at[l].to_bits() as usize);
    // The winner's entry, and its trajectory counter now (at the
    // prediction).
    let best_entry = list.get(best_at).copied().unwrap_or(0);
    let mut best_other = best_entry;
    let best_ver = traj.bodies.get((best_entry & INDEX_MASK) as usize).map_or(0, |b| b.ver);

    // Flat walls: gap h = n·x − offset − sR closes at rate g s − n·v.
    let xi = traj.centre(&bi);
    let r_i = bi.s * r_now;
    let g_i = bi.s * g;
    for (k, w) in bounds.walls.iter().enumerate() {
        let h = w.normal[0] * xi[0] + w.normal[1] * xi[1] - w.offset - r_i;
        let rate = w.normal[0] * bi.v[0] + w.normal[1] * bi.v[1] - g_i;
        if rate < 0.0 {
            let t = now + h.max(0.0) / -rate;
            if t < best_t {
                best_t = t;
                best_kind = EventKind::Wall;
                best_other = k as u32;
            }
        }
    }
    // Circular wall: |x + v u| = (Rc − r) − g u.
    if let Some(rc) = bounds.circle
        && let Some(u) = exit_time(xi, bi.v, rc - r_i, g_i)
    {
        let t = now + u;
        if t < best_t {
            best_t = t;
            best_kind = EventKind::Circle;
            best_other = 0;
        }
    }
    // Escape from the reach disk: |p + v u| = room − g u with p the
    // offset from the anchor. The distance to the edge, |p + v u| −
    // (room − g u), is convex in u and negative now: if it is still
    // negative at the earliest event so far, the escape comes later.
    let a = nb.anchor(i);
    let p = [xi[0] - a[0], xi[1] - a[1]];
    let room = nb.reach(i) - r_i;
    let u = best_t - now;
    let (q0, q1, left) = (p[0] + bi.v[0] * u, p[1] + bi.v[1] * u, room - g_i * u);
    if !(left > 0.0 && q0 * q0 + q1 * q1 < left * left)
        && let Some(u) = exit_time(p, bi.v, room, g_i)
    {
        let t = now + u;
        if t < best_t {
            best_t = t;
            best_kind = EventKind::Escape;
            best_other = 0;
        }
    }

    Event { t: best_t, other: best_other, ver: best_ver, at: (from + best_at) as u32, kind: best_kind }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pair_time_solves_the_contact_equation() {
        // Two disks approaching head on: d = 1, closing speed 1, σ0 = 0.5, σ' = 0.1.
        let (d, w, s0, sp) = (1.0, -1.0, 0.5, 0.1);
        let u = pair_time(w * w - sp * sp, d * w - s0 * sp, d * d - s0 * s0).unwrap();
        assert!((d + w * u - (s0 + sp * u)).abs() < 1e-14);
        // Receding faster than growth: never.
        assert!(pair_time(1.0 - 0.01, 1.0 - 0.05, 0.75).is_none());
        // Receding slower than growth: the growth catches up.
        let (w, sp) = (0.05, 0.1);
        let u = pair_time(w * w - sp * sp, d * w - s0 * sp, d * d - s0 * s0).unwrap();
        assert!((d + w * u - (s0 + sp * u)).abs() < 1e-12);
    }

    #[test]
    fn the_branch_free_contact_time_is_pair_time_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut signed = || 2.0 * rng.random::<f64>() - 1.0;
        for k in 0..100_000 {
            let (d, w) = ([signed(), signed()], [signed(), signed()]);
            // Gaps from overlapping to far; growth slower and faster than the speeds.
            let sig = (d[0] * d[0] + d[1] * d[1]).sqrt() * (1.0 + 0.1 * signed());
            let sigp = if k % 2 == 0 { 0.2 * signed().abs() } else { 3.0 * signed().abs() };
            let b = d[0] * w[0] + d[1] * w[1] - sig * sigp;
            let a = w[0] * w[0] + w[1] * w[1] - sigp * sigp;
            let c = d[0] * d[0] + d[1] * d[1] - sig * sig;
            let u = contact_time(a, b, c, sig, sigp);
            let old = if (b >= 0.0 && a >= 0.0)
                || (c <= 0.0 && b + sig * sigp >= (c + sig * sig).max(0.0).sqrt() * sigp)
            {
                None
            } else {
                pair_time(a, b, c)
            };
            match old {
                Some(0.0) => assert_eq!(u, f64::MIN_POSITIVE, "{a} {b} {c}"),
                Some(t) => assert_eq!(u.to_bits(), t.to_bits(), "{a} {b} {c}"),
                None => assert!(u.is_nan() || u <= 0.0, "{a} {b} {c}: {u}"),
            }
        }
    }
}
