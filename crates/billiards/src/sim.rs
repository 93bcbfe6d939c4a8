//! The event-driven dynamics: bodies, cell grid, event calendar.
//!
//! Positions are stored lazily: each body keeps its centre at the time of
//! its last update and moves on a straight line until its next event.
//! The calendar (`calendar.rs`) is a bucketed queue holding exactly one
//! event per body, which is moved when the body is predicted again (so there
//! are no stale entries to pop). A pair event records the partner's
//! trajectory counter (`ver`, bumped whenever the partner's velocity
//! changes); an event whose partner has changed course since it was
//! predicted is invalid, and is re-predicted for its owner when it comes up.
//!
//! Candidate partners come from neighbour lists with a skin: every body
//! has an anchor (its centre when the list was built) and a reach (its
//! radius then plus a skin); two bodies are neighbours when their reach
//! disks overlap, and a body's own event list includes the moment it would
//! leave its reach disk (an escape), when its list is rebuilt from the
//! grid of anchor cells. Non-neighbours cannot touch while both stay
//! inside their reach disks.

use std::array::from_fn;
use std::f64::consts::PI;

use rand::Rng;

use crate::analysis::{EndState, finish_packing};
use crate::calendar::{Calendar, Event};
use crate::container::{Container, Frame, Wall};
use crate::{BilliardsError, Observer, Packing, Params, Start, StopReason};

/// Fraction of the estimated distance to jamming the radius may grow by in
/// one window (see `Simulation::scheduled_growth`).
const APPROACH: f64 = 0.25;

/// Skin of the neighbour lists, in units of the largest radius the disks
/// can reach: a body's reach is its radius plus this much (scaled by its
/// size factor) when its list is built.
const SKIN: f64 = 0.2;

/// Bits of a neighbour entry (or pair event) that hold the body index; the
/// bits above hold the image code (see `Simulation::shifts`).
const INDEX_BITS: u32 = 28;
const INDEX_MASK: u32 = (1 << INDEX_BITS) - 1;

/// Runs of at least this many disks renumber them in cell order at the
/// start and at every window (smaller ones fit in cache anyway and keep
/// their numbering).
const SORT_MIN_N: usize = 4096;

/// The growth is slowed only once the reduced pressure exceeds this, when
/// the disks are within about 1/1000 of a radius of their final places and
/// the structure (grains, their boundaries) is frozen: before that the
/// expansion rate E alone sets the structure.
const FREEZE_PRESSURE: f64 = 1e3;

/// Contact tolerance of an unpolished packing, in units of the estimated
/// relative distance to jamming `1/Z`.
const RESOLUTION_FACTOR: f64 = 30.0;

/// One moving disk.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Body {
    /// Centre extrapolated back to the time origin along the current
    /// velocity: the centre at time `t` is `x + v t`.
    pub x: [f64; 2],
    /// Velocity.
    pub v: [f64; 2],
    /// Size factor: radius is `s · R(t)`.
    pub s: f64,
    /// Index of the grid cell holding the anchor.
    cell: u32,
    /// Position of the body in its cell's list.
    slot: u32,
    /// Trajectory counter: bumped when the velocity changes or the centre
    /// jumps by a lattice vector.
    ver: u32,
}

const K_PAIR: u8 = 0;
const K_WALL: u8 = 1;
const K_CIRCLE: u8 = 2;
const K_ESCAPE: u8 = 3;

/// Progress report, once per window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Collisions so far.
    pub collisions: u64,
    /// Current density.
    pub phi: f64,
    /// Relative growth of the radius over the last window.
    pub rel_growth: f64,
    /// Reduced pressure `Z − 1 = PA/(NkT) − 1` over the last window, from
    /// the collision virial; the relative distance to jamming is about `1/Z`.
    pub pressure: f64,
    /// Simulated time since the start.
    pub time: f64,
}

/// Time `u ≥ 0` until `|d + w u| = σ0 + σ' u` for approaching bodies, given
/// `a = |w|² − σ'²`, `b = d·w − σ0 σ'`, `c = |d|² − σ0²`.
#[inline]
fn pair_time(a: f64, b: f64, c: f64) -> Option<f64> {
    if b < 0.0 {
        if c <= 0.0 {
            return Some(0.0);
        }
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        Some(c / (disc.sqrt() - b))
    } else if a < 0.0 {
        let disc = (b * b - a * c).max(0.0);
        Some((b + disc.sqrt()) / -a)
    } else {
        None
    }
}

/// Time `u > 0` until two bodies touch, or a NaN or a number `≤ 0` if
/// they never do, given `a`, `b`, `c` as in [`pair_time`], the contact
/// distance `sig` and its growth rate `sigp`.
///
/// Apart from bodies that overlap by round-off (`c ≤ 0`), the cases of
/// `pair_time` are merged into one quotient ([`approach_time`]). The
/// quotient is the one `pair_time` computes, bit for bit.
#[inline]
fn contact_time(a: f64, b: f64, c: f64, sig: f64, sigp: f64) -> f64 {
    if c <= 0.0 {
        // Overlapping by round-off but already separating faster than the
        // growth (normal speed ≥ σ'): no collision now or later
        // (`collide_pair` would leave them alone, and a collision at once
        // would repeat for ever).
        if (b >= 0.0 && a >= 0.0) || b + sig * sigp >= (c + sig * sig).max(0.0).sqrt() * sigp {
            return f64::NAN;
        }
        // A collision at once is at u = 0, reported as the smallest u > 0.
        return pair_time(a, b, c).map_or(f64::NAN, |u| u.max(f64::MIN_POSITIVE));
    }
    approach_time(a, b, c)
}

/// [`contact_time`] for bodies that do not overlap (`c > 0`).
///
/// Whether a pair approaches is as good as random, so the neighbour loop
/// computes both cases for two pairs at a time, and picks each pair's by a
/// select of the vector unit, which never becomes a branch.
#[inline]
fn approach_time(a: f64, b: f64, c: f64) -> f64 {
    // With p = √disc + |b|: approaching (b < 0), the first root c / p;
    // receding, the growth catches up at p / (−a) if a < 0, and the
    // quotient is ≤ 0 or NaN if a ≥ 0 (never); a negative discriminant
    // (never) makes p a NaN.
    let p = (b * b - a * c).sqrt() + b.abs();
    let (num, den) = if b < 0.0 { (c, p) } else { (p, -a) };
    num / den
}

/// First time `u ≥ 0` at which a point at `p` moving with velocity `v`
/// reaches distance `room − g u` from the origin (from inside).
#[inline]
fn exit_time(p: [f64; 2], v: [f64; 2], room: f64, g: f64) -> Option<f64> {
    let c = p[0] * p[0] + p[1] * p[1] - room * room;
    let b = p[0] * v[0] + p[1] * v[1] + room * g;
    let a = v[0] * v[0] + v[1] * v[1] - g * g;
    if b > 0.0 {
        if c >= 0.0 {
            Some(0.0)
        } else {
            let disc = (b * b - a * c).max(0.0);
            Some(-c / (b + disc.sqrt()))
        }
    } else if a > 0.0 {
        let disc = (b * b - a * c).max(0.0);
        Some(((-b + disc.sqrt()) / a).max(0.0))
    } else {
        None
    }
}

