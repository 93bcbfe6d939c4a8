//! Neighbour lists with a skin, kept on the cell grid of the anchors.
//!
//! Every body has an anchor (its centre when its list was built) and a
//! reach (its radius then plus a skin); two bodies are neighbours when
//! their reach disks overlap. Non-neighbours cannot touch while both stay
//! inside their reach disks, so a body that would leave its reach disk
//! (an escape) has its list rebuilt from the anchors in the 3 × 3 cells
//! about its own. The lists are symmetric: `j` lists `i` exactly when `i`
//! lists `j`, by the opposite image.

use crate::cells::CellGrid;
use crate::lists::Lists;
use crate::trajectories::Body;

/// Bits of a neighbour entry (or pair event) that hold the body index; the
/// bits above hold the image code (see [`crate::cells::IMAGE_CODES`]).
pub(crate) const INDEX_BITS: u32 = 28;
/// Mask of the body index in a neighbour entry.
pub(crate) const INDEX_MASK: u32 = (1 << INDEX_BITS) - 1;

/// The entry for body `i` in the list of the neighbour in entry `e` of
/// `i`'s list: the opposite image.
#[inline]
pub(crate) fn mirrored(i: usize, e: u32) -> u32 {
    i as u32 | (8 - (e >> INDEX_BITS)) << INDEX_BITS
}

/// The neighbour lists of every body, with the anchors, reaches and the
/// cell grid they are built from.
#[derive(Clone, Debug)]
pub(crate) struct Neighbours {
    /// The cell grid of the anchors.
    grid: CellGrid,
    /// The bodies by the cell of their anchor (each body keeps its cell
    /// and its slot there: `Body::cell`, `Body::slot`).
    members: Lists,
    /// Per body: its neighbours, each `j | code << INDEX_BITS`, where body
    /// `j`'s image shifted by `grid.shift(code)` is the one near this body.
    lists: Lists,
    /// Per body: centre when its neighbour list was built.
    anchors: Vec<[f64; 2]>,
    /// Per body: radius of its reach disk about the anchor.
    reach: Vec<f64>,
    /// Skin added to the base radius in a reach (times the size factor).
    skin: f64,
}

impl Neighbours {
    /// Empty lists for `n` bodies on `grid`, with reaches `skin` beyond the radius.
    pub fn new(grid: CellGrid, n: usize, skin: f64) -> Neighbours {
        Neighbours {
            members: Lists::new(grid.len(), 8),
            grid,
            lists: Lists::new(n, 16),
            anchors: vec![[0.0; 2]; n],
            reach: vec![0.0; n],
            skin,
        }
    }

    /// The cell grid.
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// Body `i`'s neighbour entries.
    #[inline]
    pub fn list(&self, i: usize) -> &[u32] {
        self.lists.get(i)
    }

    /// Body `i`'s anchor.
    #[inline]
    pub fn anchor(&self, i: usize) -> [f64; 2] {
        self.anchors[i]
    }

    /// Radius of body `i`'s reach disk.
    #[inline]
    pub fn reach(&self, i: usize) -> f64 {
        self.reach[i]
    }

    /// Lattice vector of image code `code`.
    #[inline]
    pub fn shift(&self, code: u32) -> &[f64; 2] {
        self.grid.shift(code)
    }

