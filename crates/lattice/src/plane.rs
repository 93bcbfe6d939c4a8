//! The best orientation of a planar body on a planar lattice.
//!
//! For orientation `ω` the body is `K_ω = Rot(ω) K` and the largest scale is
//! `s(ω) = f(ω) / 2` with `f(ω) = min_R ‖Rot(−ω) R‖_K` over nonzero lattice
//! vectors. `f` is the lower envelope of the smooth functions
//! `g_R(ω) = ‖Rot(−ω) R‖_K`, so its maximum sits either where two of them
//! tie (a kink) or at a smooth maximum of one of them.
//!
//! The search is a branch and bound over `ω ∈ [0, π)` (`K = −K` gives period
//! π): each interval gets the exact value at its centre (a lower bound of
//! the optimum) and an upper bound for every `g_R` from convexity of the
//! gauge (the arc swept by `Rot(−ω)R` lies in a triangle of three points);
//! intervals that cannot beat the best value found are dropped. Once an
//! interval is small, the functions that can be the minimum there are known,
//! and the maximum inside it is solved for exactly: every tie
//! `g_R(ω) = g_R'(ω)` and every stationary point `g_R'(ω) = 0` in it is found
//! by bisection to the last floating-point bit, and `f` is evaluated there.

use crate::body::Body2;
use crate::lattice::Lattice2;
use crate::search::{Heap, bisect};
use densest_shapes::Vec2;
use std::f64::consts::PI;

/// Relative gap at which the search stops: no orientation is better than the
/// one returned by more than this fraction of `f`.
pub const PLANE_TOLERANCE: f64 = 1e-13;

/// Relative excess over the optimal scale within which a lattice vector
/// counts as a shortest one (in the body's gauge), i.e. as a contact of the
/// body with its image. Not a touching tolerance between outlines: it
/// compares the scales at which vectors bring images into contact. A
/// thousand times the searches' stopping gaps ([`PLANE_TOLERANCE`],
/// [`crate::SPACE_TOLERANCE`]), so that the vectors tied at the optimum,
/// which the search leaves unequal by up to that gap, are all counted.
pub const SHORTEST_VECTOR_TOLERANCE: f64 = 1e-9;

/// Relative Lipschitz slack below which an interval is solved exactly.
const REFINE_SLACK: f64 = 1e-7;

/// Number of equal intervals the search starts from.
const START_INTERVALS: usize = 64;

/// The densest packing of one body per site at one orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanePacking {
    /// Packing fraction `s² area(K) / covolume`.
    pub phi: f64,
    /// Orientation `ω ∈ [0, π)`: the angle of the body's x axis to the lattice x axis.
    pub omega: f64,
    /// Largest admissible scale `s` of the body.
    pub scale: f64,
    /// The lattice vectors at which scaled bodies touch (both signs), i.e.
    /// the minimisers of the gauge.
    pub contacts: Vec<Vec2>,
}

/// Rotates a lattice vector into the body frame of orientation `ω`
/// (`Rot(−ω) R`), given `cos ω`, `sin ω`.
#[inline]
fn to_body(r: Vec2, c: f64, s: f64) -> Vec2 {
    Vec2::new(c * r.x + s * r.y, -s * r.x + c * r.y)
}

/// The evaluation context: body, lattice and bounds that do not change.
struct Plane<'a, B: Body2> {
    body: &'a B,
    lattice: &'a Lattice2,
    /// Circumradius: `g_R ≥ |R| / rc`.
    rc: f64,
    /// Bound on `|dg_R/dω| / |R|` (tangential part of the gauge's gradient).
    lip: f64,
}

impl<B: Body2> Plane<'_, B> {
    /// Collects every lattice vector (one of `±R`) with `g_R(ω) ≤ bound`, with
    /// its gauge, into `out`; returns the smallest gauge (∞ if none).
    fn scan(&self, omega: f64, bound: f64, out: &mut Vec<(Vec2, f64)>) -> f64 {
        out.clear();
        let (s, c) = omega.sin_cos();
        let mut best = f64::INFINITY;
        self.lattice.for_each_in_disk(bound * self.rc, |r| {
            let g = self.body.gauge(to_body(r, c, s));
            if g <= bound {
                best = best.min(g);
                out.push((r, g));
            }
        });
        best
    }

    fn g(&self, r: Vec2, omega: f64) -> f64 {
        let (s, c) = omega.sin_cos();
        self.body.gauge(to_body(r, c, s))
    }

    /// `d g_R / dω`.
    fn dg(&self, r: Vec2, omega: f64) -> f64 {
        let (s, c) = omega.sin_cos();
        let v = to_body(r, c, s);
        self.body.gauge_grad(v).dot(&Vec2::new(v.y, -v.x))
    }

    /// The minimum of the gauge at `ω`, knowing that it is at most `bound`.
    fn f(&self, omega: f64, bound: f64, buf: &mut Vec<(Vec2, f64)>) -> f64 {
        self.scan(omega, bound, buf)
    }
}

