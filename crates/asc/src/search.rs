//! The adaptive-shrinking-cell search (Atkinson, Jiao & Torquato 2012,
//! Sec. III): cycles of random particle movements and random cell strains
//! biased to shrink the cell, followed for convex shapes by a fine-tuning
//! pass from the best packing found. Whenever a stage stalls, and at the end,
//! the best packing is polished by sequential linear programming
//! ([`crate::polish()`]).

use crate::moves::{MoveSizes, StrainStep};
use crate::observer::{Control, Observer, Outcome, Phase, Progress};
use crate::packing::{Blocker, Neighbourhood, Packing, SEARCH_TOLERANCE};
use crate::polish::{Polish, polish};
use crate::schedule::{Schedule, Stage};
use crate::start::{StartKind, inverted_copies, random_start_with};
use densest_shapes::{Shape, Vec2};
use nalgebra::Matrix2;
use rand::Rng;

/// Runs the schedule from `start`. The result depends only on the inputs and
/// the random stream `rng`.
pub fn search<R: Rng>(
    shape: &Shape,
    start: Packing,
    schedule: &Schedule,
    rng: &mut R,
    observer: &mut impl Observer,
) -> Outcome {
    SeedSearch::from_start(shape, start, schedule).run(rng, observer)
}

/// Runs `schedule.quenches` quick compressions of `n` particles from random
/// starts of density `start_density`, then [`search`]'s main stage and
/// fine-tuning from the densest packing they reached.
pub fn search_from_random<R: Rng>(
    shape: &Shape,
    n: usize,
    start_density: f64,
    schedule: &Schedule,
    rng: &mut R,
    observer: &mut impl Observer,
) -> Outcome {
    SeedSearch::from_random(shape, n, start_density, schedule).run(rng, observer)
}

/// One seed's search ([`search`] or [`search_from_random`]) that can be
/// advanced a few cycles at a time, so that a few threads can take turns on
/// many seeds. However the run is cut, it makes the same moves with the same
/// random numbers, as long as each call gets the seed's own stream.
pub struct SeedSearch<'a> {
    shape: &'a Shape,
    schedule: &'a Schedule,
    /// The quench stage and its paired-rotation variant.
    quench: Stage,
    paired_quench: Stage,
    /// Particles and density of the random starts.
    n: usize,
    start_density: f64,
    /// Given packings quenched after the random starts
    /// ([`SeedSearch::from_random_with_starts`]).
    starts: Vec<Packing>,
    step: Step<'a>,
}

/// Where a [`SeedSearch`] is.
enum Step<'a> {
    /// Quenches still to start, from `q` (the first call starts it).
    NextQuench { q: usize, totals: (usize, u64), best: Option<Box<Search<'a>>> },
    /// Quench `q`; `single` for the one-particle quench that an
    /// inverted-lattice start is copied from.
    Quench { q: usize, single: bool, state: Box<Search<'a>>, run: StageRun, best: Option<Box<Search<'a>>> },
    /// The main stage, or fine-tuning.
    Stage { fine: bool, state: Box<Search<'a>>, run: StageRun },
    /// Finished.
    Done(Outcome),
    /// Only while a step is being replaced.
    Moving,
}

/// How a stage cycle ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum StageStatus {
    Going,
    Ended,
    Stopped,
}

