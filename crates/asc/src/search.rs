//! The adaptive-shrinking-cell search (Atkinson, Jiao & Torquato 2012,
//! Sec. III): cycles of random particle movements and random cell strains
//! biased to shrink the cell, followed for convex shapes by a fine-tuning
//! pass from the best packing found. Whenever a stage stalls, and at the end,
//! the best packing is polished by sequential linear programming
//! ([`crate::polish()`]).

use crate::moves::{MoveSizes, StrainStep};
use crate::packing::{Blocker, Neighbourhood, Packing, SEARCH_TOLERANCE};
use crate::polish::{Polish, polish};
use crate::start::{StartKind, inverted_copies, random_start_with};
use densest_shapes::{Shape, Vec2};
use nalgebra::Matrix2;
use rand::Rng;

/// Parameters of one ASC stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// Trial movements per particle per cycle (the paper uses ≥ 500).
    pub moves_per_particle: usize,
    /// Upper bound on the number of cycles.
    pub max_cycles: usize,
    /// Probability that a trial movement is a rotation (else a translation).
    pub rotation_probability: f64,
    /// Rotate particles in pairs `(0, 1), (2, 3), …`: a trial rotation of
    /// one turns its partner by the same angle (both about their own
    /// centroids), so pairs started inverted ([`StartKind::InvertedPairs`])
    /// stay inverted and the stage searches double lattices only. Quenches
    /// from inverted starts ([`StartKind`]) always rotate in pairs.
    pub paired_rotations: bool,
    /// Acceptance rate the movement sizes are steered towards.
    pub target_acceptance: f64,
    /// Initial maximum translation, in units of the circumradius.
    pub translation: f64,
    /// Initial maximum rotation, radians.
    pub rotation: f64,
    /// Random-strain settings.
    pub strain: StrainStep,
    /// Stop when the best density has grown by less than `convergence_tol`
    /// (relative) over the last `convergence_window` cycles.
    pub convergence_window: usize,
    /// See `convergence_window`.
    pub convergence_tol: f64,
    /// When the search stalls, restart from the best packing with the cell
    /// expanded by this much (relative, per length), then by `reexpand_ratio`
    /// times less at each further stall, until below `min_reexpansion`. Zero
    /// disables it: the stage then ends at its first stall.
    pub reexpansion: f64,
    /// See `reexpansion`.
    pub reexpand_ratio: f64,
    /// See `reexpansion`.
    pub min_reexpansion: f64,
}

impl Default for Stage {
    fn default() -> Stage {
        Stage {
            moves_per_particle: 100,
            max_cycles: 20_000,
            rotation_probability: 0.5,
            paired_rotations: false,
            target_acceptance: 0.4,
            translation: 0.2,
            rotation: 0.3,
            strain: StrainStep::default(),
            convergence_window: 200,
            convergence_tol: 1e-9,
            reexpansion: 1e-2,
            reexpand_ratio: 0.5,
            min_reexpansion: 1e-7,
        }
    }
}

/// The whole schedule: quick compressions from random starts, the main
/// search from the densest of them, for convex shapes fine-tuning, and the
/// polishing stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// Independent compressions from random dilute starts (each stops at
    /// its first stall) before the main search continues from the densest;
    /// only used by [`search_from_random`].
    pub quenches: usize,
    /// How the quenches' starts are made (only used by [`search_from_random`]).
    pub starts: StartKind,
    /// The main compression.
    pub main: Stage,
    /// Fine-tuning from the best packing (convex shapes only; `None` skips it).
    pub fine_tune: Option<FineTune>,
    /// Deterministic polishing (sequential linear programming) of the best
    /// packing whenever a quench or stage stalls, and at the end (`None`
    /// skips it).
    pub polish: Option<Polish>,
}

impl Default for Schedule {
    fn default() -> Schedule {
        Schedule {
            quenches: 8,
            starts: StartKind::Random,
            main: Stage::default(),
            fine_tune: Some(FineTune::default()),
            polish: Some(Polish::default()),
        }
    }
}