/// An event-driven simulation of growing disks.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub(crate) container: Container,
    pub(crate) frame: Frame,
    inv: [[f64; 2]; 2],
    m: [usize; 2],
    walls: Vec<Wall>,
    circle: Option<f64>,
    pub(crate) bodies: Vec<Body>,
    /// Original index (as given or drawn) of each body: large runs renumber
    /// the bodies in cell order for memory locality.
    ids: Vec<u32>,
    /// The bodies by the cell of their anchor.
    cells: Grid,
    /// Per axis, for cell coordinate `c` of a body, entries `c .. c + 3` give
    /// the neighbour cells `c − 1, c, c + 1`: (index along the axis, image
    /// shift in periods + 1), index `u32::MAX` past a hard wall.
    wraps: [Vec<(u32, u32)>; 2],
    /// Lattice vector of each image code `(s0 + 1) + 3 (s1 + 1)`, `s0, s1 ∈ {−1, 0, 1}`
    /// periods along the two frame directions (codes 9–15 unused, so that
    /// any code field indexes it).
    shifts: [[f64; 2]; 16],
    /// Per body: its neighbours, each `j | code << INDEX_BITS`, where body
    /// `j`'s image shifted by `shifts[code]` is the one near this body.
    neighbours: Grid,
    /// Per body: centre when its neighbour list was built.
    anchors: Vec<[f64; 2]>,
    /// Per body: radius of its reach disk about the anchor.
    reach: Vec<f64>,
    /// Skin added to the base radius in a reach (times the size factor).
    skin: f64,
    cal: Calendar,
    now: f64,
    r0: f64,
    /// Growth rate of the base radius now.
    g: f64,
    /// Growth rate asked for (the expansion rate E).
    g_nominal: f64,
    /// Sum over this window's pair collisions of the normal momentum
    /// transfer times the contact distance (the collision virial).
    virial: f64,
    /// Reduced pressure `PA/(NkT) − 1` of the last window (0 before the first).
    pressure: f64,
    /// Σ|v|² now (tracked through collisions).
    v2: f64,
    /// Time-integrated kinetic energy of the window so far.
    ke_dt: f64,
    /// Simulated time of the window so far (closed stretches).
    window_dt: f64,
    /// Per body: normal momentum received in pair collisions this window.
    load: Vec<f64>,
    /// The same over the last finished window.
    last_load: Vec<f64>,
    speed: f64,
    time_offset: f64,
    collisions: u64,
    next_window: u64,
    window: u64,
    stop_growth: f64,
    max_collisions: u64,
    last_r: f64,
    last_growth: f64,
    pub(crate) polish: bool,
    pub(crate) phi_scale: f64,
    /// Whether every size factor is 1 (no enlarged disk).
    equal_sizes: bool,
}

/// The entry for body `i` in the list of the neighbour in entry `e` of
/// `i`'s list: the opposite image.
#[inline]
fn mirrored(i: usize, e: u32) -> u32 {
    i as u32 | (8 - (e >> INDEX_BITS)) << INDEX_BITS
}

fn invalid(name: &'static str, reason: impl Into<String>) -> BilliardsError {
    BilliardsError::InvalidParameter { name, reason: reason.into() }
}

/// Largest base radius `R` at which disks of sizes `s` at `pos` fit without
/// overlap in the container (brute force over pairs).
pub(crate) fn max_radius(container: &Container, pos: &[[f64; 2]], s: &[f64]) -> f64 {
    let frame = container.frame();
    let walls = container.walls();
    let mut r = container.inradius() / s.iter().cloned().fold(1.0, f64::max);
    for (i, p) in pos.iter().enumerate() {
        for w in &walls {
            r = r.min((w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset) / s[i]);
        }
        if let Some(rc) = container.circle_radius() {
            r = r.min((rc - (p[0] * p[0] + p[1] * p[1]).sqrt()) / s[i]);
        }
        for j in 0..i {
            let d = frame.min_image([pos[j][0] - p[0], pos[j][1] - p[1]]);
            r = r.min((d[0] * d[0] + d[1] * d[1]).sqrt() / (s[i] + s[j]));
        }
    }
    r
}

impl Simulation {
    /// Sets up a run: starting points, sizes, velocities, cell grid, calendar.
    pub fn new<R: Rng + ?Sized>(params: &Params, rng: &mut R) -> Result<Simulation, BilliardsError> {
        let container = params.container;
        let n = params.n;
        match container {
            Container::Torus { aspect } | Container::Strip { aspect } => {
                if !(aspect.is_finite() && aspect > 0.0) {
                    return Err(invalid("aspect", format!("must be a positive number, got {aspect}")));
                }
                if !(1e-3..=1e3).contains(&aspect) {
                    return Err(invalid("aspect", format!("must be between 1e-3 and 1e3, got {aspect}")));
                }
            }
            _ => {}
        }
        if n == 0 {
            return Err(invalid("n", "need at least one disk"));
        }
        if n > 50_000_000 {
            return Err(invalid("n", format!("{n} disks is more than this code supports (5e7)")));
        }
        if !(params.rate.is_finite() && params.rate > 0.0) {
            return Err(invalid("rate", format!("expansion rate E must be positive, got {}", params.rate)));
        }
        if !(params.stop_growth.is_finite() && params.stop_growth >= 0.0) {
            return Err(invalid(
                "stop",
                format!("must be a non-negative number, got {}", params.stop_growth),
            ));
        }
        if !(params.enlarge.is_finite() && params.enlarge >= 0.0 && params.enlarge <= 10.0) {
            return Err(invalid("enlarge", format!("λ must be in [0, 10], got {}", params.enlarge)));
        }
        let frame = container.frame();
        let area = container.area();
        let spacing = (area / n as f64).sqrt();

        // Positions.
        let positions: Vec<[f64; 2]> = match &params.start {
            Start::Random => {
                let mut v = Vec::with_capacity(n);
                while v.len() < n {
                    if let Some(p) = container.sample(rng.random::<f64>(), rng.random::<f64>()) {
                        v.push(p);
                    }
                }
                v
            }
            Start::Positions { positions, shrink } => {
                if positions.len() != n {
                    return Err(BilliardsError::BadStart(format!(
                        "{} positions given for {n} disks",
                        positions.len()
                    )));
                }
                if !(shrink.is_finite() && *shrink > 0.0 && *shrink <= 1.0) {
                    return Err(invalid("shrink", format!("must be in (0, 1], got {shrink}")));
                }
                if let Some(k) = positions.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
                    return Err(BilliardsError::BadStart(format!("position {k} is not finite")));
                }
                if let Some(k) = positions.iter().position(|p| !container.contains(*p, 0.0)) {
                    return Err(BilliardsError::BadStart(format!(
                        "position {k} {:?} is outside the {}",
                        positions[k],
                        container.name()
                    )));
                }
                positions.iter().map(|p| frame.wrap(*p)).collect()
            }
        };
        // Sizes: the enlarged disk is disk 0 of a random start, the most
        // central of a given one.
        let mut sizes = vec![1.0; n];
        if params.enlarge > 0.0 {
            let k = match &params.start {
                Start::Random => 0,
                Start::Positions { .. } => {
                    let c = centre(&container);
                    let dist = |p: &[f64; 2]| {
                        let d = frame.min_image([p[0] - c[0], p[1] - c[1]]);
                        d[0] * d[0] + d[1] * d[1]
                    };
                    (0..n).min_by(|&a, &b| dist(&positions[a]).total_cmp(&dist(&positions[b]))).unwrap_or(0)
                }
            };
            sizes[k] = 1.0 + params.enlarge;
        }
        let s_max = sizes.iter().cloned().fold(1.0, f64::max);
        let sum_s2: f64 = sizes.iter().map(|s| s * s).sum();
        // Upper bound on R: the disks' area cannot exceed the container's.
        let r_ub = (area / (PI * sum_s2)).sqrt().min(container.inradius() / s_max);
        let cutoff = 2.0 * s_max * r_ub * (1.0 + 1e-9);
        // Periodic cells must be at least twice as wide as the cutoff, so that
        // a disk never touches two images of the same disk.
        let narrow =
            (0..2).filter(|&k| frame.periodic[k]).map(|k| frame.width(k)).fold(f64::INFINITY, f64::min);
        if cutoff >= 0.5 * narrow {
            // Smallest n (equal disks) that passes: 4 sqrt(A / (π n)) < narrow / 2.
            let min = (64.0 * area / (PI * narrow * narrow)).floor() as usize + 1;
            return Err(BilliardsError::TooFewDisks { n, container: container.name(), min: min.max(n + 1) });
        }
        let r0 = match &params.start {
            Start::Random => 0.0,
            Start::Positions { shrink, .. } => {
                let r = max_radius(&container, &positions, &sizes);
                if r <= 0.0 || !r.is_finite() {
                    return Err(BilliardsError::BadStart("two centres coincide or touch a wall".into()));
                }
                r * shrink
            }
        };

