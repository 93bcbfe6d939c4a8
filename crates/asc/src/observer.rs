//! What a search reports after every cycle, how an observer stops it, and
//! what it returns.

use crate::packing::Packing;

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
pub struct Progress<'a> {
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
    /// The packing after the cycle: the one being compressed, or in
    /// polishing the polished candidate of the best packing.
    pub packing: &'a Packing,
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
    fn cycle(&mut self, progress: &Progress<'_>) -> Control;
}

/// An observer that never stops the run.
pub struct Silent;

impl Observer for Silent {
    fn cycle(&mut self, _: &Progress<'_>) -> Control {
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
