//! Contacts and rattlers: the constraints (pairs with their periodic image,
//! disk–wall couples) close enough to matter, their gaps, the contact
//! threshold read off the gap distribution, and the disks the contacts do
//! not hold.
//!
//! Gaps are measured relative to the contact distance (the sum of the two
//! diameters' halves for a pair, the diameter for a wall), so the paper's
//! `d(1 + 1e-12)` criterion is a relative gap of `1e-12`.

use crate::cells::{CellGrid, SEARCH_CELLS_PER_AXIS};
use crate::container::{Container, Frame, Wall};

/// What a contact is between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactKind {
    /// Disk `i` touches the image of disk `j` displaced by `shift`.
    Pair {
        /// The other disk.
        j: usize,
        /// Lattice vector added to disk `j`'s centre.
        shift: [f64; 2],
    },
    /// Disk `i` touches flat wall number `wall`.
    Wall {
        /// Index into [`Container::walls`].
        wall: usize,
    },
    /// Disk `i` touches the circular wall.
    Circle,
}

/// A contact (or near contact) of disk `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// The disk.
    pub i: usize,
    /// What it touches.
    pub kind: ContactKind,
    /// Relative gap.
    pub gap: f64,
}

/// Relative gap within which constraints are collected.
pub(crate) const NEAR: f64 = 0.05;

/// The container and the disk sizes a set of constraints is measured in.
pub(crate) struct Geometry<'a> {
    container: Container,
    frame: Frame,
    walls: Vec<Wall>,
    /// Size factor of each disk.
    pub s: &'a [f64],
}

impl<'a> Geometry<'a> {
    /// The geometry of disks of size factors `s` in `container`.
    pub fn new(container: Container, s: &'a [f64]) -> Geometry<'a> {
        Geometry { container, frame: container.frame(), walls: container.walls(), s }
    }

    /// Gap in length units, its gradient for `x_i` (and `x_j`), and its
    /// derivative in the base radius.
    pub fn eval(&self, c: &Contact, pos: &[[f64; 2]], r: f64) -> (f64, [f64; 2], f64) {
        let i = c.i;
        let p = pos[i];
        match c.kind {
            ContactKind::Pair { j, shift } => {
                let d = [pos[j][0] + shift[0] - p[0], pos[j][1] + shift[1] - p[1]];
                let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let ss = self.s[i] + self.s[j];
                (l - ss * r, [d[0] / l, d[1] / l], -ss)
            }
            ContactKind::Wall { wall } => {
                let w = self.walls[wall];
                (w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset - self.s[i] * r, w.normal, -self.s[i])
            }
            ContactKind::Circle => {
                let l = (p[0] * p[0] + p[1] * p[1]).sqrt();
                let rc = self.container.circle_radius().unwrap_or(1.0);
                (rc - l - self.s[i] * r, [-p[0] / l, -p[1] / l], -self.s[i])
            }
        }
    }

    /// The contact distance of `c` per unit base radius.
    pub fn scale(&self, c: &Contact) -> f64 {
        match c.kind {
            ContactKind::Pair { j, .. } => self.s[c.i] + self.s[j],
            _ => 2.0 * self.s[c.i],
        }
    }

    /// Relative gap of `c`: its gap over its contact distance.
    pub fn rel_gap(&self, c: &Contact, pos: &[[f64; 2]], r: f64) -> f64 {
        self.eval(c, pos, r).0 / (self.scale(c) * r)
    }

    /// The directions in which contact `c` holds disk `c.i` at base radius
    /// `r`, as gradients of its gap for `x_i` (see [`Geometry::eval`]): the
    /// one gradient, except for a disk touching the circular wall all round
    /// (its centre so near the circle's that the gap on its far side is
    /// within `tol` too, as for the one disk that fills the circle), which
    /// the wall holds in every direction: three at 120°, enough for a
    /// first-order certificate and for the rattler test.
    pub fn holding_directions(&self, c: &Contact, pos: &[[f64; 2]], r: f64, tol: f64) -> Vec<[f64; 2]> {
        let (gap, gi, _) = self.eval(c, pos, r);
        if let ContactKind::Circle = c.kind {
            let p = pos[c.i];
            let far_gap = gap + 2.0 * (p[0] * p[0] + p[1] * p[1]).sqrt();
            if far_gap <= tol * self.scale(c) * r {
                return (0..3)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 3.0;
                        [a.cos(), a.sin()]
                    })
                    .collect();
            }
        }
        vec![gi]
    }

    /// Largest radius at which constraint `c` is not violated.
    pub fn max_r(&self, c: &Contact, pos: &[[f64; 2]]) -> f64 {
        let (g0, _, dr) = self.eval(c, pos, 0.0);
        g0 / -dr
    }
}

