//! Rectangles (the pieces of the fat cross), and two of them about one
//! centre with common axes: closed-form supports and insides.

use crate::edge::{Vec2, cross};

/// A rectangle: centre, unit axis `u` (the other axis is `u` turned by a
/// right angle) and half extents along `u` and along the other axis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub center: Vec2,
    pub u: Vec2,
    pub half: Vec2,
}

/// The rectangle with these counter-clockwise vertices, if they form one
/// (to rounding of unit-size coordinates).
pub(crate) fn as_rect(v: &[Vec2]) -> Option<Rect> {
    if v.len() != 4 {
        return None;
    }
    let e0 = v[1] - v[0];
    let e1 = v[2] - v[1];
    let scale = e0.norm_squared() + e1.norm_squared();
    let opposite = (v[2] - v[3] - e0).norm_squared() + (v[3] - v[0] - e1).norm_squared();
    if e0.dot(&e1).abs() > 1e-14 * scale || opposite > 1e-28 * scale {
        return None;
    }
    let center = 0.25 * (v[0] + v[1] + v[2] + v[3]);
    Some(Rect { center, u: e0.normalize(), half: Vec2::new(0.5 * e0.norm(), 0.5 * e1.norm()) })
}

/// Two rectangles sharing one centre and one pair of axes (the fat cross's
/// arms): each piece pair is four closed-form axis tests on projections that
/// all pairs share.
#[derive(Clone, Debug)]
pub(crate) struct RectStar {
    pub center: Vec2,
    pub u: Vec2,
    /// Half extents of each rectangle along `u` and along `u` turned left.
    pub halves: [Vec2; 2],
}

impl RectStar {
    /// The star of the pieces of a shape, given as rectangles where they
    /// are (`size`: the pieces' largest reach from the centroid), if they
    /// are two rectangles about the same centre with axes along the first
    /// one's (to rounding).
    pub(crate) fn new(pieces: &[Option<Rect>], size: f64) -> Option<RectStar> {
        if pieces.len() != 2 {
            return None;
        }
        let first = pieces[0]?;
        let v0 = Vec2::new(-first.u.y, first.u.x);
        let mut halves = Vec::new();
        for p in pieces {
            let r = (*p)?;
            if (r.center - first.center).norm() > 1e-14 * size {
                return None;
            }
            let (along, across) = (r.u.dot(&first.u).abs(), r.u.dot(&v0).abs());
            if (along - 1.0).abs() <= 1e-14 && across <= 1e-14 {
                halves.push(r.half);
            } else if (across - 1.0).abs() <= 1e-14 && along <= 1e-14 {
                halves.push(Vec2::new(r.half.y, r.half.x));
            } else {
                return None;
            }
        }
        Some(RectStar { center: first.center, u: first.u, halves: [halves[0], halves[1]] })
    }

    /// Whether `p` lies inside one of the rectangles by more than `tol` on
    /// both axes (then more than `tol` from the union's boundary).
    #[inline(always)]
    pub(crate) fn contains_deep(&self, p: Vec2, tol: f64) -> bool {
        let d = p - self.center;
        let x = d.dot(&self.u).abs() + tol;
        let y = cross(self.u, d).abs() + tol;
        let [p0, p1] = self.halves;
        (x < p0.x && y < p0.y) | (x < p1.x && y < p1.y)
    }
}
