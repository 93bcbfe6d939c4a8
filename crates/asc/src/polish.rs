//! Deterministic polishing of a converged packing by sequential linear
//! programming (SLP) on the linearised contacts, in the spirit of Torquato &
//! Jiao's LP variant of the ASC scheme.
//!
//! The unknowns of one step are small displacements and rotations of the
//! particles and a symmetric strain `ε` of the cell (`Λ' = (I + ε)Λ`, the
//! particles following through their fractional coordinates). The objective
//! is the linearised cell area `tr ε`; the constraints keep every
//! near-contact non-negative to first order, inside a box trust region. A step
//! is kept only when the exact overlap predicate says the new packing is
//! overlap-free and its cell is smaller; otherwise the trust region shrinks.
//!
//! Contacts are signed distances between *features* (vertices, segments,
//! arcs) that stay smooth through zero, unlike the unsigned boundary distance
//! [`densest_shapes::gap`]:
//! - a vertex against the line of a segment (outward normal; spikes are
//!   two-sided and face the vertex);
//! - a vertex against the circle of an arc (outside a convex arc, inside a
//!   concave one);
//! - a convex arc against the line of a segment (the arc's nearest point);
//! - two arcs along the line of their centres (convex–convex, or a convex
//!   arc inside a concave one).
//!
//! Each is `u · (w(p) − w(q)) − offset` or `±|w(p) − w(q)| − offset` for
//! body-fixed points `p`, `q` of the two particles, so its gradient with
//! respect to the unknowns follows from rigid-body velocities. Every particle
//! meets its own periodic images too, so a single particle (a lattice
//! packing) is polished like any other.

use crate::packing::{Neighbourhood, Packing, SEARCH_TOLERANCE};
use densest_shapes::{Arc, Edge, Motion, Pose, Shape, Vec2};
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::Matrix2;

/// Safety factor on the second-order error of a linearised contact, in units
/// of `rho²/R` (rho the trust-region size, R the circumradius): a rotation by
/// `rho/R` moves a boundary point off its tangent line by about `rho²/2R`, and
/// two bodies and the strain add up to about 1.5 (measured); 3 leaves room.
const SECOND_ORDER: f64 = 3.0;

/// Depth, relative to the circumradius, to which two features may already
/// interpenetrate and still be linearised as a contact: a thousand times the
/// touching tolerance, so that no contact the search or the rounding left
/// slightly closed is dropped from the linear programs.
const CONTACT_DEPTH_KEPT: f64 = 1e-9;

/// The second-order error bound of a step, in units of `rho²/R`:
/// [`SECOND_ORDER`], times `R / r` for the smallest concave arc of radius
/// `r < R`. Moving a point inside a concave arc sideways by `rho` takes it
/// `rho² / 2r` closer to the arc, against the linearised gap; convex arcs
/// and straight edges err the other way or not at all.
fn second_order(features: &Features, radius: f64) -> f64 {
    let concave = features.arcs.iter().filter(|(_, convex)| !convex).map(|(a, _)| a.radius);
    SECOND_ORDER * concave.fold(1.0, |k: f64, r| k.max(radius / r))
}

/// Settings of the polishing stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Polish {
    /// Upper bound on the number of linear programs solved.
    pub max_iterations: usize,
    /// Initial (and largest) trust-region half-width, relative to the
    /// circumradius: the largest displacement per coordinate, the largest
    /// rotation times the circumradius and the largest strain times the
    /// particle diameter.
    pub trust: f64,
    /// Stop once the trust region is smaller than this (relative).
    pub min_trust: f64,
    /// Stop once a step can shrink the cell area by less than this (relative).
    pub tolerance: f64,
}

impl Default for Polish {
    fn default() -> Polish {
        Polish { max_iterations: 400, trust: 1e-3, min_trust: 1e-13, tolerance: 1e-15 }
    }
}

/// How a polish ended.
#[derive(Clone, Debug)]
pub struct Polished {
    /// The polished packing (the input when nothing was gained).
    pub packing: Packing,
    /// Linear programs solved.
    pub iterations: usize,
    /// Steps kept.
    pub accepted: usize,
}

