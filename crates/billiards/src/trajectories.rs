//! The bodies' trajectories: straight lines between events, radii growing
//! linearly in time, elastic kicks at collisions.
//!
//! Positions are stored lazily: each body keeps its centre extrapolated
//! back to the time origin along its current velocity, so the centre at
//! time `t` is `x + v t` and a collision changes only the colliding
//! bodies. The time origin is moved to the present at every window.

use std::f64::consts::PI;

use rand::Rng;

use crate::container::Frame;
use crate::params::BilliardsError;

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
    /// Trajectory counter: bumped when the velocity changes or the centre
    /// jumps by a lattice vector.
    pub ver: u32,
    /// Cell of the anchor in the neighbour grid, kept by `Neighbours`
    /// (here, beside the rest of the body, for locality; with it the body
    /// is 56 bytes, whose index arithmetic is one instruction shorter than
    /// that of 48).
    pub cell: u32,
    /// Position of the body in its cell's list, kept by `Neighbours`.
    pub slot: u32,
}

/// The bodies, their original numbering, the clock and the growth law
/// `R(t) = r0 + g t` of the base radius.
#[derive(Clone, Debug)]
pub(crate) struct Trajectories {
    /// The bodies, in the present numbering.
    pub bodies: Vec<Body>,
    /// Original index (as given or drawn) of each body: large runs renumber
    /// the bodies in cell order for memory locality.
    ids: Vec<u32>,
    /// Time since the time origin.
    pub now: f64,
    /// Base radius at the time origin.
    pub r0: f64,
    /// Growth rate of the base radius.
    pub g: f64,
    /// Simulated time before the time origin.
    time_offset: f64,
    /// R.m.s. speed the velocities are rescaled to.
    speed: f64,
    /// Σ|v|² now (tracked through collisions).
    v2: f64,
    /// Whether the mean velocity is removed at a rescaling (fully periodic cells).
    remove_mean: bool,
    /// Whether every size factor is 1 (no enlarged disk).
    pub equal_sizes: bool,
}

