//! The best axis direction of a spheroid on a lattice in space.
//!
//! The spheroid of aspect ratio `X` has semi-axis `X` along its symmetry
//! axis `n` and 1 across it. Its squared gauge is the quadratic form
//! `h_R(n) = ‖R‖² = |R|² + κ (R·n)²` with `κ = 1/X² − 1`, so the largest
//! scale is `√t / 2` with `t(n) = min_R h_R(n)` over nonzero lattice vectors,
//! and `φ = (π/6) X t^{3/2} / covolume`.
//!
//! `t(n)` is maximised over the sphere by branch and bound on the gnomonic
//! cube map. Each cell gets the exact value at its centre (from an exact
//! enumeration of the lattice vectors in the ellipsoid `h_R(n) ≤ T`) and an
//! exact upper bound: over a spherical cap of radius δ about the centre, the
//! largest `h_R` comes from the extreme angle between `n` and `±R`, which is
//! known in closed form. For the cubic lattices only the fundamental domain
//! `n_x ≥ n_y ≥ n_z ≥ 0` is searched (the lattice has the full cube group).
//!
//! When a cell is small, its maximum is solved for exactly: the maximum of a
//! minimum of the `h_R` sits where one of them is at its own maximum, where
//! two tie with `n` in the plane of the two vectors (the Lagrange condition;
//! the tie is then a trigonometric equation solved in closed form), or where
//! three tie (two quadratic equations in two unknowns, solved by Newton's
//! method to machine precision). Each candidate is evaluated exactly.

use crate::lattice::Lattice3;
use crate::search::Heap;
use nalgebra::{Matrix3, Vector3};

/// Relative gap at which the search stops: no axis direction is better than
/// the one returned by more than this fraction of `t`.
pub const SPACE_TOLERANCE: f64 = 1e-12;

/// Relative slack of the cell bound below which a cell is solved exactly.
const REFINE_SLACK: f64 = 1e-6;

/// Cells per side of each cube face at the start.
const START_CELLS: usize = 12;

/// The densest packing of one spheroid per lattice site.
#[derive(Clone, Debug, PartialEq)]
pub struct SpacePacking {
    /// Packing fraction.
    pub phi: f64,
    /// Unit vector along the symmetry axis (sign and, on cubic lattices, the
    /// cube symmetry chosen so that `n_x ≥ n_y ≥ n_z ≥ 0`).
    pub axis: Vector3<f64>,
    /// Largest admissible scale (the body is scaled by `scale`: semi-axes
    /// `scale·X` along the axis and `scale` across).
    pub scale: f64,
    /// Lattice vectors at which the scaled spheroids touch (both signs).
    pub contacts: Vec<Vector3<f64>>,
}

/// The search problem: lattice, aspect ratio and derived constants.
struct Problem<'a> {
    lattice: &'a Lattice3,
    x: f64,
    kappa: f64,
    /// `max(κ, X² − 1)`: relative change of any `h_R` per radian of axis tilt.
    rate: f64,
}

impl Problem<'_> {
    fn h(&self, r: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
        let d = r.dot(n);
        r.norm_squared() + self.kappa * d * d
    }

    fn form(&self, n: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::identity() + self.kappa * n * n.transpose()
    }

    /// Every lattice vector (one of `±R`) with `h_R(n) ≤ bound`, with `h_R`;
    /// returns the smallest (∞ if none).
    fn scan(&self, n: &Vector3<f64>, bound: f64, out: &mut Vec<(Vector3<f64>, f64)>) -> f64 {
        out.clear();
        let mut best = f64::INFINITY;
        self.lattice.for_each_in_ellipsoid(&self.form(n), bound, |r| {
            let h = self.h(&r, n);
            if h <= bound {
                best = best.min(h);
                out.push((r, h));
            }
        });
        best
    }

    /// The exact range of `h_R` over the cap of angular radius `delta` about `n`.
    fn cap_range(&self, r: &Vector3<f64>, n: &Vector3<f64>, delta: f64) -> (f64, f64) {
        let rr = r.norm_squared();
        let a0 = r.cross(n).norm().atan2(r.dot(n).abs());
        let near = (a0 - delta).max(0.0).cos();
        let far = (a0 + delta).min(std::f64::consts::FRAC_PI_2).cos();
        let (hn, hf) = (rr * (1.0 + self.kappa * near * near), rr * (1.0 + self.kappa * far * far));
        if self.kappa >= 0.0 { (hf, hn) } else { (hn, hf) }
    }
}