/// Body-frame features of a shape.
#[derive(Clone, Debug)]
struct Features {
    points: Vec<Vec2>,
    /// Per point, the unit directions in which the boundary and spikes
    /// leave it (to tell the side a body lies on against a spike).
    leaving: Vec<Vec<Vec2>>,
    /// `(from, to, outward unit normal)`; `None` for a two-sided spike.
    segments: Vec<(Vec2, Vec2, Option<Vec2>)>,
    /// Arcs with whether the shape lies on their centre's side (convex).
    arcs: Vec<(Arc, bool)>,
}

impl Features {
    fn new(shape: &Shape) -> Features {
        let mut f =
            Features { points: Vec::new(), leaving: Vec::new(), segments: Vec::new(), arcs: Vec::new() };
        let add_point = |f: &mut Features, p: Vec2, t: Vec2| {
            let t = t / t.norm();
            match f.points.iter().position(|q| (q - p).norm() <= 1e-12 * (1.0 + p.norm())) {
                Some(k) => f.leaving[k].push(t),
                None => {
                    f.points.push(p);
                    f.leaving.push(vec![t]);
                }
            }
        };
        for e in shape.boundary() {
            let (t0, t1) = match e {
                Edge::Segment(s) | Edge::Spike(s) => (s.to - s.from, s.from - s.to),
                Edge::Arc(a) => {
                    let (u0, u1) = (perp(a.from - a.center), perp(a.to - a.center));
                    if a.ccw { (u0, -u1) } else { (-u0, u1) }
                }
            };
            add_point(&mut f, e.from(), t0);
            add_point(&mut f, e.to(), t1);
            match e {
                Edge::Segment(s) => {
                    let d = s.to - s.from;
                    f.segments.push((s.from, s.to, Some(Vec2::new(d.y, -d.x) / d.norm())));
                }
                Edge::Spike(s) => f.segments.push((s.from, s.to, None)),
                // A counter-clockwise boundary turning counter-clockwise about
                // the centre has the inside towards the centre.
                Edge::Arc(a) => f.arcs.push((*a, a.ccw)),
            }
        }
        for s in shape.spikes() {
            add_point(&mut f, s.from, s.to - s.from);
            add_point(&mut f, s.to, s.from - s.to);
            f.segments.push((s.from, s.to, None));
        }
        f
    }
}

/// A body-fixed point of one of the two particles of a pair (`0` is the
/// first, `1` the second), in its body frame.
#[derive(Clone, Copy, Debug)]
struct Material {
    body: usize,
    x: Vec2,
}

/// One linearisable contact of a pair.
#[derive(Clone, Copy, Debug)]
enum Contact {
    /// `n · (w(p) − w(q)) − offset`, `n` fixed to body `owner`
    /// (body-frame normal `normal`).
    Plane { owner: usize, normal: Vec2, q: Material, p: Material, offset: f64 },
    /// `sign · |w(p) − w(q)| − offset`.
    Distance { q: Material, p: Material, sign: f64, offset: f64 },
}

/// Two particles (or a particle and its own image) in world coordinates:
/// the first at the origin, the second at `d`, with world rotations.
#[derive(Clone, Copy, Debug)]
struct Pair {
    index: [usize; 2],
    /// Where each body's frame sits in the world.
    place: [Motion; 2],
}

fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

impl Pair {
    /// Particles `index`, the first at the origin and the second at `d`,
    /// with `(cos, sin)` of their world angles.
    fn new(index: [usize; 2], d: Vec2, [(c0, s0), (c1, s1)]: [(f64, f64); 2]) -> Pair {
        let place =
            [Motion { offset: Vec2::zeros(), cos: c0, sin: s0 }, Motion { offset: d, cos: c1, sin: s1 }];
        Pair { index, place }
    }

