//! A seed's search cut into slices (as the runner's threads take turns on
//! seeds) is the same search run whole, with or without given starts.

use densest_asc::{Outcome, Schedule, SeedSearch, Silent, Stage, StartKind, search_from_random, supercells};
use densest_shapes::families;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A seed advanced a cycle at a time, with other seeds' slices between
/// its own, ends exactly where the same seed run whole ends.
#[test]
fn a_run_cut_into_slices_is_the_run_whole() {
    let shape = families::curved_triangle(-0.5).unwrap();
    let stage = Stage { max_cycles: 120, convergence_window: 40, ..Stage::default() };
    let schedule = Schedule {
        quenches: 3,
        starts: StartKind::InvertedLattice,
        main: stage.clone(),
        fine_tune: None,
        polish: None,
    };
    let whole: Vec<Outcome> = (1..=2)
        .map(|seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            search_from_random(&shape, 2, 0.3, &schedule, &mut rng, &mut Silent)
        })
        .collect();
    let mut seeds: Vec<_> = (1..=2)
        .map(|seed| {
            (SeedSearch::from_random(&shape, 2, 0.3, &schedule), ChaCha8Rng::seed_from_u64(seed), None)
        })
        .collect();
    while seeds.iter().any(|s| s.2.is_none()) {
        for (search, rng, out) in seeds.iter_mut().filter(|s| s.2.is_none()) {
            let mut budget = 1;
            *out = search.advance(rng, &mut Silent, || {
                budget -= 1;
                budget >= 0
            });
        }
    }
    for (w, (_, _, cut)) in whole.iter().zip(seeds) {
        let cut = cut.unwrap();
        assert_eq!((w.phi, w.cycles, w.trial_moves), (cut.phi, cut.cycles, cut.trial_moves));
        assert_eq!(w.best, cut.best);
    }
}

/// The same with given starts (supercells of a lattice packing): sliced
/// runs are the whole runs, and no outcome is below the densest start,
/// even when a short search from random starts ends below it.
#[test]
fn a_run_from_given_starts_is_sliced_alike_and_never_below_them() {
    let shape = families::fat_cross(0.55).unwrap();
    let stage = Stage { max_cycles: 400, convergence_window: 60, ..Stage::default() };
    let lattice_schedule = Schedule { quenches: 2, main: stage, fine_tune: None, ..Schedule::default() };
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let lattice = search_from_random(&shape, 1, 0.3, &lattice_schedule, &mut rng, &mut Silent);
    let starts = supercells(&lattice.best, 2);
    let floor = starts.iter().map(|p| p.density(shape.area())).fold(0.0, f64::max);
    let stage = Stage { max_cycles: 30, convergence_window: 20, ..Stage::default() };
    let schedule =
        Schedule { quenches: 2, main: stage, fine_tune: None, polish: None, ..Schedule::default() };
    let search = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let from_random = search_from_random(&shape, 2, 0.3, &schedule, &mut rng, &mut Silent);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = SeedSearch::from_random_with_starts(&shape, 2, 0.3, &schedule, starts.clone());
        (from_random, s.run(&mut rng, &mut Silent))
    };
    let whole: Vec<(Outcome, Outcome)> = (1..=2).map(search).collect();
    assert!(whole.iter().any(|(random, _)| random.phi < floor), "the random search alone ends below");
    let mut seeds: Vec<_> = (1..=2)
        .map(|seed| {
            let s = SeedSearch::from_random_with_starts(&shape, 2, 0.3, &schedule, starts.clone());
            (s, ChaCha8Rng::seed_from_u64(seed), None)
        })
        .collect();
    while seeds.iter().any(|s| s.2.is_none()) {
        for (search, rng, out) in seeds.iter_mut().filter(|s| s.2.is_none()) {
            let mut budget = 1;
            *out = search.advance(rng, &mut Silent, || {
                budget -= 1;
                budget >= 0
            });
        }
    }
    for ((_, w), (_, _, cut)) in whole.iter().zip(seeds) {
        let cut = cut.unwrap();
        assert!(w.phi >= floor, "{} < {floor}", w.phi);
        assert_eq!((w.phi, w.cycles, w.trial_moves), (cut.phi, cut.cycles, cut.trial_moves));
        assert_eq!(w.best, cut.best);
    }
}