        // The skin, kept small enough that reaches stay below half a period.
        let skin = (SKIN * r_ub).min(0.5 * (0.25 * narrow / s_max - r_ub));
        let reach_cutoff = 2.0 * s_max * (r_ub + skin) * (1.0 + 1e-9);
        let m = [
            ((frame.width(0) / reach_cutoff).floor() as usize).clamp(1, 1 << 15),
            ((frame.width(1) / reach_cutoff).floor() as usize).clamp(1, 1 << 15),
        ];
        let [a0, a1] = frame.basis;
        let shifts: [[f64; 2]; 16] = std::array::from_fn(|code| {
            let (s0, s1) = ((code % 3) as f64 - 1.0, (code / 3) as f64 - 1.0);
            if code < 9 { [s0 * a0[0] + s1 * a1[0], s0 * a0[1] + s1 * a1[1]] } else { [0.0; 2] }
        });
        let inv = frame.inverse();
        let mut sim = Simulation {
            container,
            frame,
            inv,
            m,
            walls: container.walls(),
            circle: container.circle_radius(),
            bodies: Vec::with_capacity(n),
            ids: (0..n as u32).collect(),
            cells: Grid::new(m[0] * m[1], 8),
            wraps: [wrap_table(m[0], frame.periodic[0]), wrap_table(m[1], frame.periodic[1])],
            shifts,
            neighbours: Grid::new(n, 16),
            anchors: vec![[0.0; 2]; n],
            reach: vec![0.0; n],
            skin,
            cal: Calendar::default(),
            now: 0.0,
            r0,
            g: 0.5 * params.rate * spacing,
            g_nominal: 0.5 * params.rate * spacing,
            virial: 0.0,
            pressure: 0.0,
            v2: 0.0,
            ke_dt: 0.0,
            window_dt: 0.0,
            load: vec![0.0; n],
            last_load: vec![0.0; n],
            speed: spacing,
            time_offset: 0.0,
            collisions: 0,
            next_window: params.effective_window(),
            window: params.effective_window(),
            stop_growth: params.stop_growth,
            max_collisions: params.max_collisions,
            last_r: r0,
            last_growth: f64::INFINITY,
            polish: params.polish,
            phi_scale: PI * sum_s2 / area,
            equal_sizes: sizes.iter().all(|&s| s == 1.0),
        };
        for (k, p) in positions.iter().enumerate() {
            // Box–Muller normal velocity components.
            let mut normal = || {
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random::<f64>();
                (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
            };
            let v = [normal(), normal()];
            sim.bodies.push(Body { x: *p, v, s: sizes[k], cell: 0, slot: 0, ver: 0 });
        }
        sim.normalise_velocities()?;
        sim.restart();
        Ok(sim)
    }

    fn cell_of(&self, p: [f64; 2]) -> usize {
        let q = [p[0] - self.frame.origin[0], p[1] - self.frame.origin[1]];
        let mut c = [0usize; 2];
        for k in 0..2 {
            let f = self.inv[k][0] * q[0] + self.inv[k][1] * q[1];
            c[k] = ((f * self.m[k] as f64).floor().max(0.0) as usize).min(self.m[k] - 1);
        }
        c[1] * self.m[0] + c[0]
    }

    /// Base radius `R` now.
    pub fn radius(&self) -> f64 {
        self.r0 + self.g * self.now
    }

    /// Current density.
    pub fn phi(&self) -> f64 {
        let r = self.radius();
        self.phi_scale * r * r
    }

    /// Pair and wall collisions processed so far.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether there are no disks (never true for a constructed simulation).
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// Grid dimensions (cells along each frame direction).
    pub fn grid(&self) -> [usize; 2] {
        self.m
    }

    /// Centre of body `b` now.
    #[inline]
    fn centre(&self, b: &Body) -> [f64; 2] {
        [b.x[0] + b.v[0] * self.now, b.x[1] + b.v[1] * self.now]
    }

    /// Changes body `i`'s velocity by `dv` now, keeping its centre.
    #[inline]
    fn kick(&mut self, i: usize, dv: [f64; 2]) {
        let now = self.now;
        let b = &mut self.bodies[i];
        b.v[0] += dv[0];
        b.v[1] += dv[1];
        b.x[0] -= dv[0] * now;
        b.x[1] -= dv[1] * now;
    }

    /// Removes the mean velocity (fully periodic cells) and rescales to an
    /// r.m.s. speed of one mean spacing per unit time (at a time origin).
    fn normalise_velocities(&mut self) -> Result<f64, BilliardsError> {
        debug_assert!(self.now == 0.0, "velocities are rescaled at a time origin");
        let n = self.bodies.len() as f64;
        if self.frame.periodic[0] && self.frame.periodic[1] && self.bodies.len() > 1 {
            let mut mean = [0.0; 2];
            for b in &self.bodies {
                mean[0] += b.v[0] / n;
                mean[1] += b.v[1] / n;
            }
            for b in &mut self.bodies {
                b.v[0] -= mean[0];
                b.v[1] -= mean[1];
            }
        }
        let ms: f64 = self.bodies.iter().map(|b| b.v[0] * b.v[0] + b.v[1] * b.v[1]).sum::<f64>() / n;
        if !ms.is_finite() {
            return Err(BilliardsError::Numerical("velocities became non-finite".into()));
        }
        if ms == 0.0 {
            return Ok(0.0);
        }
        let f = self.speed / ms.sqrt();
        for b in &mut self.bodies {
            b.v[0] *= f;
            b.v[1] *= f;
            b.ver = b.ver.wrapping_add(1);
        }
        self.v2 = n * self.speed * self.speed;
        Ok(ms)
    }