impl<'a> SeedSearch<'a> {
    /// [`search`]'s schedule from `start`.
    pub fn from_start(shape: &'a Shape, start: Packing, schedule: &'a Schedule) -> SeedSearch<'a> {
        let state = Box::new(Search::new(shape, start));
        let run = StageRun::new(&schedule.main, &state);
        let n = state.packing.len();
        SeedSearch::with_step(shape, schedule, n, 0.0, Step::Stage { fine: false, state, run })
    }

    /// [`search_from_random`]'s schedule for `n` particles.
    pub fn from_random(
        shape: &'a Shape,
        n: usize,
        start_density: f64,
        schedule: &'a Schedule,
    ) -> SeedSearch<'a> {
        let step = Step::NextQuench { q: 0, totals: (0, 0), best: None };
        SeedSearch::with_step(shape, schedule, n, start_density, step)
    }

    /// [`SeedSearch::from_random`] whose quenches also start from each of
    /// the given overlap-free packings of `n` particles (after the
    /// `schedule.quenches` random ones, none if that is zero), each with its
    /// cell expanded by the main stage's [`Stage::reexpansion`] (less if that
    /// makes a non-convex shape overlap) so that the quench can leave it.
    /// A quench from a start counts the start itself as its best packing
    /// so far, so the outcome is never less dense than the densest start,
    /// even when the observer stops the run early. With no starts this is
    /// [`SeedSearch::from_random`], move for move.
    pub fn from_random_with_starts(
        shape: &'a Shape,
        n: usize,
        start_density: f64,
        schedule: &'a Schedule,
        starts: Vec<Packing>,
    ) -> SeedSearch<'a> {
        assert!(starts.iter().all(|p| p.len() == n), "every start has n particles");
        let mut search = SeedSearch::from_random(shape, n, start_density, schedule);
        search.starts = starts;
        search
    }

    fn with_step(
        shape: &'a Shape,
        schedule: &'a Schedule,
        n: usize,
        start_density: f64,
        step: Step<'a>,
    ) -> Self {
        let quench = Stage { reexpansion: 0.0, ..schedule.main.clone() };
        let paired_quench = Stage { paired_rotations: true, ..quench.clone() };
        SeedSearch { shape, schedule, quench, paired_quench, n, start_density, starts: Vec::new(), step }
    }

    /// The number of quenches from random starts: at least one when there
    /// is no given start.
    fn random_quenches(&self) -> usize {
        if self.starts.is_empty() { self.schedule.quenches.max(1) } else { self.schedule.quenches }
    }

    /// `out`, or the densest given start if that is denser (for a run the
    /// observer stopped before the starts' quenches ran).
    fn at_least_the_starts(&self, mut out: Outcome) -> Outcome {
        let area = self.shape.area();
        let densest = self.starts.iter().max_by(|a, b| a.density(area).total_cmp(&b.density(area)));
        if let Some(start) = densest.filter(|p| p.density(area) > out.phi) {
            out.phi = start.density(area);
            out.best = start.clone();
        }
        out
    }

    /// Runs to the end.
    pub fn run<R: Rng>(mut self, rng: &mut R, observer: &mut impl Observer) -> Outcome {
        loop {
            if let Some(out) = self.advance(rng, observer, || true) {
                return out;
            }
        }
    }

    /// Runs cycles while `go_on()` says so after each one (polishing runs
    /// whole); returns the outcome once the schedule is done.
    pub fn advance<R: Rng>(
        &mut self,
        rng: &mut R,
        observer: &mut impl Observer,
        mut go_on: impl FnMut() -> bool,
    ) -> Option<Outcome> {
        let polish = self.schedule.polish.as_ref();
        loop {
            match std::mem::replace(&mut self.step, Step::Moving) {
                Step::NextQuench { q, totals, best } => self.start_quench(q, totals, best, rng),
                Step::Quench { q, single, mut state, mut run, best } => {
                    let stage = self.quench_stage(q, single);
                    let status = state.stage_cycle(&mut run, stage, Phase::Quench, polish, rng, observer);
                    self.step = match status {
                        StageStatus::Going => Step::Quench { q, single, state, run, best },
                        _ => self.end_quench(q, single, state, best, status == StageStatus::Stopped, rng),
                    };
                    if status == StageStatus::Going && !go_on() {
                        return None;
                    }
                }
                Step::Stage { fine, mut state, mut run } => {
                    let (stage, phase) = match (&self.schedule.fine_tune, fine) {
                        (Some(ft), true) => (&ft.stage, Phase::FineTune),
                        _ => (&self.schedule.main, Phase::Main),
                    };
                    let status = state.stage_cycle(&mut run, stage, phase, polish, rng, observer);
                    self.step = match status {
                        StageStatus::Going => Step::Stage { fine, state, run },
                        _ => self.end_stage(fine, state, status == StageStatus::Stopped, observer),
                    };
                    if status == StageStatus::Going && !go_on() {
                        return None;
                    }
                }
                Step::Done(out) => return Some(out),
                Step::Moving => unreachable!("a step is always put back"),
            }
        }
    }

    /// The stage of quench `q` (`single`: of its one-particle quench).
    fn quench_stage(&self, q: usize, single: bool) -> &Stage {
        let kind = self.schedule.starts.for_start(q);
        let random = q < self.random_quenches();
        if random && !single && matches!(kind, StartKind::InvertedPairs | StartKind::InvertedLattice) {
            &self.paired_quench
        } else {
            &self.quench
        }
    }

    /// Starts quench `q`, or the main stage once the quenches are done.
    fn start_quench<R: Rng>(
        &mut self,
        q: usize,
        totals: (usize, u64),
        best: Option<Box<Search<'a>>>,
        rng: &mut R,
    ) {
        let (shape, n) = (self.shape, self.n);
        if q >= self.random_quenches() + self.starts.len() {
            let b = best.expect("one quench ran");
            let state = Box::new(Search::continuing(shape, b.best, totals, Some(b.best_phi_all)));
            let run = StageRun::new(&self.schedule.main, &state);
            self.step = Step::Stage { fine: false, state, run };
            return;
        }
        let best_phi_all = best.as_ref().map(|b| b.best_phi_all);
        if let Some(given) = q.checked_sub(self.random_quenches()).map(|k| self.starts[k].clone()) {
            let mut state = Box::new(Search::continuing(shape, given, totals, best_phi_all));
            state.reexpand(self.schedule.main.reexpansion);
            let run = StageRun::new(self.quench_stage(q, false), &state);
            self.step = Step::Quench { q, single: false, state, run, best };
            return;
        }
        let kind = self.schedule.starts.for_start(q);
        let single = kind == StartKind::InvertedLattice && n >= 2;
        let start = if single {
            // The one-particle quench that the copies are made of.
            random_start_with(shape, 1, self.start_density, StartKind::Random, rng)
        } else {
            random_start_with(shape, n, self.start_density, kind, rng)
        };
        let state = Box::new(Search::continuing(shape, start, totals, best_phi_all));
        let mut run = StageRun::new(self.quench_stage(q, single), &state);
        run.rotate_all = kind == StartKind::Spread;
        self.step = Step::Quench { q, single, state, run, best };
    }

    /// What follows quench `q`.
    fn end_quench<R: Rng>(
        &self,
        q: usize,
        single: bool,
        state: Box<Search<'a>>,
        mut best: Option<Box<Search<'a>>>,
        stopped: bool,
        rng: &mut R,
    ) -> Step<'a> {
        let (shape, n) = (self.shape, self.n);
        let totals = (state.cycles, state.trial_moves);
        if single {
            if stopped {
                let b = best.unwrap_or_else(|| {
                    let start = random_start_with(shape, n, self.start_density, StartKind::Random, rng);
                    Box::new(Search::new(shape, start))
                });
                return Step::Done(self.at_least_the_starts(b.stopped_outcome(totals)));
            }
            let best_phi_all = best.as_ref().map(|b| b.best_phi_all);
            let start = inverted_copies(shape, &state.best, n, (q / 2) % 2);
            let state = Box::new(Search::continuing(shape, start, totals, best_phi_all));
            let run = StageRun::new(self.quench_stage(q, false), &state);
            return Step::Quench { q, single: false, state, run, best };
        }
        if best.as_ref().is_none_or(|b| state.best_phi > b.best_phi) {
            best = Some(state);
        }
        if stopped {
            let out = best.expect("one quench ran").stopped_outcome(totals);
            return Step::Done(self.at_least_the_starts(out));
        }
        Step::NextQuench { q: q + 1, totals, best }
    }

    /// What follows the main stage (`fine` false) or fine-tuning: for convex
    /// shapes fine-tuning, then polishing.
    fn end_stage(
        &self,
        fine: bool,
        mut state: Box<Search<'a>>,
        mut stopped: bool,
        observer: &mut impl Observer,
    ) -> Step<'a> {
        if !fine
            && !stopped
            && let Some(ft) = self.schedule.fine_tune.as_ref().filter(|_| self.shape.is_convex())
        {
            let mut from = state.best.clone();
            from.lattice *= 1.0 + ft.expansion;
            state.restart_from(from);
            let run = StageRun::new(&ft.stage, &state);
            return Step::Stage { fine: true, state, run };
        }
        if let Some(p) = self.schedule.polish.as_ref().filter(|_| !stopped) {
            stopped = state.polish_best(p, observer);
        }
        Step::Done(state.outcome(stopped))
    }
}