/// All pairs and walls within relative gap [`NEAR`], found with a cell grid.
pub(crate) fn near_constraints(geo: &Geometry, pos: &[[f64; 2]], r: f64) -> Vec<Contact> {
    let s_max = geo.s.iter().cloned().fold(1.0, f64::max);
    let cutoff = 2.0 * s_max * r * (1.0 + NEAR) * (1.0 + 1e-9);
    let grid = CellGrid::new(geo.frame, cutoff, SEARCH_CELLS_PER_AXIS);
    let (cells, members) = grid.members(pos);
    let mut out = Vec::new();
    for i in 0..pos.len() {
        grid.around(cells[i] as usize, |cell, code| {
            let shift = *grid.shift(code);
            for &j in members.get(cell) {
                let j = j as usize;
                if j > i {
                    let c = Contact { i, kind: ContactKind::Pair { j, shift }, gap: 0.0 };
                    let g = geo.rel_gap(&c, pos, r);
                    if g < NEAR {
                        out.push(Contact { gap: g, ..c });
                    }
                }
            }
        });
        for wall in 0..geo.walls.len() {
            let c = Contact { i, kind: ContactKind::Wall { wall }, gap: 0.0 };
            let g = geo.rel_gap(&c, pos, r);
            if g < NEAR {
                out.push(Contact { gap: g, ..c });
            }
        }
        if geo.container.circle_radius().is_some() {
            let c = Contact { i, kind: ContactKind::Circle, gap: 0.0 };
            let g = geo.rel_gap(&c, pos, r);
            if g < NEAR {
                out.push(Contact { gap: g, ..c });
            }
        }
    }
    out
}

/// Candidate contact thresholds, best first: the geometric middles of the
/// largest jumps (factor at least 30) in the sorted relative gaps below
/// 1e-4. Gaps below 1e-14 (round-off) count as 1e-14.
pub(crate) fn contact_thresholds(gaps: &[f64]) -> Vec<f64> {
    let mut g: Vec<f64> = gaps.iter().map(|x| x.max(1e-14)).collect();
    g.sort_by(f64::total_cmp);
    let mut jumps: Vec<(f64, f64)> = Vec::new();
    for k in 0..g.len() {
        if g[k] >= 1e-4 {
            break;
        }
        let next = if k + 1 < g.len() { g[k + 1] } else { NEAR };
        let ratio = next / g[k];
        if ratio >= 30.0 {
            jumps.push((ratio, (g[k] * next).sqrt()));
        }
    }
    jumps.sort_by(|a, b| b.0.total_cmp(&a.0));
    jumps.into_iter().map(|(_, t)| t).collect()
}

/// The contacts, the rattlers and the smallest non-contact gap of disks of
/// base radius `r` and size factors `s` at centres `pos` in `container`.
///
/// Returns `(contacts, rattlers, min_gap)`: the pairs (with their periodic
/// image) and disk–wall couples whose relative gap is at most `tol`; the
/// indices of the rattlers, in increasing order; and the smallest relative
/// gap above `tol` of any pair or wall (capped at 0.05, the range searched).
///
/// Rattlers are found by peeling: a disk whose contact directions (with
/// non-rattlers and walls) leave a gap of at least π cannot be held, and is
/// removed; repeat until nothing changes.
pub fn analyse(
    container: Container,
    pos: &[[f64; 2]],
    s: &[f64],
    r: f64,
    tol: f64,
) -> (Vec<Contact>, Vec<usize>, f64) {
    let geo = Geometry::new(container, s);
    let near = near_constraints(&geo, pos, r);
    let contacts: Vec<Contact> = near.iter().filter(|c| c.gap <= tol).cloned().collect();
    let rattlers = rattlers(&geo, pos, r, tol, &contacts);
    let min_gap = near.iter().filter(|c| c.gap > tol).map(|c| c.gap).fold(NEAR, f64::min);
    (contacts, rattlers, min_gap)
}

fn rattlers(geo: &Geometry, pos: &[[f64; 2]], r: f64, tol: f64, contacts: &[Contact]) -> Vec<usize> {
    let n = pos.len();
    // Direction from each disk to what it touches.
    let mut dirs: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for c in contacts {
        match c.kind {
            ContactKind::Pair { j, .. } => {
                let (_, gi, _) = geo.eval(c, pos, r);
                dirs[c.i].push((j, gi[1].atan2(gi[0])));
                dirs[j].push((c.i, (-gi[1]).atan2(-gi[0])));
            }
            _ => {
                for gi in geo.holding_directions(c, pos, r, tol) {
                    dirs[c.i].push((usize::MAX, (-gi[1]).atan2(-gi[0])));
                }
            }
        }
    }
    let mut rattler = vec![false; n];
    loop {
        let mut changed = false;
        for i in 0..n {
            if rattler[i] {
                continue;
            }
            let mut a: Vec<f64> =
                dirs[i].iter().filter(|(j, _)| *j == usize::MAX || !rattler[*j]).map(|(_, t)| *t).collect();
            let held = if a.len() < 3 {
                false
            } else {
                a.sort_by(f64::total_cmp);
                let mut gap = a[0] + 2.0 * std::f64::consts::PI - a[a.len() - 1];
                for w in a.windows(2) {
                    gap = gap.max(w[1] - w[0]);
                }
                gap < std::f64::consts::PI - 1e-9
            };
            if !held {
                rattler[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..n).filter(|&i| rattler[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threshold_splits_at_the_largest_jump() {
        let gaps = [1e-11, 3e-11, 2e-10, 5e-5, 1e-3, 0.02];
        let t = contact_thresholds(&gaps)[0];
        assert!(t > 2e-10 && t < 5e-5, "{t}");
        assert!(contact_thresholds(&[1e-3, 2e-3, 0.01]).is_empty());
    }

    #[test]
    fn a_loose_disk_is_a_rattler() {
        // Three disks in a row on the floor of the square; the middle one is
        // pinned left and right only, which does not hold it.
        let pos = vec![[0.1, 0.1], [0.3, 0.1], [0.5, 0.1]];
        let (contacts, rattlers, _) = analyse(Container::Square, &pos, &[1.0; 3], 0.1, 1e-12);
        assert!(contacts.len() >= 4);
        assert_eq!(rattlers, vec![0, 1, 2]);
    }
}