    /// Moves the time origin to now, re-anchors every body (renumbering
    /// large runs in cell order) and predicts every body afresh.
    fn restart(&mut self) {
        self.reset_time_origin();
        self.anchor_all(self.bodies.len() >= SORT_MIN_N);
        self.predict_all();
    }

    /// At a time origin: wraps every centre into the frame, anchors every
    /// body at its centre (optionally renumbering the bodies in cell order
    /// first), and rebuilds the cell grid and every neighbour list.
    fn anchor_all(&mut self, sort: bool) {
        debug_assert!(self.now == 0.0, "bodies are anchored at a time origin");
        let n = self.bodies.len();
        for k in 0..n {
            let x = self.frame.wrap(self.bodies[k].x);
            self.bodies[k].x = x;
            self.bodies[k].cell = self.cell_of(x) as u32;
        }
        if sort {
            self.sort_by_cell();
        }
        self.cells = Grid::new(self.m[0] * self.m[1], self.cells.cap);
        self.neighbours = Grid::new(n, self.neighbours.cap);
        let r = self.radius();
        for k in 0..n {
            let b = &mut self.bodies[k];
            b.slot = self.cells.push(b.cell as usize, k as u32);
            self.anchors[k] = b.x;
            self.reach[k] = b.s * (r + self.skin);
        }
        for k in 0..n {
            self.collect_neighbours(k, false);
        }
    }

    /// Fills body `i`'s neighbour list from the anchors in the 3 × 3 cells
    /// about its own; with `both`, also adds `i` to each neighbour's list.
    fn collect_neighbours(&mut self, i: usize, both: bool) {
        let mx = self.m[0];
        let ci = self.bodies[i].cell as usize;
        let (cx, cy) = (ci % mx, ci / mx);
        let a = self.anchors[i];
        let ri = self.reach[i];
        for &(ny, oy) in &self.wraps[1][cy..cy + 3] {
            if ny == u32::MAX {
                continue;
            }
            for &(nx, ox) in &self.wraps[0][cx..cx + 3] {
                if nx == u32::MAX {
                    continue;
                }
                let code = ox + 3 * oy;
                let sh = self.shifts[code as usize];
                let (o0, o1) = (sh[0] - a[0], sh[1] - a[1]);
                for &j in self.cells.get(ny as usize * mx + nx as usize) {
                    if j as usize == i {
                        continue;
                    }
                    let aj = self.anchors[j as usize];
                    let (d0, d1) = (aj[0] + o0, aj[1] + o1);
                    let sum = ri + self.reach[j as usize];
                    if d0 * d0 + d1 * d1 < sum * sum {
                        self.neighbours.push(i, j | code << INDEX_BITS);
                        if both {
                            self.neighbours.push(j as usize, i as u32 | (8 - code) << INDEX_BITS);
                        }
                    }
                }
            }
        }
    }

    /// Body `i` has reached the edge of its reach disk: takes it out of its
    /// neighbours' lists, wraps its centre into the frame (a jump by a
    /// lattice vector bumps its trajectory counter), anchors it at its centre
    /// and collects its neighbours afresh.
    fn escape(&mut self, i: usize) {
        for k in 0..self.neighbours.get(i).len() {
            let e = self.neighbours.get(i)[k];
            let j = (e & INDEX_MASK) as usize;
            let back = self.entry_of(j, mirrored(i, e));
            self.neighbours.swap_remove(j, back as u32);
        }
        self.neighbours.clear(i);
        let x = self.centre(&self.bodies[i]);
        let w = self.frame.wrap(x);
        if w != x {
            let b = &mut self.bodies[i];
            b.x = [b.x[0] + (w[0] - x[0]), b.x[1] + (w[1] - x[1])];
            b.ver = b.ver.wrapping_add(1);
        }
        let old = self.bodies[i].cell as usize;
        let new = self.cell_of(w);
        if new != old {
            let slot = self.bodies[i].slot;
            if let Some(moved) = self.cells.swap_remove(old, slot) {
                self.bodies[moved as usize].slot = slot;
            }
            let b = &mut self.bodies[i];
            b.slot = self.cells.push(new, i as u32);
            b.cell = new as u32;
        }
        self.anchors[i] = w;
        self.reach[i] = self.bodies[i].s * (self.radius() + self.skin);
        self.collect_neighbours(i, true);
    }

    /// The place of entry `e` in body `i`'s neighbour list (which holds it).
    #[inline]
    fn entry_of(&self, i: usize, e: u32) -> usize {
        let at = self.neighbours.get(i).iter().position(|&x| x == e);
        debug_assert!(at.is_some(), "neighbour lists are symmetric");
        at.unwrap_or(0)
    }

    /// Swaps entries 0 and `k` of body `i`'s neighbour list.
    #[inline]
    fn move_to_front(&mut self, i: usize, k: usize) {
        self.neighbours.row_mut(i).swap(0, k);
    }

    /// Moves the time origin to now.
    fn reset_time_origin(&mut self) {
        let now = self.now;
        for b in &mut self.bodies {
            b.x = [b.x[0] + b.v[0] * now, b.x[1] + b.v[1] * now];
        }
        self.r0 = self.radius();
        self.time_offset += now;
        self.now = 0.0;
    }

    /// Predicts every body afresh into an empty calendar (at a time origin,
    /// with fresh anchors).
    fn predict_all(&mut self) {
        let events: Vec<Event> = (0..self.bodies.len()).map(|i| self.next_event(i)).collect();
        self.cal.arrange(self.now, events.into_iter());
    }

    /// Predicts body `i`'s next event and puts it in the calendar.
    fn predict(&mut self, i: usize) {
        let e = self.next_event(i);
        self.cal.set(i, e);
    }

    /// Predicts body `i`'s next event just after a collision with the
    /// neighbour in entry `at` of its list, leaving that pair out: it now
    /// separates faster than the disks grow (normal speed `2σ' − v_n > σ'`,
    /// or it was left alone at `v_n ≥ σ'`), so it cannot touch again before
    /// one of them changes course. The entry is moved to the front of the
    /// list, which is then scanned from its second entry.
    fn predict_apart(&mut self, i: usize, at: usize) {
        self.move_to_front(i, at);
        let e = self.next_event_from(i, 1);
        self.cal.set(i, e);
    }

    /// Body `i`'s next event.
    fn next_event(&self, i: usize) -> Event {
        self.next_event_from(i, 0)
    }

    /// Body `i`'s next event over its neighbours from entry `from` on.
    fn next_event_from(&self, i: usize, from: usize) -> Event {
        if self.equal_sizes {
            self.next_event_sized::<true>(i, from)
        } else {
            self.next_event_sized::<false>(i, from)
        }
    }