/// The running state of one stage (see [`Search::stage_cycle`]).
struct StageRun {
    sizes: MoveSizes,
    strain: StrainStep,
    history: Vec<f64>,
    start_best: f64,
    expansion: f64,
    /// The next cycle's number, from 1.
    cycle: usize,
    /// A trial rotation turns every particle by the same angle (a quench
    /// from a [`StartKind::Spread`] start keeps its turns).
    rotate_all: bool,
}

impl StageRun {
    fn new(stage: &Stage, state: &Search<'_>) -> StageRun {
        StageRun {
            sizes: MoveSizes::new(stage.translation * state.radius, stage.rotation, state.radius),
            strain: stage.strain.clone(),
            history: Vec::with_capacity(stage.max_cycles.min(1 << 16)),
            start_best: state.best_phi,
            expansion: stage.reexpansion,
            cycle: 1,
            rotate_all: false,
        }
    }
}

struct Search<'a> {
    shape: &'a Shape,
    area: f64,
    radius: f64,
    packing: Packing,
    near: Neighbourhood,
    /// Scratch copies for the strain trials (kept to reuse their allocations).
    trial_packing: Packing,
    trial_near: Neighbourhood,
    best: Packing,
    best_phi: f64,
    /// Best density over all searches of this seed (for progress reports).
    best_phi_all: f64,
    cycles: usize,
    trial_moves: u64,
    /// Per particle, the pair that blocked its last rejected movement.
    move_blockers: Vec<Blocker>,
    /// The pair that made the last strain attempt fail.
    strain_blocker: Blocker,
}