impl Trajectories {
    /// Bodies at `positions` with size factors `sizes`, velocities drawn
    /// from a normal distribution and rescaled to r.m.s. speed `speed`;
    /// base radius `r0` growing at `g`.
    pub fn new<R: Rng + ?Sized>(
        positions: &[[f64; 2]],
        sizes: &[f64],
        (r0, g, speed): (f64, f64, f64),
        remove_mean: bool,
        rng: &mut R,
    ) -> Result<Trajectories, BilliardsError> {
        let n = positions.len();
        let mut bodies = Vec::with_capacity(n);
        for (k, p) in positions.iter().enumerate() {
            // Box–Muller normal velocity components.
            let mut normal = || {
                let u1: f64 = 1.0 - rng.random::<f64>();
                let u2: f64 = rng.random::<f64>();
                (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
            };
            let v = [normal(), normal()];
            bodies.push(Body { x: *p, v, s: sizes[k], ver: 0, cell: 0, slot: 0 });
        }
        let mut t = Trajectories {
            bodies,
            ids: (0..n as u32).collect(),
            now: 0.0,
            r0,
            g,
            time_offset: 0.0,
            speed,
            v2: 0.0,
            remove_mean,
            equal_sizes: sizes.iter().all(|&s| s == 1.0),
        };
        t.normalise_velocities()?;
        Ok(t)
    }

    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Base radius `R` now.
    #[inline]
    pub fn radius(&self) -> f64 {
        self.r0 + self.g * self.now
    }

    /// Simulated time since the start.
    pub fn time(&self) -> f64 {
        self.time_offset + self.now
    }

    /// R.m.s. speed the velocities are rescaled to.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Σ|v|² now.
    pub fn v2(&self) -> f64 {
        self.v2
    }

    /// Centre of body `b` now.
    #[inline]
    pub fn centre(&self, b: &Body) -> [f64; 2] {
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

    /// Elastic collision of `i` with the image of `j` shifted by `shift`:
    /// the normal relative velocity `v_n` becomes `2σ' − v_n`. Returns the
    /// momentum transfer `k` (negative) and the contact distance, unless
    /// the pair already separates faster than it grows. Both trajectory
    /// counters are bumped either way.
    #[inline]
    pub fn collide_pair(&mut self, i: usize, j: usize, shift: [f64; 2]) -> Option<(f64, f64)> {
        let (bi, bj) = (self.bodies[i], self.bodies[j]);
        let (xi, xj) = (self.centre(&bi), self.centre(&bj));
        let d = [xj[0] + shift[0] - xi[0], xj[1] + shift[1] - xi[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let mut transfer = None;
        if len > 0.0 {
            let nrm = [d[0] / len, d[1] / len];
            let vn = (bj.v[0] - bi.v[0]) * nrm[0] + (bj.v[1] - bi.v[1]) * nrm[1];
            let sigp = (bi.s + bj.s) * self.g;
            if vn < sigp {
                let k = vn - sigp;
                self.v2 -= 2.0 * k * sigp;
                self.kick(i, [k * nrm[0], k * nrm[1]]);
                self.kick(j, [-k * nrm[0], -k * nrm[1]]);
                transfer = Some((k, len));
            }
        }
        self.bodies[i].ver = self.bodies[i].ver.wrapping_add(1);
        self.bodies[j].ver = self.bodies[j].ver.wrapping_add(1);
        transfer
    }

    /// Reflection of body `i` off a wall with inward normal `nrm`: the
    /// normal speed becomes `2g − v_n`.
    #[inline]
    pub fn reflect(&mut self, i: usize, nrm: [f64; 2]) {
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

    /// Wraps body `i`'s centre now into `frame` (a jump by a lattice vector
    /// bumps its trajectory counter); returns the wrapped centre.
    pub fn wrap_centre(&mut self, i: usize, frame: &Frame) -> [f64; 2] {
        let x = self.centre(&self.bodies[i]);
        let w = frame.wrap(x);
        if w != x {
            let b = &mut self.bodies[i];
            b.x = [b.x[0] + (w[0] - x[0]), b.x[1] + (w[1] - x[1])];
            b.ver = b.ver.wrapping_add(1);
        }
        w
    }

    /// At a time origin: wraps every centre into `frame`.
    pub fn wrap_all(&mut self, frame: &Frame) {
        debug_assert!(self.now == 0.0, "bodies are wrapped at a time origin");
        for b in &mut self.bodies {
            b.x = frame.wrap(b.x);
        }
    }

    /// Moves the time origin to now.
    pub fn reset_time_origin(&mut self) {
        let now = self.now;
        for b in &mut self.bodies {
            b.x = [b.x[0] + b.v[0] * now, b.x[1] + b.v[1] * now];
        }
        self.r0 = self.radius();
        self.time_offset += now;
        self.now = 0.0;
    }

    /// Removes the mean velocity (if asked at construction) and rescales to
    /// the r.m.s. speed (at a time origin); returns the mean square speed
    /// before the rescaling.
    pub fn normalise_velocities(&mut self) -> Result<f64, BilliardsError> {
        debug_assert!(self.now == 0.0, "velocities are rescaled at a time origin");
        let n = self.bodies.len() as f64;
        if self.remove_mean && self.bodies.len() > 1 {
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

    /// Renumbers the bodies: new body `k` is old body `order[k]`.
    pub fn permute(&mut self, order: &[usize]) {
        self.bodies = order.iter().map(|&k| self.bodies[k]).collect();
        self.ids = order.iter().map(|&k| self.ids[k]).collect();
    }

    /// Puts per-body values back in the original numbering.
    pub fn by_id<T: Copy + Default>(&self, v: impl Iterator<Item = T>) -> Vec<T> {
        let mut out = vec![T::default(); self.bodies.len()];
        for (k, x) in v.enumerate() {
            out[self.ids[k] as usize] = x;
        }
        out
    }
}