    /// [`Simulation::next_event`], with `EQUAL` if every size factor is 1
    /// (the contact distance is then the same for every pair, and its
    /// terms are computed once).
    fn next_event_sized<const EQUAL: bool>(&self, i: usize, from: usize) -> Event {
        let now = self.now;
        let bi = self.bodies[i];
        let r_now = self.r0 + self.g * now;
        let g = self.g;
        let mut best_kind = K_PAIR;

        // The earliest contact time over the neighbours (a NaN for never,
        // which is never earlier) and its place in the list, kept by selects
        // rather than branches: which neighbour comes first is not
        // predictable. Two neighbours are tested at a time, one in each
        // lane of the vector unit (an odd list repeats its last entry in
        // the second lane), each lane keeping its own earliest; the place
        // is kept as the bits of a float so that its select stays in the
        // vector unit.
        let mut lane_t = [f64::INFINITY; 2];
        let mut lane_at = [0.0f64; 2];
        let list = self.neighbours.get(i).get(from..).unwrap_or_default();
        let len = list.len();
        let mut k = 0;
        while k < len {
            let at = [k, (k + 1).min(len - 1)];
            let at_f = at.map(|k| f64::from_bits(k as u64));
            let entry = at.map(|k| list[k]);
            let bj = entry.map(|e| &self.bodies[(e & INDEX_MASK) as usize]);
            let sh = entry.map(|e| &self.shifts[(e >> INDEX_BITS) as usize]);
            let w0: [f64; 2] = from_fn(|l| bj[l].v[0] - bi.v[0]);
            let w1: [f64; 2] = from_fn(|l| bj[l].v[1] - bi.v[1]);
            let d0: [f64; 2] = from_fn(|l| bj[l].x[0] + (sh[l][0] - bi.x[0]) + w0[l] * now);
            let d1: [f64; 2] = from_fn(|l| bj[l].x[1] + (sh[l][1] - bi.x[1]) + w1[l] * now);
            let ss: [f64; 2] = from_fn(|l| if EQUAL { 2.0 } else { bi.s + bj[l].s });
            let sig: [f64; 2] = from_fn(|l| ss[l] * r_now);
            let sigp: [f64; 2] = from_fn(|l| ss[l] * g);
            let b: [f64; 2] = from_fn(|l| d0[l] * w0[l] + d1[l] * w1[l] - sig[l] * sigp[l]);
            let a: [f64; 2] = from_fn(|l| w0[l] * w0[l] + w1[l] * w1[l] - sigp[l] * sigp[l]);
            let c: [f64; 2] = from_fn(|l| d0[l] * d0[l] + d1[l] * d1[l] - sig[l] * sig[l]);
            let mut u: [f64; 2] = from_fn(|l| approach_time(a[l], b[l], c[l]));
            // A lane overlapping by round-off takes the careful path (rare:
            // the pair that has just collided is left out).
            if (c[0] <= 0.0) | (c[1] <= 0.0) {
                u = from_fn(|l| contact_time(a[l], b[l], c[l], sig[l], sigp[l]));
            }
            let t: [f64; 2] = from_fn(|l| {
                let never = ((u[l] > 0.0) as u64).wrapping_sub(1);
                f64::from_bits((now + u[l]).to_bits() | never)
            });
            lane_at = from_fn(|l| if t[l] < lane_t[l] { at_f[l] } else { lane_at[l] });
            lane_t = from_fn(|l| if t[l] < lane_t[l] { t[l] } else { lane_t[l] });
            k += 2;
        }
        let l = (lane_t[1] < lane_t[0]) as usize;
        let (mut best_t, best_at) = (lane_t[l], lane_at[l].to_bits() as usize);
        // The winner's entry, and its trajectory counter now (at the
        // prediction).
        let best_entry = list.get(best_at).copied().unwrap_or(0);
        let mut best_other = best_entry;
        let best_ver = self.bodies.get((best_entry & INDEX_MASK) as usize).map_or(0, |b| b.ver);

        // Flat walls: gap h = n·x − offset − sR closes at rate g s − n·v.
        let xi = self.centre(&bi);
        let r_i = bi.s * r_now;
        let g_i = bi.s * g;
        for (k, w) in self.walls.iter().enumerate() {
            let h = w.normal[0] * xi[0] + w.normal[1] * xi[1] - w.offset - r_i;
            let rate = w.normal[0] * bi.v[0] + w.normal[1] * bi.v[1] - g_i;
            if rate < 0.0 {
                let t = now + h.max(0.0) / -rate;
                if t < best_t {
                    best_t = t;
                    best_kind = K_WALL;
                    best_other = k as u32;
                }
            }
        }
        // Circular wall: |x + v u| = (Rc − r) − g u.
        if let Some(rc) = self.circle
            && let Some(u) = exit_time(xi, bi.v, rc - r_i, g_i)
        {
            let t = now + u;
            if t < best_t {
                best_t = t;
                best_kind = K_CIRCLE;
                best_other = 0;
            }
        }
        // Escape from the reach disk: |p + v u| = room − g u with p the
        // offset from the anchor. The distance to the edge, |p + v u| −
        // (room − g u), is convex in u and negative now: if it is still
        // negative at the earliest event so far, the escape comes later.
        let a = self.anchors[i];
        let p = [xi[0] - a[0], xi[1] - a[1]];
        let room = self.reach[i] - r_i;
        let u = best_t - now;
        let (q0, q1, left) = (p[0] + bi.v[0] * u, p[1] + bi.v[1] * u, room - g_i * u);
        if !(left > 0.0 && q0 * q0 + q1 * q1 < left * left)
            && let Some(u) = exit_time(p, bi.v, room, g_i)
        {
            let t = now + u;
            if t < best_t {
                best_t = t;
                best_kind = K_ESCAPE;
                best_other = 0;
            }
        }

        Event { t: best_t, other: best_other, ver: best_ver, at: (from + best_at) as u32, kind: best_kind }
    }

