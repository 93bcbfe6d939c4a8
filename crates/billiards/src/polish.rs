//! Polishing a jammed configuration to the strict local optimum of its
//! contact network.
//!
//! Sequential linear programming (up to [`SLP_MAX_N`] disks: maximise the
//! radius subject to the linearised constraints in a shrinking trust
//! region) moves the stalled configuration along its floppy directions.
//! Then Gauss–Newton steps on "every contact gap is zero" (up to
//! [`POLISH_MAX_N`] disks), unknowns the centres and the base radius, each
//! step the minimum-norm least-squares solution by CGLS, make the contacts
//! exact.

use crate::contacts::{Contact, ContactKind, Geometry, near_constraints};
use densest_space::CONTACT_TOLERANCE;

/// Largest disk count for which the Gauss–Newton polish runs (its CGLS
/// solves cost about n² operations: a minute at n = 2000).
pub const POLISH_MAX_N: usize = 500;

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
pub(crate) fn polish(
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

/// Largest disk count for which the sequential-LP step runs.
pub const SLP_MAX_N: usize = 150;

/// Sequential linear programming: maximise the base radius subject to the
/// linearised constraints, within a box trust region of half-width `delta`
/// per coordinate. A step is kept only if the exact largest radius the new
/// centres allow is larger; otherwise the region shrinks.
pub(crate) fn slp(geo: &Geometry, pos: &[[f64; 2]], r: f64) -> (Vec<[f64; 2]>, f64) {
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
            let terms = contact_terms(c, gi, dr, rho, &vars);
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

/// Largest growth rate of the radius, per unit of the largest centre
/// motion, that the certificate tolerates as round-off.
const CERTIFY_SLACK: f64 = 1e-9;

/// Whether the contacts hold the packing: the linear program "maximise the
/// radius growth `ρ` over centre motions `|dx| ≤ 1` that open no contact
/// to first order" has optimum `ρ ≤` [`CERTIFY_SLACK`]. Only the contacts
/// constrain the motion (every other gap is open); a motion of the rattlers
/// grows nothing, so they do not spoil the certificate. `None` when the LP
/// cannot be solved.
pub(crate) fn certify(geo: &Geometry, pos: &[[f64; 2]], r: f64, contacts: &[Contact]) -> Option<bool> {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let mut lp = Problem::new(OptimizationDirection::Maximize);
    let vars: Vec<_> = (0..2 * pos.len()).map(|_| lp.add_var(0.0, (-1.0, 1.0))).collect();
    let rho = lp.add_var(1.0, (0.0, 1.0));
    for c in contacts {
        let (_, _, dr) = geo.eval(c, pos, r);
        for gi in geo.holding_directions(c, pos, r, CONTACT_TOLERANCE) {
            let terms = contact_terms(c, gi, dr, rho, &vars);
            lp.add_constraint(terms.as_slice(), ComparisonOp::Ge, 0.0);
        }
    }
    let sol = lp.solve().ok()?.into_solution().ok()?;
    Some(sol.var_value(rho) <= CERTIFY_SLACK)
}

/// The linearised row of one contact in the polishing and certificate
/// programs: `dr · ρ` plus the gap's gradient on the centres it involves
/// (both disks of a pair, the one disk of a wall).
fn contact_terms(
    c: &Contact,
    gi: [f64; 2],
    dr: f64,
    rho: microlp::Variable,
    vars: &[microlp::Variable],
) -> Vec<(microlp::Variable, f64)> {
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
    terms
}
