//! Contacts, rattlers and the final polishing of a jammed configuration;
//! the grains (crystalline clusters of one lattice orientation) of a packing.
//!
//! *Constraints* are the pairs (with their periodic image) and disk–wall
//! couples that are close enough to matter. Their gaps are measured relative
//! to the contact distance (the sum of the two diameters' halves for a pair,
//! the diameter for a wall), so the paper's `d(1 + 1e-12)` criterion is a
//! relative gap of `1e-12`.
//!
//! Polishing (up to [`SLP_MAX_N`] disks): sequential linear programming
//! (maximise the radius subject to the linearised constraints in a shrinking
//! trust region) moves the stalled configuration along its floppy directions
//! to the strict local optimum. Then the contacts of the event-driven end state are the constraints
//! below the largest jump of the (log) gap distribution. Gauss–Newton steps
//! on "every contact gap is zero", unknowns the centres and the base radius,
//! each step the minimum-norm least-squares solution by CGLS, make those
//! contacts exact. The result is accepted only if no other constraint then
//! overlaps and the radius did not shrink; either way the final radius is the
//! largest at which the final centres do not overlap, so the reported density
//! is always that of a valid packing.
//!
//! Grains ([`find_grains`], [`Packing::grains`]): each disk's local
//! bond-orientational order `ψ6` over its near neighbours; disks with
//! `|ψ6|` near 1 are crystalline, and neighbouring crystalline disks of
//! nearly the same lattice orientation `arg ψ6 / 6` form a grain.

use crate::container::{Container, Frame};
use crate::{Disk, Packing, StopReason};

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
const NEAR: f64 = 0.05;
/// Contact tolerance after a successful polish (the paper's criterion).
pub const CONTACT_TOL: f64 = 1e-12;

struct Geometry<'a> {
    container: Container,
    frame: Frame,
    walls: Vec<crate::Wall>,
    s: &'a [f64],
}

impl Geometry<'_> {
    /// Gap in length units, its gradient for `x_i` (and `x_j`), and its
    /// derivative in the base radius.
    fn eval(&self, c: &Contact, pos: &[[f64; 2]], r: f64) -> (f64, [f64; 2], f64) {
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

    fn scale(&self, c: &Contact) -> f64 {
        match c.kind {
            ContactKind::Pair { j, .. } => self.s[c.i] + self.s[j],
            _ => 2.0 * self.s[c.i],
        }
    }

    fn rel_gap(&self, c: &Contact, pos: &[[f64; 2]], r: f64) -> f64 {
        self.eval(c, pos, r).0 / (self.scale(c) * r)
    }

    /// Largest radius at which constraint `c` is not violated.
    fn max_r(&self, c: &Contact, pos: &[[f64; 2]]) -> f64 {
        let (g0, _, dr) = self.eval(c, pos, 0.0);
        g0 / -dr
    }
}

/// A cell grid over a container's frame for finding the pairs of centres
/// (with their periodic images) closer than a cut-off.
struct CellGrid<'a> {
    frame: Frame,
    pos: &'a [[f64; 2]],
    /// Cells along each frame direction.
    m: [usize; 2],
    /// Cell of each centre.
    cell: Vec<[usize; 2]>,
    /// Centres per cell, row by row.
    members: Vec<Vec<usize>>,
}