    /// Particles `i` and `j` of a neighbourhood, `pose` placing `j` in
    /// `i`'s frame, as a pair in the world frame with `i` at the origin.
    fn of(near: &Neighbourhood, i: usize, j: usize, pose: Pose) -> Pair {
        let ri = near.rotation(i);
        let d = Motion { offset: Vec2::zeros(), cos: ri.0, sin: ri.1 }.rotate(pose.offset);
        Pair::new([i, j], d, [ri, near.rotation(j)])
    }

    fn centre(&self, body: usize) -> Vec2 {
        self.place[body].offset
    }

    fn world(&self, m: Material) -> Vec2 {
        self.place[m.body].apply(m.x)
    }

    /// Point of body `from`'s frame expressed in body `to`'s frame.
    fn in_frame(&self, from: usize, to: usize, x: Vec2) -> Vec2 {
        self.place[to].apply_inverse(self.place[from].apply(x))
    }

    fn arc_to_frame(&self, from: usize, to: usize, a: &Arc) -> Arc {
        Arc {
            center: self.in_frame(from, to, a.center),
            from: self.in_frame(from, to, a.from),
            to: self.in_frame(from, to, a.to),
            ..*a
        }
    }
}

/// The unknowns of one step, in LP order: per particle `(dx, dy, dθ)`, then
/// the strain `(ε11, ε22, ε12)`.
struct Layout {
    n: usize,
}

impl Layout {
    fn translation(&self, k: usize) -> usize {
        3 * k
    }
    fn rotation(&self, k: usize) -> usize {
        3 * k + 2
    }
    fn strain(&self) -> usize {
        3 * self.n
    }
    fn len(&self) -> usize {
        3 * self.n + 3
    }
}

/// Adds to `grad` the derivative of `u · w(m)` with respect to the unknowns.
fn add_velocity(grad: &mut [f64], layout: &Layout, pair: &Pair, m: Material, u: Vec2, sign: f64) {
    let k = pair.index[m.body];
    let o = pair.place[m.body].rotate(m.x);
    let c = pair.centre(m.body);
    let t = layout.translation(k);
    grad[t] += sign * u.x;
    grad[t + 1] += sign * u.y;
    grad[layout.rotation(k)] += sign * u.dot(&perp(o));
    let e = layout.strain();
    grad[e] += sign * u.x * c.x;
    grad[e + 1] += sign * u.y * c.y;
    grad[e + 2] += sign * (u.x * c.y + u.y * c.x);
}

impl Contact {
    /// Value and gradient (physical units) at the pair's configuration.
    fn linearise(&self, pair: &Pair, layout: &Layout, grad: &mut [f64]) -> f64 {
        grad.iter_mut().for_each(|g| *g = 0.0);
        match *self {
            Contact::Plane { owner, normal, q, p, offset } => {
                let n = pair.place[owner].rotate(normal);
                let v = pair.world(p) - pair.world(q);
                add_velocity(grad, layout, pair, p, n, 1.0);
                add_velocity(grad, layout, pair, q, n, -1.0);
                grad[layout.rotation(pair.index[owner])] += perp(n).dot(&v);
                n.dot(&v) - offset
            }
            Contact::Distance { q, p, sign, offset } => {
                let v = pair.world(p) - pair.world(q);
                let len = v.norm();
                let u = v / len;
                add_velocity(grad, layout, pair, p, u, sign);
                add_velocity(grad, layout, pair, q, u, -sign);
                sign * len - offset
            }
        }
    }
}

/// The normal of a two-sided spike (from `from` along `d`, in body `to`'s
/// frame) facing the side where body `from`'s point `k` lies, or `None` when
/// that body reaches to both sides of the spike's line there. A point within
/// `below` of the line (perhaps across it by the touching tolerance) is placed
/// by the directions in which its body's boundary leaves it.
fn spike_side(
    features: &Features,
    pair: &Pair,
    (body, to): (usize, usize),
    k: usize,
    from: Vec2,
    d: Vec2,
    below: f64,
) -> Option<Vec2> {
    let u = Vec2::new(d.y, -d.x) / d.norm();
    let p = pair.in_frame(body, to, features.points[k]);
    let side = u.dot(&(p - from));
    if side.abs() > below {
        return Some(if side > 0.0 { u } else { -u });
    }
    let turn = |t: Vec2| pair.place[to].rotate_back(pair.place[body].rotate(t));
    let sides = features.leaving[k].iter().map(|&t| u.dot(&turn(t)));
    let (pos, neg) = sides.fold((false, false), |(a, b), s| (a || s > 1e-9, b || s < -1e-9));
    match (pos, neg) {
        (true, false) => Some(u),
        (false, true) => Some(-u),
        _ => None,
    }
}