/// An interval of orientations that may still hold the optimum.
#[derive(Clone, Copy, Debug)]
struct Interval {
    lo: f64,
    hi: f64,
    /// Upper bound of `f` on the interval.
    ub: f64,
}

/// φ of `body` on `lattice` at the fixed orientation `omega`.
pub fn plane_packing_at<B: Body2>(body: &B, lattice: &Lattice2, omega: f64) -> PlanePacking {
    let ctx = context(body, lattice);
    let mut buf = Vec::new();
    let bound = root_bound(body, lattice);
    let f = ctx.f(omega, bound, &mut buf);
    finish(&ctx, omega.rem_euclid(PI), f, &mut buf)
}

fn context<'a, B: Body2>(body: &'a B, lattice: &'a Lattice2) -> Plane<'a, B> {
    let (ri, rc) = (body.inradius(), body.circumradius());
    let lip = (1.0 / (ri * ri) - 1.0 / (rc * rc)).max(0.0).sqrt();
    Plane { body, lattice, rc, lip }
}

/// `f` can never exceed `2 √(covolume / area)` (φ ≤ 1); a little slack for rounding.
fn root_bound<B: Body2>(body: &B, lattice: &Lattice2) -> f64 {
    2.0 * (lattice.covolume() / body.area()).sqrt() * (1.0 + 1e-9)
}

fn finish<B: Body2>(ctx: &Plane<'_, B>, omega: f64, f: f64, buf: &mut Vec<(Vec2, f64)>) -> PlanePacking {
    // rem_euclid of a tiny negative angle rounds to π itself.
    let omega = if omega >= PI - 4.0 * f64::EPSILON { 0.0 } else { omega };
    ctx.scan(omega, f * (1.0 + SHORTEST_VECTOR_TOLERANCE), buf);
    let contacts = buf.iter().flat_map(|&(r, _)| [r, -r]).collect();
    let scale = 0.5 * f;
    PlanePacking { phi: scale * scale * ctx.body.area() / ctx.lattice.covolume(), omega, scale, contacts }
}

/// The densest packing of `body` on `lattice` over all orientations.
///
/// # Example
/// ```
/// use densest_lattice::{Ellipse, Lattice2, plane_packing};
/// // Ellipses of aspect √3 on the square lattice reach the hexagonal disk density.
/// let p = plane_packing(&Ellipse::with_aspect(3f64.sqrt()).unwrap(), &Lattice2::square());
/// assert!((p.phi - std::f64::consts::PI / 12f64.sqrt()).abs() < 1e-12);
/// assert_eq!(p.contacts.len(), 6);
/// ```
pub fn plane_packing<B: Body2>(body: &B, lattice: &Lattice2) -> PlanePacking {
    let ctx = context(body, lattice);
    let mut buf = Vec::new();
    let root = root_bound(body, lattice);
    let (best_f, best_omega, best_half) = (0.0f64, 0.0f64, PI);
    let mut heap: Heap<Interval> = Heap::new();

    // Evaluates an interval: exact value at the centre, upper bound on all of it.
    let mut visit = |lo: f64, hi: f64, bound: f64, best: &mut (f64, f64, f64)| -> Interval {
        let mid = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo);
        let f0 = ctx.scan(mid, bound, &mut buf);
        if f0 > best.0 && f0.is_finite() {
            *best = (f0, mid, half);
        }
        // Over the interval, Rot(−ω)R runs along an arc that lies in the
        // triangle of its end points and the meeting point of the end
        // tangents, R(mid)/cos(half); the gauge is convex, so its maximum
        // over the arc is at most its largest value at those three corners.
        let (sl, cl) = lo.sin_cos();
        let (sh, ch) = hi.sin_cos();
        let stretch = 1.0 / half.cos();
        let ub = buf
            .iter()
            .map(|&(r, g)| {
                let a = ctx.body.gauge(to_body(r, cl, sl));
                let b = ctx.body.gauge(to_body(r, ch, sh));
                a.max(b).max(g * stretch) * (1.0 + 4.0 * f64::EPSILON)
            })
            .fold(bound, f64::min);
        Interval { lo, hi, ub }
    };

    let step = PI / START_INTERVALS as f64;
    let mut best = (best_f, best_omega, best_half);
    for i in 0..START_INTERVALS {
        let iv = visit(i as f64 * step, (i + 1) as f64 * step, root, &mut best);
        heap.push(iv.ub, iv);
    }
    let mut near = Vec::new();
    while let Some((ub, iv)) = heap.pop() {
        if ub <= best.0 * (1.0 + PLANE_TOLERANCE) {
            break;
        }
        let half = 0.5 * (iv.hi - iv.lo);
        let slack = ctx.lip * ctx.rc * half;
        if slack <= REFINE_SLACK || half < 1e-15 {
            let (omega, f) = refine(&ctx, iv, slack, &mut near);
            if f > best.0 {
                // A solved maximum needs no polishing (half-width 0).
                best = (f, omega, 0.0);
            }
            continue;
        }
        let mid = 0.5 * (iv.lo + iv.hi);
        for (lo, hi) in [(iv.lo, mid), (mid, iv.hi)] {
            let child = visit(lo, hi, iv.ub, &mut best);
            if child.ub > best.0 * (1.0 + PLANE_TOLERANCE) {
                heap.push(child.ub, child);
            }
        }
    }
    // The search stopped on a centre value within the tolerance of the
    // optimum: solve for the maximum next to it (f ≤ best (1 + tol) everywhere).
    if best.2 > 0.0 {
        let w = 3.0 * best.2;
        let iv = Interval { lo: best.1 - w, hi: best.1 + w, ub: best.0 * (1.0 + PLANE_TOLERANCE) };
        let slack = ctx.lip * ctx.rc * w;
        let (omega, f) = refine(&ctx, iv, slack, &mut near);
        if f > best.0 {
            best = (f, omega, 0.0);
        }
    }
    let (best_f, best_omega) = (best.0, best.1);
    finish(&ctx, best_omega.rem_euclid(PI), best_f, &mut buf)
}

