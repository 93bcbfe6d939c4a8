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
//! ~1e-13; contacts are identified at `d(1 + 1e-12)` as in the paper
//! (`densest_space::CONTACT_TOLERANCE`, the touching tolerance of the shapes), and
//! rattlers are the disks whose contact directions do not surround them.
//! Larger packings keep the configuration of the dynamics: contacts are the
//! gaps below the clear jump of the gap distribution or, failing one, below
//! `30/Z` (the resolution of the run, reported as `contact_tol`), and the
//! rattlers are the disks that took (almost) no part in the collisions of
//! the last window, i.e. carry no load.
//!
//! [`search`] runs one seed's search: a packing from a random start, then
//! restarts from shaken copies of the densest packing so far (every centre
//! displaced at random by up to a fraction of a radius, the disks shrunk
//! and regrown), keeping the densest; [`ladder_rate`] gives each seed of a
//! small search its expansion rate. A polished packing of up to
//! [`SLP_MAX_N`] disks carries a certificate ([`Packing::certified`]): a
//! linear program over its contacts finds no centre motion that grows the
//! disks to first order.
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
mod cells;
mod contacts;
pub mod container;
mod grains;
mod lists;
mod neighbours;
mod packing;
mod params;
mod polish;
mod predict;
mod progress;
mod search;
mod sim;
pub mod start;
mod trajectories;
mod window;

pub use contacts::{Contact, ContactKind, analyse};
pub use container::{Container, Frame, Wall};
pub use grains::{
    CRYSTAL_MIN_NEIGHBOURS, CRYSTAL_PSI6, GRAIN_ANGLE_DEG, GrainThresholds, Grains, MIN_GRAIN,
    NEIGHBOUR_CUTOFF, find_grains,
};
pub use packing::{Disk, Packing, StopReason};
pub use params::{BYTES_PER_DISK, BilliardsError, MAX_DISKS, MAX_RATE, MIN_RATE, Params, Start};
pub use polish::{POLISH_MAX_N, SLP_MAX_N};
pub use progress::{ORDERING_PHI, Observer, Progress, RateMeter};
pub use search::{RATE_LADDER, Restarts, SearchOutcome, ladder_rate, search};
pub use sim::Simulation;
pub use window::FREEZE_PRESSURE;

use rand::Rng;

/// Runs the billiards algorithm to jamming and analyses the result.
///
/// The parameters are checked first ([`Params::validate`]); a result that
/// is not finite is an error ([`BilliardsError::Numerical`]), never a
/// packing. The RNG draws the starting points and velocities; the same RNG state
/// gives the same packing.
pub fn pack<R: Rng + ?Sized>(
    params: &Params,
    rng: &mut R,
    observer: &mut dyn Observer,
) -> Result<Packing, BilliardsError> {
    let mut sim = Simulation::new(params, rng)?;
    let stop = sim.run(observer)?;
    let packing = sim.finish(stop);
    if !packing.phi.is_finite()
        || packing.disks.iter().any(|d| !(d.x.is_finite() && d.y.is_finite() && d.r.is_finite()))
    {
        return Err(BilliardsError::Numerical(format!("the packing is not finite (phi {})", packing.phi)));
    }
    Ok(packing)
}