/// A square cell `[u0 ± w] × [v0 ± w]` on face `face` of the cube map.
#[derive(Clone, Copy, Debug)]
struct Cell {
    face: usize,
    u: f64,
    v: f64,
    w: f64,
    /// Upper bound of `t` on the cell.
    ub: f64,
}

/// The direction of face coordinates `(u, v)` (not normalised).
fn face_point(face: usize, u: f64, v: f64) -> Vector3<f64> {
    match face {
        0 => Vector3::new(1.0, u, v),
        1 => Vector3::new(u, 1.0, v),
        _ => Vector3::new(u, v, 1.0),
    }
}

/// The derivatives of [`face_point`] along `u` and `v`.
fn face_axes(face: usize) -> (Vector3<f64>, Vector3<f64>) {
    match face {
        0 => (Vector3::y(), Vector3::z()),
        1 => (Vector3::x(), Vector3::z()),
        _ => (Vector3::x(), Vector3::y()),
    }
}

/// Angle between two vectors, accurate also for tiny angles.
fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// Centre direction and circumscribed cap radius of a cell.
fn cell_cap(c: &Cell) -> (Vector3<f64>, f64) {
    let n0 = face_point(c.face, c.u, c.v).normalize();
    let mut delta = 0.0f64;
    for (du, dv) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
        delta = delta.max(angle(&n0, &face_point(c.face, c.u + du * c.w, c.v + dv * c.w)));
    }
    (n0, delta * (1.0 + 1e-12) + 1e-300)
}

/// Upper bound on the shortest vector's `|R|²` (not necessarily sharp).
fn shortest_squared_bound(l: &Lattice3) -> f64 {
    let b = l.basis;
    let mut best = f64::INFINITY;
    for i in 0..3 {
        best = best.min(b.column(i).norm_squared());
        for j in 0..i {
            best = best.min((b.column(i) + b.column(j)).norm_squared());
            best = best.min((b.column(i) - b.column(j)).norm_squared());
        }
    }
    best
}

/// The spheroid packing at the fixed axis direction `axis`.
pub fn spheroid_packing_at(aspect: f64, lattice: &Lattice3, axis: Vector3<f64>) -> SpacePacking {
    let p = problem(aspect, lattice);
    let n = axis.normalize();
    let mut buf = Vec::new();
    let t = p.scan(&n, root_bound(&p), &mut buf);
    finish(&p, n, t, false)
}

fn problem(aspect: f64, lattice: &Lattice3) -> Problem<'_> {
    let kappa = 1.0 / (aspect * aspect) - 1.0;
    let rate = kappa.max(aspect * aspect - 1.0).max(0.0);
    Problem { lattice, x: aspect, kappa, rate }
}

/// No `t` can exceed this: from `φ ≤ π/√18` (a lattice packing of ellipsoids
/// is an affine image of one of spheres) and from the shortest vector.
fn root_bound(p: &Problem<'_>) -> f64 {
    let det = p.lattice.covolume();
    let dens = (2f64.sqrt() * det / p.x).powf(2.0 / 3.0);
    let single = shortest_squared_bound(p.lattice) * (1.0 + p.kappa.max(0.0));
    dens.min(single) * (1.0 + 1e-9)
}

