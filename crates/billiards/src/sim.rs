//! The event-driven run: events taken from the calendar in time order,
//! windows of collisions, the stop rules, and the hand-over to the analysis.
//!
//! The parts, each owning its invariants: the bodies' trajectories
//! (`trajectories.rs`), their neighbour lists on the cell grid of their
//! anchors (`neighbours.rs`), the prediction of each body's next event
//! (`predict.rs`), the calendar holding exactly one event per body
//! (`calendar.rs`), and the windows with their pressure measurement, growth
//! schedule and stop rules (`window.rs`). A pair event records the
//! partner's trajectory counter; an event whose partner has changed course
//! since it was predicted is invalid, and is re-predicted for its owner
//! when it comes up.

use std::f64::consts::PI;

use rand::Rng;

use crate::analysis::{EndState, finish_packing};
use crate::calendar::{Calendar, Event, EventKind};
use crate::cells::CellGrid;
use crate::container::{Container, Frame};
use crate::neighbours::{INDEX_BITS, INDEX_MASK, Neighbours, mirrored};
use crate::packing::{Disk, Packing, StopReason};
use crate::params::{BilliardsError, Params, Start, check_memory};
use crate::predict::{Boundary, next_event};
use crate::progress::{Observer, Progress};
use crate::start::max_radius;
use crate::trajectories::Trajectories;
use crate::window::{Meter, Schedule};

/// Skin of the neighbour lists, in units of the largest radius the disks
/// can reach: a body's reach is its radius plus this much (scaled by its
/// size factor) when its list is built.
const SKIN: f64 = 0.2;

/// Largest number of cells of the neighbour grid along a frame direction.
const MAX_CELLS_PER_AXIS: usize = 1 << 15;

/// Runs of at least this many disks renumber them in cell order at the
/// start and at every window (smaller ones fit in cache anyway and keep
/// their numbering).
const SORT_MIN_N: usize = 4096;

/// Contact tolerance of an unpolished packing, in units of the estimated
/// relative distance to jamming `1/Z`.
const RESOLUTION_FACTOR: f64 = 30.0;

/// An event-driven simulation of growing disks.
#[derive(Clone, Debug)]
pub struct Simulation {
    container: Container,
    /// The container's frame: the cell grid's parallelogram and periods.
    frame: Frame,
    /// The container's walls.
    bounds: Boundary,
    /// The bodies, the clock and the growth law.
    traj: Trajectories,
    /// The neighbour lists on the cell grid of the anchors.
    nb: Neighbours,
    /// One event per body.
    cal: Calendar,
    /// The pressure measurement of the present window.
    meter: Meter,
    /// Window boundaries, growth rate schedule, stop rules.
    schedule: Schedule,
    /// Pair and wall collisions processed.
    collisions: u64,
    /// Whether `finish` polishes.
    polish: bool,
    /// Density per squared base radius.
    phi_scale: f64,
}

