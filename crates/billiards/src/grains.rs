//! Grains: crystalline clusters of one lattice orientation.
//!
//! Each disk's local bond-orientational order `ψ6` over its near
//! neighbours; disks with `|ψ6|` near 1 are crystalline, and neighbouring
//! crystalline disks of nearly the same lattice orientation `arg ψ6 / 6`
//! form a grain.

use crate::cells::{CellGrid, SEARCH_CELLS_PER_AXIS};
use crate::container::Container;
use crate::packing::{Disk, Packing};

/// Neighbour cut-off of the bond-orientational order, in units of the
/// contact distance `r_i + r_j`. The six first neighbours of a hexagonal
/// crystal sit at 1 (a few percent more in a strained jammed grain, up to
/// about 1.2 across a rattler's cage), its second shell at √3 ≈ 1.73: 1.3
/// takes the whole first shell and nothing of the second.
pub const NEIGHBOUR_CUTOFF: f64 = 1.3;

/// Fewest neighbours of a crystalline disk. With fewer, `|ψ6|` says little
/// (a single neighbour always gives 1); a disk beside a vacancy keeps five
/// neighbours, one between two vacancies four.
pub const CRYSTAL_MIN_NEIGHBOURS: usize = 4;

/// `|ψ6|` above which a disk is crystalline. Bonds tilted at random by δ
/// (radians, r.m.s.) lower `|ψ6|` by about 18δ², so a disk inside a grain
/// strained by a few percent keeps `|ψ6| ≳ 0.95`; a disk on a grain
/// boundary sees two orientations and drops below. At 0.8 the disks of
/// strained boundaries still pass and bridge grains of different
/// orientation (in a 2000-disk torus packing at E = 100 two grains of 578
/// and 461 disks merged); `k` neighbours at random angles reach 0.9 with
/// probability about exp(−0.81 k), 2 % for k = 5.
pub const CRYSTAL_PSI6: f64 = 0.9;

/// Largest misorientation, in degrees, of two neighbouring crystalline
/// disks of one grain (orientations `arg ψ6 / 6`, compared modulo 60°).
/// Neighbours inside a jammed grain agree to about a degree; the
/// misorientations of distinct grains are spread over 0–30°, so 5° splits
/// all but the lowest-angle boundaries.
pub const GRAIN_ANGLE_DEG: f64 = 5.0;

/// Fewest disks a grain is counted with: more than one disk and its first
/// shell (7), so that isolated hexagonal patches of a disordered packing
/// do not count as grains.
pub const MIN_GRAIN: usize = 10;

/// The thresholds of the grain analysis; the default is the constants above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrainThresholds {
    /// Neighbour cut-off in contact distances ([`NEIGHBOUR_CUTOFF`]).
    pub neighbour_cutoff: f64,
    /// Fewest neighbours of a crystalline disk ([`CRYSTAL_MIN_NEIGHBOURS`]).
    pub min_neighbours: usize,
    /// `|ψ6|` a crystalline disk exceeds ([`CRYSTAL_PSI6`]).
    pub psi6: f64,
    /// Largest misorientation within a grain, degrees ([`GRAIN_ANGLE_DEG`]).
    pub angle_deg: f64,
    /// Fewest disks of a counted grain ([`MIN_GRAIN`]).
    pub min_grain: usize,
}

impl Default for GrainThresholds {
    fn default() -> GrainThresholds {
        GrainThresholds {
            neighbour_cutoff: NEIGHBOUR_CUTOFF,
            min_neighbours: CRYSTAL_MIN_NEIGHBOURS,
            psi6: CRYSTAL_PSI6,
            angle_deg: GRAIN_ANGLE_DEG,
            min_grain: MIN_GRAIN,
        }
    }
}

/// Local hexagonal order and the grains of a set of disks (see [`find_grains`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Grains {
    /// The thresholds used.
    pub thresholds: GrainThresholds,
    /// Per disk: `ψ6 = (1/k) Σ exp(6iθ)` over the directions θ to its `k`
    /// neighbours (centres closer than the cut-off times the contact
    /// distance, periodic images included), as (real, imaginary); zero
    /// without neighbours.
    pub psi6: Vec<[f64; 2]>,
    /// Per disk: number of neighbours.
    pub neighbours: Vec<usize>,
    /// Per disk: enough neighbours and `|ψ6|` above the threshold.
    pub crystalline: Vec<bool>,
    /// Per disk: its grain (an index into `sizes`), if it belongs to one
    /// that is counted (at least `min_grain` disks).
    pub grain: Vec<Option<usize>>,
    /// Sizes (disk counts) of the counted grains, largest first.
    pub sizes: Vec<usize>,
}

impl Grains {
    /// Fraction of the disks that are crystalline.
    pub fn crystalline_fraction(&self) -> f64 {
        let n = self.crystalline.len();
        if n == 0 { 0.0 } else { self.crystalline.iter().filter(|&&c| c).count() as f64 / n as f64 }
    }