fn finish(p: &Problem<'_>, n: Vector3<f64>, t: f64, cubic: bool) -> SpacePacking {
    let mut buf = Vec::new();
    p.scan(&n, t * (1.0 + crate::plane::SHORTEST_VECTOR_TOLERANCE), &mut buf);
    let contacts = buf.iter().flat_map(|&(r, _)| [r, -r]).collect();
    let axis = if cubic {
        let mut a = [n.x.abs(), n.y.abs(), n.z.abs()];
        a.sort_by(|x, y| y.total_cmp(x));
        Vector3::new(a[0], a[1], a[2])
    } else if n.z < 0.0 || (n.z == 0.0 && (n.y < 0.0 || (n.y == 0.0 && n.x < 0.0))) {
        -n
    } else {
        n
    };
    let scale = 0.5 * t.sqrt();
    let phi = std::f64::consts::PI / 6.0 * p.x * t * t.sqrt() / p.lattice.covolume();
    SpacePacking { phi, axis, scale, contacts }
}

/// Whether the lattice is invariant under the 48 symmetries of the cube
/// (coordinate permutations and sign changes), checked on its basis.
fn has_cube_symmetry(l: &Lattice3) -> bool {
    let inv = match l.basis.try_inverse() {
        Some(m) => m,
        None => return false,
    };
    let is_lattice_vector = |v: Vector3<f64>| {
        let z = inv * v;
        z.iter().all(|c| (c - c.round()).abs() < 1e-9)
    };
    let perms = [[0, 1, 2], [1, 0, 2], [0, 2, 1], [2, 1, 0], [1, 2, 0], [2, 0, 1]];
    for perm in perms {
        for signs in 0..8u8 {
            for i in 0..3 {
                let b = l.basis.column(i);
                let mut v = Vector3::zeros();
                for k in 0..3 {
                    let s = if signs >> k & 1 == 1 { -1.0 } else { 1.0 };
                    v[k] = s * b[perm[k]];
                }
                if !is_lattice_vector(v) {
                    return false;
                }
            }
        }
    }
    true
}

/// The densest packing of spheroids of aspect ratio `aspect` (semi-axis
/// `aspect` along the axis, 1 across) on `lattice`, over all axis directions.
///
/// # Example
/// ```
/// use densest_lattice::{Lattice3, spheroid_packing};
/// // Oblate spheroids of aspect 1/2 on the simple cubic lattice: an affine fcc.
/// let p = spheroid_packing(0.5, &Lattice3::simple_cubic());
/// assert!((p.phi - std::f64::consts::PI / 18f64.sqrt()).abs() < 1e-12);
/// assert_eq!(p.contacts.len(), 12);
/// ```
pub fn spheroid_packing(aspect: f64, lattice: &Lattice3) -> SpacePacking {
    let p = problem(aspect, lattice);
    let cubic = has_cube_symmetry(lattice);
    let root = root_bound(&p);
    let mut buf = Vec::new();
    // Best value, its direction, and the cell it is the centre of (None once solved exactly).
    let mut best: (f64, Vector3<f64>, Option<Cell>) = (0.0, Vector3::z(), None);
    let mut heap: Heap<Cell> = Heap::new();

    let mut visit = |c: Cell, bound: f64, best: &mut (f64, Vector3<f64>, Option<Cell>)| -> Cell {
        let (n0, delta) = cell_cap(&c);
        let t0 = p.scan(&n0, bound, &mut buf);
        if t0.is_finite() && t0 > best.0 {
            *best = (t0, n0, Some(c));
        }
        let ub = buf.iter().map(|(r, _)| p.cap_range(r, &n0, delta).1).fold(bound, f64::min);
        Cell { ub, ..c }
    };

    let faces: &[usize] = if cubic { &[0] } else { &[0, 1, 2] };
    let (lo, hi) = if cubic { (0.0, 1.0) } else { (-1.0, 1.0) };
    let w = 0.5 * (hi - lo) / START_CELLS as f64;
    for &face in faces {
        for i in 0..START_CELLS {
            for j in 0..START_CELLS {
                let c = Cell {
                    face,
                    u: lo + (2 * i + 1) as f64 * w,
                    v: lo + (2 * j + 1) as f64 * w,
                    w,
                    ub: root,
                };
                // Fundamental domain of the cube group on face x: 1 ≥ u ≥ v ≥ 0.
                if cubic && c.v - c.w > c.u + c.w {
                    continue;
                }
                let c = visit(c, root, &mut best);
                heap.push(c.ub, c);
            }
        }
    }

    let mut processed = 0usize;
    while let Some((ub, c)) = heap.pop() {
        if ub <= best.0 * (1.0 + SPACE_TOLERANCE) {
            break;
        }
        processed += 1;
        if processed > 20_000_000 {
            break;
        }
        let (_, delta) = cell_cap(&c);
        let slack = p.rate * delta;
        if slack <= REFINE_SLACK || c.w < 1e-15 {
            let (n, t) = refine(&p, &c, slack);
            if t > best.0 {
                best = (t, n, None);
            }
            continue;
        }
        let hw = 0.5 * c.w;
        for (du, dv) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let child = Cell { u: c.u + du * hw, v: c.v + dv * hw, w: hw, ..c };
            if cubic && child.v - child.w > child.u + child.w {
                continue;
            }
            let child = visit(child, c.ub, &mut best);
            if child.ub > best.0 * (1.0 + SPACE_TOLERANCE) {
                heap.push(child.ub, child);
            }
        }
    }
    // Stopped on a centre value within the tolerance: solve for the maximum
    // next to it (t ≤ best (1 + tol) everywhere).
    if let Some(c) = best.2 {
        let c = Cell { w: 3.0 * c.w, ub: best.0 * (1.0 + SPACE_TOLERANCE), ..c };
        let (_, delta) = cell_cap(&c);
        let (n, t) = refine(&p, &c, p.rate * delta);
        if t > best.0 {
            best = (t, n, None);
        }
    }
    finish(&p, best.1, best.0, cubic)
}