    /// Elastic collision of `i` with the image `shifts[code]` of `j`.
    fn collide_pair(&mut self, i: usize, j: usize, code: u32) {
        let (bi, bj) = (self.bodies[i], self.bodies[j]);
        let (xi, xj) = (self.centre(&bi), self.centre(&bj));
        let sh = self.shifts[code as usize];
        let d = [xj[0] + sh[0] - xi[0], xj[1] + sh[1] - xi[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if len > 0.0 {
            let nrm = [d[0] / len, d[1] / len];
            let vn = (bj.v[0] - bi.v[0]) * nrm[0] + (bj.v[1] - bi.v[1]) * nrm[1];
            let sigp = (bi.s + bj.s) * self.g;
            if vn < sigp {
                let k = vn - sigp;
                self.virial -= k * len;
                self.v2 -= 2.0 * k * sigp;
                self.load[i] -= k;
                self.load[j] -= k;
                self.kick(i, [k * nrm[0], k * nrm[1]]);
                self.kick(j, [-k * nrm[0], -k * nrm[1]]);
            }
        }
        self.bodies[i].ver = self.bodies[i].ver.wrapping_add(1);
        self.bodies[j].ver = self.bodies[j].ver.wrapping_add(1);
    }

    fn reflect(&mut self, i: usize, nrm: [f64; 2]) {
        // `nrm` points into the container; the normal speed becomes 2g − v_n.
        let b = self.bodies[i];
        let g = b.s * self.g;
        let vn = b.v[0] * nrm[0] + b.v[1] * nrm[1];
        if vn < g {
            let k = 2.0 * (g - vn);
            self.v2 += 2.0 * k * g;
            self.kick(i, [k * nrm[0], k * nrm[1]]);
        }
        self.bodies[i].ver = b.ver.wrapping_add(1);
    }

    /// Processes events until `count` more collisions have happened or the
    /// next window boundary is reached; returns the number processed.
    fn run_until(&mut self, target: u64) -> Result<u64, BilliardsError> {
        let start = self.collisions;
        while self.collisions < target {
            let Some((i, e)) = self.cal.first() else {
                break;
            };
            self.now = e.t;
            match e.kind {
                K_PAIR => {
                    let j = (e.other & INDEX_MASK) as usize;
                    if self.bodies[j].ver != e.ver {
                        self.predict(i);
                        continue;
                    }
                    self.collide_pair(i, j, e.other >> INDEX_BITS);
                    self.collisions += 1;
                    // The partner's entry is where it was at the prediction
                    // unless an escape has rearranged the list since.
                    let at = if self.neighbours.get(i).get(e.at as usize) == Some(&e.other) {
                        e.at as usize
                    } else {
                        self.entry_of(i, e.other)
                    };
                    let back = self.entry_of(j, mirrored(i, e.other));
                    self.predict_apart(i, at);
                    self.predict_apart(j, back);
                }
                K_WALL => {
                    let w = self.walls[e.other as usize].normal;
                    self.reflect(i, w);
                    self.collisions += 1;
                    self.predict(i);
                }
                K_CIRCLE => {
                    let x = self.centre(&self.bodies[i]);
                    let l = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    if l > 0.0 {
                        self.reflect(i, [-x[0] / l, -x[1] / l]);
                    }
                    self.collisions += 1;
                    self.predict(i);
                }
                _ => {
                    self.escape(i);
                    self.predict(i);
                    continue;
                }
            }
        }
        Ok(self.collisions - start)
    }

    /// Processes `count` collisions (crossing window boundaries, with their
    /// velocity rescaling, but ignoring the stop rule). For benchmarks.
    pub fn step(&mut self, count: u64) -> Result<(), BilliardsError> {
        let target = self.collisions + count;
        while self.collisions < target {
            let upto = target.min(self.next_window);
            if self.run_until(upto)? == 0 && self.collisions < upto {
                break;
            }
            if self.collisions >= self.next_window {
                self.end_window()?;
            }
        }
        Ok(())
    }

    fn end_window(&mut self) -> Result<f64, BilliardsError> {
        self.next_window = self.collisions + self.window;
        let r = self.radius();
        let growth = if r > 0.0 { (r - self.last_r) / r } else { f64::INFINITY };
        self.last_r = r;
        self.last_growth = growth;
        let dt = self.now;
        self.reset_time_origin();
        self.close_segment(dt)?;
        let g = self.scheduled_growth(r);
        // At the time origin a new rate keeps R continuous.
        self.g = g;
        self.anchor_all(self.bodies.len() >= SORT_MIN_N);
        self.predict_all();
        Ok(growth)
    }

    /// Ends a stretch of constant kinetic scale, `dt` long, at a time
    /// origin: adds its time and its time-integrated kinetic energy to the
    /// window's, and rescales the velocities (the heat drain). Leaves the
    /// calendar to the caller.
    fn close_segment(&mut self, dt: f64) -> Result<(), BilliardsError> {
        let v2_end = self.v2;
        let v2_start = self.bodies.len() as f64 * self.speed * self.speed;
        // KE = Σ|v|²/2, averaged over the stretch (it only grows, smoothly).
        self.ke_dt += 0.25 * (v2_start + v2_end) * dt;
        self.window_dt += dt;
        self.normalise_velocities()?;
        Ok(())
    }

    /// Growth rate for the next window: the nominal one, unless that would
    /// grow the radius by more than [`APPROACH`] of its estimated distance
    /// to jamming within one window.
    ///
    /// Near jamming the reduced pressure `Z = PA/(NkT)` of hard disks is
    /// `≈ 1/(1 − R/R_J)`, and `Z − 1` is the collision virial over
    /// `2 Δt · KE`. Slowing the growth as `Z` rises keeps every window a
    /// small step of a quasi-static compression, so the disks can relax
    /// (straighten out, buckle chains) before the contacts close; at the
    /// nominal rate a fast run arrests in a Zeno sequence of collisions
    /// along nearly straight chains, long before the packing is
    /// mechanically jammed.
    fn scheduled_growth(&mut self, r: f64) -> f64 {
        let ke = std::mem::take(&mut self.ke_dt);
        let dt = std::mem::take(&mut self.window_dt);
        let virial = std::mem::take(&mut self.virial);
        std::mem::swap(&mut self.load, &mut self.last_load);
        self.load.iter_mut().for_each(|x| *x = 0.0);
        if !(dt > 0.0 && ke > 0.0 && virial > 0.0 && r > 0.0) {
            return self.g_nominal;
        }
        let z = virial / (2.0 * ke);
        self.pressure = z;
        if z < FREEZE_PRESSURE {
            return self.g_nominal;
        }
        // Relative distance to jamming ≈ 1/Z; allow APPROACH of it per window.
        let g = APPROACH * r / (z * dt);
        g.min(self.g_nominal)
    }

    /// Runs to jamming (or the collision limit, or until the observer says stop).
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<StopReason, BilliardsError> {
        loop {
            if self.collisions >= self.max_collisions {
                return Ok(StopReason::CollisionLimit);
            }
            let upto = self.next_window.min(self.max_collisions);
            let done = self.run_until(upto)?;
            if done == 0 && self.collisions < upto {
                // Empty calendar: nothing can move any more.
                return Ok(StopReason::Jammed);
            }
            if self.collisions < self.next_window {
                continue;
            }
            let growth = self.end_window()?;
            let p = Progress {
                collisions: self.collisions,
                phi: self.phi(),
                rel_growth: growth,
                pressure: self.pressure,
                time: self.time_offset + self.now,
            };
            if !observer.progress(&p) {
                return Ok(StopReason::Observer);
            }
            if growth < self.stop_growth {
                return Ok(StopReason::Jammed);
            }
        }
    }

    /// Renumbers the bodies in the order of their cells (cell by cell,
    /// each cell's bodies in their present order), so that neighbours sit
    /// close together in memory. Leaves the grid, the anchors and the
    /// neighbour lists to the caller (`anchor_all`).
    fn sort_by_cell(&mut self) {
        let mut start = vec![0usize; self.m[0] * self.m[1] + 1];
        for b in &self.bodies {
            start[b.cell as usize + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut order = vec![0usize; self.bodies.len()];
        for (k, b) in self.bodies.iter().enumerate() {
            let c = b.cell as usize;
            order[start[c]] = k;
            start[c] += 1;
        }
        self.bodies = order.iter().map(|&k| self.bodies[k]).collect();
        self.ids = order.iter().map(|&k| self.ids[k]).collect();
        self.load = order.iter().map(|&k| self.load[k]).collect();
        self.last_load = order.iter().map(|&k| self.last_load[k]).collect();
    }

    /// Puts per-body values back in the original numbering.
    fn by_id<T: Copy + Default>(&self, v: impl Iterator<Item = T>) -> Vec<T> {
        let mut out = vec![T::default(); self.bodies.len()];
        for (k, x) in v.enumerate() {
            out[self.ids[k] as usize] = x;
        }
        out
    }

    /// Centres (wrapped into the frame), size factors and base radius now,
    /// in the original numbering.
    pub(crate) fn state(&self) -> (Vec<[f64; 2]>, Vec<f64>, f64) {
        let pos = self.by_id(self.bodies.iter().map(|b| self.frame.wrap(self.centre(b))));
        let s = self.by_id(self.bodies.iter().map(|b| b.s));
        (pos, s, self.radius())
    }

    /// Analyses (and by default polishes) the current configuration.
    pub fn finish(&mut self, stop: StopReason) -> Packing {
        let (pos, s, r) = self.state();
        // Contacts of an unpolished packing are resolved to a few times the
        // distance to jamming.
        let resolution = if self.pressure > 0.0 { RESOLUTION_FACTOR / self.pressure } else { 1.0 };
        let load = self.by_id(self.last_load.iter().copied());
        let end = EndState { r, resolution, load: Some(&load), collisions: self.collisions, stop };
        finish_packing(self.container, pos, s, end, self.polish)
    }
}

/// A point at the middle of the container.
fn centre(c: &Container) -> [f64; 2] {
    match *c {
        Container::Torus { aspect } | Container::Strip { aspect } => [0.5, 0.5 * aspect],
        Container::Hexagon | Container::Circle => [0.0, 0.0],
        Container::Square => [0.5, 0.5],
        Container::Triangle => [0.5, crate::container::SQRT3 / 6.0],
    }
}

/// The neighbour table of one axis of `count` cells (see `Simulation::wraps`).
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

/// Short lists in one flat array (the bodies of each cell, the neighbours
/// of each body): list `c` is `items[c·cap .. c·cap + len[c]]`. A full
/// list doubles every list's capacity (items keep their slots), so there
/// is no allocation per event and no pointer to follow per list.
#[derive(Clone, Debug)]
struct Grid {
    cap: usize,
    len: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(lists: usize, cap: usize) -> Grid {
        Grid { cap, len: vec![0; lists], items: vec![0; lists * cap] }
    }

    #[inline]
    fn get(&self, c: usize) -> &[u32] {
        let start = c * self.cap;
        &self.items[start..start + self.len[c] as usize]
    }

    /// List `c`, mutable.
    #[inline]
    fn row_mut(&mut self, c: usize) -> &mut [u32] {
        let start = c * self.cap;
        &mut self.items[start..start + self.len[c] as usize]
    }

    /// Appends body `i` to cell `c`; returns its slot.
    fn push(&mut self, c: usize, i: u32) -> u32 {
        let slot = self.len[c] as usize;
        if slot == self.cap {
            let cap = 2 * self.cap;
            let mut items = vec![0; self.len.len() * cap];
            for (k, &l) in self.len.iter().enumerate() {
                let l = l as usize;
                items[k * cap..k * cap + l].copy_from_slice(&self.items[k * self.cap..k * self.cap + l]);
            }
            self.items = items;
            self.cap = cap;
        }
        self.items[c * self.cap + slot] = i;
        self.len[c] += 1;
        slot as u32
    }

    /// Empties list `c`.
    fn clear(&mut self, c: usize) {
        self.len[c] = 0;
    }

    /// Removes the entry in `slot` of list `c` by moving the last one there;
    /// returns the moved entry, if any.
    fn swap_remove(&mut self, c: usize, slot: u32) -> Option<u32> {
        let last = self.len[c] - 1;
        self.len[c] = last;
        let base = c * self.cap;
        if slot < last {
            let moved = self.items[base + last as usize];
            self.items[base + slot as usize] = moved;
            Some(moved)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pair_time_solves_the_contact_equation() {
        // Two disks approaching head on: d = 1, closing speed 1, σ0 = 0.5, σ' = 0.1.
        let (d, w, s0, sp) = (1.0, -1.0, 0.5, 0.1);
        let u = pair_time(w * w - sp * sp, d * w - s0 * sp, d * d - s0 * s0).unwrap();
        assert!((d + w * u - (s0 + sp * u)).abs() < 1e-14);
        // Receding faster than growth: never.
        assert!(pair_time(1.0 - 0.01, 1.0 - 0.05, 0.75).is_none());
        // Receding slower than growth: the growth catches up.
        let (w, sp) = (0.05, 0.1);
        let u = pair_time(w * w - sp * sp, d * w - s0 * sp, d * d - s0 * s0).unwrap();
        assert!((d + w * u - (s0 + sp * u)).abs() < 1e-12);
    }

    #[test]
    fn the_branch_free_contact_time_is_pair_time_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut signed = || 2.0 * rng.random::<f64>() - 1.0;
        for k in 0..100_000 {
            let (d, w) = ([signed(), signed()], [signed(), signed()]);
            // Gaps from overlapping to far; growth slower and faster than the speeds.
            let sig = (d[0] * d[0] + d[1] * d[1]).sqrt() * (1.0 + 0.1 * signed());
            let sigp = if k % 2 == 0 { 0.2 * signed().abs() } else { 3.0 * signed().abs() };
            let b = d[0] * w[0] + d[1] * w[1] - sig * sigp;
            let a = w[0] * w[0] + w[1] * w[1] - sigp * sigp;
            let c = d[0] * d[0] + d[1] * d[1] - sig * sig;
            let u = contact_time(a, b, c, sig, sigp);
            let old = if (b >= 0.0 && a >= 0.0)
                || (c <= 0.0 && b + sig * sigp >= (c + sig * sig).max(0.0).sqrt() * sigp)
            {
                None
            } else {
                pair_time(a, b, c)
            };
            match old {
                Some(0.0) => assert_eq!(u, f64::MIN_POSITIVE, "{a} {b} {c}"),
                Some(t) => assert_eq!(u.to_bits(), t.to_bits(), "{a} {b} {c}"),
                None => assert!(u.is_nan() || u <= 0.0, "{a} {b} {c}: {u}"),
            }
        }
    }

    #[test]
    fn collisions_conserve_momentum_on_the_torus_and_never_overlap() {
        let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, 200) };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut sim = Simulation::new(&params, &mut rng).unwrap();
        sim.run_until(20_000).unwrap();
        let p: [f64; 2] = sim.bodies.iter().fold([0.0, 0.0], |a, b| [a[0] + b.v[0], a[1] + b.v[1]]);
        assert!(p[0].abs() < 1e-9 && p[1].abs() < 1e-9, "{p:?}");
        let (pos, s, r) = sim.state();
        let rmax = max_radius(&sim.container, &pos, &s);
        assert!(rmax >= r * (1.0 - 1e-9), "overlap: fits {rmax}, radius {r}");
        assert!(sim.phi() > 0.3);
    }

    #[test]
    fn disks_stay_inside_every_hard_container() {
        for c in [Container::Square, Container::Circle, Container::Triangle, Container::Strip { aspect: 0.3 }]
        {
            let params = Params { rate: 0.5, ..Params::new(c, 60) };
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut sim = Simulation::new(&params, &mut rng).unwrap();
            sim.step(30_000).unwrap();
            let (pos, s, r) = sim.state();
            let rmax = max_radius(&c, &pos, &s);
            assert!(rmax >= r * (1.0 - 1e-9), "{c}: fits {rmax}, radius {r}");
            assert!(sim.phi() > 0.4, "{c}: phi {}", sim.phi());
        }
    }

    #[test]
    fn renumbering_in_cell_order_keeps_the_state_and_the_original_order() {
        let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, 300) };
        let mut sim = Simulation::new(&params, &mut ChaCha8Rng::seed_from_u64(4)).unwrap();
        sim.step(3_000).unwrap();
        let before = sim.state();
        sim.reset_time_origin();
        sim.anchor_all(true);
        sim.predict_all();
        assert_eq!(sim.state(), before);
        let cells: Vec<u32> = sim.bodies.iter().map(|b| b.cell).collect();
        assert!(cells.windows(2).all(|w| w[0] <= w[1]), "bodies not in cell order");
        for (k, b) in sim.bodies.iter().enumerate() {
            assert_eq!(sim.cells.get(b.cell as usize)[b.slot as usize] as usize, k);
        }
        // The renumbered run goes on without overlaps.
        sim.step(3_000).unwrap();
        let (pos, s, r) = sim.state();
        assert!(max_radius(&sim.container, &pos, &s) >= r * (1.0 - 1e-9));
    }

    /// Brute force: every pair whose reach disks overlap lists the other,
    /// with the image code of the nearest image, and no other pair does;
    /// every body is inside its reach disk and listed in its anchor's cell.
    fn check_neighbour_lists(sim: &mut Simulation) {
        let n = sim.bodies.len();
        let r = sim.radius();
        for i in 0..n {
            let b = sim.bodies[i];
            let x = sim.centre(&b);
            let off = [x[0] - sim.anchors[i][0], x[1] - sim.anchors[i][1]];
            let room = sim.reach[i] - b.s * r;
            assert!((off[0] * off[0] + off[1] * off[1]).sqrt() <= room * (1.0 + 1e-9) + 1e-15, "{i} escaped");
            assert_eq!(sim.cells.get(b.cell as usize)[b.slot as usize] as usize, i);
            let mut listed: Vec<u32> = sim.neighbours.get(i).to_vec();
            listed.sort_unstable();
            let mut expected = Vec::new();
            for j in 0..n {
                let d = sim.frame.min_image([
                    sim.anchors[j][0] - sim.anchors[i][0],
                    sim.anchors[j][1] - sim.anchors[i][1],
                ]);
                if j != i && d[0] * d[0] + d[1] * d[1] < (sim.reach[i] + sim.reach[j]).powi(2) {
                    let code = (0..9)
                        .find(|&c| {
                            let sh = sim.shifts[c];
                            let e = [
                                sim.anchors[j][0] + sh[0] - sim.anchors[i][0] - d[0],
                                sim.anchors[j][1] + sh[1] - sim.anchors[i][1] - d[1],
                            ];
                            e[0].abs() + e[1].abs() < 1e-9
                        })
                        .expect("image within one period");
                    expected.push(j as u32 | (code as u32) << INDEX_BITS);
                }
            }
            expected.sort_unstable();
            assert_eq!(listed, expected, "neighbours of {i}");
            for &e in sim.neighbours.get(i) {
                let j = (e & INDEX_MASK) as usize;
                let back = sim.neighbours.get(j).iter().filter(|&&x| x == mirrored(i, e)).count();
                assert_eq!(back, 1, "{j} lists {i} once, by the opposite image");
            }
        }
    }

    #[test]
    fn neighbour_lists_stay_exact_through_escapes_and_windows() {
        let cases = [
            (Container::Torus { aspect: 0.8 }, 0.0),
            (Container::Hexagon, 0.0),
            (Container::Strip { aspect: 0.4 }, 0.0),
            (Container::Torus { aspect: 1.0 }, 0.5),
        ];
        for (c, enlarge) in cases {
            let params = Params { rate: 1.0, window: 3_000, enlarge, ..Params::new(c, 150) };
            let mut sim = Simulation::new(&params, &mut ChaCha8Rng::seed_from_u64(8)).unwrap();
            check_neighbour_lists(&mut sim);
            for _ in 0..5 {
                sim.step(1_700).unwrap();
                check_neighbour_lists(&mut sim);
                let (pos, s, r) = sim.state();
                assert!(max_radius(&sim.container, &pos, &s) >= r * (1.0 - 1e-9), "{c}: overlap");
            }
            assert!(sim.phi() > 0.5, "{c}: phi {}", sim.phi());
        }
    }

    #[test]
    fn a_full_cell_doubles_the_capacity_and_keeps_every_slot() {
        let mut g = Grid::new(3, 8);
        let slots: Vec<u32> = (0..20).map(|i| g.push(1, i)).collect();
        g.push(0, 99);
        assert_eq!(slots, (0..20).collect::<Vec<u32>>());
        assert_eq!(g.get(1), (0..20).collect::<Vec<u32>>().as_slice());
        assert_eq!(g.get(0), &[99]);
        assert_eq!(g.swap_remove(1, 3), Some(19));
        assert_eq!(g.get(1)[3], 19);
        assert_eq!(g.swap_remove(1, 18), None);
        assert_eq!(g.get(1).len(), 18);
    }

    #[test]
    fn no_collision_loop_for_a_round_off_overlap_that_already_separates() {
        // Regression: two disks overlapping by round-off and separating a
        // little faster than they grow were predicted to collide at once,
        // for ever (`collide_pair` leaves such a pair alone), freezing time.
        let params = Params {
            rate: 1.0,
            start: Start::Positions { positions: vec![[0.3, 0.5], [0.7, 0.5]], shrink: 0.5 },
            ..Params::new(Container::Square, 2)
        };
        let mut sim = Simulation::new(&params, &mut ChaCha8Rng::seed_from_u64(0)).unwrap();
        let r = sim.radius();
        let sigp = 2.0 * sim.g;
        sim.bodies[0].x = [0.5 - r * (1.0 - 1e-9), 0.5];
        sim.bodies[1].x = [0.5 + r * (1.0 - 1e-9), 0.5];
        sim.bodies[0].v = [-0.5 * sigp * (1.0 + 1e-12), 0.0];
        sim.bodies[1].v = [0.5 * sigp * (1.0 + 1e-12), 0.0];
        sim.predict(0);
        let e = sim.cal.event(0);
        assert!(!(e.kind == K_PAIR && e.t <= sim.now), "immediate collision predicted: {e:?}");
    }

    #[test]
    fn too_few_disks_on_a_torus_is_an_error() {
        let params = Params::new(Container::Torus { aspect: 1.0 }, 3);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let e = Simulation::new(&params, &mut rng).unwrap_err();
        assert!(matches!(e, BilliardsError::TooFewDisks { min, .. } if min > 3), "{e}");
    }
}