impl Simulation {
    /// Sets up a run: starting points, sizes, velocities, cell grid, calendar.
    pub fn new<R: Rng + ?Sized>(params: &Params, rng: &mut R) -> Result<Simulation, BilliardsError> {
        let container = params.container;
        let n = params.n;
        params.validate()?;
        check_memory(n)?;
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
            Start::Positions { positions, .. } => {
                if positions.len() != n {
                    return Err(BilliardsError::BadStart(format!(
                        "{} positions given for {n} disks",
                        positions.len()
                    )));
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
                    let c = crate::start::centre(&container);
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
        let grid = CellGrid::new(frame, reach_cutoff, MAX_CELLS_PER_AXIS);
        let g = 0.5 * params.rate * spacing;
        let remove_mean = frame.periodic[0] && frame.periodic[1];
        let traj = Trajectories::new(&positions, &sizes, (r0, g, spacing), remove_mean, rng)?;
        let window = params.effective_window();
        let mut sim = Simulation {
            container,
            frame,
            bounds: Boundary { walls: container.walls(), circle: container.circle_radius() },
            traj,
            nb: Neighbours::new(grid, n, skin),
            cal: Calendar::default(),
            meter: Meter::new(n),
            schedule: Schedule::new(window, params.stop_growth, params.max_collisions, r0, g),
            collisions: 0,
            polish: params.polish,
            phi_scale: PI * sum_s2 / area,
        };
        sim.restart();
        Ok(sim)
    }

    /// Base radius `R` now.
    pub fn radius(&self) -> f64 {
        self.traj.radius()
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
        self.traj.len()
    }

    /// Whether there are no disks (never true for a constructed simulation).
    pub fn is_empty(&self) -> bool {
        self.traj.len() == 0
    }

    /// Grid dimensions (cells along each frame direction).
    pub fn grid(&self) -> [usize; 2] {
        self.nb.grid().dims()
    }

    /// Moves the time origin to now, re-anchors every body (renumbering
    /// large runs in cell order) and predicts every body afresh.
    fn restart(&mut self) {
        self.traj.reset_time_origin();
        self.anchor_all(self.traj.len() >= SORT_MIN_N);
        self.predict_all();
    }

    /// At a time origin: wraps every centre into the frame, optionally
    /// renumbers the bodies in cell order (so that neighbours sit close
    /// together in memory), and anchors every body at its centre.
    fn anchor_all(&mut self, sort: bool) {
        self.traj.wrap_all(&self.frame);
        if sort {
            let order = self.nb.cell_order(&self.traj.bodies);
            self.traj.permute(&order);
            self.meter.permute(&order);
        }
        let r = self.traj.radius();
        self.nb.rebuild(&mut self.traj.bodies, r);
    }

    /// Body `i` has reached the edge of its reach disk: takes it out of its
    /// neighbours' lists, wraps its centre into the frame, anchors it at
    /// its centre and collects its neighbours afresh.
    fn escape(&mut self, i: usize) {
        self.nb.detach(i);
        let w = self.traj.wrap_centre(i, &self.frame);
        let reach = self.nb.reach_for(self.traj.bodies[i].s, self.traj.radius());
        self.nb.attach(&mut self.traj.bodies, i, w, reach);
    }

    /// Predicts every body afresh into an empty calendar (at a time origin,
    /// with fresh anchors).
    fn predict_all(&mut self) {
        let events: Vec<Event> =
            (0..self.traj.len()).map(|i| next_event(&self.traj, &self.nb, &self.bounds, i, 0)).collect();
        self.cal.arrange(self.traj.now, events.into_iter());
    }

    /// Predicts body `i`'s next event and puts it in the calendar.
    fn predict(&mut self, i: usize) {
        let e = next_event(&self.traj, &self.nb, &self.bounds, i, 0);
        self.cal.set(i, e);
    }

    /// Predicts body `i`'s next event just after a collision with the
    /// neighbour in entry `at` of its list, leaving that pair out: it now
    /// separates faster than the disks grow (normal speed `2σ' − v_n > σ'`,
    /// or it was left alone at `v_n ≥ σ'`), so it cannot touch again before
    /// one of them changes course. The entry is moved to the front of the
    /// list, which is then scanned from its second entry.
    fn predict_apart(&mut self, i: usize, at: usize) {
        self.nb.move_to_front(i, at);
        let e = next_event(&self.traj, &self.nb, &self.bounds, i, 1);
        self.cal.set(i, e);
    }

    /// Processes events until the collision count reaches `target` or the
    /// calendar runs empty; returns the number of collisions processed.
    fn run_until(&mut self, target: u64) -> Result<u64, BilliardsError> {
        let start = self.collisions;
        while self.collisions < target {
            let Some((i, e)) = self.cal.first() else {
                break;
            };
            self.traj.now = e.t;
            match e.kind {
                EventKind::Pair => {
                    let j = (e.other & INDEX_MASK) as usize;
                    if self.traj.bodies[j].ver != e.ver {
                        self.predict(i);
                        continue;
                    }
                    let shift = *self.nb.shift(e.other >> INDEX_BITS);
                    if let Some((k, len)) = self.traj.collide_pair(i, j, shift) {
                        self.meter.pair(i, j, k, len);
                    }
                    self.collisions += 1;
                    // The partner's entry is where it was at the prediction
                    // unless an escape has rearranged the list since.
                    let at = if self.nb.list(i).get(e.at as usize) == Some(&e.other) {
                        e.at as usize
                    } else {
                        self.nb.entry_of(i, e.other)
                    };
                    let back = self.nb.entry_of(j, mirrored(i, e.other));
                    self.predict_apart(i, at);
                    self.predict_apart(j, back);
                }
                EventKind::Wall => {
                    let w = self.bounds.walls[e.other as usize].normal;
                    self.traj.reflect(i, w);
                    self.collisions += 1;
                    self.predict(i);
                }
                EventKind::Circle => {
                    let x = self.traj.centre(&self.traj.bodies[i]);
                    let l = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    if l > 0.0 {
                        self.traj.reflect(i, [-x[0] / l, -x[1] / l]);
                    }
                    self.collisions += 1;
                    self.predict(i);
                }
                EventKind::Escape => {
                    self.escape(i);
                    self.predict(i);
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
            let upto = target.min(self.schedule.next_window());
            if self.run_until(upto)? == 0 && self.collisions < upto {
                break;
            }
            if self.collisions >= self.schedule.next_window() {
                self.end_window()?;
            }
        }
        Ok(())
    }

    /// Ends a window: moves the time origin to now, rescales the
    /// velocities, sets the growth rate for the next window, re-anchors and
    /// re-predicts every body; returns the relative growth of the radius
    /// over the window.
    fn end_window(&mut self) -> Result<f64, BilliardsError> {
        let r = self.traj.radius();
        let growth = self.schedule.end(self.collisions, r);
        let dt = self.traj.now;
        self.traj.reset_time_origin();
        // The stretch of constant kinetic scale ends (KE = Σ|v|²/2 only
        // grows, smoothly, over it); the heat drain rescales the velocities.
        let v2_start = self.traj.len() as f64 * self.traj.speed() * self.traj.speed();
        self.meter.add_stretch(v2_start, self.traj.v2(), dt);
        self.traj.normalise_velocities()?;
        let measured = self.meter.close(r);
        // At the time origin a new rate keeps R continuous.
        self.traj.g = self.schedule.growth_rate(r, measured);
        self.anchor_all(self.traj.len() >= SORT_MIN_N);
        self.predict_all();
        Ok(growth)
    }

    /// Runs to jamming (or the collision limit, or until the observer says stop).
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<StopReason, BilliardsError> {
        loop {
            let max = self.schedule.max_collisions();
            if self.collisions >= max {
                return Ok(StopReason::CollisionLimit);
            }
            let upto = self.schedule.next_window().min(max);
            let done = self.run_until(upto)?;
            if done == 0 && self.collisions < upto {
                // Empty calendar: nothing can move any more.
                return Ok(StopReason::Jammed);
            }
            if self.collisions < self.schedule.next_window() {
                continue;
            }
            let growth = self.end_window()?;
            let p = Progress {
                collisions: self.collisions,
                phi: self.phi(),
                rel_growth: growth,
                pressure: self.meter.pressure(),
                time: self.traj.time(),
            };
            if !observer.progress(&p) {
                return Ok(StopReason::Observer);
            }
            observer.window(&p, &|| self.disks());
            if self.schedule.jammed(growth) {
                return Ok(StopReason::Jammed);
            }
        }
    }

    /// The disks now: centres wrapped into the frame, radii, in the
    /// original numbering.
    pub fn disks(&self) -> Vec<Disk> {
        let (pos, s, r) = self.state();
        pos.iter().zip(&s).map(|(p, s)| Disk { x: p[0], y: p[1], r: s * r }).collect()
    }

    /// Centres (wrapped into the frame), size factors and base radius now,
    /// in the original numbering.
    pub(crate) fn state(&self) -> (Vec<[f64; 2]>, Vec<f64>, f64) {
        let t = &self.traj;
        let pos = t.by_id(t.bodies.iter().map(|b| self.frame.wrap(t.centre(b))));
        let s = t.by_id(t.bodies.iter().map(|b| b.s));
        (pos, s, self.radius())
    }

    /// Analyses (and by default polishes) the current configuration.
    pub fn finish(&mut self, stop: StopReason) -> Packing {
        let (pos, s, r) = self.state();
        // Contacts of an unpolished packing are resolved to a few times the
        // distance to jamming.
        let pressure = self.meter.pressure();
        let resolution = if pressure > 0.0 { RESOLUTION_FACTOR / pressure } else { 1.0 };
        let load = self.traj.by_id(self.meter.last_load().iter().copied());
        let end = EndState { r, resolution, load: Some(&load), collisions: self.collisions, stop };
        finish_packing(self.container, pos, s, end, self.polish)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::container::Container;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn collisions_conserve_momentum_on_the_torus_and_never_overlap() {
        let params = Params { rate: 1.0, ..Params::new(Container::Torus { aspect: 1.0 }, 200) };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut sim = Simulation::new(&params, &mut rng).unwrap();
        sim.run_until(20_000).unwrap();
        let p: [f64; 2] = sim.traj.bodies.iter().fold([0.0, 0.0], |a, b| [a[0] + b.v[0], a[1] + b.v[1]]);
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
        sim.traj.reset_time_origin();
        sim.anchor_all(true);
        sim.predict_all();
        assert_eq!(sim.state(), before);
        let cells: Vec<u32> = sim.traj.bodies.iter().map(|b| b.cell).collect();
        assert!(cells.windows(2).all(|w| w[0] <= w[1]), "bodies not in cell order");
        for (k, b) in sim.traj.bodies.iter().enumerate() {
            assert_eq!(sim.nb.members(b.cell as usize)[b.slot as usize] as usize, k);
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
        let n = sim.len();
        let r = sim.radius();
        let nb = &sim.nb;
        for i in 0..n {
            let b = sim.traj.bodies[i];
            let x = sim.traj.centre(&b);
            let off = [x[0] - nb.anchor(i)[0], x[1] - nb.anchor(i)[1]];
            let room = nb.reach(i) - b.s * r;
            assert!((off[0] * off[0] + off[1] * off[1]).sqrt() <= room * (1.0 + 1e-9) + 1e-15, "{i} escaped");
            assert_eq!(nb.members(b.cell as usize)[b.slot as usize] as usize, i);
            let mut listed: Vec<u32> = nb.list(i).to_vec();
            listed.sort_unstable();
            let mut expected = Vec::new();
            for j in 0..n {
                let (ai, aj) = (nb.anchor(i), nb.anchor(j));
                let d = sim.frame.min_image([aj[0] - ai[0], aj[1] - ai[1]]);
                if j != i && d[0] * d[0] + d[1] * d[1] < (nb.reach(i) + nb.reach(j)).powi(2) {
                    let code = (0..9)
                        .find(|&c| {
                            let sh = *nb.shift(c);
                            let e = [aj[0] + sh[0] - ai[0] - d[0], aj[1] + sh[1] - ai[1] - d[1]];
                            e[0].abs() + e[1].abs() < 1e-9
                        })
                        .expect("image within one period");
                    expected.push(j as u32 | code << INDEX_BITS);
                }
            }
            expected.sort_unstable();
            assert_eq!(listed, expected, "neighbours of {i}");
            for &e in nb.list(i) {
                let j = (e & INDEX_MASK) as usize;
                let back = nb.list(j).iter().filter(|&&x| x == mirrored(i, e)).count();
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
        let sigp = 2.0 * sim.traj.g;
        let b = &mut sim.traj.bodies;
        b[0].x = [0.5 - r * (1.0 - 1e-9), 0.5];
        b[1].x = [0.5 + r * (1.0 - 1e-9), 0.5];
        b[0].v = [-0.5 * sigp * (1.0 + 1e-12), 0.0];
        b[1].v = [0.5 * sigp * (1.0 + 1e-12), 0.0];
        sim.predict(0);
        let e = sim.cal.event(0);
        assert!(!(e.kind == EventKind::Pair && e.t <= sim.traj.now), "immediate collision predicted: {e:?}");
    }

    #[test]
    fn too_few_disks_on_a_torus_is_an_error() {
        let params = Params::new(Container::Torus { aspect: 1.0 }, 3);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let e = Simulation::new(&params, &mut rng).unwrap_err();
        assert!(matches!(e, BilliardsError::TooFewDisks { min, .. } if min > 3), "{e}");
    }
}