impl<'a> Search<'a> {
    fn new(shape: &'a Shape, mut start: Packing) -> Search<'a> {
        start.wrap();
        start.reduce();
        let near = Neighbourhood::new(&start, shape.circumradius());
        let phi = start.density(shape.area());
        Search {
            shape,
            area: shape.area(),
            radius: shape.circumradius(),
            best: start.clone(),
            best_phi: phi,
            best_phi_all: phi,
            trial_packing: start.clone(),
            trial_near: near.clone(),
            move_blockers: vec![Blocker::default(); start.len()],
            packing: start,
            near,
            strain_blocker: Blocker::default(),
            cycles: 0,
            trial_moves: 0,
        }
    }

    /// A state from `start` that continues a seed's totals (cycles, trial
    /// moves) and, if given, its best density so far.
    fn continuing(
        shape: &'a Shape,
        start: Packing,
        totals: (usize, u64),
        best_phi_all: Option<f64>,
    ) -> Search<'a> {
        let mut state = Search::new(shape, start);
        (state.cycles, state.trial_moves) = totals;
        if let Some(phi) = best_phi_all {
            state.best_phi_all = phi;
        }
        state
    }

    /// The outcome of a run the observer stopped, with the seed's totals.
    fn stopped_outcome(mut self, totals: (usize, u64)) -> Outcome {
        (self.cycles, self.trial_moves) = totals;
        self.outcome(true)
    }

    fn restart_from(&mut self, mut from: Packing) {
        from.wrap();
        from.reduce();
        self.near = Neighbourhood::new(&from, self.radius);
        self.packing = from;
    }

    /// Polishes the best packing; returns whether the observer asked to stop.
    fn polish_best(&mut self, settings: &Polish, observer: &mut impl Observer) -> bool {
        let mut stopped = false;
        let mut cycle = 0;
        let area = self.area;
        let (mut best_all, moves) = (self.best_phi_all, self.trial_moves);
        let result = polish(self.shape, &self.best, settings, |p| {
            cycle += 1;
            let phi = p.density(area);
            best_all = best_all.max(phi);
            let progress = Progress {
                phase: Phase::Polish,
                cycle,
                max_cycles: settings.max_iterations,
                phi,
                best_phi: best_all,
                trial_moves: moves,
                packing: p,
            };
            stopped = observer.cycle(&progress) == Control::Stop;
            !stopped
        });
        let phi = result.packing.density(area);
        if phi > self.best_phi {
            self.best_phi = phi;
            self.best = result.packing;
            self.best_phi_all = self.best_phi_all.max(phi);
        }
        stopped
    }

    fn outcome(self, interrupted: bool) -> Outcome {
        Outcome {
            phi: self.best_phi,
            best: self.best,
            cycles: self.cycles,
            trial_moves: self.trial_moves,
            interrupted,
        }
    }