/// The points within `reach` of a tip where two concave arcs meet that lie
/// beyond both arcs (in neither's angular range), each paired with the arc
/// whose disc it is deeper inside: the contact of that arc is extended past
/// its end. Outside the shape near the tip is the union of the two discs,
/// so a point that stays inside one of them stays clear; without it a point
/// touching the tip head on (tip against tip) would meet no contact at all.
fn beyond_tips(features: &Features, points: &[Vec2], reach: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let depth = |arc: &Arc, p: Vec2| arc.radius - (p - arc.center).norm();
    for (i, &(a, ca)) in features.arcs.iter().enumerate() {
        for (j, &(b, cb)) in features.arcs.iter().enumerate() {
            if ca || cb || i == j || (a.to - b.from).norm() > 1e-12 * (1.0 + a.to.norm()) {
                continue;
            }
            for (k, &p) in points.iter().enumerate() {
                let beyond = !a.contains_direction(p - a.center) && !b.contains_direction(p - b.center);
                if beyond && (p - a.to).norm() <= reach {
                    out.push(if depth(&a, p) >= depth(&b, p) { (i, k) } else { (j, k) });
                }
            }
        }
    }
    out
}

/// The points within `reach` of an outermost tip `T` where two concave
/// arcs `(i, j)` meet that lie beyond the tip's supporting line (at most
/// `below` short of it), as `(point, (i, j), T)`. The shape lies inside the
/// circumscribed circle, so it lies behind the line through `T` across
/// `T`'s direction: keeping the point beyond that line keeps it clear, the
/// one constraint needed where a tip meets a tip (the arcs' contacts there
/// are the intersection of their discs, which forbids free motions).
fn tip_planes(
    features: &Features,
    points: &[Vec2],
    reach: f64,
    below: f64,
) -> Vec<(usize, (usize, usize), Vec2)> {
    let outermost = features.points.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let mut out = Vec::new();
    for (i, &(a, ca)) in features.arcs.iter().enumerate() {
        for (j, &(b, cb)) in features.arcs.iter().enumerate() {
            let tip = a.to;
            let meet = (tip - b.from).norm() <= 1e-12 * (1.0 + tip.norm());
            if ca || cb || i == j || !meet || tip.norm() < outermost * (1.0 - 1e-12) {
                continue;
            }
            let n = tip / tip.norm();
            for (k, &p) in points.iter().enumerate() {
                if (p - tip).norm() <= reach && n.dot(&(p - tip)) >= -below {
                    out.push((k, (i, j), tip));
                }
            }
        }
    }
    out
}

/// Every contact of every pair of the neighbourhood within `cutoff` (and
/// not below `-below`), replacing `contacts`.
fn near_contacts(
    features: &Features,
    near: &Neighbourhood,
    cutoff: f64,
    below: f64,
    contacts: &mut Vec<(Pair, Contact)>,
) {
    contacts.clear();
    let mut found = Vec::new();
    near.for_each_pair(|i, j, pose| {
        let pair = Pair::of(near, i, j, pose);
        found.clear();
        pair_contacts(features, &pair, cutoff, below, &mut found);
        contacts.extend(found.iter().map(|&c| (pair, c)));
    });
}