/// Fine-tuning: restart from the best packing with the cell expanded by
/// `expansion` (relative, per length) and movements and strains scaled down.
#[derive(Clone, Debug, PartialEq)]
pub struct FineTune {
    /// Relative expansion of the cell's lengths before restarting.
    pub expansion: f64,
    /// The stage to run (with small movements and strains).
    pub stage: Stage,
}

impl Default for FineTune {
    fn default() -> FineTune {
        FineTune {
            expansion: 1e-6,
            stage: Stage {
                translation: 1e-4,
                rotation: 1e-4,
                strain: StrainStep { max: 1e-5, ..StrainStep::default() },
                max_cycles: 5_000,
                convergence_window: 300,
                reexpansion: 0.0,
                ..Stage::default()
            },
        }
    }
}

/// Which part of the schedule is running.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// A quick compression from a random start.
    Quench,
    /// The main compression.
    Main,
    /// Fine-tuning.
    FineTune,
    /// Polishing by sequential linear programming (one "cycle" per kept step).
    Polish,
}

/// What the observer sees after each cycle.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Current phase.
    pub phase: Phase,
    /// Cycle number within the phase.
    pub cycle: usize,
    /// Cycle limit of the phase.
    pub max_cycles: usize,
    /// Density now.
    pub phi: f64,
    /// Best density so far (all phases).
    pub best_phi: f64,
    /// Trial particle movements so far (all phases).
    pub trial_moves: u64,
}

/// Whether to go on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Keep going.
    Continue,
    /// Stop now and return the best packing so far.
    Stop,
}

/// Receives progress; the library itself never prints.
pub trait Observer {
    /// Called after every cycle.
    fn cycle(&mut self, progress: &Progress) -> Control;
}

/// An observer that never stops the run.
pub struct Silent;

impl Observer for Silent {
    fn cycle(&mut self, _: &Progress) -> Control {
        Control::Continue
    }
}

/// The result of a search.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The densest packing visited.
    pub best: Packing,
    /// Its density.
    pub phi: f64,
    /// Cycles run, all phases.
    pub cycles: usize,
    /// Trial particle movements, all phases.
    pub trial_moves: u64,
    /// Whether the observer stopped the run early.
    pub interrupted: bool,
}

/// Runs the schedule from `start`. The result depends only on the inputs and
/// the random stream `rng`.
pub fn search<R: Rng>(
    shape: &Shape,
    start: Packing,
    schedule: &Schedule,
    rng: &mut R,
    observer: &mut impl Observer,
) -> Outcome {
    let state = Search::new(shape, start);
    finish(state, schedule, rng, observer)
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
    let quench = Stage { reexpansion: 0.0, ..schedule.main.clone() };
    let paired_quench = Stage { paired_rotations: true, ..quench.clone() };
    let polish = schedule.polish.as_ref();
    // The seed's running totals: cycles and trial moves.
    let mut totals = (0, 0);
    let mut best: Option<Search<'_>> = None;
    for q in 0..schedule.quenches.max(1) {
        let kind = schedule.starts.for_start(q);
        let best_phi_all = best.as_ref().map(|b| b.best_phi_all);
        let start = if kind == StartKind::InvertedLattice && n >= 2 {
            // The one-particle quench that the copies are made of.
            let single = random_start_with(shape, 1, start_density, StartKind::Random, rng);
            let mut single = Search::continuing(shape, single, totals, best_phi_all);
            let stopped = single.run_stage(&quench, Phase::Quench, polish, rng, observer);
            totals = (single.cycles, single.trial_moves);
            if stopped {
                let b = best.unwrap_or_else(|| {
                    Search::new(shape, random_start_with(shape, n, start_density, StartKind::Random, rng))
                });
                return b.stopped_outcome(totals);
            }
            inverted_copies(shape, &single.best, n, (q / 2) % 2)
        } else {
            random_start_with(shape, n, start_density, kind, rng)
        };
        let paired = matches!(kind, StartKind::InvertedPairs | StartKind::InvertedLattice);
        let stage = if paired { &paired_quench } else { &quench };
        let mut state = Search::continuing(shape, start, totals, best_phi_all);
        let stopped = state.run_stage(stage, Phase::Quench, polish, rng, observer);
        totals = (state.cycles, state.trial_moves);
        if best.as_ref().is_none_or(|b| state.best_phi > b.best_phi) {
            best = Some(state);
        }
        if stopped {
            return best.expect("one quench ran").stopped_outcome(totals);
        }
    }
    let b = best.expect("one quench ran");
    let state = Search::continuing(shape, b.best, totals, Some(b.best_phi_all));
    finish(state, schedule, rng, observer)
}