    /// The order of the bodies cell by cell (each cell's bodies in their
    /// present order), given their centres: new body `k` is old body
    /// `order[k]`.
    pub fn cell_order(&self, bodies: &[Body]) -> Vec<usize> {
        let cells: Vec<usize> = bodies.iter().map(|b| self.grid.cell_of(b.x)).collect();
        let mut start = vec![0usize; self.grid.len() + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut order = vec![0usize; bodies.len()];
        for (k, &c) in cells.iter().enumerate() {
            order[start[c]] = k;
            start[c] += 1;
        }
        order
    }

    /// At a time origin, with the centres in the frame: anchors every body
    /// at its centre with a reach about base radius `r`, and rebuilds the
    /// cell lists (with each body's cell and slot) and every neighbour list.
    pub fn rebuild(&mut self, bodies: &mut [Body], r: f64) {
        let n = bodies.len();
        self.members = self.members.emptied(self.grid.len());
        self.lists = self.lists.emptied(n);
        for (k, b) in bodies.iter_mut().enumerate() {
            let cell = self.grid.cell_of(b.x);
            b.cell = cell as u32;
            b.slot = self.members.push(cell, k as u32);
            self.anchors[k] = b.x;
            self.reach[k] = b.s * (r + self.skin);
        }
        for (k, b) in bodies.iter().enumerate() {
            self.collect(k, b.cell as usize, false);
        }
    }

    /// Fills body `i`'s neighbour list from the anchors in the 3 × 3 cells
    /// about its own, `cell`; with `both`, also adds `i` to each
    /// neighbour's list.
    fn collect(&mut self, i: usize, cell: usize, both: bool) {
        let a = self.anchors[i];
        let ri = self.reach[i];
        let Neighbours { grid, members, lists, anchors, reach, .. } = self;
        grid.around(cell, |cell, code| {
            let sh = grid.shift(code);
            let (o0, o1) = (sh[0] - a[0], sh[1] - a[1]);
            for &j in members.get(cell) {
                if j as usize == i {
                    continue;
                }
                let aj = anchors[j as usize];
                let (d0, d1) = (aj[0] + o0, aj[1] + o1);
                let sum = ri + reach[j as usize];
                if d0 * d0 + d1 * d1 < sum * sum {
                    lists.push(i, j | code << INDEX_BITS);
                    if both {
                        lists.push(j as usize, i as u32 | (8 - code) << INDEX_BITS);
                    }
                }
            }
        });
    }

    /// Takes body `i` out of its neighbours' lists and empties its own.
    pub fn detach(&mut self, i: usize) {
        for k in 0..self.lists.get(i).len() {
            let e = self.lists.get(i)[k];
            let j = (e & INDEX_MASK) as usize;
            let back = self.entry_of(j, mirrored(i, e));
            self.lists.swap_remove(j, back as u32);
        }
        self.lists.clear(i);
    }

    /// Anchors the detached body `i` of `bodies` at `centre` (in the
    /// frame) with reach `reach`, and collects its neighbours afresh
    /// (adding it to theirs).
    pub fn attach(&mut self, bodies: &mut [Body], i: usize, centre: [f64; 2], reach: f64) {
        let (old, slot) = (bodies[i].cell as usize, bodies[i].slot);
        let new = self.grid.cell_of(centre);
        if new != old {
            if let Some(moved) = self.members.swap_remove(old, slot) {
                bodies[moved as usize].slot = slot;
            }
            bodies[i].slot = self.members.push(new, i as u32);
            bodies[i].cell = new as u32;
        }
        self.anchors[i] = centre;
        self.reach[i] = reach;
        self.collect(i, new, true);
    }

    /// Reach radius of a body of size factor `s` anchored at base radius `r`.
    #[inline]
    pub fn reach_for(&self, s: f64, r: f64) -> f64 {
        s * (r + self.skin)
    }

    /// The place of entry `e` in body `i`'s neighbour list (which holds it).
    #[inline]
    pub fn entry_of(&self, i: usize, e: u32) -> usize {
        let at = self.lists.get(i).iter().position(|&x| x == e);
        debug_assert!(at.is_some(), "neighbour lists are symmetric");
        at.unwrap_or(0)
    }

    /// Swaps entries 0 and `k` of body `i`'s neighbour list.
    #[inline]
    pub fn move_to_front(&mut self, i: usize, k: usize) {
        self.lists.row_mut(i).swap(0, k);
    }

    /// The bodies anchored in cell `c` (for checks).
    #[cfg(test)]
    pub fn members(&self, c: usize) -> &[u32] {
        self.members.get(c)
    }
}