/// Collects the contacts of a pair whose signed distance lies in
/// `[-below, cutoff]`.
fn pair_contacts(features: &Features, pair: &Pair, cutoff: f64, below: f64, out: &mut Vec<Contact>) {
    let keep = |v: f64| v >= -below && v <= cutoff;
    for (x, y) in [(0usize, 1usize), (1, 0)] {
        // Y's points and arcs in X's frame.
        let points: Vec<Vec2> = features.points.iter().map(|&p| pair.in_frame(y, x, p)).collect();
        for &(from, to, normal) in &features.segments {
            let d = to - from;
            let len = d.norm();
            let margin = cutoff / len;
            let within = |p: Vec2| {
                let t = (p - from).dot(&d) / (len * len);
                (-margin..=1.0 + margin).contains(&t)
            };
            for (k, &p) in points.iter().enumerate() {
                if !within(p) {
                    continue;
                }
                let n = match normal {
                    Some(n) => n,
                    None => match spike_side(features, pair, (y, x), k, from, d, below) {
                        Some(n) => n,
                        None => continue,
                    },
                };
                if keep(n.dot(&(p - from))) {
                    let q = Material { body: x, x: from };
                    let p = Material { body: y, x: features.points[k] };
                    out.push(Contact::Plane { owner: x, normal: n, q, p, offset: 0.0 });
                }
            }
            // Convex arcs of Y against this segment's line.
            for &(arc, convex) in &features.arcs {
                if !convex {
                    continue;
                }
                let a = pair.arc_to_frame(y, x, &arc);
                let n = normal.unwrap_or_else(|| {
                    let u = Vec2::new(d.y, -d.x) / len;
                    if u.dot(&(a.center - from)) < 0.0 { -u } else { u }
                });
                let foot = a.center - a.radius * n;
                if !a.contains_direction(-n) || !within(foot) {
                    continue;
                }
                let v = n.dot(&(a.center - from)) - a.radius;
                if keep(v) {
                    let q = Material { body: x, x: from };
                    let p = Material { body: y, x: arc.center };
                    out.push(Contact::Plane { owner: x, normal: n, q, p, offset: a.radius });
                }
            }
        }
        // Y's points against X's arcs.
        let planes = tip_planes(features, &points, cutoff, below);
        for &(k, _, tip) in &planes {
            let normal = tip / tip.norm();
            if keep(normal.dot(&(points[k] - tip))) {
                let q = Material { body: x, x: tip };
                let p = Material { body: y, x: features.points[k] };
                out.push(Contact::Plane { owner: x, normal, q, p, offset: 0.0 });
            }
        }
        let beyond = beyond_tips(features, &points, cutoff);
        for (index, &(a, convex)) in features.arcs.iter().enumerate() {
            let sign = if convex { 1.0 } else { -1.0 };
            for (k, &p) in points.iter().enumerate() {
                let v = p - a.center;
                if !a.contains_direction(v) && !beyond.contains(&(index, k)) {
                    continue;
                }
                if planes.iter().any(|&(t, (i, j), _)| t == k && (i == index || j == index)) {
                    continue;
                }
                if keep(sign * (v.norm() - a.radius)) {
                    let q = Material { body: x, x: a.center };
                    let p = Material { body: y, x: features.points[k] };
                    out.push(Contact::Distance { q, p, sign, offset: sign * a.radius });
                }
            }
        }
    }
    // Arc against arc, in the first body's frame.
    for &(a, ca) in &features.arcs {
        for &(b0, cb) in &features.arcs {
            let b = pair.arc_to_frame(1, 0, &b0);
            let dc = b.center - a.center;
            let dist = dc.norm();
            if dist <= 0.0 {
                continue;
            }
            let e = dc / dist;
            let (value, sign, offset, ok) = match (ca, cb) {
                (true, true) => {
                    let r = a.radius + b.radius;
                    (dist - r, 1.0, r, a.contains_direction(e) && b.contains_direction(-e))
                }
                // The first arc inside the second's (concave) circle.
                (true, false) => {
                    let r = a.radius - b.radius;
                    (-dist - r, -1.0, r, a.contains_direction(-e) && b.contains_direction(-e))
                }
                (false, true) => {
                    let r = b.radius - a.radius;
                    (-dist - r, -1.0, r, a.contains_direction(e) && b.contains_direction(e))
                }
                (false, false) => continue,
            };
            if ok && keep(value) {
                let q = Material { body: 0, x: a.center };
                let p = Material { body: 1, x: b0.center };
                out.push(Contact::Distance { q, p, sign, offset });
            }
        }
    }
}