    /// Runs the next cycle of a stage; says whether the stage goes on, has
    /// ended (its last cycle, or a stall it does not re-expand from) or the
    /// observer stopped it. With `polish`, the best packing is polished
    /// whenever the stage stalls (before a re-expansion or the end), so that
    /// later search starts from the jammed optimum of its basin.
    fn stage_cycle<R: Rng>(
        &mut self,
        run: &mut StageRun,
        stage: &Stage,
        phase: Phase,
        polish: Option<&Polish>,
        rng: &mut R,
        observer: &mut impl Observer,
    ) -> StageStatus {
        if run.cycle > stage.max_cycles {
            return StageStatus::Ended;
        }
        let cycle = run.cycle;
        run.cycle += 1;
        self.movements(stage, &mut run.sizes, run.rotate_all, rng);
        self.strain(&mut run.strain, rng);
        self.cycles += 1;
        let phi = self.packing.density(self.area);
        if phi > self.best_phi {
            self.best_phi = phi;
            self.best.clone_from(&self.packing);
        }
        self.best_phi_all = self.best_phi_all.max(self.best_phi);
        let progress = Progress {
            phase,
            cycle,
            max_cycles: stage.max_cycles,
            phi,
            best_phi: self.best_phi_all,
            trial_moves: self.trial_moves,
            packing: &self.packing,
        };
        if observer.cycle(&progress) == Control::Stop {
            return StageStatus::Stopped;
        }
        run.history.push(self.best_phi.max(run.start_best));
        let w = stage.convergence_window;
        if w > 0 && run.history.len() > w {
            let then = run.history[run.history.len() - 1 - w];
            if self.best_phi - then <= stage.convergence_tol * self.best_phi {
                if let Some(p) = polish
                    && self.polish_best(p, observer)
                {
                    return StageStatus::Stopped;
                }
                if run.expansion < stage.min_reexpansion || run.expansion <= 0.0 {
                    return StageStatus::Ended;
                }
                self.reexpand(run.expansion);
                run.expansion *= stage.reexpand_ratio;
                run.sizes = MoveSizes::new(stage.translation * self.radius, stage.rotation, self.radius);
                run.strain = stage.strain.clone();
                run.history.clear();
            }
        }
        StageStatus::Going
    }

    /// Restarts from the best packing with the cell expanded by `expansion`
    /// (relative, per length). For a non-convex shape an expansion can create
    /// overlaps; then smaller ones are tried, and none if all fail.
    fn reexpand(&mut self, expansion: f64) {
        let mut e = expansion;
        for _ in 0..20 {
            let mut from = self.best.clone();
            from.lattice *= 1.0 + e;
            let near = Neighbourhood::new(&from, self.radius);
            if self.shape.is_convex() || !near.any_overlap_within(self.shape, SEARCH_TOLERANCE) {
                self.packing = from;
                self.near = near;
                return;
            }
            e *= 0.5;
        }
        self.restart_from(self.best.clone());
    }

    fn movements<R: Rng>(&mut self, stage: &Stage, sizes: &mut MoveSizes, rotate_all: bool, rng: &mut R) {
        let n = self.packing.len();
        for _ in 0..stage.moves_per_particle {
            for i in 0..n {
                self.trial_moves += 1;
                let rotate = rng.random::<f64>() < stage.rotation_probability;
                let p = self.near.position(i);
                let (c, s) = self.near.rotation(i);
                let partner = i ^ 1;
                if rotate && rotate_all {
                    let dtheta = sizes.rotation * (2.0 * rng.random::<f64>() - 1.0);
                    let ok = self.rotate_all(dtheta);
                    sizes.record_rotation(ok);
                } else if rotate && stage.paired_rotations && partner < n {
                    let dtheta = sizes.rotation * (2.0 * rng.random::<f64>() - 1.0);
                    let ok = self.rotate_pair(i, partner, dtheta);
                    sizes.record_rotation(ok);
                } else if rotate {
                    let dtheta = sizes.rotation * (2.0 * rng.random::<f64>() - 1.0);
                    let angle = self.packing.angle[i] + dtheta;
                    let (s2, c2) = angle.sin_cos();
                    let ok = !self.near.particle_overlaps_from(
                        self.shape,
                        i,
                        p,
                        c2,
                        s2,
                        &mut self.move_blockers[i],
                    );
                    sizes.record_rotation(ok);
                    if ok {
                        self.packing.angle[i] = angle.rem_euclid(std::f64::consts::TAU);
                        self.near.set_particle(i, p, c2, s2);
                    }
                } else {
                    let step = Vec2::new(2.0 * rng.random::<f64>() - 1.0, 2.0 * rng.random::<f64>() - 1.0)
                        * sizes.translation;
                    let q = p + step;
                    let ok =
                        !self.near.particle_overlaps_from(self.shape, i, q, c, s, &mut self.move_blockers[i]);
                    sizes.record_translation(ok);
                    if ok {
                        let inv = self.packing.lattice.try_inverse().unwrap_or_else(Matrix2::identity);
                        let f = densest_space::wrap_unit(inv * q);
                        self.packing.frac[i] = f;
                        self.near.set_particle(i, self.packing.lattice * f, c, s);
                    }
                }
            }
        }
        sizes.adapt(stage.target_acceptance);
    }

