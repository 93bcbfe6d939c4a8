//! The Torquato–Jiao adaptive-shrinking-cell (ASC) search for dense periodic
//! packings of one shape, after Atkinson, Jiao & Torquato, PRE 86, 031302
//! (2012), Sec. III.
//!
//! A [`Packing`] holds a lattice cell and `N` particles in fractional
//! coordinates; every particle meets every other one and all periodic images,
//! its own included (so `N = 1` is a lattice packing). [`search`] alternates
//! random particle movements with random cell strains biased to shrink the
//! cell, adapting the sizes of both, and reports through an [`Observer`]; for
//! convex shapes it finishes with a fine-tuning pass. Last, [`polish`] takes
//! the best packing to its jammed optimum by sequential linear programming on
//! the linearised contacts (any shape: it needs only signed feature
//! distances), each step checked with the exact overlap predicate.
//!
//! The library never prints or opens files, and its random stream is passed
//! in, so a run depends only on its inputs and seed.
//!
//! # Searching over basis sizes
//! A packing of `d` particles is also a packing of every multiple `m · d`:
//! [`supercells`] lists its `σ(m)` supercells of index `m`, and
//! [`supercell_starts`] those of a set of best packings whose basis divides
//! `n`. [`SeedSearch::from_random_with_starts`] quenches from such starts
//! besides its random ones and never ends below the densest of them, so a
//! search over `N = 1, 2, …` that hands each size the best packings of its
//! divisors is monotone along divisors (`φ(N) ≥ φ(d)` for `d | N`; `N = 5`
//! sees only `N = 1`, `N = 6` not `N = 4`, so the answer over sizes is the
//! best over all of them):
//! ```text
//! let mut bests: Vec<(usize, Packing)> = Vec::new();
//! for n in 1..=6 {
//!     let starts = supercell_starts(&bests, n);
//!     let out = SeedSearch::from_random_with_starts(&shape, n, 0.3, &schedule, starts).run(&mut rng, &mut Silent);
//!     bests.push((n, out.best));
//! }
//! ```
//! [`structure`] then says what a packing is: its primitive basis (a
//! lattice found with `N = 4` reports 1), its [`PlaneGroup`], Table I's
//! columns, contacts and rattlers, and whether the polishing linear program
//! certifies it jammed to first order.
//!
//! # What each part buys at larger N
//! Measured with `examples/basis_search.rs` (raw rows in
//! `benches/results/asc_basis_search_*.csv`): seeds 1–4, the runner's
//! default schedule for a bare shape file (start density 0.2, 8 quenches,
//! fine-tuning and polishing), `N = 1…4` unless said; "hits" counts the
//! seeds that reach the best φ. Densities are deterministic; seconds were
//! not comparable (load 10–22 on 2 cores). The best over sizes: fat cross
//! `w = 0.55` 0.9354839 (`N = 1`), curved triangles `k = 0.1` 0.9675828
//! (`N = 2`), `k = 0.3` 0.9304204 (`N = 4`, `pgg`), `k = 0.7` 0.9297472
//! and Reuleaux 0.9295668 (`N = 3`, `p31m`), pentagon 0.9213107, heptagon
//! 0.8926907, moon `k = 0.5` 0.9286751, crescent `k = −0.5` 0.9118372 (all
//! `N = 2`). Random starts alone find the structures beyond `N = 2`; what
//! the search adds at larger `N` is:
//! - **Supercell starts** (always on in
//!   [`SeedSearch::from_random_with_starts`]) are what makes larger `N`
//!   safe: fat cross `w = 0.55` (to `N = 6`) without them ends at 0.9107780
//!   at `N = 4` and 0.8873435 at `N = 5`, with them at its lattice
//!   0.9354839 at every `N`, 4/4 seeds (1/4 at `N = 2, 4, 6` without);
//!   curved triangle `k = 0.1` at `N = 4` 0.9672248 → 0.9675828 (its
//!   double lattice); crescent `k = −0.5` at `N = 4` 0.8787170 → 0.9118372.
//!   They raise the hit rate where the best is the same (heptagon `N = 3`
//!   1/4 → 4/4, moon `k = 0.5` `N = 4` 2/4 → 4/4). Where the best at `N` is
//!   a new structure they can cost a little: the random quenches are the
//!   same, but the start quenches change which packing (and which random
//!   numbers) the main stage continues with; `k = 0.1` at `N = 3` ends at
//!   0.8587444 with them, 0.8589165 without.
//! - **Spread starts** ([`StartKind::Spread`], orientations spread over
//!   the shape's period, quenched with all particles turning together)
//!   reach the same best φ as random starts on the curved triangles
//!   (`k = 0.3` and `0.7` to `N = 6`, Reuleaux to `N = 4`), the pentagon
//!   and the heptagon (to `N = 4`), with more seeds there at `k = 0.3`
//!   (`N = 4` 3/4 → 4/4, `N = 5` 1/4 → 2/4); on the moons, whose spread is
//!   that of an `N`-fold rotation, they end lower: crescent `k = −0.5`
//!   0.9061431 instead of 0.9118372 at `N = 2` and `4`, 0.8550565 (its
//!   lattice) instead of 0.8867811 at `N = 3`; moon `k = 0.5` 0.9123139
//!   instead of 0.9192568 at `N = 3`. Not a default: an option.
//! - **More quenches** (`8 · N / 2` at `N ≥ 2`: 12 at `N = 3`, 16 at
//!   `N = 4`; with supercell starts) reach the same best φ at even `N` on
//!   curved triangles `k = 0.1`, `0.3`, `0.7`, heptagon and both moons, with
//!   more seeds there (`k = 0.3` `N = 4` 3/4 → 4/4, moon `k = 0.5` `N = 3`
//!   2/4 → 4/4) at up to twice the time; at `N = 3`, where no seed agrees
//!   with another on the low-symmetry `p1` optima, they move the best
//!   either way: `k = 0.1` 0.8587444 → 0.8589122, crescent 0.8867811 →
//!   0.8857195. Not a default.
//!
//! # Example
//! ```
//! use densest_asc::{random_start, search, Schedule, Silent, Stage, StartKind};
//! use densest_shapes::families;
//! use rand::SeedableRng;
//! let square = families::fat_cross(1.0).unwrap();
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let start = random_start(&square, 1, 0.3, &mut rng);
//! let schedule = Schedule { quenches: 1, starts: StartKind::Random, main: Stage { max_cycles: 300, ..Stage::default() }, fine_tune: None, polish: None };
//! let out = search(&square, start, &schedule, &mut rng, &mut Silent);
//! assert!(out.phi > 0.9); // squares tile the plane
//! ```

mod moves;
mod observer;
mod packing;
mod polish;
mod schedule;
mod search;
mod start;
mod structure;
mod supercell;
mod symmetry;

pub use densest_space::wrap_unit;
pub use moves::StrainStep;
pub use observer::{Control, Observer, Outcome, Phase, Progress, Silent};
pub use packing::{Neighbourhood, Packing};
pub use polish::{Polish, Polished, polish};
pub use schedule::{FineTune, Schedule, Stage};
pub use search::{SeedSearch, search, search_from_random};
pub use start::{StartKind, random_start};
pub use structure::{PlaneGroup, STRUCTURE_CONTACT_GAP, Structure, StructureTolerances, structure};
pub use supercell::{supercell, supercell_starts, supercells};
