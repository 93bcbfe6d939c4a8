//! Contacts, rattlers and the final polishing of a jammed configuration.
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

/// All pairs and walls within relative gap [`NEAR`], found with a cell grid.
fn near_constraints(geo: &Geometry, pos: &[[f64; 2]], r: f64) -> Vec<Contact> {
    let n = pos.len();
    let frame = &geo.frame;
    let s_max = geo.s.iter().cloned().fold(1.0, f64::max);
    let cutoff = 2.0 * s_max * r * (1.0 + NEAR) * (1.0 + 1e-9);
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
    let mut cells = vec![Vec::new(); m[0] * m[1]];
    let cc: Vec<[usize; 2]> = pos.iter().map(|p| cell_of(*p)).collect();
    for (i, c) in cc.iter().enumerate() {
        cells[c[1] * m[0] + c[0]].push(i);
    }
    let mut out = Vec::new();
    for i in 0..n {
        let [cx, cy] = cc[i];
        for oy in -1i64..=1 {
            let (ny, sy) = match wrap_index(cy as i64 + oy, m[1], frame.periodic[1]) {
                Some(v) => v,
                None => continue,
            };
            for ox in -1i64..=1 {
                let (nx, sx) = match wrap_index(cx as i64 + ox, m[0], frame.periodic[0]) {
                    Some(v) => v,
                    None => continue,
                };
                let shift = [
                    sx * frame.basis[0][0] + sy * frame.basis[1][0],
                    sx * frame.basis[0][1] + sy * frame.basis[1][1],
                ];
                for &j in &cells[ny * m[0] + nx] {
                    if j <= i {
                        continue;
                    }
                    let c = Contact { i, kind: ContactKind::Pair { j, shift }, gap: 0.0 };
                    let g = geo.rel_gap(&c, pos, r);
                    if g < NEAR {
                        out.push(Contact { gap: g, ..c });
                    }
                }
            }
        }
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
}