/// Polishes `packing` (assumed overlap-free). `report(packing)` is called
/// after every kept step; it returns false to stop. The result depends only
/// on the inputs.
///
/// # Example
/// ```
/// use densest_asc::{polish, Packing, Polish};
/// use densest_shapes::{families, Vec2};
/// use nalgebra::Matrix2;
/// // A square of side 2 in a slightly too large, slightly sheared cell.
/// let square = families::fat_cross(1.0).unwrap();
/// let lattice = Matrix2::new(2.001, 0.0003, 0.0, 2.002);
/// let start = Packing { lattice, frac: vec![Vec2::new(0.5, 0.5)], angle: vec![0.001] };
/// let out = polish(&square, &start, &Polish::default(), |_| true);
/// assert!((out.packing.density(square.area()) - 1.0).abs() < 1e-12); // squares tile
/// ```
pub fn polish(
    shape: &Shape,
    packing: &Packing,
    settings: &Polish,
    mut report: impl FnMut(&Packing) -> bool,
) -> Polished {
    let radius = shape.circumradius();
    let features = Features::new(shape);
    let n = packing.len();
    let layout = Layout { n };
    let mut current = packing.clone();
    current.wrap();
    current.reduce();
    let mut out = Polished { packing: current.clone(), iterations: 0, accepted: 0 };
    if n == 0 {
        return out;
    }
    // Unknowns are scaled so that the trust region is the unit box: a
    // displacement of `rho`, a rotation of `rho / R`, a strain of `rho / 2R`.
    let scale = |v: usize| -> f64 {
        if v >= layout.strain() {
            1.0 / (2.0 * radius)
        } else if v % 3 == 2 {
            1.0 / radius
        } else {
            1.0
        }
    };
    let largest = settings.trust * radius;
    let mut rho = largest;
    let mut grad = vec![0.0; layout.len()];
    let mut contacts: Vec<(Pair, Contact)> = Vec::new();
    while out.iterations < settings.max_iterations && rho >= settings.min_trust * radius {
        out.iterations += 1;
        // Contacts a step of size rho could close (with room to spare).
        let cutoff = 8.0 * rho;
        let below = CONTACT_DEPTH_KEPT * radius;
        // Second-order error of the linearised contacts after a step of
        // size rho: measured at about 1.5 rho²/R on jammed polygons.
        let margin = second_order(&features, radius) * rho * rho / radius;
        let near = Neighbourhood::new(&current, radius);
        near_contacts(&features, &near, cutoff, below, &mut contacts);
        let mut lp = Problem::new(OptimizationDirection::Minimize);
        let vars: Vec<_> = (0..layout.len())
            .map(|v| {
                // Particle 0 stays put (the translations are a symmetry); the
                // objective is tr ε.
                let fixed = v < 2;
                let obj = if v == layout.strain() || v == layout.strain() + 1 { 1.0 } else { 0.0 };
                lp.add_var(obj, if fixed { (0.0, 0.0) } else { (-1.0, 1.0) })
            })
            .collect();
        for (pair, c) in &contacts {
            let value = c.linearise(pair, &layout, &mut grad);
            let big = grad.iter().enumerate().map(|(v, g)| (g * scale(v)).abs()).fold(0.0, f64::max);
            if big <= 0.0 {
                continue;
            }
            let terms: Vec<_> = grad
                .iter()
                .enumerate()
                .filter_map(|(v, g)| {
                    let g = g * scale(v) * rho;
                    (g.abs() > 1e-9 * big * rho).then_some((vars[v], g / rho))
                })
                .collect();
            // The contact must end at least `margin` open (more than the
            // exact step's second-order error can take back); one inside the
            // touching tolerance is pushed out of it.
            lp.add_constraint(terms.as_slice(), ComparisonOp::Ge, (margin - value) / rho);
        }
        let solution = match lp.solve().ok().and_then(|o| o.into_solution().ok()) {
            Some(s) => s,
            None => {
                rho *= 0.25;
                continue;
            }
        };
        let z: Vec<f64> = vars.iter().map(|&v| solution.var_value(v)).collect();
        let e = layout.strain();
        let s = rho * scale(e);
        let eps = Matrix2::new(s * z[e], s * z[e + 2], s * z[e + 2], s * z[e + 1]);
        let predicted = -(eps[(0, 0)] + eps[(1, 1)]);
        if predicted <= settings.tolerance {
            // Nothing to gain at this size (the margins cost more than the
            // step brings): try smaller steps.
            rho *= 0.25;
            continue;
        }
        let trial = step(&current, &layout, &z, rho, radius);
        let smaller = trial.cell_area() < current.cell_area();
        if smaller && !Neighbourhood::new(&trial, radius).any_overlap_within(shape, SEARCH_TOLERANCE) {
            current = trial;
            out.accepted += 1;
            out.packing = current.clone();
            if !report(&current) {
                break;
            }
            let on_boundary = z.iter().any(|v| v.abs() > 0.999);
            if on_boundary {
                rho = (2.0 * rho).min(largest);
            }
        } else {
            rho *= 0.25;
        }
    }
    out
}