    /// Mean size of the counted grains (0 without any).
    pub fn mean_size(&self) -> f64 {
        if self.sizes.is_empty() {
            0.0
        } else {
            self.sizes.iter().sum::<usize>() as f64 / self.sizes.len() as f64
        }
    }

    /// Size of the largest grain (0 without any).
    pub fn largest(&self) -> usize {
        self.sizes.first().copied().unwrap_or(0)
    }

    /// The largest grain as a fraction of all disks.
    pub fn largest_fraction(&self) -> f64 {
        let n = self.crystalline.len();
        if n == 0 { 0.0 } else { self.largest() as f64 / n as f64 }
    }

    /// Lattice orientation of disk `i`, `arg ψ6 / 6`, in radians in (−π/6, π/6].
    pub fn orientation(&self, i: usize) -> f64 {
        let [re, im] = self.psi6[i];
        im.atan2(re) / 6.0
    }
}

/// Bond-orientational order `ψ6` of every disk and the grains: connected
/// clusters of neighbouring crystalline disks whose orientations agree
/// within `thresholds.angle_deg` (union–find over the neighbour pairs).
/// Positions may be anywhere in the periodic directions (they are wrapped
/// into the frame); neighbours are found through every periodic image.
pub fn find_grains(container: Container, disks: &[Disk], thresholds: GrainThresholds) -> Grains {
    let GrainThresholds { neighbour_cutoff, min_neighbours, psi6, angle_deg, min_grain } = thresholds;
    let n = disks.len();
    let frame = container.frame();
    let pos: Vec<[f64; 2]> = disks.iter().map(|d| frame.wrap([d.x, d.y])).collect();
    let r_max = disks.iter().map(|d| d.r).fold(0.0, f64::max);
    let mut psi = vec![[0.0; 2]; n];
    let mut neighbours = vec![0usize; n];
    let mut pairs = Vec::new();
    if r_max > 0.0 {
        let grid = CellGrid::new(frame, 2.0 * neighbour_cutoff * r_max * (1.0 + 1e-9), SEARCH_CELLS_PER_AXIS);
        let (cells, members) = grid.members(&pos);
        for i in 0..n {
            grid.around(cells[i] as usize, |cell, code| {
                let shift = *grid.shift(code);
                for &j in members.get(cell) {
                    let j = j as usize;
                    if j <= i {
                        continue;
                    }
                    let (p, q) = (pos[i], pos[j]);
                    let d = [q[0] + shift[0] - p[0], q[1] + shift[1] - p[1]];
                    let reach = neighbour_cutoff * (disks[i].r + disks[j].r);
                    if d[0] * d[0] + d[1] * d[1] < reach * reach {
                        // The bond seen from j points the other way: same exp(6iθ).
                        let (s, c) = (6.0 * d[1].atan2(d[0])).sin_cos();
                        for k in [i, j] {
                            psi[k][0] += c;
                            psi[k][1] += s;
                            neighbours[k] += 1;
                        }
                        pairs.push((i, j));
                    }
                }
            });
        }
    }
    for (p, &k) in psi.iter_mut().zip(&neighbours) {
        if k > 0 {
            p[0] /= k as f64;
            p[1] /= k as f64;
        }
    }
    let crystalline: Vec<bool> =
        (0..n).map(|i| neighbours[i] >= min_neighbours && psi[i][0].hypot(psi[i][1]) > psi6).collect();
    let max_angle = angle_deg.to_radians();
    let mut sets = UnionFind::new(n);
    for &(i, j) in &pairs {
        if crystalline[i] && crystalline[j] {
            // arg(ψ6_i · conj ψ6_j) / 6: the misorientation modulo 60°.
            let [a, b] = psi[i];
            let [c, d] = psi[j];
            let misorientation = (b * c - a * d).atan2(a * c + b * d).abs() / 6.0;
            if misorientation < max_angle {
                sets.union(i, j);
            }
        }
    }
    let mut size_of_root = vec![0usize; n];
    let roots: Vec<usize> = (0..n).map(|i| sets.find(i)).collect();
    for (i, &r) in roots.iter().enumerate() {
        if crystalline[i] {
            size_of_root[r] += 1;
        }
    }
    let mut counted: Vec<usize> = (0..n).filter(|&r| size_of_root[r] >= min_grain).collect();
    counted.sort_by_key(|&r| (std::cmp::Reverse(size_of_root[r]), r));
    let mut label = vec![None; n];
    for (g, &r) in counted.iter().enumerate() {
        label[r] = Some(g);
    }
    let grain = (0..n).map(|i| if crystalline[i] { label[roots[i]] } else { None }).collect();
    let sizes = counted.iter().map(|&r| size_of_root[r]).collect();
    Grains { thresholds, psi6: psi, neighbours, crystalline, grain, sizes }
}

