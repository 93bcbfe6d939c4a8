//! The cell grid over a container's frame, shared by the neighbour lists
//! of the dynamics and the contact and grain searches of the analysis.
//!
//! The frame is cut into `m[0] × m[1]` cells along its two directions,
//! each at least a cut-off wide, so that two points closer than the
//! cut-off lie in the same or adjacent cells (through a periodic side,
//! adjacent with an image shift).

use crate::container::Frame;
use crate::lists::Lists;

/// Image codes: code `(s0 + 1) + 3 (s1 + 1)` stands for a shift by
/// `s0, s1 ∈ {−1, 0, 1}` periods along the two frame directions; code 4
/// is no shift, and `8 − code` the opposite one. Codes 9–15 are unused, so
/// that any four-bit field indexes the shift table.
pub(crate) const IMAGE_CODES: usize = 16;

/// Largest number of cells along a frame direction of the grids of the
/// one-off searches (contacts, grains).
pub(crate) const SEARCH_CELLS_PER_AXIS: usize = 4096;

/// A cell grid over a frame: cell numbers, the 3 × 3 cells about a cell
/// with their image shifts.
#[derive(Clone, Debug)]
pub(crate) struct CellGrid {
    frame: Frame,
    /// Inverse basis of the frame (see [`Frame::inverse`]).
    inv: [[f64; 2]; 2],
    /// Cells along each frame direction.
    m: [usize; 2],
    /// Per axis, for cell coordinate `c`, entries `c .. c + 3` give the
    /// neighbour cells `c − 1, c, c + 1`: (index along the axis, image
    /// shift in periods + 1), index `u32::MAX` past a hard wall.
    wraps: [Vec<(u32, u32)>; 2],
    /// Lattice vector of each image code.
    shifts: [[f64; 2]; IMAGE_CODES],
}

impl CellGrid {
    /// The grid over `frame` with cells at least `cutoff` wide, at most
    /// `max_per_axis` along each direction.
    pub fn new(frame: Frame, cutoff: f64, max_per_axis: usize) -> CellGrid {
        let m = [
            ((frame.width(0) / cutoff).floor() as usize).clamp(1, max_per_axis),
            ((frame.width(1) / cutoff).floor() as usize).clamp(1, max_per_axis),
        ];
        let [a0, a1] = frame.basis;
        let shifts = std::array::from_fn(|code| {
            let (s0, s1) = ((code % 3) as f64 - 1.0, (code / 3) as f64 - 1.0);
            if code < 9 { [s0 * a0[0] + s1 * a1[0], s0 * a0[1] + s1 * a1[1]] } else { [0.0; 2] }
        });
        CellGrid {
            frame,
            inv: frame.inverse(),
            m,
            wraps: [wrap_table(m[0], frame.periodic[0]), wrap_table(m[1], frame.periodic[1])],
            shifts,
        }
    }

    /// Cells along each frame direction.
    pub fn dims(&self) -> [usize; 2] {
        self.m
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.m[0] * self.m[1]
    }

    /// The cell holding point `p` (points outside the frame go to the
    /// nearest border cell).
    #[inline]
    pub fn cell_of(&self, p: [f64; 2]) -> usize {
        let q = [p[0] - self.frame.origin[0], p[1] - self.frame.origin[1]];
        let mut c = [0usize; 2];
        for k in 0..2 {
            let f = self.inv[k][0] * q[0] + self.inv[k][1] * q[1];
            c[k] = ((f * self.m[k] as f64).floor().max(0.0) as usize).min(self.m[k] - 1);
        }
        c[1] * self.m[0] + c[0]
    }

    /// Lattice vector of image code `code`.
    #[inline]
    pub fn shift(&self, code: u32) -> &[f64; 2] {
        &self.shifts[code as usize]
    }

    /// Calls `f(cell, code)` for each of the (up to) 3 × 3 cells about
    /// `cell`, row by row, with the image code of the shift that brings
    /// that cell next to `cell`; cells past a hard wall are left out.
    #[inline]
    pub fn around(&self, cell: usize, mut f: impl FnMut(usize, u32)) {
        let mx = self.m[0];
        let (cx, cy) = (cell % mx, cell / mx);
        for &(ny, oy) in &self.wraps[1][cy..cy + 3] {
            if ny == u32::MAX {
                continue;
            }
            for &(nx, ox) in &self.wraps[0][cx..cx + 3] {
                if nx == u32::MAX {
                    continue;
                }
                f(ny as usize * mx + nx as usize, ox + 3 * oy);
            }
        }
    }

    /// The indices of `points` listed by cell, in index order within a cell.
    pub fn members(&self, points: &[[f64; 2]]) -> (Vec<u32>, Lists) {
        let cells: Vec<u32> = points.iter().map(|p| self.cell_of(*p) as u32).collect();
        let mut lists = Lists::new(self.len(), 8);
        for (i, &c) in cells.iter().enumerate() {
            lists.push(c as usize, i as u32);
        }
        (cells, lists)
    }
}

/// The neighbour table of one axis of `count` cells (see `CellGrid::wraps`).
fn wrap_table(count: usize, periodic: bool) -> Vec<(u32, u32)> {
    (-1..=count as i64)
        .map(|n| {
            if (0..count as i64).contains(&n) {
                (n as u32, 1)
            } else if !periodic {
                (u32::MAX, 1)
            } else if n < 0 {
                ((n + count as i64) as u32, 0)
            } else {
                ((n - count as i64) as u32, 2)
            }
        })
        .collect()
}
