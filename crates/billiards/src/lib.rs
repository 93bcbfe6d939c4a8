//! Event-driven packings of growing disks: the "billiards" algorithm of
//! Lubachevsky, Graham & Stillinger (1997).
//!
//! Disks move on straight lines, collide elastically (equal masses) and grow
//! at a common rate until they jam. Collisions are found by an event-driven
//! scheme: every disk has exactly one event (its next pair collision, wall
//! collision or escape from its neighbour region) in a bucketed calendar
//! (constant time per change); pair events carry the partner's trajectory
//! counter, so that predictions made invalid by the partner's later
//! collisions are recognised and re-predicted when they surface. Candidate
//! partners come from neighbour lists with a skin: each disk's list holds
//! the disks whose "reach" disks (radius plus a skin of 0.2 of the largest
//! possible radius, about the centre when the list was built) overlap its
//! own, and a disk that would leave its reach disk has its list rebuilt
//! from a cell grid of the list centres. The cost of a prediction is thus
//! independent of the number of disks.
//!
//! Growth: every disk `i` has radius `s_i · R(t)` with `R(t) = R_0 + G t`;
//! `s_i = 1` except for an optionally enlarged disk (`1 + λ`). The expansion
//! rate `E` is the diameter growth `2G` in units of the mean spacing
//! `ℓ = √(area / n)`, with velocities rescaled to an r.m.s. speed of one `ℓ`
//! per unit time ("heat drain") every window of collisions. At a pair
//! collision the normal relative velocity `v_n` becomes `2σ' − v_n`, where
//! `σ'` is the growth rate of the contact distance, so the disks always
//! separate; walls reflect the same way.
//!
//! Near jamming the growth is slowed: once the reduced pressure `Z` (from
//! the collision virial) exceeds 1000, each window may grow `R` by at most
//! a quarter of its estimated distance to jamming `1/Z`. The structure is
//! frozen by then; the slow final approach lets nearly straight chains and
//! loose grain boundaries settle instead of arresting in a Zeno cascade of
//! collisions, so `R` converges geometrically, window by window.
//!
//! The run stops when the relative growth of `R` over a window of collisions
//! (`50 n` collisions by default) falls below a threshold (1e-12), i.e. when
//! `Z ≳ 2·10¹¹`. Small packings (up to [`POLISH_MAX_N`] disks) are then
//! *polished*: the contact network is identified from the gap distribution,
//! and a Gauss–Newton solve (minimum-norm steps by CGLS) makes every contact
//! exact, which moves the density to the jammed optimum of that network to
//! ~1e-13; contacts are identified at `d(1 + 1e-12)` as in the paper, and
//! rattlers are the disks whose contact directions do not surround them.
//! Larger packings keep the configuration of the dynamics: contacts are the
//! gaps below the clear jump of the gap distribution or, failing one, below
//! `30/Z` (the resolution of the run, reported as `contact_tol`), and the
//! rattlers are the disks that took (almost) no part in the collisions of
//! the last window, i.e. carry no load.
//!
//! The crate never prints or opens files; progress goes to an [`Observer`].
//!
//! # Example
//! ```
//! use densest_billiards::{pack, Container, Params};
//! use rand::SeedableRng;
//! let params = Params { rate: 0.5, ..Params::new(Container::Square, 6) };
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let p = pack(&params, &mut rng, &mut ()).unwrap();
//! assert!(p.phi > 0.5 && p.phi < 0.8);
//! ```

// Index loops over the two frame directions read better than zipped iterators.
#![allow(clippy::needless_range_loop)]

mod analysis;
mod calendar;
pub mod container;
mod sim;
pub mod start;

pub use analysis::{
    CONTACT_TOL, CRYSTAL_MIN_NEIGHBOURS, CRYSTAL_PSI6, Contact, ContactKind, GRAIN_ANGLE_DEG,
    GrainThresholds, Grains, MIN_GRAIN, NEIGHBOUR_CUTOFF, POLISH_MAX_N, SLP_MAX_N, analyse, find_grains,
};
pub use container::{Container, Frame, Wall};
pub use sim::{Progress, Simulation};

use rand::Rng;
use thiserror::Error;

