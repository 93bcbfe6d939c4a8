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
//! divisors is monotone in `N`:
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
mod packing;
mod polish;
mod search;
mod start;
mod structure;
mod supercell;
mod symmetry;

pub use moves::StrainStep;
pub use packing::{Neighbourhood, Packing, wrap_unit};
pub use polish::{Polish, Polished, polish};
pub use search::{
    Control, FineTune, Observer, Outcome, Phase, Progress, Schedule, SeedSearch, Silent, Stage, search,
    search_from_random,
};
pub use start::{StartKind, random_start};
pub use structure::{PlaneGroup, Structure, StructureTolerances, structure};
pub use supercell::{supercell, supercell_starts, supercells};