/// Solves `a cos²θ + 2b sinθ cosθ + c sin²θ = 0` for θ (mod π).
fn quadratic_form_zeros(a: f64, b: f64, c: f64) -> Vec<f64> {
    let (m, d) = (0.5 * (a + c), 0.5 * (a - c));
    let rho = d.hypot(b);
    if rho.is_nan() || rho <= 1e-300 {
        return vec![];
    }
    let r = -m / rho;
    if r.abs() > 1.0 + 1e-12 {
        return vec![];
    }
    let psi0 = b.atan2(d);
    let ac = r.clamp(-1.0, 1.0).acos();
    vec![0.5 * (psi0 + ac), 0.5 * (psi0 - ac)]
}

/// The exact maximum of `t` near a small cell.
fn refine(p: &Problem<'_>, c: &Cell, slack: f64) -> (Vector3<f64>, f64) {
    let (n0, delta) = cell_cap(c);
    let mut near = Vec::new();
    let bound = c.ub / (1.0 - slack.min(0.5)) * (1.0 + 1e-12);
    p.scan(&n0, bound, &mut near);
    near.retain(|(r, _)| p.cap_range(r, &n0, delta).0 <= c.ub * (1.0 + 1e-12));
    let vecs: Vec<Vector3<f64>> = near.iter().map(|x| x.0).collect();
    let hmat = |r: &Vector3<f64>| Matrix3::identity() * r.norm_squared() + p.kappa * r * r.transpose();

    let mut cands: Vec<Vector3<f64>> = vec![n0];
    for (i, ri) in vecs.iter().enumerate() {
        let e = ri.normalize();
        if p.kappa > 0.0 {
            cands.push(e);
        } else {
            let q = n0 - e * e.dot(&n0);
            if q.norm() > 1e-300 {
                cands.push(q.normalize());
            }
        }
        for rj in vecs.iter().skip(i + 1) {
            let cr = ri.cross(rj);
            if cr.norm() > 1e-300 {
                cands.push(cr.normalize());
            }
            // Tie with n in span(ri, rj).
            let e1 = e;
            let e2 = rj - e1 * e1.dot(rj);
            if e2.norm() < 1e-300 {
                continue;
            }
            let e2 = e2.normalize();
            let a = hmat(ri) - hmat(rj);
            let qa = (a * e1).dot(&e1);
            let qb = (a * e1).dot(&e2);
            let qc = (a * e2).dot(&e2);
            for th in quadratic_form_zeros(qa, qb, qc) {
                cands.push(e1 * th.cos() + e2 * th.sin());
            }
        }
    }
    // Triple ties by Newton's method in the cell's face coordinates.
    let (eu, ev) = face_axes(c.face);
    for i in 0..vecs.len() {
        for j in i + 1..vecs.len() {
            for k in j + 1..vecs.len() {
                let a = hmat(&vecs[i]) - hmat(&vecs[j]);
                let b = hmat(&vecs[i]) - hmat(&vecs[k]);
                let scale = vecs[i].norm_squared();
                let (mut u, mut v) = (c.u, c.v);
                let mut ok = false;
                for _ in 0..60 {
                    let n = face_point(c.face, u, v);
                    let (an, bn) = (a * n, b * n);
                    let (f1, f2) = (an.dot(&n), bn.dot(&n));
                    let (j11, j12, j21, j22) =
                        (2.0 * an.dot(&eu), 2.0 * an.dot(&ev), 2.0 * bn.dot(&eu), 2.0 * bn.dot(&ev));
                    let det = j11 * j22 - j12 * j21;
                    if det.is_nan() || det.abs() <= 1e-300 {
                        break;
                    }
                    let du = (f1 * j22 - f2 * j12) / det;
                    let dv = (j11 * f2 - j21 * f1) / det;
                    u -= du;
                    v -= dv;
                    if u.is_nan() || v.is_nan() || u.abs() >= 1e6 || v.abs() >= 1e6 {
                        break;
                    }
                    if du.abs() + dv.abs() <= 4.0 * f64::EPSILON * (1.0 + u.abs() + v.abs()) {
                        ok = true;
                        break;
                    }
                    if (f1.abs() + f2.abs()) <= 1e-15 * scale * n.norm_squared() {
                        ok = true;
                    }
                }
                if ok {
                    cands.push(face_point(c.face, u, v).normalize());
                }
            }
        }
    }
    let mut buf = Vec::new();
    let mut best = (n0, f64::NEG_INFINITY);
    for n in cands {
        let n = n.normalize();
        // Any vector bounds t(n) from above; the smallest of the near ones is a good bound.
        // (Capped by the cell's bound: a better point elsewhere belongs to another cell.)
        let bound = vecs.iter().map(|r| p.h(r, &n)).fold(c.ub * (1.0 + 1e-9), f64::min) * (1.0 + 1e-12);
        let t = p.scan(&n, bound, &mut buf);
        if t.is_finite() && t > best.1 {
            best = (n, t);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn cubic_lattices_are_detected() {
        assert!(has_cube_symmetry(&Lattice3::simple_cubic()));
        assert!(has_cube_symmetry(&Lattice3::body_centred_cubic()));
        assert!(has_cube_symmetry(&Lattice3::face_centred_cubic()));
        let mut l = Lattice3::simple_cubic();
        l.basis[(2, 2)] = 1.3;
        assert!(!has_cube_symmetry(&l));
    }

    #[test]
    fn spheres_on_cubic_lattices() {
        let sc = spheroid_packing(1.0, &Lattice3::simple_cubic());
        assert!((sc.phi - PI / 6.0).abs() < 1e-14);
        assert_eq!(sc.contacts.len(), 6);
        let bcc = spheroid_packing(1.0, &Lattice3::body_centred_cubic());
        assert!((bcc.phi - PI * 3f64.sqrt() / 8.0).abs() < 1e-14);
        assert_eq!(bcc.contacts.len(), 8);
        let fcc = spheroid_packing(1.0, &Lattice3::face_centred_cubic());
        assert!((fcc.phi - PI / 18f64.sqrt()).abs() < 1e-14);
        assert_eq!(fcc.contacts.len(), 12);
    }

    #[test]
    fn quadratic_form_zeros_are_zeros() {
        for (a, b, c) in [(1.0, 0.3, -2.0), (-0.5, 1.0, 0.2), (0.0, 1.0, 0.0)] {
            for th in quadratic_form_zeros(a, b, c) {
                let (s, co) = th.sin_cos();
                assert!((a * co * co + 2.0 * b * s * co + c * s * s).abs() < 1e-14);
            }
        }
    }
}