/// What can go wrong when setting up or running a packing.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BilliardsError {
    /// A parameter is out of its range.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Why it was refused.
        reason: String,
    },
    /// A periodic cell too small for the number of disks (a disk could touch
    /// two images of the same disk).
    #[error("{n} disks are too few for the periodic {container}: need at least {min}")]
    TooFewDisks {
        /// The number asked for.
        n: usize,
        /// The container.
        container: &'static str,
        /// The smallest supported number.
        min: usize,
    },
    /// A given starting configuration overlaps or leaves the container.
    #[error("starting configuration is not a packing: {0}")]
    BadStart(String),
    /// The dynamics produced non-finite numbers.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// How the disks start.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Uniform random points of zero radius.
    Random,
    /// Given centres; the disks start at `shrink` times the largest radius
    /// these centres allow.
    Positions {
        /// Disk centres, inside the container.
        positions: Vec<[f64; 2]>,
        /// Fraction (in (0, 1]) of the largest non-overlapping radius to start from.
        shrink: f64,
    },
}

/// Parameters of one packing run.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The container.
    pub container: Container,
    /// Number of disks.
    pub n: usize,
    /// Expansion rate `E`: diameter growth per unit time, in mean spacings.
    pub rate: f64,
    /// Stop when the relative growth of the radius over one window falls below this.
    pub stop_growth: f64,
    /// Collisions per window (velocity rescaling and the stop test); 0 = automatic.
    pub window: u64,
    /// Hard limit on the number of collisions.
    pub max_collisions: u64,
    /// Starting configuration.
    pub start: Start,
    /// `λ`: disk 0 of a random start (or the most central given disk) has
    /// diameter `1 + λ` times the others'.
    pub enlarge: f64,
    /// Whether to polish the jammed configuration (Gauss–Newton on the contacts).
    pub polish: bool,
}

impl Params {
    /// Default parameters for `n` disks in `container`.
    pub fn new(container: Container, n: usize) -> Params {
        Params {
            container,
            n,
            rate: 0.001,
            stop_growth: 1e-12,
            window: 0,
            max_collisions: 2_000_000_000,
            start: Start::Random,
            enlarge: 0.0,
            polish: true,
        }
    }

    /// The window actually used (automatic: `50 n`, at least 5000).
    pub fn effective_window(&self) -> u64 {
        if self.window > 0 { self.window } else { (50 * self.n as u64).max(5000) }
    }
}

/// One disk of a result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Centre x.
    pub x: f64,
    /// Centre y.
    pub y: f64,
    /// Radius.
    pub r: f64,
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// Relative growth over a window fell below the threshold.
    Jammed,
    /// The collision limit was reached.
    CollisionLimit,
    /// The observer asked to stop.
    Observer,
}

/// A finished packing.
#[derive(Clone, Debug, PartialEq)]
pub struct Packing {
    /// The container.
    pub container: Container,
    /// The disks (periodic ones in the frame, hexagon ones in the hexagon).
    pub disks: Vec<Disk>,
    /// Density: total disk area over container area.
    pub phi: f64,
    /// Density when the event-driven run stopped (before polishing).
    pub phi_dynamics: f64,
    /// Contacts at relative tolerance [`Packing::contact_tol`].
    pub contacts: Vec<Contact>,
    /// Indices of the rattlers: polished packings, disks whose contact
    /// directions do not surround them (peeled recursively); unpolished ones,
    /// disks that received under 1% of the mean momentum in the last window.
    pub rattlers: Vec<usize>,
    /// Relative gap below which two bodies count as touching.
    pub contact_tol: f64,
    /// Smallest relative gap of a pair or wall that is not a contact.
    pub min_noncontact_gap: f64,
    /// Pair and wall collisions processed.
    pub collisions: u64,
    /// Whether the polishing step was applied and accepted.
    pub polished: bool,
    /// Why the dynamics stopped.
    pub stop: StopReason,
}

/// Progress reports and early stopping.
pub trait Observer {
    /// Called once per window; return `false` to stop the run.
    fn progress(&mut self, p: &Progress) -> bool;
}

impl Observer for () {
    fn progress(&mut self, _p: &Progress) -> bool {
        true
    }
}

/// Runs the billiards algorithm to jamming and analyses the result.
///
/// The RNG draws the starting points and velocities; the same RNG state
/// gives the same packing.
pub fn pack<R: Rng + ?Sized>(
    params: &Params,
    rng: &mut R,
    observer: &mut dyn Observer,
) -> Result<Packing, BilliardsError> {
    let mut sim = Simulation::new(params, rng)?;
    let stop = sim.run(observer)?;
    Ok(sim.finish(stop))
}