    /// Turns particles `i` and `j` by `dtheta` each if that creates no
    /// overlap (between them, with the others or with any image); returns
    /// whether it was kept.
    fn rotate_pair(&mut self, i: usize, j: usize, dtheta: f64) -> bool {
        let (pi, pj) = (self.near.position(i), self.near.position(j));
        let (ci, si) = self.near.rotation(i);
        let (ai, aj) = (self.packing.angle[i] + dtheta, self.packing.angle[j] + dtheta);
        let (si2, ci2) = ai.sin_cos();
        let (sj2, cj2) = aj.sin_cos();
        if self.near.particle_overlaps_from(self.shape, i, pi, ci2, si2, &mut self.move_blockers[i]) {
            return false;
        }
        self.near.set_particle(i, pi, ci2, si2);
        if self.near.particle_overlaps_from(self.shape, j, pj, cj2, sj2, &mut self.move_blockers[j]) {
            self.near.set_particle(i, pi, ci, si);
            return false;
        }
        self.near.set_particle(j, pj, cj2, sj2);
        self.packing.angle[i] = ai.rem_euclid(std::f64::consts::TAU);
        self.packing.angle[j] = aj.rem_euclid(std::f64::consts::TAU);
        true
    }

    /// Turns every particle by `dtheta` (each about its own centroid) if
    /// that creates no overlap; returns whether it was kept.
    fn rotate_all(&mut self, dtheta: f64) -> bool {
        for i in 0..self.packing.len() {
            let p = self.near.position(i);
            let (s2, c2) = (self.packing.angle[i] + dtheta).sin_cos();
            if self.near.particle_overlaps_from(self.shape, i, p, c2, s2, &mut self.move_blockers[i]) {
                for j in 0..i {
                    let (s, c) = self.packing.angle[j].sin_cos();
                    let pj = self.near.position(j);
                    self.near.set_particle(j, pj, c, s);
                }
                return false;
            }
            self.near.set_particle(i, p, c2, s2);
        }
        for a in &mut self.packing.angle {
            *a = (*a + dtheta).rem_euclid(std::f64::consts::TAU);
        }
        true
    }

    fn strain<R: Rng>(&mut self, strain: &mut StrainStep, rng: &mut R) {
        let mut max = strain.max;
        // The attempts differ only in the lattice: particles, angles and
        // cached rotations are copied once per step.
        let (trial, moved) = (&mut self.trial_near, &mut self.trial_packing);
        trial.clone_from(&self.near);
        moved.clone_from(&self.packing);
        for attempt in 0..strain.attempts {
            let eps = strain.sample(max, rng);
            let deformed = (Matrix2::identity() + eps) * self.packing.lattice;
            trial.set_lattice(deformed, self.radius);
            moved.lattice = deformed;
            trial.set_positions(moved);
            if !trial.any_overlap_from(self.shape, SEARCH_TOLERANCE, &mut self.strain_blocker) {
                if moved.reduce() {
                    trial.set_lattice(moved.lattice, self.radius);
                    trial.set_positions(moved);
                }
                std::mem::swap(&mut self.packing, &mut self.trial_packing);
                std::mem::swap(&mut self.near, &mut self.trial_near);
                strain.record_success(attempt, max);
                return;
            }
            max *= strain.shrink;
        }
        strain.record_failure();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::start::random_start_with;
    use densest_shapes::families;
    use rand::SeedableRng;

    #[test]
    fn rotating_all_together_keeps_the_turns_and_never_overlaps() {
        let shape = families::curved_triangle(0.7).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let start = random_start_with(&shape, 4, 0.5, StartKind::Spread, &mut rng);
        let tau = std::f64::consts::TAU;
        let turns =
            |p: &Packing| -> Vec<f64> { p.angle.iter().map(|a| (a - p.angle[0]).rem_euclid(tau)).collect() };
        let before = turns(&start);
        let mut state = Search::new(&shape, start);
        let stage = Stage { rotation_probability: 1.0, ..Stage::default() };
        let mut sizes = MoveSizes::new(0.1, 0.5, state.radius);
        state.movements(&stage, &mut sizes, true, &mut rng);
        assert!(state.packing.angle != state.best.angle, "some rotations were kept");
        for (a, b) in turns(&state.packing).iter().zip(&before) {
            let d = (a - b).rem_euclid(tau);
            assert!(d.min(tau - d) < 1e-9, "{a} vs {b}");
        }
        assert!(!Neighbourhood::new(&state.packing, state.radius).any_overlap(&shape));
    }
}
