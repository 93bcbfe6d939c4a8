//! Overlap of rectangles in closed form: separating axes of two rectangles,
//! and of two stars of rectangles (two fat crosses) with the projections
//! all piece pairs share computed once.

use super::rect::{Rect, RectStar};
use crate::edge::Vec2;
use crate::motion::Motion;

/// Whether some rectangle of `a` overlaps some rectangle of `b` (placed by
/// `m`) by more than `tol`: [`rect_rect_overlap`] with the projections of the
/// centre offset and the axis angles computed once.
#[inline]
pub(crate) fn rect_star_overlap(a: &RectStar, b: &RectStar, m: &Motion, tol: f64) -> bool {
    let d = m.apply(b.center) - a.center;
    let (ua, va) = (a.u, Vec2::new(-a.u.y, a.u.x));
    let ub = m.rotate(b.u);
    let vb = Vec2::new(-ub.y, ub.x);
    let ac = ua.dot(&ub).abs();
    let as_ = va.dot(&ub).abs();
    let (dx, dy) = (d.dot(&ua).abs() + tol, d.dot(&va).abs() + tol);
    let (ex, ey) = (d.dot(&ub).abs() + tol, d.dot(&vb).abs() + tol);
    let pair = |p: Vec2, q: Vec2| {
        (dx < p.x + q.x * ac + q.y * as_)
            & (dy < p.y + q.x * as_ + q.y * ac)
            & (ex < q.x + p.x * ac + p.y * as_)
            & (ey < q.y + p.x * as_ + p.y * ac)
    };
    let [p0, p1] = a.halves;
    let [q0, q1] = b.halves;
    pair(p0, q0) | pair(p0, q1) | pair(p1, q0) | pair(p1, q1)
}

/// Closed-form separating axes for two rectangles, `m` placing `q` in `p`'s
/// frame: apart when the centre offset projected on an axis of either reaches
/// the sum of their half widths along it, less `tol`.
#[inline(always)]
pub(crate) fn rect_rect_overlap(p: &Rect, q: &Rect, m: &Motion, tol: f64) -> bool {
    let d = m.apply(q.center) - p.center;
    let uq = m.rotate(q.u);
    let (up, vp) = (p.u, Vec2::new(-p.u.y, p.u.x));
    let vq = Vec2::new(-uq.y, uq.x);
    // |cos| and |sin| of the angle between the rectangles' axes.
    let ac = up.dot(&uq).abs();
    let as_ = vp.dot(&uq).abs();
    let apart_p = (d.dot(&up).abs() >= p.half.x + q.half.x * ac + q.half.y * as_ - tol)
        | (d.dot(&vp).abs() >= p.half.y + q.half.x * as_ + q.half.y * ac - tol);
    let apart_q = (d.dot(&uq).abs() >= q.half.x + p.half.x * ac + p.half.y * as_ - tol)
        | (d.dot(&vq).abs() >= q.half.y + p.half.x * as_ + p.half.y * ac - tol);
    !(apart_p | apart_q)
}