/// The main stage and fine-tuning from the state's packing.
fn finish<R: Rng>(
    mut state: Search<'_>,
    schedule: &Schedule,
    rng: &mut R,
    observer: &mut impl Observer,
) -> Outcome {
    let shape = state.shape;
    let mut stopped = state.run_stage(&schedule.main, Phase::Main, schedule.polish.as_ref(), rng, observer);
    if let Some(ft) = schedule.fine_tune.as_ref().filter(|_| !stopped && shape.is_convex()) {
        let mut from = state.best.clone();
        from.lattice *= 1.0 + ft.expansion;
        state.restart_from(from);
        stopped = state.run_stage(&ft.stage, Phase::FineTune, schedule.polish.as_ref(), rng, observer);
    }
    if let Some(p) = schedule.polish.as_ref().filter(|_| !stopped) {
        stopped = state.polish_best(p, observer);
    }
    state.outcome(stopped)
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

    /// Runs one stage; returns whether the observer asked to stop. With
    /// `polish`, the best packing is polished whenever the stage stalls
    /// (before a re-expansion or the end), so that later search starts from
    /// the jammed optimum of its basin.
    fn run_stage<R: Rng>(
        &mut self,
        stage: &Stage,
        phase: Phase,
        polish: Option<&Polish>,
        rng: &mut R,
        observer: &mut impl Observer,
    ) -> bool {
        let mut sizes = MoveSizes::new(stage.translation * self.radius, stage.rotation, self.radius);
        let mut strain = stage.strain.clone();
        let mut history: Vec<f64> = Vec::with_capacity(stage.max_cycles.min(1 << 16));
        let start_best = self.best_phi;
        let mut expansion = stage.reexpansion;
        for cycle in 1..=stage.max_cycles {
            self.movements(stage, &mut sizes, rng);
            self.strain(&mut strain, rng);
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
            };
            if observer.cycle(&progress) == Control::Stop {
                return true;
            }
            history.push(self.best_phi.max(start_best));
            let w = stage.convergence_window;
            if w > 0 && history.len() > w {
                let then = history[history.len() - 1 - w];
                if self.best_phi - then <= stage.convergence_tol * self.best_phi {
                    if let Some(p) = polish
                        && self.polish_best(p, observer)
                    {
                        return true;
                    }
                    if expansion < stage.min_reexpansion || expansion <= 0.0 {
                        break;
                    }
                    self.reexpand(expansion);
                    expansion *= stage.reexpand_ratio;
                    sizes = MoveSizes::new(stage.translation * self.radius, stage.rotation, self.radius);
                    strain = stage.strain.clone();
                    history.clear();
                }
            }
        }
        false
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

    fn movements<R: Rng>(&mut self, stage: &Stage, sizes: &mut MoveSizes, rng: &mut R) {
        let n = self.packing.len();
        for _ in 0..stage.moves_per_particle {
            for i in 0..n {
                self.trial_moves += 1;
                let rotate = rng.random::<f64>() < stage.rotation_probability;
                let p = self.near.position(i);
                let (c, s) = self.near.rotation(i);
                let partner = i ^ 1;
                if rotate && stage.paired_rotations && partner < n {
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
                        let f = crate::packing::wrap_unit(inv * q);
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