/// The exact maximum of `f` in a small interval: ties and stationary points
/// of the functions that can be the minimum there.
fn refine<B: Body2>(ctx: &Plane<'_, B>, iv: Interval, slack: f64, near: &mut Vec<(Vec2, f64)>) -> (f64, f64) {
    let (lo, hi) = (iv.lo, iv.hi);
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo);
    let bound = iv.ub / (1.0 - slack.min(0.5)) * (1.0 + 1e-12);
    ctx.scan(mid, bound, near);
    near.retain(|&(r, g)| g - ctx.lip * r.norm() * half <= iv.ub * (1.0 + 1e-12));
    let mut cands = vec![lo, mid, hi];
    for i in 0..near.len() {
        let ri = near[i].0;
        // Stationary maximum of g_i: derivative goes from + to −.
        let (da, db) = (ctx.dg(ri, lo), ctx.dg(ri, hi));
        if da > 0.0 && db < 0.0 {
            cands.push(bisect(lo, hi, |w| ctx.dg(ri, w) > 0.0));
        }
        for &(rj, _) in near.iter().skip(i + 1) {
            let d = |w: f64| ctx.g(ri, w) - ctx.g(rj, w);
            let (fa, fb) = (d(lo), d(hi));
            if fa == 0.0 {
                cands.push(lo);
            } else if fb == 0.0 {
                cands.push(hi);
            } else if (fa < 0.0) != (fb < 0.0) {
                let sa = fa < 0.0;
                cands.push(bisect(lo, hi, |w| (d(w) < 0.0) == sa));
            }
        }
    }
    let mut buf = Vec::new();
    let mut best = (mid, f64::NEG_INFINITY);
    for w in cands {
        let f = ctx.f(w, iv.ub * (1.0 + 1e-9), &mut buf);
        if f.is_finite() && f > best.1 {
            best = (w, f);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{Ellipse, Rectangle};

    #[test]
    fn square_on_square_lattice_tiles() {
        let p = plane_packing(&Rectangle::with_aspect(1.0).unwrap(), &Lattice2::square());
        assert!((p.phi - 1.0).abs() < 1e-14, "{}", p.phi);
    }

    #[test]
    fn disk_on_hexagonal_lattice() {
        let p = plane_packing(&Ellipse::with_aspect(1.0).unwrap(), &Lattice2::hexagonal());
        assert!((p.phi - PI / 12f64.sqrt()).abs() < 1e-14);
        assert_eq!(p.contacts.len(), 6);
    }

    #[test]
    fn fixed_orientation_is_never_better_than_the_optimum() {
        let body = Ellipse::with_aspect(2.7).unwrap();
        let lat = Lattice2::square();
        let best = plane_packing(&body, &lat);
        for i in 0..400 {
            let w = i as f64 * PI / 400.0;
            assert!(plane_packing_at(&body, &lat, w).phi <= best.phi * (1.0 + 1e-14));
        }
        let again = plane_packing_at(&body, &lat, best.omega);
        assert!((again.phi - best.phi).abs() < 1e-15);
    }
}