impl Packing {
    /// The grains of this packing at the default thresholds (see [`find_grains`]).
    pub fn grains(&self) -> Grains {
        find_grains(self.container, &self.disks, GrainThresholds::default())
    }
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n).collect(), size: vec![1; n] }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, i: usize, j: usize) {
        let (mut a, mut b) = (self.find(i), self.find(j));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Centres of the triangular lattice of spacing `a` rotated by `angle`
    /// about `origin`, kept where `keep` says.
    fn lattice(a: f64, angle: f64, origin: [f64; 2], keep: impl Fn([f64; 2]) -> bool) -> Vec<[f64; 2]> {
        let (s, c) = angle.sin_cos();
        let mut out = Vec::new();
        for i in -60i32..=60 {
            for j in -60i32..=60 {
                let u = a * (i as f64 + 0.5 * j as f64);
                let v = a * (j as f64 * 3f64.sqrt() / 2.0);
                let p = [origin[0] + c * u - s * v, origin[1] + s * u + c * v];
                if keep(p) {
                    out.push(p);
                }
            }
        }
        out
    }

    fn dist2(p: [f64; 2], q: [f64; 2]) -> f64 {
        (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
    }

    fn disks(pos: &[[f64; 2]], r: f64) -> Vec<Disk> {
        pos.iter().map(|p| Disk { x: p[0], y: p[1], r }).collect()
    }

    #[test]
    fn a_perfect_hexagonal_crystal_on_the_torus_is_one_grain() {
        let (rows, per) = (20, 16);
        let torus = Container::Torus { aspect: rows as f64 * 3f64.sqrt() / 2.0 / per as f64 };
        let pos = crate::start::hex_rows(&torus, rows, per);
        let g = find_grains(torus, &disks(&pos, 0.5 / per as f64), GrainThresholds::default());
        assert!(g.neighbours.iter().all(|&k| k == 6), "{:?}", g.neighbours);
        assert_eq!(g.crystalline_fraction(), 1.0);
        assert_eq!(g.sizes, vec![rows * per]);
        assert_eq!(g.largest_fraction(), 1.0);
        assert!(g.grain.iter().all(|&k| k == Some(0)));
    }

    #[test]
    fn the_perfect_arrangement_of_the_periodic_hexagon_is_one_grain() {
        let k = 7;
        let pos: Vec<[f64; 2]> =
            crate::start::hexagon_lattice(k).iter().map(|p| Container::Hexagon.canonical(*p)).collect();
        let g = find_grains(Container::Hexagon, &disks(&pos, 0.5 / k as f64), GrainThresholds::default());
        assert!(g.neighbours.iter().all(|&k| k == 6));
        assert_eq!(g.sizes, vec![3 * k * k]);
    }

    #[test]
    fn two_crystals_rotated_by_15_degrees_are_two_grains() {
        let a = 0.04;
        let inside = |p: [f64; 2], x0: f64, x1: f64| (x0..x1).contains(&p[0]) && (0.02..0.98).contains(&p[1]);
        let mut pos = lattice(a, 0.0, [0.5, 0.5], |p| inside(p, 0.02, 0.48));
        let left = pos.len();
        pos.extend(lattice(a, 15f64.to_radians(), [0.5, 0.5], |p| inside(p, 0.52, 0.98)));
        let g = find_grains(Container::Square, &disks(&pos, 0.45 * a), GrainThresholds::default());
        assert_eq!(g.sizes.len(), 2, "{:?}", g.sizes);
        assert!(g.sizes.iter().sum::<usize>() <= pos.len());
        assert!(g.sizes[1] as f64 > 0.8 * left as f64, "{:?} of {left}", g.sizes);
        let nearest = |q: [f64; 2]| {
            (0..pos.len()).min_by(|&i, &j| dist2(pos[i], q).total_cmp(&dist2(pos[j], q))).unwrap()
        };
        let (i, j) = (nearest([0.25, 0.5]), nearest([0.75, 0.5]));
        assert_ne!(g.grain[i].unwrap(), g.grain[j].unwrap());
        let turn = (g.orientation(j) - g.orientation(i)).to_degrees();
        assert!((turn - 15.0).abs() < 1e-6, "{turn}");
    }

    #[test]
    fn random_points_are_not_crystalline() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 2000;
        let pos: Vec<[f64; 2]> = (0..n).map(|_| [rng.random::<f64>(), rng.random::<f64>()]).collect();
        // Disks of the size of a dense packing (nominal φ = 0.85), overlapping.
        let r = (0.85 / (n as f64 * std::f64::consts::PI)).sqrt();
        let g = find_grains(Container::Torus { aspect: 1.0 }, &disks(&pos, r), GrainThresholds::default());
        assert!(g.crystalline_fraction() < 0.05, "{}", g.crystalline_fraction());
        assert!(g.sizes.is_empty(), "{:?}", g.sizes);
    }
}