/// The packing after the step `z` (scaled by `rho`).
fn step(p: &Packing, layout: &Layout, z: &[f64], rho: f64, radius: f64) -> Packing {
    let e = layout.strain();
    let s = rho / (2.0 * radius);
    let eps = Matrix2::new(s * z[e], s * z[e + 2], s * z[e + 2], s * z[e + 1]);
    let inv = p.lattice.try_inverse().unwrap_or_else(Matrix2::identity);
    let mut out = p.clone();
    out.lattice = (Matrix2::identity() + eps) * p.lattice;
    for k in 0..layout.n {
        let t = layout.translation(k);
        let moved = p.position(k) + Vec2::new(rho * z[t], rho * z[t + 1]);
        out.frac[k] = inv * moved;
        out.angle[k] = (p.angle[k] + rho / radius * z[layout.rotation(k)]).rem_euclid(std::f64::consts::TAU);
    }
    out.wrap();
    out.reduce();
    out
}

/// The first-order test of a jammed packing: the optimum of the linear
/// program "minimise `tr ε` over motions of the particles and strains of
/// the cell inside the unit box (displacements up to the circumradius `R`
/// per coordinate, rotations up to one radian, strains up to 1/2), particle
/// 0 held in place, subject to every contact's linearised gap staying
/// `≥ 0`", where the contacts are the feature pairs that [`polish`]
/// linearises whose signed distance is at most `contact_tolerance · R`.
/// Zero (to rounding) when no first-order motion shrinks the cell; negative
/// otherwise (`-1` when nothing holds the cell at all). `None` if the
/// linear program fails.
pub(crate) fn first_order_residual(shape: &Shape, packing: &Packing, contact_tolerance: f64) -> Option<f64> {
    let radius = shape.circumradius();
    let features = Features::new(shape);
    let layout = Layout { n: packing.len() };
    let mut current = packing.clone();
    current.wrap();
    current.reduce();
    let near = Neighbourhood::new(&current, radius);
    let (cutoff, below) = (contact_tolerance * radius, CONTACT_DEPTH_KEPT * radius);
    let mut contacts = Vec::new();
    near_contacts(&features, &near, cutoff, below, &mut contacts);
    // The unknowns in units of the box: displacement R, rotation 1, strain 1/2.
    let scale = |v: usize| {
        if v >= layout.strain() {
            0.5
        } else if v % 3 == 2 {
            1.0
        } else {
            radius
        }
    };
    let mut lp = Problem::new(OptimizationDirection::Minimize);
    let e = layout.strain();
    let vars: Vec<_> = (0..layout.len())
        .map(|v| {
            let obj = if v == e || v == e + 1 { 0.5 } else { 0.0 };
            lp.add_var(obj, if v < 2 { (0.0, 0.0) } else { (-1.0, 1.0) })
        })
        .collect();
    let mut grad = vec![0.0; layout.len()];
    for (pair, c) in &contacts {
        c.linearise(pair, &layout, &mut grad);
        let scaled: Vec<f64> = grad.iter().enumerate().map(|(v, g)| g * scale(v)).collect();
        let big = scaled.iter().map(|g| g.abs()).fold(0.0, f64::max);
        if big <= 0.0 {
            continue;
        }
        let terms: Vec<_> = scaled
            .iter()
            .enumerate()
            .filter(|(_, g)| g.abs() > 1e-12 * big)
            .map(|(v, g)| (vars[v], g / big))
            .collect();
        lp.add_constraint(terms.as_slice(), ComparisonOp::Ge, 0.0);
    }
    lp.solve().ok().and_then(|o| o.into_solution().ok()).map(|s| s.objective())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::Silent;
    use crate::schedule::{Schedule, Stage};
    use crate::search::search_from_random;
    use densest_shapes::families;
    use rand::SeedableRng;

    /// A short search (no fine-tuning, no polish), then the polish: returns
    /// φ before and after; the polished packing must be overlap-free.
    fn search_then_polish(shape: &Shape, n: usize, seed: u64, cycles: usize) -> (f64, f64) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let main = Stage { max_cycles: cycles, moves_per_particle: 50, ..Stage::default() };
        let schedule = Schedule { quenches: 1, main, fine_tune: None, polish: None, ..Schedule::default() };
        let out = search_from_random(shape, n, 0.2, &schedule, &mut rng, &mut Silent);
        let p = polish(shape, &out.best, &Polish::default(), |_| true);
        assert!(!Neighbourhood::new(&p.packing, shape.circumradius()).any_overlap(shape));
        let again = polish(shape, &out.best, &Polish::default(), |_| true);
        assert_eq!(p.packing, again.packing, "deterministic");
        (out.phi, p.packing.density(shape.area()))
    }

    #[test]
    fn octagon_lattice_reaches_the_optimum() {
        let oct = families::regular_polygon(8).unwrap();
        let exact = (4.0 + 4.0 * 2f64.sqrt()) / (5.0 + 4.0 * 2f64.sqrt());
        let (before, after) = search_then_polish(&oct, 1, 1, 1500);
        assert!(exact - before > 1e-7, "the search alone stops short ({before})");
        assert!((after - exact).abs() < 1e-12, "{after} vs {exact}");
    }

    #[test]
    fn pentagon_double_lattice_reaches_the_optimum() {
        let pent = families::regular_polygon(5).unwrap();
        let exact = (5.0 - 5f64.sqrt()) / 3.0;
        let (before, after) = search_then_polish(&pent, 2, 1, 1500);
        assert!(exact - before > 1e-7, "the search alone stops short ({before})");
        assert!((after - exact).abs() < 1e-12, "{after} vs {exact}");
    }

    #[test]
    fn concave_arc_and_spiked_shapes_gain() {
        // From short searches (300 cycles) far from converged: the concave
        // cross and the convex arc triangle polish to their optima, the
        // crescent and the spiked triangle (two-sided spikes; regression: a
        // vertex across a spike by the touching tolerance used to be faced
        // the wrong way, and no step was ever kept) at least gain.
        let cases = [
            (families::fat_cross(0.3).unwrap(), Some((204.0 / 205.0, 1e-12))),
            (families::curved_triangle(0.3).unwrap(), Some((0.930217, 5e-7))),
            (families::moon(-0.5).unwrap(), None),
            (families::curved_triangle(-1.5).unwrap(), None),
        ];
        for (shape, optimum) in cases {
            let (before, after) = search_then_polish(&shape, 2, 2, 300);
            let label = shape.label();
            assert!(after > before + 1e-4, "{label}: {before} -> {after}");
            if let Some((phi, tol)) = optimum {
                assert!((after - phi).abs() < tol, "{label}: {after} vs {phi}");
            }
        }
    }
}