impl<'a> CellGrid<'a> {
    /// Grid for centres `pos` (inside the frame) with cells at least `cutoff` wide.
    fn new(frame: Frame, pos: &'a [[f64; 2]], cutoff: f64) -> CellGrid<'a> {
        let inv = frame.inverse();
        let m = [
            ((frame.width(0) / cutoff).floor() as usize).clamp(1, 4096),
            ((frame.width(1) / cutoff).floor() as usize).clamp(1, 4096),
        ];
        let cell_of = |p: [f64; 2]| {
            let q = [p[0] - frame.origin[0], p[1] - frame.origin[1]];
            let mut c = [0usize; 2];
            for k in 0..2 {
                let f = inv[k][0] * q[0] + inv[k][1] * q[1];
                c[k] = ((f * m[k] as f64).floor().max(0.0) as usize).min(m[k] - 1);
            }
            c
        };
        let cell: Vec<[usize; 2]> = pos.iter().map(|p| cell_of(*p)).collect();
        let mut members = vec![Vec::new(); m[0] * m[1]];
        for (i, c) in cell.iter().enumerate() {
            members[c[1] * m[0] + c[0]].push(i);
        }
        CellGrid { frame, pos, m, cell, members }
    }

    /// Calls `f(j, shift)` for every centre `j > i` in the cells around
    /// centre `i`'s, with the lattice vector `shift` that brings that image
    /// of `j` next to `i`. Every image closer than the cut-off is visited
    /// exactly once.
    fn candidates(&self, i: usize, mut f: impl FnMut(usize, [f64; 2])) {
        let frame = &self.frame;
        let [cx, cy] = self.cell[i];
        for oy in -1i64..=1 {
            let Some((ny, sy)) = wrap_index(cy as i64 + oy, self.m[1], frame.periodic[1]) else {
                continue;
            };
            for ox in -1i64..=1 {
                let Some((nx, sx)) = wrap_index(cx as i64 + ox, self.m[0], frame.periodic[0]) else {
                    continue;
                };
                let shift = [
                    sx * frame.basis[0][0] + sy * frame.basis[1][0],
                    sx * frame.basis[0][1] + sy * frame.basis[1][1],
                ];
                for &j in &self.members[ny * self.m[0] + nx] {
                    if j > i {
                        f(j, shift);
                    }
                }
            }
        }
    }

    /// Displacement from centre `i` to the image of centre `j` shifted by `shift`.
    fn displacement(&self, i: usize, j: usize, shift: [f64; 2]) -> [f64; 2] {
        let (p, q) = (self.pos[i], self.pos[j]);
        [q[0] + shift[0] - p[0], q[1] + shift[1] - p[1]]
    }
}

/// All pairs and walls within relative gap [`NEAR`], found with a cell grid.
fn near_constraints(geo: &Geometry, pos: &[[f64; 2]], r: f64) -> Vec<Contact> {
    let s_max = geo.s.iter().cloned().fold(1.0, f64::max);
    let cutoff = 2.0 * s_max * r * (1.0 + NEAR) * (1.0 + 1e-9);
    let grid = CellGrid::new(geo.frame, pos, cutoff);
    let mut out = Vec::new();
    for i in 0..pos.len() {
        grid.candidates(i, |j, shift| {
            let c = Contact { i, kind: ContactKind::Pair { j, shift }, gap: 0.0 };
            let g = geo.rel_gap(&c, pos, r);
            if g < NEAR {
                out.push(Contact { gap: g, ..c });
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

fn wrap_index(c: i64, m: usize, periodic: bool) -> Option<(usize, f64)> {
    if c < 0 {
        periodic.then_some(((c + m as i64) as usize, -1.0))
    } else if c >= m as i64 {
        periodic.then_some(((c - m as i64) as usize, 1.0))
    } else {
        Some((c as usize, 0.0))
    }
}

/// Largest disk count for which the Gauss–Newton polish runs (its CGLS
/// solves cost about n² operations: a minute at n = 2000).
pub const POLISH_MAX_N: usize = 500;

/// An unpolished packing's rattlers: disks that received less than this
/// fraction of the mean normal momentum in the last window of collisions.
const RATTLER_LOAD: f64 = 0.01;

/// Loosest contact tolerance an unpolished packing may be analysed with.
const MAX_RESOLUTION: f64 = 1e-6;

/// Candidate contact thresholds, best first: the geometric middles of the
/// largest jumps (factor at least 30) in the sorted relative gaps below
/// 1e-4. Gaps below 1e-14 (round-off) count as 1e-14.
fn contact_thresholds(gaps: &[f64]) -> Vec<f64> {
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

/// Sparse Jacobian row: entries for `x_i`, optionally `x_j`, and `R`.
struct Row {
    i: usize,
    j: Option<usize>,
    gi: [f64; 2],
    dr: f64,
}

fn apply(rows: &[Row], v: &[f64], out: &mut [f64]) {
    let rcol = v.len() - 1;
    for (k, row) in rows.iter().enumerate() {
        let mut s = row.dr * v[rcol];
        match row.j {
            Some(j) => {
                s += row.gi[0] * (v[2 * j] - v[2 * row.i]) + row.gi[1] * (v[2 * j + 1] - v[2 * row.i + 1]);
            }
            None => s += row.gi[0] * v[2 * row.i] + row.gi[1] * v[2 * row.i + 1],
        }
        out[k] = s;
    }
}

fn apply_t(rows: &[Row], w: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|x| *x = 0.0);
    let rcol = out.len() - 1;
    for (row, &wk) in rows.iter().zip(w) {
        out[rcol] += row.dr * wk;
        match row.j {
            Some(j) => {
                out[2 * j] += row.gi[0] * wk;
                out[2 * j + 1] += row.gi[1] * wk;
                out[2 * row.i] -= row.gi[0] * wk;
                out[2 * row.i + 1] -= row.gi[1] * wk;
            }
            None => {
                out[2 * row.i] += row.gi[0] * wk;
                out[2 * row.i + 1] += row.gi[1] * wk;
            }
        }
    }
}

/// Minimum-norm least-squares solution of `J x = b` by CGLS.
fn cgls(rows: &[Row], b: &[f64], unknowns: usize) -> Vec<f64> {
    let mut x = vec![0.0; unknowns];
    let mut r = b.to_vec();
    let mut s = vec![0.0; unknowns];
    apply_t(rows, &r, &mut s);
    let mut p = s.clone();
    let mut gamma: f64 = s.iter().map(|v| v * v).sum();
    let gamma0 = gamma;
    let mut q = vec![0.0; rows.len()];
    let max_iter = 20 * unknowns + 200;
    for _ in 0..max_iter {
        if gamma <= gamma0 * 1e-30 || gamma == 0.0 {
            break;
        }
        apply(rows, &p, &mut q);
        let qq: f64 = q.iter().map(|v| v * v).sum();
        if qq == 0.0 {
            break;
        }
        let alpha = gamma / qq;
        x.iter_mut().zip(&p).for_each(|(x, p)| *x += alpha * p);
        r.iter_mut().zip(&q).for_each(|(r, q)| *r -= alpha * q);
        apply_t(rows, &r, &mut s);
        let g_new: f64 = s.iter().map(|v| v * v).sum();
        let beta = g_new / gamma;
        gamma = g_new;
        p.iter_mut().zip(&s).for_each(|(p, s)| *p = s + beta * *p);
    }
    x
}

/// Gauss–Newton on the contact set; returns polished centres and radius.
fn polish(
    geo: &Geometry,
    pos: &[[f64; 2]],
    r: f64,
    near: &[Contact],
    tol: f64,
) -> Option<(Vec<[f64; 2]>, f64)> {
    let n = pos.len();
    let mut active: Vec<Contact> = near.iter().filter(|c| c.gap < tol).cloned().collect();
    let mut p = pos.to_vec();
    let mut rr = r;
    for _round in 0..6 {
        let mut converged = false;
        for _it in 0..12 {
            let mut rows = Vec::with_capacity(active.len());
            let mut rhs = Vec::with_capacity(active.len());
            let mut worst: f64 = 0.0;
            for c in &active {
                let (gap, gi, dr) = geo.eval(c, &p, rr);
                worst = worst.max(gap.abs() / (geo.scale(c) * rr));
                let j = match c.kind {
                    ContactKind::Pair { j, .. } => Some(j),
                    _ => None,
                };
                rows.push(Row { i: c.i, j, gi, dr });
                rhs.push(-gap);
            }
            converged = worst < 1e-14;
            if worst < 1e-15 {
                break;
            }
            let dx = cgls(&rows, &rhs, 2 * n + 1);
            for (k, q) in p.iter_mut().enumerate() {
                q[0] += dx[2 * k];
                q[1] += dx[2 * k + 1];
            }
            rr += dx[2 * n];
            if !(rr.is_finite() && rr > 0.0) {
                return None;
            }
        }
        if !converged {
            return None;
        }
        // Any other constraint now overlapping joins the contacts.
        let mut added = false;
        for c in near {
            if geo.rel_gap(c, &p, rr) < -1e-13 && !active.iter().any(|a| a.i == c.i && a.kind == c.kind) {
                active.push(*c);
                added = true;
            }
        }
        if !added {
            return Some((p, rr));
        }
    }
    None
}

/// Contacts at relative tolerance `tol`, rattlers, and the final radius, of
/// the centres `pos` (sizes `s`) in `container`.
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
    let geo = Geometry { container, frame: container.frame(), walls: container.walls(), s };
    let near = near_constraints(&geo, pos, r);
    let contacts: Vec<Contact> = near.iter().filter(|c| c.gap <= tol).cloned().collect();
    let rattlers = rattlers(&geo, pos, &contacts);
    let min_gap = near.iter().filter(|c| c.gap > tol).map(|c| c.gap).fold(NEAR, f64::min);
    (contacts, rattlers, min_gap)
}

fn rattlers(geo: &Geometry, pos: &[[f64; 2]], contacts: &[Contact]) -> Vec<usize> {
    let n = pos.len();
    // Direction from each disk to what it touches.
    let mut dirs: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for c in contacts {
        let (_, gi, _) = geo.eval(c, pos, 1.0);
        match c.kind {
            ContactKind::Pair { j, .. } => {
                dirs[c.i].push((j, gi[1].atan2(gi[0])));
                dirs[j].push((c.i, (-gi[1]).atan2(-gi[0])));
            }
            _ => dirs[c.i].push((usize::MAX, (-gi[1]).atan2(-gi[0]))),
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

/// Largest disk count for which the sequential-LP step runs.
pub const SLP_MAX_N: usize = 150;

/// Sequential linear programming: maximise the base radius subject to the
/// linearised constraints, within a box trust region of half-width `delta`
/// per coordinate. A step is kept only if the exact largest radius the new
/// centres allow is larger; otherwise the region shrinks.
fn slp(geo: &Geometry, pos: &[[f64; 2]], r: f64) -> (Vec<[f64; 2]>, f64) {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let n = pos.len();
    let mut p = pos.to_vec();
    let mut near = near_constraints(geo, &p, r);
    let valid_r =
        |near: &[Contact], q: &[[f64; 2]]| near.iter().map(|c| geo.max_r(c, q)).fold(f64::INFINITY, f64::min);
    let mut rr = valid_r(&near, &p).min(r);
    let mut delta = 1e-3 * rr;
    for _ in 0..80 {
        if delta < 1e-14 * rr {
            break;
        }
        let mut lp = Problem::new(OptimizationDirection::Maximize);
        let vars: Vec<_> = (0..2 * n).map(|_| lp.add_var(0.0, (-1.0, 1.0))).collect();
        let rho = lp.add_var(1.0, (-1.0, 1.0));
        for c in &near {
            let (gap, gi, dr) = geo.eval(c, &p, rr);
            // Only constraints the step can reach.
            if gap > 4.0 * delta * (1.0 + geo.scale(c)) {
                continue;
            }
            let mut terms = vec![(rho, dr)];
            match c.kind {
                ContactKind::Pair { j, .. } => {
                    terms.push((vars[2 * j], gi[0]));
                    terms.push((vars[2 * j + 1], gi[1]));
                    terms.push((vars[2 * c.i], -gi[0]));
                    terms.push((vars[2 * c.i + 1], -gi[1]));
                }
                _ => {
                    terms.push((vars[2 * c.i], gi[0]));
                    terms.push((vars[2 * c.i + 1], gi[1]));
                }
            }
            lp.add_constraint(terms.as_slice(), ComparisonOp::Ge, -gap.max(0.0) / delta);
        }
        let sol = match lp.solve().ok().and_then(|o| o.into_solution().ok()) {
            Some(s) => s,
            None => {
                delta *= 0.25;
                continue;
            }
        };
        let q: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                [
                    p[k][0] + delta * sol.var_value(vars[2 * k]),
                    p[k][1] + delta * sol.var_value(vars[2 * k + 1]),
                ]
            })
            .collect();
        let predicted = delta * sol.var_value(rho);
        let new_r = valid_r(&near, &q);
        if new_r > rr {
            let gain = new_r - rr;
            p = q;
            rr = new_r;
            near = near_constraints(geo, &p, rr);
            rr = rr.min(valid_r(&near, &p));
            if gain > 0.5 * predicted {
                // At most 1% of a radius per step: no constraint beyond NEAR can be reached.
                delta = (2.0 * delta).min(0.01 * rr);
            } else if gain < 0.1 * predicted {
                delta *= 0.5;
            }
            if gain < 1e-16 * rr {
                break;
            }
        } else {
            delta *= 0.25;
        }
    }
    (p, rr)
}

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
        let grid = CellGrid::new(frame, &pos, 2.0 * neighbour_cutoff * r_max * (1.0 + 1e-9));
        for i in 0..n {
            grid.candidates(i, |j, shift| {
                let d = grid.displacement(i, j, shift);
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

/// What the event-driven run hands to the analysis besides the centres.
pub(crate) struct EndState<'a> {
    /// Base radius when the dynamics stopped.
    pub r: f64,
    /// Relative gap the dynamics resolves (a multiple of `1/Z`).
    pub resolution: f64,
    /// Per disk: momentum received in the last window, if known.
    pub load: Option<&'a [f64]>,
    /// Collisions processed.
    pub collisions: u64,
    /// Why the dynamics stopped.
    pub stop: StopReason,
}

/// Polishes (if asked), identifies contacts and rattlers, builds the result.
pub(crate) fn finish_packing(
    container: Container,
    pos: Vec<[f64; 2]>,
    s: Vec<f64>,
    end: EndState,
    do_polish: bool,
) -> Packing {
    let EndState { r: r_dyn, resolution, load, collisions, stop } = end;
    let geo = Geometry { container, frame: container.frame(), walls: container.walls(), s: &s };
    let phi_scale = std::f64::consts::PI * s.iter().map(|x| x * x).sum::<f64>() / container.area();
    let r_dynamics = r_dyn;
    let (pos, r_dyn) =
        if do_polish && pos.len() <= SLP_MAX_N { slp(&geo, &pos, r_dyn) } else { (pos, r_dyn) };
    let near = near_constraints(&geo, &pos, r_dyn);
    let thresholds = contact_thresholds(&near.iter().map(|c| c.gap).collect::<Vec<_>>());
    let threshold = thresholds.first().copied();
    let mut final_pos = pos.clone();
    let mut polished = false;
    if do_polish && pos.len() <= POLISH_MAX_N {
        // Try the three most convincing contact sets; keep the densest valid result.
        let mut best_r = r_dyn * (1.0 - 1e-12);
        for &t in thresholds.iter().take(3) {
            if let Some((p, rr)) = polish(&geo, &pos, r_dyn, &near, t) {
                let r_valid = near.iter().map(|c| geo.max_r(c, &p)).fold(rr, f64::min);
                if r_valid >= best_r && r_valid <= r_dyn * (1.0 + 1e-4) {
                    best_r = r_valid;
                    final_pos = p;
                    polished = true;
                }
            }
        }
    }
    // The largest radius these centres allow (every constraint beyond NEAR is far).
    let mut r_final = if polished { f64::INFINITY } else { r_dyn };
    for c in &near {
        r_final = r_final.min(geo.max_r(c, &final_pos));
    }
    if !r_final.is_finite() {
        r_final = r_dyn;
    }
    // Unpolished: contacts are the gaps below the clear jump of the gap
    // distribution if there is one, else below the resolution of the
    // dynamics (a multiple of its distance to jamming).
    let tol = if polished {
        CONTACT_TOL
    } else {
        threshold.unwrap_or(resolution).clamp(CONTACT_TOL, MAX_RESOLUTION)
    };
    let (contacts, mut rattlers, min_gap) = analyse(container, &final_pos, &s, r_final, tol);
    if let (false, Some(load)) = (polished, load) {
        // Not jammed to the paper's precision: the dynamics itself says who
        // is held. Disks of the stressed network take part in the collisions
        // that carry the pressure; a rattler only hits its cage now and then.
        let mean = load.iter().sum::<f64>() / load.len().max(1) as f64;
        if mean > 0.0 {
            rattlers = (0..load.len()).filter(|&i| load[i] < RATTLER_LOAD * mean).collect();
        }
    }
    let disks = final_pos
        .iter()
        .zip(&s)
        .map(|(p, si)| {
            let q = container.canonical(*p);
            Disk { x: q[0], y: q[1], r: si * r_final }
        })
        .collect();
    Packing {
        container,
        disks,
        phi: phi_scale * r_final * r_final,
        phi_dynamics: phi_scale * r_dynamics * r_dynamics,
        contacts,
        rattlers,
        contact_tol: tol,
        min_noncontact_gap: min_gap,
        collisions,
        polished,
        stop,
    }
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
    fn polish_makes_a_slightly_loose_square_lattice_of_four_exact() {
        // Four disks in the unit square: optimum r = 1/4 at the quarter points.
        let pos = vec![[0.25 + 1e-9, 0.25], [0.75, 0.25 - 2e-9], [0.25, 0.75], [0.75 + 1e-9, 0.75 + 1e-9]];
        let s = vec![1.0; 4];
        let r = max_radius_brute(&pos);
        let p = finish_packing(
            Container::Square,
            pos,
            s,
            EndState { r, resolution: 1e-12, load: None, collisions: 0, stop: StopReason::Jammed },
            true,
        );
        assert!(p.polished);
        assert!((p.disks[0].r - 0.25).abs() < 1e-14, "{}", p.disks[0].r);
        // 4 pair contacts + 8 wall contacts, no rattlers.
        assert_eq!(p.contacts.len(), 12);
        assert!(p.rattlers.is_empty());
    }

    fn max_radius_brute(pos: &[[f64; 2]]) -> f64 {
        crate::sim::max_radius(&Container::Square, pos, &vec![1.0; pos.len()])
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
